"""URDF: an articulated model for robotics tools, its joints and limits from the Customizer.

``armature urdf MODEL --out DIR`` writes ``DIR/<model>/<model>.urdf`` and
``DIR/<model>/meshes/<symbol>.stl``. It is one of two writers of the robot
view (:mod:`armature.robots.robot`: links, joints, limits, inertials, driven
joints); :mod:`armature.robots.mjcf` is the other, so the two cannot disagree.

- one link per node, named as the node, its frame the node's frame; its
  visual and collision mesh is the node's symbol (``meshes/upper_arm.stl``
  for both upper arms), in the symbol's own frame, in METRES (the STL is
  scaled, so the URDF needs no ``scale``); the colour is the node's. A link
  ``world`` is the model's origin (OpenSCAD's).
- each link with geometry has an ``<inertial>``: mass, centre of mass and
  inertia tensor about it in the link's frame, from OCCT's mass properties
  of the part's exact solid at the model's ``DENSITY``; a link between two
  turns gets a milligram's (:data:`armature.robots.inertia.GIMBAL_MASS`).
- each joint of a node's chain becomes a URDF joint of its kind
  (``revolute``, ``continuous``, ``prismatic``), its origin the product of
  the fixed factors before it, its axis the joint's. A node moved by two
  joints (the humanoid's shoulders and hips, ``rotate([raise, swing, 0])`` =
  ``R_y(swing) R_x(raise)``; the head's turn then nod) gets an intermediate
  link ``<joint>_link`` between them. A node with no joint, or fixed factors
  after its last one, hangs from a ``fixed`` joint ``<node>_mount`` (the
  robot arm's gripper: ``rpy`` is OpenSCAD's ``rotate`` order,
  ``Rz(y) Ry(p) Rx(r)``, in radians).
- a joint's limits are its Customizer parameter's slider range, in radians
  (degrees * pi / 180) or metres (mm / 1000); its effort and velocity the
  robot view's (:data:`armature.robots.robot.DEFAULT_EFFORT`, a model's ``EFFORT``).
  A joint driven by another's parameter (the car's
  ``front_right_wheel_steer`` by ``steer``, each ``<wheel>_spin`` by
  ``distance``) is a ``mimic`` of the joint named after the parameter, so a
  tool has exactly the Customizer's sliders.
- a ``<mujoco>`` block tells MuJoCo, which reads the URDF as written, to keep
  bodies joined by a fixed joint apart (the gripper) and the mesh paths as
  written; other readers skip it.

A scene (a model whose Customizer has a ``Scene`` tab: ``traffic``) has no
URDF meaning, being many robots: it is refused.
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
from armature.robots import documents
from armature.robots import robot as robot_view
from armature.robots.documents import number_text
from armature.robots.robot import DEG, MM, ROOT_LINK, to_si, unit  # noqa: F401  (this module's names before the robot view)


def rpy(rotation: np.ndarray) -> tuple[float, float, float]:
    """URDF's roll, pitch, yaw of a rotation: ``R = Rz(yaw) Ry(pitch) Rx(roll)``, radians.

    At a pitch of +-90 degrees (the gripper's mount) the yaw is taken as 0.

    Args:
        rotation: (3, 3) float.

    Raises:
        ValueError: the angles do not give ``rotation`` back (not a rotation).
    """
    r = np.asarray(rotation, dtype=float)
    pitch = math.atan2(-r[2, 0], math.hypot(r[0, 0], r[1, 0]))
    if math.hypot(r[0, 0], r[1, 0]) < 1e-12:
        roll, yaw = math.atan2(-r[1, 2], r[1, 1]), 0.0
    else:
        roll, yaw = math.atan2(r[2, 1], r[2, 2]), math.atan2(r[1, 0], r[0, 0])
    if not np.allclose(_rotation(roll, pitch, yaw), r, atol=1e-9):
        raise ValueError(f"not a rotation matrix: {r.tolist()}")
    return roll, pitch, yaw


def _rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = (
        math.cos(roll),
        math.sin(roll),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(yaw),
        math.sin(yaw),
    )
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _origin(parent: ET.Element, m: np.ndarray) -> None:
    """An ``<origin>`` of a (4, 4) matrix in metres."""
    ET.SubElement(
        parent,
        "origin",
        xyz=" ".join(number_text(c) for c in m[:3, 3]),
        rpy=" ".join(number_text(a) for a in rpy(m[:3, :3])),
    )


def _inertial(parent: ET.Element, inertial: robot_view.Inertial) -> None:
    element = ET.SubElement(parent, "inertial")
    ET.SubElement(element, "origin", xyz=" ".join(number_text(c) for c in inertial.com), rpy="0 0 0")
    ET.SubElement(element, "mass", value=number_text(inertial.mass))
    i = inertial.inertia
    ET.SubElement(
        element,
        "inertia",
        ixx=number_text(i[0, 0]),
        ixy=number_text(i[0, 1]),
        ixz=number_text(i[0, 2]),
        iyy=number_text(i[1, 1]),
        iyz=number_text(i[1, 2]),
        izz=number_text(i[2, 2]),
    )


def robot(model: str) -> tuple[ET.Element, dict[str, Shape]]:
    """The URDF of ``model`` as XML, and the meshes it refers to.

    Returns:
        (the ``<robot>`` element, symbol -> the build123d shape of its mesh).

    Raises:
        ValueError: a scene; two joints of one name; nodes of one symbol with
            different geometry; a mimic whose joint is missing.
        KeyError: an unknown model.
    """
    from armature.hierarchy.colors import rgba

    view = robot_view.view(model, "URDF")
    xml = ET.Element("robot", name=model)
    xml.append(
        ET.Comment(
            f" Armature: {model}, from scad/{model}.scad's Customizer and "
            f"py/armature/models/{model}.py. Metres, radians, kilograms; density "
            f"{number_text(view.density)} kg/m^3. "
        )
    )
    # MuJoCo reads this block (other readers skip it): keep the fixed-joint bodies (the gripper) apart, and the
    # mesh paths as written.
    extension = ET.SubElement(xml, "mujoco")
    ET.SubElement(extension, "compiler", fusestatic="false", strippath="false", discardvisual="true")
    colors = list(dict.fromkeys(link.color for link in view.links if link.color is not None))
    for name in colors:
        material = ET.SubElement(xml, "material", name=name)
        ET.SubElement(material, "color", rgba=" ".join(number_text(c) for c in rgba(name)))
    for link in view.links:
        element = ET.SubElement(xml, "link", name=link.name)
        if link.inertial is not None:
            _inertial(element, link.inertial)
        if link.symbol is not None:
            for tag in ("visual", "collision"):
                part = ET.SubElement(element, tag)
                geometry = ET.SubElement(part, "geometry")
                ET.SubElement(geometry, "mesh", filename=f"meshes/{link.symbol}.stl")
                if tag == "visual" and link.color is not None:  # a link with geometry has its colour
                    ET.SubElement(part, "material", name=link.color)
    for joint in view.joints:
        element = ET.SubElement(xml, "joint", name=joint.name, type=joint.kind)
        ET.SubElement(element, "parent", link=joint.parent)
        ET.SubElement(element, "child", link=joint.child)
        _origin(element, joint.origin)
        if joint.axis is None or joint.effort is None or joint.velocity is None:  # fixed
            continue
        ET.SubElement(element, "axis", xyz=" ".join(number_text(c) for c in joint.axis))
        limit = {"effort": number_text(joint.effort), "velocity": number_text(joint.velocity)}
        if joint.limits is not None:
            limit = {"lower": number_text(joint.limits[0]), "upper": number_text(joint.limits[1]), **limit}
        ET.SubElement(element, "limit", limit)
        if joint.master is not None:
            ET.SubElement(element, "mimic", joint=joint.master, multiplier=number_text(joint.multiplier), offset="0")
    return xml, view.shapes


def write(model: str, out_dir: Path | str | None = None) -> Path:
    """Write ``<out>/<model>/<model>.urdf`` and its ``meshes/``, all at once.

    The folder is made beside its place and renamed into it when complete;
    an earlier one is replaced whole.

    Args:
        model: the model.
        out_dir: the folder to write into; default ``exports/urdf``.

    Returns:
        The ``.urdf`` file.

    Raises:
        ValueError: a scene, or a model the URDF cannot express (:func:`robot`).
        KeyError: an unknown model.
    """
    models.scad(model)  # KeyError for an unknown model
    xml, shapes = robot(model)
    out = Path(out_dir) if out_dir is not None else paths.EXPORTS_DIR / "urdf"
    return documents.write_document(model, xml, shapes, out, ".urdf")
