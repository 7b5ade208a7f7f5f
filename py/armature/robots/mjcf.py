"""MJCF: the model as a MuJoCo simulation, the second writer of the robot view.

``armature mjcf MODEL --out DIR`` writes ``DIR/<model>/<model>.xml`` and
``DIR/<model>/meshes/<symbol>.stl`` (metres). Everything comes from the robot
view (:mod:`armature.robots.robot`), the one the URDF (:mod:`armature.robots.urdf`) is
written from, so the two cannot disagree:

- one ``<body>`` per node, named as the node, with its inertial (mass, centre
  of mass, ``fullinertia`` about it, from the exact solid) and its mesh
  (``contype``/``conaffinity`` 0: the kit's parts overlap by design where
  they meet and the models have no floor, so nothing collides). A MuJoCo
  body may hold several joints applied in turn, so the URDF's link between
  two turns (the humanoid's shoulders, hips and head) is no body here: both
  joints sit in the node's body, each conjugated into the body's frame (the
  fixed factors after it moved before it), which leaves the body's frame the
  node's frame in every pose.
- one ``<joint>`` per moving URDF joint, named as it, with its range
  (``hinge`` for a turn, ``slide`` for a slide; a continuous turn unlimited).
- one ``<position>`` actuator per Customizer joint, named as the joint, its
  ``ctrlrange`` the slider's (radians or metres), its ``forcerange`` the
  joint's effort. The gains make every joint a servo of the same
  bandwidth, :data:`BANDWIDTH` Hz: ``kp = I w^2``, ``kv = 2 I w`` with
  ``w = 2 pi BANDWIDTH`` and ``I`` the joint's inertia (the mass matrix's
  diagonal: the subtree it moves, about its axis, or its mass for a slide),
  the largest over the default pose and the shipped poses: critically
  damped there, overdamped in lighter poses, never oscillating (:func:`gains`).
  A joint then settles in well under 0.1 s and gravity bends it by
  ``torque / kp``: at 25 Hz under 1.2 mm at the robot arm's gripper and the
  humanoid's hands.
- a joint driven by another's slider (the car's ``front_right_wheel_steer``
  by ``steer``, each wheel's spin by ``distance``) is an ``<equality>``
  joint constraint ``joint1 = multiplier * joint2``, the URDF's ``mimic``.
- materials from the kit's colour table (:func:`armature.hierarchy.colors.rgba`),
  gravity on (-9.81 m/s^2 along Z), a :data:`TIMESTEP` step with the
  ``implicitfast`` integrator, and one ``<key>`` per shipped pose (its
  ``qpos`` and its ``ctrl``), named as the pose.

A scene is many robots, not one: it is refused in one line, as by the URDF.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from build123d import Shape

from armature import models, paths
from armature.hierarchy import poses
from armature.robots import documents
from armature.robots import robot as robot_view
from armature.robots.documents import number_text
from armature.robots.robot import Robot, RobotJoint

BANDWIDTH = 25.0
"""Hz: every actuated joint's natural frequency as a critically damped servo."""
TIMESTEP = 0.0005
"""Seconds per simulation step: an eightieth of the servos' period at :data:`BANDWIDTH`."""
LIMIT_TIMECONST = 0.002
"""Seconds: the time constant of the joint limits and the driven joints' equality constraints (MuJoCo's soft
constraints; its default 0.02 lets a limp limb fall 0.35 rad past its stop), four steps, critically damped."""
GRAVITY = 9.81
"""m/s^2, along -Z."""
FLOOR_COLOR = (0.82, 0.84, 0.86, 1.0)
"""The floor's colour: drawn only (nothing collides), for a picture."""


def _vec(values) -> str:
    return " ".join(number_text(c) for c in values)


def quaternion(rotation: np.ndarray) -> np.ndarray:
    """MuJoCo's (w, x, y, z) unit quaternion of a rotation (3, 3), w >= 0.

    Returns:
        (4,) float.
    """
    r = np.asarray(rotation, dtype=float)
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0:  # Shepperd: divide by the largest of the four
        s = 2 * math.sqrt(1 + trace)
        q = np.array([s / 4, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s])
    else:
        i = int(np.argmax(np.diag(r)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2 * math.sqrt(max(1e-300, 1 + r[i, i] - r[j, j] - r[k, k]))
        q = np.zeros(4)
        q[0] = (r[k, j] - r[j, k]) / s
        q[1 + i] = s / 4
        q[1 + j] = (r[j, i] + r[i, j]) / s
        q[1 + k] = (r[k, i] + r[i, k]) / s
        if q[0] < 0:
            q = -q
    return q / np.linalg.norm(q)


def body_chains(view: Robot) -> dict[str, list[RobotJoint]]:
    """Per node link, the URDF joints from its parent node's link (or ``world``) to it, parent side first.

    Raises:
        ValueError: a link between two turns that is not on one node's chain.
    """
    into = {joint.child: joint for joint in view.joints}
    out: dict[str, list[RobotJoint]] = {}
    for link in view.links:
        if link.node is None:
            continue
        chain = [into[link.name]]
        while view.link(chain[0].parent).node is None and chain[0].parent != robot_view.ROOT_LINK:
            chain.insert(0, into[chain[0].parent])
        out[link.name] = chain
    return out


def body_frame(chain: list[RobotJoint]) -> tuple[np.ndarray, list[tuple[RobotJoint, np.ndarray, np.ndarray]]]:
    """A node's body frame at zero and its joints in it.

    The node's frame is ``O1 M1(q1) O2 M2(q2) ... Ok`` (origins O, motions M);
    with ``S_i`` the origins after joint i it equals
    ``B * prod_i (S_i^-1 M_i(q_i) S_i)``, ``B = O1 O2 ... Ok``: MuJoCo's body at
    ``B`` with each joint's axis and anchor moved by ``S_i^-1``.

    Returns:
        (B (4, 4) metres, [(joint, its axis (3,) in the body, its anchor (3,) in the body)]).
    """
    frame = np.eye(4)
    for joint in chain:
        frame = frame @ joint.origin
    placed = []
    for i, joint in enumerate(chain):
        if not joint.moves:
            continue
        after = np.eye(4)
        for later in chain[i + 1 :]:
            after = after @ later.origin
        inverse = np.linalg.inv(after)
        placed.append((joint, inverse[:3, :3] @ np.asarray(joint.axis), inverse[:3, 3].copy()))
    return frame, placed


def joint_inertias(view: Robot, q: dict[str, float] | None = None) -> dict[str, float]:
    """Each moving joint's inertia at the joint values ``q`` (default zero): the mass matrix's diagonal entry.

    For a turn, the links it moves about its axis through its anchor
    (``a^T I a + m |(c - p) x a|^2`` summed), kg m^2; for a slide, their mass, kg.
    """
    frames = view.world_frames(q)
    below: dict[str, list[str]] = {}
    for joint in view.joints:
        below.setdefault(joint.parent, []).append(joint.child)

    def subtree(link: str) -> list[str]:
        out = [link]
        for child in below.get(link, []):
            out += subtree(child)
        return out

    out: dict[str, float] = {}
    for joint in view.joints:
        if not joint.moves:
            continue
        at = frames[joint.parent] @ joint.origin
        axis, anchor = at[:3, :3] @ np.asarray(joint.axis), at[:3, 3]
        total = 0.0
        for name in subtree(joint.child):
            inertial = view.link(name).mass_properties
            if joint.kind == "prismatic":
                total += inertial.mass
                continue
            world = frames[name]
            rotation = world[:3, :3]
            com = world[:3, :3] @ inertial.com + world[:3, 3]
            tensor = rotation @ inertial.inertia @ rotation.T
            total += axis @ tensor @ axis + inertial.mass * float(np.sum(np.cross(com - anchor, axis) ** 2))
        out[joint.name] = total
    return out


def gains(view: Robot, bandwidth: float = BANDWIDTH) -> dict[str, tuple[float, float]]:
    """Each Customizer joint's (kp, kv): a servo of natural frequency ``bandwidth`` Hz, critically damped at its
    largest inertia over the default pose and the shipped poses (overdamped, never underdamped, in the others:
    the car's heading swings a chassis 0.8 m out 180 times harder than one at the origin).

    Returns:
        joint name -> (kp N m/rad or N/m, kv N m s/rad or N s/m).
    """
    omega = 2 * math.pi * bandwidth
    configurations: list[dict[str, float]] = [{}] + [
        view.configuration(pose) for pose in poses.resolve_all(view.model).values()
    ]
    inertias = [joint_inertias(view, q) for q in configurations]
    largest = {p.name: max(i[p.name] for i in inertias) for p in view.sliders}
    return {name: (inertia * omega**2, 2 * inertia * omega) for name, inertia in largest.items()}


def qpos_order(view: Robot) -> list[str]:
    """The moving joints in MuJoCo's ``qpos`` order (bodies depth first, a body's joints in turn)."""
    chains = body_chains(view)
    return [j.name for link in view.links if link.name in chains for j in chains[link.name] if j.moves]


def document(model: str) -> tuple[ET.Element, dict[str, Shape]]:
    """The MJCF of ``model`` as XML, and the meshes it refers to.

    Raises:
        ValueError: a scene, or a model the robot view refuses.
        KeyError: an unknown model.
    """
    from armature.hierarchy.colors import rgba

    view = robot_view.view(model, "MJCF")
    chains = body_chains(view)
    xml = ET.Element("mujoco", model=model)
    xml.append(
        ET.Comment(
            f" Armature: {model}, from scad/{model}.scad's Customizer and py/armature/models/{model}.py. "
            f"Metres, radians, kilograms; density {number_text(view.density)} kg/m^3; servos of "
            f"{number_text(BANDWIDTH)} Hz (armature.robots.mjcf). "
        )
    )
    ET.SubElement(xml, "compiler", angle="radian", autolimits="true", inertiafromgeom="false")
    option = ET.SubElement(
        xml, "option", timestep=number_text(TIMESTEP), gravity=f"0 0 {number_text(-GRAVITY)}", integrator="implicitfast"
    )
    ET.SubElement(option, "flag", contact="disable")
    visual = ET.SubElement(xml, "visual")
    ET.SubElement(visual, "global", offwidth="1280", offheight="960")
    ET.SubElement(visual, "quality", shadowsize="2048")
    default = ET.SubElement(xml, "default")
    ET.SubElement(default, "geom", contype="0", conaffinity="0")
    ET.SubElement(default, "joint", solreflimit=f"{number_text(LIMIT_TIMECONST)} 1")
    asset = ET.SubElement(xml, "asset")
    ET.SubElement(
        asset,
        "texture",
        name="sky",
        type="skybox",
        builtin="gradient",
        rgb1="0.95 0.97 1",
        rgb2="0.62 0.7 0.8",
        width="256",
        height="256",
    )
    for symbol in view.shapes:
        ET.SubElement(asset, "mesh", name=symbol, file=f"meshes/{symbol}.stl")
    for color in dict.fromkeys(link.color for link in view.links if link.color is not None):
        ET.SubElement(asset, "material", name=color, rgba=_vec(rgba(color)))
    world = ET.SubElement(xml, "worldbody")
    ET.SubElement(world, "light", name="sun", pos="0 0 2", dir="0 0 -1", directional="true")
    ET.SubElement(world, "geom", name="floor", type="plane", size="1 1 0.01", rgba=_vec(FLOOR_COLOR))
    bodies: dict[str, ET.Element] = {}
    for link in view.links:
        if link.name not in chains:
            continue
        chain = chains[link.name]
        parent = chain[0].parent
        frame, placed = body_frame(chain)
        body = ET.SubElement(
            world if parent == robot_view.ROOT_LINK else bodies[parent],
            "body",
            name=link.name,
            pos=_vec(frame[:3, 3]),
            quat=_vec(quaternion(frame[:3, :3])),
        )
        bodies[link.name] = body
        props = link.mass_properties
        i = props.inertia
        ET.SubElement(
            body,
            "inertial",
            pos=_vec(props.com),
            mass=number_text(props.mass),
            fullinertia=_vec((i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2])),
        )
        for joint, axis, anchor in placed:
            attributes = {
                "name": joint.name,
                "type": "slide" if joint.kind == "prismatic" else "hinge",
                "axis": _vec(axis),
                "pos": _vec(anchor),
            }
            if joint.limits is not None:
                attributes["range"] = _vec(joint.limits)
            ET.SubElement(body, "joint", attributes)
        if link.symbol is not None and link.color is not None:  # a link with geometry has its colour
            ET.SubElement(body, "geom", name=link.name, type="mesh", mesh=link.symbol, material=link.color)
    actuators = ET.SubElement(xml, "actuator")
    for name, (kp, kv) in gains(view).items():
        joint = view.joint(name)
        assert joint.effort is not None, f"{name}: a slider's joint moves, so it has an effort"
        ET.SubElement(
            actuators,
            "position",
            name=name,
            joint=name,
            kp=number_text(kp),
            kv=number_text(kv),
            ctrlrange=_vec(view.slider_range(name)),
            forcerange=f"{number_text(-joint.effort)} {number_text(joint.effort)}",
        )
    followers = [j for j in view.joints if j.moves and j.master is not None]
    if followers:
        equality = ET.SubElement(xml, "equality")
        for joint in followers:
            assert joint.master is not None
            ET.SubElement(
                equality,
                "joint",
                name=f"{joint.name}_follows_{joint.master}",
                joint1=joint.name,
                joint2=joint.master,
                polycoef=f"0 {number_text(joint.multiplier)} 0 0 0",
                solref=f"{number_text(LIMIT_TIMECONST)} 1",
            )
    keyframes = ET.SubElement(xml, "keyframe")
    order = qpos_order(view)
    for name, pose in poses.resolve_all(model).items():
        q = view.configuration(pose)
        ET.SubElement(
            keyframes, "key", name=name, qpos=_vec(q[j] for j in order), ctrl=_vec(q[p.name] for p in view.sliders)
        )
    return xml, view.shapes


def write(model: str, out_dir: Path | str | None = None) -> Path:
    """Write ``<out>/<model>/<model>.xml`` and its ``meshes/``, all at once (an earlier folder replaced whole).

    Args:
        model: the model.
        out_dir: the folder to write into; default ``exports/mjcf``.

    Returns:
        The ``.xml`` file.

    Raises:
        ValueError: a scene, or a model the robot view refuses.
        KeyError: an unknown model.
    """
    models.scad(model)  # KeyError for an unknown model
    xml, shapes = document(model)
    out = Path(out_dir) if out_dir is not None else paths.EXPORTS_DIR / "mjcf"
    return documents.write_document(model, xml, shapes, out, ".xml")
