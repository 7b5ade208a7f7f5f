"""The robot view of a model's tree: links, joints, limits, inertials and driven joints, in SI units.

The URDF (:mod:`armature.robots.urdf`) and the MJCF (:mod:`armature.robots.mjcf`) are two
writers of this one view, so they cannot disagree. Everything comes from the
Python tree (:mod:`armature.hierarchy.tree`) of the model at its default pose:

- one :class:`Link` per node, named as the node, its frame the node's frame,
  its mesh the node's symbol; a link ``world`` is the model's origin. A node
  moved by two joints with nothing fixed between them (the humanoid's
  shoulders and hips, the head's turn then nod) gets a link ``<joint>_link``
  between the two turns (a URDF joint has one axis).
- one :class:`RobotJoint` per joint of a node's chain
  (:class:`armature.hierarchy.frames.Joint`), its origin the product of the fixed
  factors before it; a node with no joint, or fixed factors after its last
  one, hangs from a ``fixed`` joint ``<node>_mount``.
- a joint's limits are its Customizer slider's range in radians or metres;
  a joint driven by another's parameter (the car's ``front_right_wheel_steer``
  by ``steer``, each ``<wheel>_spin`` by ``distance``) follows the joint named
  after the parameter with a multiplier (URDF ``mimic``, MJCF equality).
- effort and velocity limits: the model module's ``EFFORT`` and ``VELOCITY``
  (joint name -> N m or N, rad/s or m/s) where it names the joint, else
  :data:`DEFAULT_EFFORT` and :data:`DEFAULT_VELOCITY` for its kind: a hobby
  servo's, the size of motor that would drive these desk-sized PLA parts.
- every link with geometry has an :class:`Inertial`: mass = volume x density,
  the centre of mass and the inertia tensor about it in the link's frame, from
  OCCT's mass properties of the part's exact build123d solid
  (:func:`mass_properties`), never from a mesh. The density is the model's
  ``DENSITY`` (kg/m^3; the .scad file's ``DENSITY``, PLA's 1240 in every
  model). A link between two turns has no geometry: it gets
  :data:`GIMBAL_MASS` and :data:`GIMBAL_INERTIA`, small enough to change no
  dynamics (a milligram, under 0.1 % of the lightest part) and large enough
  for every reader (MuJoCo refuses a moving body whose mass or inertia is
  below ``mjMINVAL``, 1e-15).

A scene (a model whose Customizer has a ``Scene`` tab) is many robots and
has no robot view: :func:`view` refuses it with one line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from armature import models
from armature.errors import InvalidValue, UnknownName
from armature.hierarchy import joints
from armature.hierarchy.frames import Joint, axis_matrix, compose, matrix
from armature.hierarchy.joints import Parameter
from armature.robots.inertia import MM, Inertial, gimbal_inertial, inertial

if TYPE_CHECKING:
    from build123d import Shape

    from armature.hierarchy.tree import Node

DEG = math.pi / 180
"""Radians per degree."""
ROOT_LINK = "world"
"""The link at the model's origin."""

DEFAULT_EFFORT = {"revolute": 1.0, "continuous": 1.0, "prismatic": 20.0}
"""The effort limit of a joint of each kind, N m (turns) or N (slides): a standard hobby servo's
stall torque (about 1 N m), and 20 N for a slide. The models' heaviest load is the robot arm's
shoulder, 0.06 N m under gravity with the arm held level."""
DEFAULT_VELOCITY = {"revolute": 6.0, "continuous": 6.0, "prismatic": 1.0}
"""The velocity limit of a joint of each kind, rad/s (turns) or m/s (slides): a hobby servo's
no-load speed (60 degrees in 0.17 s), and 1 m/s for a slide."""


@dataclass(frozen=True)
class Link:
    """One link (MuJoCo: one body) of the robot.

    Attributes:
        name: the node's name, ``world``, or ``<joint>_link`` between two turns.
        node: the node's name, or ``None`` for ``world`` and a link between turns.
        symbol: the symbol whose mesh it carries (``None``: no geometry).
        color: the node's colour name (``None``: no geometry).
        inertial: its mass properties (``None`` for ``world`` only).
    """

    name: str
    node: str | None
    symbol: str | None
    color: str | None
    inertial: Inertial | None

    @property
    def mass_properties(self) -> Inertial:
        """:attr:`inertial` of a link that has one (every link but ``world``).

        Raises:
            ValueError: the link is ``world``.
        """
        if self.inertial is None:
            raise ValueError(f"link {self.name!r} has no mass properties")
        return self.inertial


@dataclass(frozen=True)
class RobotJoint:
    """One joint between two links.

    Attributes:
        name: the joint's name (``<node>_mount`` for a fixed one).
        kind: ``revolute``, ``continuous``, ``prismatic`` or ``fixed``.
        parent: the parent link's name.
        child: the child link's name.
        origin: (4, 4) float, the child's frame in the parent's at the joint's
            zero, metres.
        axis: the unit axis in the child's frame (``None`` when fixed).
        limits: (lower, upper) in radians or metres, or ``None`` (fixed,
            continuous).
        effort: N m or N (``None`` when fixed).
        velocity: rad/s or m/s (``None`` when fixed).
        master: the joint it follows (``None``: driven by its own slider).
        multiplier: its value per unit of the master's (SI units both).
    """

    name: str
    kind: str
    parent: str
    child: str
    origin: np.ndarray
    axis: tuple[float, float, float] | None = None
    limits: tuple[float, float] | None = None
    effort: float | None = None
    velocity: float | None = None
    master: str | None = None
    multiplier: float = 1.0

    @property
    def moves(self) -> bool:
        """Whether it is not fixed."""
        return self.kind != "fixed"


@dataclass(frozen=True)
class Robot:
    """The robot view of a model.

    Attributes:
        model: the model.
        density: kg/m^3.
        links: ``world`` first, then parents before children.
        joints: in the same order as their child links.
        shapes: symbol -> the build123d shape of its mesh (mm, the symbol's frame).
        sliders: the Customizer joints (:func:`armature.hierarchy.joints.joints`), each
            the name of the joint it drives.
    """

    model: str
    density: float
    links: tuple[Link, ...]
    joints: tuple[RobotJoint, ...]
    shapes: dict[str, Shape]
    sliders: tuple[Parameter, ...]

    def link(self, name: str) -> Link:
        """The link called ``name``.

        Raises:
            KeyError: there is none.
        """
        for link in self.links:
            if link.name == name:
                return link
        raise UnknownName(f"{self.model}: no link {name!r}")

    def joint(self, name: str) -> RobotJoint:
        """The joint called ``name``.

        Raises:
            KeyError: there is none.
        """
        for joint in self.joints:
            if joint.name == name:
                return joint
        raise UnknownName(f"{self.model}: no joint {name!r}")

    def slider_range(self, name: str) -> tuple[float, float]:
        """The Customizer slider ``name``'s range in SI units (radians or metres), low end first."""
        p = next(p for p in self.sliders if p.name == name)
        kind = self.joint(name).kind
        low, high, _ = p.slider
        return (to_si(low, kind), to_si(high, kind))

    def configuration(self, pose: dict[str, float]) -> dict[str, float]:
        """Every moving joint's value for a pose, SI units: a slider's joint its value, a follower its master's
        times the multiplier.

        Args:
            pose: parameter -> value in the kit's units (degrees, mm), as :func:`armature.hierarchy.poses.resolve` gives.
        """
        out = {p.name: to_si(pose[p.name], self.joint(p.name).kind) for p in self.sliders}
        for joint in self.joints:
            if joint.moves and joint.master is not None:
                out[joint.name] = joint.multiplier * out[joint.master]
        return out

    def world_frames(self, q: dict[str, float] | None = None) -> dict[str, np.ndarray]:
        """Every link's (4, 4) world matrix in metres at the joint values ``q`` (default all zero).

        Args:
            q: moving joint name -> radians or metres; a joint not named is at zero.
        """
        q = q or {}
        out = {ROOT_LINK: np.eye(4)}
        for joint in self.joints:
            out[joint.child] = out[joint.parent] @ joint.origin @ motion(joint, q.get(joint.name, 0.0))
        return out


def box_corners(shape: Shape) -> np.ndarray:
    """(8, 3) float: the corners of ``shape``'s bounding box, in its own frame and units (mm)."""
    bb = shape.bounding_box()
    lo, hi = np.array(tuple(bb.min)), np.array(tuple(bb.max))
    return np.array([np.where([i & 1, i & 2, i & 4], hi, lo) for i in range(8)])


def to_si(value: float, kind: str) -> float:
    """A joint value in the kit's units (degrees, or mm for a slide) in SI (radians, metres)."""
    return value * MM if kind == "prismatic" else math.radians(value)


def unit(kind: str) -> float:
    """The SI units per kit unit of a joint of ``kind``: radians per degree, metres per mm."""
    return MM if kind == "prismatic" else DEG


def motion(joint: RobotJoint, value: float) -> np.ndarray:
    """(4, 4) float: the joint's motion at ``value`` (radians or metres) about or along its axis."""
    m = np.eye(4)
    if joint.kind == "fixed" or joint.axis is None or value == 0:
        return m
    if joint.kind == "prismatic":
        m[:3, 3] = value * np.asarray(joint.axis, dtype=float)
        return m
    assert joint.axis is not None, f"{joint.name}: a joint that moves has an axis"
    return axis_matrix(joint.axis, math.degrees(value))


def density(model: str) -> float:
    """The model's density (kg/m^3, :attr:`armature.models.Model.density`).

    Raises:
        InvalidValue: not a finite number.
    """
    value = float(models.get(model).density)
    if not math.isfinite(value):
        raise InvalidValue(f"{model}: density {value!r} must be a positive number of kg/m^3")
    return value


def refuse_scene(model: str, what: str, advice: str = "") -> None:
    """Raise ``ValueError`` for a scene: it has no ``what`` meaning (one line).

    Args:
        model: the model.
        what: the format or the run (``URDF``, ``MJCF``, ``simulation``).
        advice: the message's end; default ``write the <what> of the model it places``.

    Raises:
        ValueError: ``model`` is a scene.
        KeyError: an unknown model.
    """
    if joints.is_scene(model):
        raise InvalidValue(
            f"{model} is a scene (its Customizer has a {joints.SCENE_TAB} tab), many models in one: "
            f"it has no {what} meaning; {advice or f'write the {what} of the model it places'}"
        )


def view(model: str, what: str = "robot") -> Robot:
    """The robot view of ``model`` at its default pose.

    Args:
        model: the model.
        what: the format asked for, named in a scene's refusal (``URDF``, ``MJCF``).

    Raises:
        ValueError: a scene; two joints of one name; nodes of one symbol with
            different geometry; a follower whose joint is missing.
        KeyError: an unknown model.
    """
    params = {p.name: p for p in joints.parameters(model)}
    refuse_scene(model, what)
    described = models.get(model)
    root = described.build({name: p.default for name, p in params.items()})
    rho = density(model)
    efforts, velocities = described.efforts, described.velocities
    all_joints = {j.name: j for n in root.walk() for j in n.joints}
    if len(all_joints) != sum(len(n.joints) for n in root.walk()):
        raise InvalidValue(f"{model}: two joints of one name")
    shapes: dict[str, Shape] = {}
    links: list[Link] = [Link(ROOT_LINK, None, None, None, None)]
    out_joints: list[RobotJoint] = []

    def add_joint(name: str, kind: str, parent: str, child: str, origin: np.ndarray, joint: Joint | None) -> None:
        origin = origin.copy()
        origin[:3, 3] *= MM
        if joint is None:
            out_joints.append(RobotJoint(name, "fixed", parent, child, origin))
            return
        p = params[joint.parameter]
        limits = None
        if joint.kind != "continuous":
            lo, hi = sorted(to_si(joint.ratio * v, joint.kind) for v in p.slider[:2])
            limits = (lo, hi)
        master, multiplier = None, 1.0
        if joint.name != joint.parameter:
            leader = all_joints.get(joint.parameter)
            if leader is None:
                raise InvalidValue(
                    f"{model}: joint {joint.name!r} follows {joint.parameter!r}, but no joint has that name"
                )
            master, multiplier = leader.name, joint.ratio * unit(joint.kind) / unit(leader.kind)
        out_joints.append(
            RobotJoint(
                name,
                joint.kind,
                parent,
                child,
                origin,
                joint.axis,
                limits,
                float(efforts.get(name, DEFAULT_EFFORT[joint.kind])),
                float(velocities.get(name, DEFAULT_VELOCITY[joint.kind])),
                master,
                multiplier,
            )
        )

    def visit(node: Node, parent_link: str) -> None:
        pending: list = []
        current = parent_link
        moving = node.joints
        for factor in node.chain:
            if not isinstance(factor, Joint):
                pending.append(factor)
                continue
            last = factor is moving[-1] and node.chain[-1] is factor
            child = node.name if last else f"{factor.name}_link"
            if not last:
                links.append(Link(child, None, None, None, gimbal_inertial()))
            add_joint(factor.name, factor.kind, current, child, matrix(compose(pending)), factor)
            current, pending = child, []
        if current != node.name:
            add_joint(f"{node.name}_mount", "fixed", current, node.name, matrix(compose(pending)), None)
        if node.drawn:
            known = shapes.setdefault(node.symbol, node.solid)
            if known is not node.solid:
                raise InvalidValue(f"{model}: nodes of symbol {node.symbol!r} have different geometry")
            links.append(Link(node.name, node.name, node.symbol, node.color, inertial(node.solid, rho)))
        else:
            links.append(Link(node.name, node.name, None, None, gimbal_inertial()))
        for kid in node.children:
            visit(kid, node.name)

    visit(root, ROOT_LINK)
    sliders = tuple(p for p in joints.joints(model))
    for p in sliders:
        if p.name not in all_joints:
            raise InvalidValue(f"{model}: the Customizer joint {p.name!r} moves no joint of the tree")
    return Robot(model, rho, tuple(links), tuple(out_joints), shapes, sliders)
