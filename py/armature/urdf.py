"""URDF: an articulated model for robotics tools, its joints and limits from the Customizer.

``armature urdf MODEL --out DIR`` writes ``DIR/<model>/<model>.urdf`` and
``DIR/<model>/meshes/<symbol>.stl``. Everything comes from the Python tree
(:mod:`armature.tree`) of the model at its default pose:

- one link per node, named as the node, its frame the node's frame; its
  visual and collision mesh is the node's symbol (``meshes/upper_arm.stl``
  for both upper arms), in the symbol's own frame, in METRES (the STL is
  scaled, so the URDF needs no ``scale``); the colour is the node's. A link
  ``world`` is the model's origin (OpenSCAD's).
- each node's placement is a chain of fixed Places (translate, rotate) and named joints
  (:class:`armature.frames.Joint`, written in the model's node functions);
  each joint becomes a URDF joint of its kind (``revolute``, ``continuous``,
  ``prismatic``), its origin the product of the fixed factors before it, its
  axis the joint's. A node moved by two joints (the humanoid's shoulders and
  hips, ``rotate([raise, swing, 0])`` = ``R_y(swing) R_x(raise)``; the head's
  turn then nod) gets an intermediate link ``<joint>_link`` between them. A
  node with no joint, or fixed factors after its last one, hangs from a
  ``fixed`` joint ``<node>_mount`` (the robot arm's gripper: ``rpy`` is
  OpenSCAD's ``rotate`` order, ``Rz(y) Ry(p) Rx(r)``, in radians).
- a joint's limits are its Customizer parameter's slider range, in radians
  (degrees * pi / 180) or metres (mm / 1000). A joint driven by another's
  parameter (the car's ``front_right_wheel_steer`` by ``steer``, each
  ``<wheel>_spin`` by ``distance``) is a ``mimic`` of the joint named after
  the parameter, so a tool has exactly the Customizer's sliders. The effort
  and velocity URDF requires are placeholders, 1 N m (N) and 1 rad/s (m/s):
  the kit's models have no motors.

A scene (a model whose Customizer has a ``Scene`` tab: ``traffic``) has no
URDF meaning, being many robots: it is refused.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from armature import canonical, joints, models, paths
from armature.frames import Joint, compose, matrix

MM = 0.001
"""Metres per millimetre."""
DEG = math.pi / 180
"""Radians per degree."""
ROOT_LINK = "world"
EFFORT = 1.0
VELOCITY = 1.0


def unit(kind: str) -> float:
    """The URDF (SI) units per kit unit of a joint of ``kind``: radians per degree, metres per mm."""
    return MM if kind == "prismatic" else DEG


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
    cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), \
        math.cos(yaw), math.sin(yaw)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _num(v: float) -> str:
    """A number as the shortest text that reads back as the same float (no -0, no 1e-17 noise)."""
    v = float(v)
    if abs(v) < 1e-15:
        return "0"
    text = repr(v)
    return text[:-2] if text.endswith(".0") else text


def to_si(value: float, kind: str) -> float:
    """A joint value in the kit's units (degrees, or mm for a slide) in the URDF's (radians, metres)."""
    return value / 1000 if kind == "prismatic" else math.radians(value)


def _origin(parent: ET.Element, m: np.ndarray) -> None:
    ET.SubElement(parent, "origin", xyz=" ".join(_num(c / 1000) for c in m[:3, 3]),
                  rpy=" ".join(_num(a) for a in rpy(m[:3, :3])))


def robot(model: str) -> tuple[ET.Element, dict[str, object]]:
    """The URDF of ``model`` as XML, and the meshes it refers to.

    Returns:
        (the ``<robot>`` element, symbol -> the build123d shape of its mesh).

    Raises:
        ValueError: a scene; two joints of one name; nodes of one symbol with
            different geometry; a mimic whose joint is missing.
        KeyError: an unknown model.
    """
    params = {p.name: p for p in joints.parameters(model)}
    if joints.is_scene(model):
        raise ValueError(f"{model} is a scene (its Customizer has a {joints.SCENE_TAB} tab), many models in one: "
                         "it has no URDF meaning; write the URDF of the model it places")
    root = models.get(model).build({name: p.default for name, p in params.items()})
    from armature.colors import rgba

    xml = ET.Element("robot", name=model)
    xml.append(ET.Comment(f" Armature: {model}, from scad/{model}.scad's Customizer and "
                          f"py/armature/models/{model}.py. Metres, radians. "))
    shapes: dict[str, object] = {}
    colors: dict[str, str] = {}
    all_joints = {j.name: j for n in root.walk() for j in n.joints}
    if len(all_joints) != sum(len(n.joints) for n in root.walk()):
        raise ValueError(f"{model}: two joints of one name")
    links = [ET.Element("link", name=ROOT_LINK)]
    joint_elements: list[ET.Element] = []

    def link(name: str) -> ET.Element:
        element = ET.Element("link", name=name)
        links.append(element)
        return element

    def add_joint(name: str, kind: str, parent: str, child: str, origin: np.ndarray, joint: Joint | None) -> None:
        element = ET.Element("joint", name=name, type=kind)
        ET.SubElement(element, "parent", link=parent)
        ET.SubElement(element, "child", link=child)
        _origin(element, origin)
        if joint is not None:
            ET.SubElement(element, "axis", xyz=" ".join(_num(c) for c in joint.axis))
            p = params[joint.parameter]
            if joint.kind != "continuous":
                lo, hi = sorted(to_si(joint.ratio * v, joint.kind) for v in (p.minimum, p.maximum))
                ET.SubElement(element, "limit", lower=_num(lo), upper=_num(hi), effort=_num(EFFORT),
                              velocity=_num(VELOCITY))
            if joint.name != joint.parameter:
                master = all_joints.get(joint.parameter)
                if master is None:
                    raise ValueError(f"{model}: joint {joint.name!r} follows {joint.parameter!r}, "
                                     "but no joint has that name")
                ET.SubElement(element, "mimic", joint=master.name,
                              multiplier=_num(joint.ratio * unit(joint.kind) / unit(master.kind)), offset="0")
        joint_elements.append(element)

    def visit(node, parent_link: str) -> None:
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
                link(child)
            add_joint(factor.name, factor.kind, current, child, matrix(compose(pending)), factor)
            current, pending = child, []
        element = link(node.name)
        if current != node.name:
            add_joint(f"{node.name}_mount", "fixed", current, node.name, matrix(compose(pending)), None)
        if node.drawn:
            known = shapes.setdefault(node.symbol, node.shape)
            if known is not node.shape:
                raise ValueError(f"{model}: nodes of symbol {node.symbol!r} have different geometry")
            colors[node.color] = node.color
            for tag in ("visual", "collision"):
                part = ET.SubElement(element, tag)
                geometry = ET.SubElement(part, "geometry")
                ET.SubElement(geometry, "mesh", filename=f"meshes/{node.symbol}.stl")
                if tag == "visual":
                    ET.SubElement(part, "material", name=node.color)
        for child in node.children:
            visit(child, node.name)

    visit(root, ROOT_LINK)
    for name in colors:
        material = ET.SubElement(xml, "material", name=name)
        ET.SubElement(material, "color", rgba=" ".join(_num(c) for c in rgba(name)))
    xml.extend(links)
    xml.extend(joint_elements)
    return xml, shapes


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
    from armature.mesh import tessellate

    models.scad(model)  # KeyError for an unknown model
    xml, shapes = robot(model)
    out = Path(out_dir) if out_dir is not None else paths.EXPORTS_DIR / "urdf"
    try:
        out.mkdir(parents=True, exist_ok=True)
        work = Path(tempfile.mkdtemp(prefix=f".{model}-", dir=out))
    except OSError as exc:
        raise OSError(f"cannot write to {out}: {exc.strerror or exc}; choose another folder (--out DIR)") from None
    final = out / model
    try:
        (work / "meshes").mkdir()
        for symbol, shape in shapes.items():
            mesh = tessellate(shape)
            mesh.apply_scale(MM)
            stl = work / "meshes" / f"{symbol}.stl"
            mesh.export(stl, file_type="stl")
            canonical.rewrite(stl)
        ET.indent(xml)
        (work / f"{model}.urdf").write_bytes(ET.tostring(xml, encoding="utf-8", xml_declaration=True) + b"\n")
        os.chmod(work, 0o777 & ~_umask())
        old = None
        if final.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{model}-old-", dir=out))
            os.replace(final, old / model)
        os.replace(work, final)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return final / f"{model}.urdf"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
