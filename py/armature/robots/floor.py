"""The model on a floor: its root free, a floor plane, the parts touching it with friction (``simulate --floor``).

:func:`document` is the MJCF of :mod:`armature.robots.mjcf` with these changes, all decided by what the robot
view declares (:func:`plan`), never by a model's name:

- the root node's own joints (the car's ``heading`` and ``distance``, the humanoid's ``torso_turn``) become
  one free joint, ``<root>_free``: the floor carries the root, no servo does; their servos go;
- a slider that moved the root and drives other joints (the car's ``distance``, whose followers are the four
  ``<wheel>_spin``) drives those through an open differential: a fixed tendon whose length is the mean of
  the followers' values over their multipliers (so, in the slider's own units, the slider's value), and the
  slider's servo (same gains, range and effort) on that tendon. Each follower turns as its contact lets it,
  the inner wheel slower than the outer in a turn; the equality constraints that tied them to the slider go;
- the differential turns the followers that only roll (the car's rear wheels); a follower steered by
  another joint rolls free (the front wheels), as on a car with rear-wheel drive (driving all four through
  one differential let the front pair, on a longer path in a turn, set the mean: the car turned 4 % less);
- a wheel (:class:`Wheel`: a continuous turn that such a slide drives) touches the floor through a sphere on
  its axle as large as the part around the axle (:func:`wheel_contact`); every other part through its mesh
  (MuJoCo: the mesh's convex hull). Parts touch the floor only, never each other (the kit's parts overlap
  where they meet): ``contype``/``conaffinity`` bits; contacts as stiff as the joint limits
  (:data:`CONTACT_TIMECONST`);
- the servos of the joints that carry a part on the floor are faster (:data:`FLOOR_BANDWIDTH`);
- the floor is a plane at z = 0 (the kit's ground: the car's wheels and the humanoid's soles stand on it),
  with a checker so the motion shows in a render; contacts on, elliptic friction cones, :data:`FRICTION`.

The keyframes (``<key>``) of the MJCF are left out: a free joint's ``qpos`` is seven numbers, the root's
place, which the tree gives per pose (:meth:`armature.robots.simulate.Simulation.set_pose`).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from armature import models, paths
from armature.robots import documents, mjcf
from armature.robots import robot as robot_view
from armature.robots.documents import number_text
from armature.robots.inertia import MM
from armature.robots.robot import Robot

if TYPE_CHECKING:
    from build123d import Shape

FRICTION = (1.0, 0.005, 0.0001)
"""MuJoCo's ``friction``: sliding (rubber on a floor, about 1), torsional, rolling."""
IMPRATIO = 10.0
"""MuJoCo's ``impratio``: frictional constraints this much harder than normal ones, so a rolling wheel creeps
little (with elliptic cones, as MuJoCo's documentation advises)."""
FLOOR_BIT = 1
"""The contact bit: the floor's ``contype`` and every part's ``conaffinity``, so parts touch the floor only."""
FLOOR_SIZE = 1.5
"""Metres: the floor's half side (drawn; contacts see an infinite plane)."""
WHEEL_GROUP = 3
"""MuJoCo's geom group of a wheel's contact sphere (not drawn by default: the mesh is)."""
CONTACT_TIMECONST = mjcf.LIMIT_TIMECONST
"""Seconds: the contacts' time constant (MuJoCo's ``solref``; its default 0.02 lets a wheel sink 0.09 mm into
the floor, which shortens its rolling radius by 0.4 %), as stiff as the joint limits."""
FLOOR_BANDWIDTH = 200.0
"""Hz: the bandwidth of the servos whose joint carries a part on the floor (a wheel's steering, a leg). Their
load there is the floor's reaction (a tyre's scrub, the body's weight), which the inertia-based
:data:`armature.robots.mjcf.BANDWIDTH` does not see; at 25 Hz the car's steering reached 5 of its 25 degrees.
An eighth of the step's rate at :data:`armature.robots.mjcf.TIMESTEP`: stable."""
ON_FLOOR = 1e-3
"""Metres: a part whose lowest point in the model's default pose is this near z = 0 stands on the floor."""


@dataclass(frozen=True)
class Wheel:
    """A wheel: a continuous turn of a node driven by a slide that moved the root (rolling, ``distance / r``).

    Attributes:
        body: the node (MuJoCo body) that turns.
        joint: the turn's joint.
        drive: the slider whose slide drives it.
        radius: metres, the kit's rolling radius: ``1 / multiplier`` (the joint's radians per metre driven).
    """

    body: str
    joint: str
    drive: str
    radius: float


@dataclass(frozen=True)
class FloorPlan:
    """What :func:`document` changes, from the robot view.

    Attributes:
        root: the root node.
        freed: the root's own joints, replaced by the free joint.
        drives: slider (one that moved the root) -> the joints it drives, which the differential turns.
        wheels: the wheels among those.
        grounded: the sliders whose joint carries a part on the floor in the default pose (servos of
            :data:`FLOOR_BANDWIDTH`), not those the free root replaced.
    """

    root: str
    freed: tuple[str, ...]
    drives: dict[str, tuple[str, ...]]
    wheels: tuple[Wheel, ...]
    grounded: tuple[str, ...]

    @property
    def free_joint(self) -> str:
        """The free joint's name, ``<root>_free``."""
        return f"{self.root}_free"


def plan(view: Robot) -> FloorPlan:
    """The floor's changes to ``view``'s MJCF (:mod:`armature.robots.floor`)."""
    chains = mjcf.body_chains(view)
    root = next(link.name for link in view.links if link.name in chains)
    freed = tuple(j.name for j in chains[root] if j.moves)
    slider_names = {p.name for p in view.sliders}
    drives: dict[str, tuple[str, ...]] = {}
    wheels: list[Wheel] = []
    body_of = {j.name: link for link, chain in chains.items() for j in chain}
    for name in freed:
        if name not in slider_names:
            continue
        followers = tuple(j.name for j in view.joints if j.moves and j.master == name)
        steered = {f for f in followers if any(j.moves and j.name != f for j in chains[body_of[f]])}
        if followers:
            drives[name] = tuple(f for f in followers if f not in steered) or followers
        if view.joint(name).kind != "prismatic":
            continue
        for follower in followers:
            joint = view.joint(follower)
            if joint.kind == "continuous":
                wheels.append(Wheel(body_of[follower], follower, name, 1.0 / abs(joint.multiplier)))
    frames = view.world_frames()
    parent_of = {link: chain[0].parent for link, chain in chains.items()}
    carrying: set[str] = set()
    for link in chains:
        symbol = view.link(link).symbol
        if symbol is None:
            continue
        corners = robot_view.box_corners(view.shapes[symbol]) * MM
        if (corners @ frames[link][:3, :3].T + frames[link][:3, 3])[:, 2].min() > ON_FLOOR:
            continue
        while link in chains:  # the joints from the root to a part on the floor carry it
            carrying.update(j.name for j in chains[link] if j.moves)
            link = parent_of[link]
    grounded = tuple(p.name for p in view.sliders if p.name in carrying and p.name not in freed)
    return FloorPlan(root, freed, drives, tuple(wheels), grounded)


def wheel_contact(model: str, view: Robot, wheel: Wheel) -> tuple[np.ndarray, float]:
    """The contact sphere of ``wheel``: on its axle, as large as the part's own mesh around the axle.

    A wheel touches the floor at one point below its axle, as a tyre's narrow contact does: a sphere, since a
    cylinder touches at its two edges, which scrub against the steering (the car's steering servo then lagged
    its target by 0.3 degrees and the car turned 10 % less than its steer).

    Returns:
        (its centre (3,) in the body's frame, metres: the axle's middle; its radius, metres: the largest
        distance of the mesh's vertices, OCCT's, which lie on the exact surface, from the axle).
    """
    from armature.exports import symbols

    chain = mjcf.body_chains(view)[wheel.body]
    placed = {joint.name: (axis, anchor) for joint, axis, anchor in mjcf.body_frame(chain)[1]}
    axis, anchor = placed[wheel.joint]
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    symbol = view.link(wheel.body).symbol
    assert symbol is not None, f"{wheel.body}: a wheel without a part rolls on nothing"
    points = np.asarray(symbols.build123d_symbol(model, symbol).vertices) * MM - anchor
    along = points @ axis
    radial = np.linalg.norm(points - np.outer(along, axis), axis=1)
    return anchor + axis * (along.max() + along.min()) / 2, float(radial.max())


def _vec(values) -> str:
    return " ".join(number_text(v) for v in values)


def document(model: str) -> tuple[ET.Element, dict[str, Shape]]:
    """The MJCF of ``model`` on the floor (:mod:`armature.robots.floor`), and the meshes it refers to.

    Raises:
        ValueError: a scene, or a model the robot view refuses.
        KeyError: an unknown model.
    """
    xml, shapes = mjcf.document(model)
    view = robot_view.view(model, "MJCF")
    floor = plan(view)
    xml.append(
        ET.Comment(
            f" On the floor (armature.robots.floor): {floor.root} free ({', '.join(floor.freed)} replaced), "
            f"driven through a differential: {', '.join(floor.drives) or 'none'}. "
        )
    )
    option = xml.find("option")
    assert option is not None
    option.set("cone", "elliptic")
    option.set("impratio", number_text(IMPRATIO))
    for flag in option.findall("flag"):
        option.remove(flag)
    asset = xml.find("asset")
    assert asset is not None
    ET.SubElement(
        asset,
        "texture",
        name="floor",
        type="2d",
        builtin="checker",
        rgb1=_vec(mjcf.FLOOR_COLOR[:3]),
        rgb2=_vec(0.9 * c for c in mjcf.FLOOR_COLOR[:3]),
        width="512",
        height="512",
    )
    ET.SubElement(asset, "material", name="floor", texture="floor", texrepeat=_vec((2 * FLOOR_SIZE / 0.1,) * 2))
    world = xml.find("worldbody")
    assert world is not None
    ground = world.find("geom[@name='floor']")
    assert ground is not None
    ground.attrib.pop("rgba", None)
    ground.set("material", "floor")
    ground.set("size", _vec((FLOOR_SIZE, FLOOR_SIZE, 0.01)))
    ground.set("contype", str(FLOOR_BIT))
    ground.set("conaffinity", "0")
    ground.set("friction", _vec(FRICTION))
    ground.set("solref", f"{number_text(CONTACT_TIMECONST)} 1")
    bodies = {body.get("name"): body for body in world.iter("body")}
    root = bodies[floor.root]
    for joint in root.findall("joint"):
        if joint.get("name") in floor.freed:
            root.remove(joint)
    root.insert(1, ET.Element("freejoint", name=floor.free_joint))
    wheel_bodies = {w.body: w for w in floor.wheels}
    for name, body in bodies.items():
        for geom in body.findall("geom"):
            if name not in wheel_bodies:
                geom.set("conaffinity", str(FLOOR_BIT))
                geom.set("friction", _vec(FRICTION))
                geom.set("solref", f"{number_text(CONTACT_TIMECONST)} 1")
        if name in wheel_bodies:
            centre, radius = wheel_contact(model, view, wheel_bodies[name])
            ET.SubElement(
                body,
                "geom",
                name=f"{name}_contact",
                type="sphere",
                size=_vec((radius,)),
                pos=_vec(centre),
                conaffinity=str(FLOOR_BIT),
                friction=_vec(FRICTION),
                solref=f"{number_text(CONTACT_TIMECONST)} 1",
                group=str(WHEEL_GROUP),
                rgba="0 0 0 0",
                mass="0",
            )
    actuators = xml.find("actuator")
    assert actuators is not None
    scale = FLOOR_BANDWIDTH / mjcf.BANDWIDTH
    for actuator in list(actuators):
        joint_name = actuator.get("joint")
        if joint_name in floor.grounded:  # critically damped at the same inertia, faster
            actuator.set("kp", number_text(float(actuator.get("kp", "0")) * scale**2))
            actuator.set("kv", number_text(float(actuator.get("kv", "0")) * scale))
        if joint_name not in floor.freed:
            continue
        actuators.remove(actuator)
        if joint_name in floor.drives:
            actuator.attrib.pop("joint")
            actuator.set("tendon", f"{joint_name}_drive")
            actuators.append(actuator)
    if floor.drives:
        tendons = ET.Element("tendon")
        xml.insert(list(xml).index(actuators), tendons)
        for slider, followers in floor.drives.items():
            fixed = ET.SubElement(tendons, "fixed", name=f"{slider}_drive")
            for follower in followers:
                coef = 1.0 / (len(followers) * view.joint(follower).multiplier)
                ET.SubElement(fixed, "joint", joint=follower, coef=number_text(coef))
    equality = xml.find("equality")
    if equality is not None:
        for constraint in list(equality):
            if constraint.get("joint2") in floor.drives:
                equality.remove(constraint)
        if not list(equality):
            xml.remove(equality)
    keyframes = xml.find("keyframe")
    if keyframes is not None:
        xml.remove(keyframes)
    return xml, shapes


def write(model: str, out_dir: Path | str | None = None) -> Path:
    """Write ``<out>/<model>/<model>_floor.xml`` and its ``meshes/``, all at once (as :func:`mjcf.write`).

    Raises:
        ValueError: a scene, or a model the robot view refuses.
        KeyError: an unknown model.
    """
    models.scad(model)
    xml, shapes = document(model)
    out = Path(out_dir) if out_dir is not None else paths.EXPORTS_DIR / "mjcf"
    return documents.write_document(model, xml, shapes, out, "_floor.xml")


def yaw(rotation: np.ndarray) -> float:
    """Degrees: the heading of a frame (3, 3), its X axis's direction about world Z."""
    return math.degrees(math.atan2(rotation[1, 0], rotation[0, 0]))


def tilt(rotation: np.ndarray, kit: np.ndarray) -> float:
    """Degrees between the Z axes of two frames (3, 3): how far one leans from the other."""
    return math.degrees(math.acos(min(1.0, max(-1.0, float(rotation[:, 2] @ kit[:, 2])))))


@dataclass(frozen=True)
class FloorReading:
    """What :class:`FloorMeter` measured at one time, against the kit's tree of that time's pose.

    Attributes:
        travel: mm, the root's path along the floor since the start, signed by its heading (backwards < 0).
        driven: mm, the change of the slider that drives the wheels (the car's ``distance``) since the start,
            ``0`` for a model with none.
        heading: degrees, the root's heading less the kit's tree's root's (wrapped to [-180, 180)).
        tilt: degrees between the root's Z axis and the kit's tree's root's.
        height: mm, the root's height above the kit's tree's root's (a figure sinking or falling: negative).
        wheel_slip: wheel joint -> percent: ``(turn * radius - travel) / |travel|`` since the start, the
            wheel's turn times the kit's rolling radius against how far its centre went along its rolling
            direction (``0`` until it went 1 mm).
        foot_slip: body -> mm, how far the body's lowest points at the start (a part resting on the floor that
            is no wheel) moved along the floor since.
    """

    travel: float
    driven: float
    heading: float
    tilt: float
    height: float
    wheel_slip: dict[str, float]
    foot_slip: dict[str, float]

    @property
    def travel_error(self) -> float:
        """Percent: the travel against the driven slider's change (``0`` while it is under 1 mm)."""
        return 100 * (self.travel - self.driven) / abs(self.driven) if abs(self.driven) >= 1 else 0.0


class FloorMeter:
    """Follows a free root on the floor step by step (:meth:`sample`) and reads it against the kit's tree.

    Args:
        sim_mj: the ``mujoco.MjModel`` of a :func:`document`.
        data: its ``mujoco.MjData``, at the start (:meth:`armature.robots.simulate.Simulation.set_pose`).
        view: the robot view.
        points: body -> (n, 3) float, its origin and its part's bounding box corners, metres, body frame.
        start: the pose at the start (kit units).
    """

    def __init__(self, sim_mj: Any, data: Any, view: Robot, points: dict[str, np.ndarray], start: dict) -> None:
        self.mj, self.data, self.view = sim_mj, data, view
        self.plan = plan(view)
        self.start = dict(start)
        drive = [w.drive for w in self.plan.wheels]
        self.drive = drive[0] if drive else None
        root = data.body(self.plan.root)
        self._last = root.xpos.copy()
        self.travel = 0.0
        self._turn0 = {w.joint: self._angle(w.joint) for w in self.plan.wheels}
        self._centre = {w.joint: data.xanchor[sim_mj.joint(w.joint).id].copy() for w in self.plan.wheels}
        self.rolled = {w.joint: 0.0 for w in self.plan.wheels}
        wheels = {w.body for w in self.plan.wheels}
        self.feet: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        for name, pts in points.items():
            body = data.body(name)
            pts = pts[1:]  # the part's bounding box corners (a frame on the ground, as the car's, is no foot)
            world = pts @ body.xmat.reshape(3, 3).T + body.xpos
            if name in wheels or not len(pts) or world[:, 2].min() > ON_FLOOR:
                continue
            low = pts[world[:, 2] <= world[:, 2].min() + ON_FLOOR].mean(axis=0)
            self.feet[name] = (low, body.xmat.reshape(3, 3) @ low + body.xpos)

    def _angle(self, joint: str) -> float:
        return float(self.data.qpos[self.mj.joint(joint).qposadr[0]])

    def sample(self) -> None:
        """Add the motion since the last sample (call it every few steps: the paths are chords)."""
        root = self.data.body(self.plan.root)
        step = (root.xpos - self._last)[:2]
        forward = root.xmat.reshape(3, 3)[:2, 0]
        self.travel += float(np.copysign(np.linalg.norm(step), step @ forward))
        self._last = root.xpos.copy()
        for wheel in self.plan.wheels:
            joint = self.mj.joint(wheel.joint).id
            centre = self.data.xanchor[joint].copy()
            rolling = np.cross(self.data.xaxis[joint], (0.0, 0.0, 1.0))
            self.rolled[wheel.joint] += float((centre - self._centre[wheel.joint]) @ rolling)
            self._centre[wheel.joint] = centre

    def reading(self, pose: dict, kit_root: np.ndarray) -> FloorReading:
        """The reading now, against ``pose`` (kit units) and its tree's root world matrix (4, 4, mm)."""
        root = self.data.body(self.plan.root).xmat.reshape(3, 3)
        height = 1000 * float(self.data.body(self.plan.root).xpos[2]) - float(kit_root[2, 3])
        heading = (yaw(root) - yaw(kit_root[:3, :3]) + 180.0) % 360.0 - 180.0
        slips: dict[str, float] = {}
        for wheel in self.plan.wheels:
            rolled = self.rolled[wheel.joint]
            turned = (self._angle(wheel.joint) - self._turn0[wheel.joint]) * wheel.radius
            slips[wheel.joint] = 100 * (turned - rolled) / abs(rolled) if abs(rolled) >= 1e-3 else 0.0
        feet = {}
        for name, (low, first) in self.feet.items():
            body = self.data.body(name)
            feet[name] = 1000 * float(np.linalg.norm((body.xmat.reshape(3, 3) @ low + body.xpos - first)[:2]))
        driven = pose[self.drive] - self.start[self.drive] if self.drive else 0.0
        return FloorReading(1000 * self.travel, driven, heading, tilt(root, kit_root[:3, :3]), height, slips, feet)
