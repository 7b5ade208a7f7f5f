"""The plan of a parametric FreeCAD document: what :mod:`armature.freecad.fcstd` has FreeCAD build.

A model's tree as FreeCAD's terms (:func:`plan`, a :class:`Plan`): the
``Pose`` sheet's rows (a configuration table of the pose file's poses), the
``Joints`` sheet, and per node its chain of factors as frames FreeCAD can
hold (:func:`frames_of`: one placement is a translation then one rotation,
so a chain of several is nested frames), each joint's angle an expression of
a row-2 cell. Plain data and strings: nothing here runs FreeCAD.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from armature import models
from armature.errors import InvalidValue
from armature.hierarchy import joints, poses
from armature.hierarchy.frames import Joint, Place
from armature.hierarchy.tree import Node

SHEET = "Pose"
JOINT_SHEET = "Joints"
FIRST_POSE_ROW = 3


def column(i: int) -> str:
    """The spreadsheet column of 0-based index ``i``: A, B, ..., Z, AA, AB, ..."""
    name = ""
    i += 1
    while i:
        i, r = divmod(i - 1, 26)
        name = chr(ord("A") + r) + name
    return name


def document_name(model: str, count: int | None = None) -> str:
    """The FCStd's file name: ``<model>.FCStd``, a scene's ``<model>-count<N>.FCStd``."""
    return f"{model}.FCStd" if count is None else f"{model}-count{count}.FCStd"


def layouts(model: str, poses_file: Path | str | None = None) -> dict[int | None, list[str]]:
    """The documents of a model: count (``None`` for a model that is no
    scene) -> the pose names of that count, in file order.

    A scene's count is its number of instances (the traffic's and the
    crowd's ``count``, the hotel's ``floors`` x ``rooms_per_floor``): the
    poses of one document have one tree, node for node.

    Raises:
        ValueError: two poses of one count whose trees differ (a hotel of
            10 x 20 rooms and one of 20 x 10).
    """
    table = poses.resolve_all(model, poses_file)
    if not joints.is_scene(model):
        return {None: list(table)}
    out: dict[int | None, list[str]] = {}
    trees: dict[int, tuple[str, list[str]]] = {}
    for name, pose in table.items():
        root = models.get(model).build(pose)
        count, nodes = len(root.children), [n.name for n in root.walk()]
        first = trees.setdefault(count, (name, nodes))
        if first[1] != nodes:
            raise InvalidValue(
                f"{model}: the poses {first[0]} and {name} have {count} instances each, but other nodes: "
                "one document of a count holds one tree"
            )
        out.setdefault(count, []).append(name)
    return out


# --- frames: a node's chain of factors as FreeCAD placements ------------------------------------------------


@dataclass
class Frame:
    """One FreeCAD placement of a node's chain.

    Attributes:
        label: the App::Part's label (the node's name for its last frame).
        matrix: (4, 4) float, the placement at the plan's pose.
        expressions: FreeCAD property path -> expression
            (``{".Placement.Rotation.Angle": "Pose.phi * 1 deg"}``).
        axis: the rotation axis, for a frame whose angle is bound.
        joints: the joints of the frame (names).
    """

    label: str
    matrix: np.ndarray
    expressions: dict[str, str] = field(default_factory=dict)
    axis: tuple[float, float, float] | None = None
    joints: list[str] = field(default_factory=list)


def _fixed(factor: Place | Joint) -> bool:
    return isinstance(factor, Place)


def _number(v: float) -> str:
    text = repr(float(v))
    return f"({text})" if text.startswith("-") else text


def frames_of(
    node: Node, joint_expr: Callable[[Joint], str | None], scaled: Mapping[int, str] | None = None
) -> list[Frame]:
    """The FreeCAD placements of ``node``'s chain, parent side first; their
    product is the node's ``M_local``.

    Args:
        node: the node.
        joint_expr: a joint -> the expression of its value (degrees, or mm
            for a slide), or ``None`` for a joint held fixed at its value.
        scaled: factor index -> an expression of the translation of that
            fixed factor, a vector in mm (``"-225 * Pose.spacing"`` per
            coordinate, ``"x;y;z"``), for a scene's layout.

    Returns:
        One :class:`Frame` per placement; the last is labelled with the node's name.
    """
    scaled = dict(scaled or {})
    groups: list[dict] = []
    current: Any = None  # the frame being made (a dict of groups'), None before the first
    for k, factor in enumerate(node.chain):
        expr = joint_expr(factor) if isinstance(factor, Joint) else None
        bound_translate = k in scaled
        if isinstance(factor, Joint) and expr is None:
            factor = factor.place  # a joint held at its value: a fixed factor
        if isinstance(factor, Place) and not bound_translate:
            if current is None or current["bound"]:
                current = {"matrix": np.eye(4), "bound": False, "exprs": {}, "axis": None, "joints": []}
                groups.append(current)
            current["matrix"] = current["matrix"] @ factor.matrix
            continue
        if bound_translate:  # a translation bound to the sheet: it must start a frame
            assert isinstance(factor, Place), f"{node.name}: factor {k} is laid out, so it is a fixed one"
            current = {
                "matrix": factor.matrix.copy(),
                "bound": True,
                "exprs": {},
                "axis": None,
                "joints": [],
                "translated": True,
            }
            for axis, text in zip("xyz", scaled[k].split(";")):
                current["exprs"][f".Placement.Base.{axis}"] = f"({text}) * 1 mm"
            groups.append(current)
            continue
        assert isinstance(factor, Joint)
        joint = factor
        m = current["matrix"] if current is not None else None
        pure_translation = m is not None and not current["bound"] and np.allclose(m[:3, :3], np.eye(3), atol=1e-12)
        can_rotate = current is not None and (
            pure_translation or (current["bound"] and current["axis"] is None and current.get("translated"))
        )
        if joint.kind == "prismatic" or not can_rotate:
            current = {"matrix": np.eye(4), "bound": True, "exprs": {}, "axis": None, "joints": []}
            groups.append(current)
        current["bound"] = True
        current["joints"].append(joint.name)
        current["matrix"] = current["matrix"] @ joint.place.matrix
        if joint.kind == "prismatic":
            current["translated"] = True
            for axis, c in zip("xyz", joint.axis):
                if c:
                    current["exprs"][f".Placement.Base.{axis}"] = f"{_number(c)} * ({expr}) * 1 mm"
        else:
            current["axis"] = joint.axis
            current["exprs"][".Placement.Rotation.Angle"] = f"({expr}) * 1 deg"
    if not groups:
        groups.append({"matrix": np.eye(4), "bound": False, "exprs": {}, "axis": None, "joints": []})
    out = []
    for i, g in enumerate(groups):
        last = i == len(groups) - 1
        label = node.name if last else f"{node.name}__{'_'.join(g['joints']) or f'frame{i}'}"
        out.append(Frame(label, g["matrix"], g["exprs"], g["axis"], g["joints"]))
    return out


# --- the model's expressions -------------------------------------------------------------------------------


def outer_label(model: str, nodes: list[dict]) -> str:
    """The outermost App::Part's label: the model's name; ``<model>_model``
    where a node other than a root merged into that part (a scene's root named
    as the model, with one frame: the traffic's) has the name, as the tray's
    ``tray`` does: labels are unique, the node keeps its name."""
    merged = nodes[0]["name"] == model and len(nodes[0]["frames"]) == 1
    clash = model in [n["name"] for n in (nodes[1:] if merged else nodes)]
    return f"{model}_model" if clash else model


@dataclass
class Plan:
    """What :mod:`armature.freecad.build` makes, as JSON-ready data (:meth:`as_dict`)."""

    model: str
    header: list[str]
    rows: list[list]
    joint_rows: list[list]
    symbols: list[dict]
    nodes: list[dict]

    def as_dict(self) -> dict:
        return {
            "model": self.model,
            "label": outer_label(self.model, self.nodes),
            "sheet": SHEET,
            "header": self.header,
            "rows": self.rows,
            "joint_rows": self.joint_rows,
            "symbols": self.symbols,
            "nodes": self.nodes,
        }


def _layout_expressions(model: str, root: Node, pose: Mapping[str, float]) -> dict[str, dict[int, str]]:
    """For a scene: node -> {factor index: translation expression} for the
    fixed factors that move with ``spacing`` (found by building the tree at
    another spacing: the instance transforms are linear in it)."""
    if "spacing" not in pose:
        return {}
    other = dict(pose)
    step = 7.0
    other["spacing"] = pose["spacing"] + step
    moved = {n.name: n for n in models.get(model).build(other).walk()}
    out: dict[str, dict[int, str]] = {}
    for node in root.walk():
        twin = moved[node.name]
        for k, (a, b) in enumerate(zip(node.chain, twin.chain)):
            if not (isinstance(a, Place) and isinstance(b, Place)) or np.allclose(a.matrix, b.matrix, atol=1e-12):
                continue
            if not np.allclose(a.matrix[:3, :3], b.matrix[:3, :3], atol=1e-12) or not np.allclose(
                a.matrix[:3, :3], np.eye(3), atol=1e-12
            ):
                raise InvalidValue(f"{model}: node {node.name}: spacing changes a factor that is no translation")
            per = (b.matrix[:3, 3] - a.matrix[:3, 3]) / step
            base = a.matrix[:3, 3] - per * pose["spacing"]
            parts = []
            for c0, c1 in zip(base, per):
                c0 = 0.0 if abs(c0) < 1e-9 else float(c0)
                c1 = 0.0 if abs(c1) < 1e-12 else float(round(c1, 9))
                parts.append(f"{_number(c0)} + {_number(c1)} * Pose.spacing")
            out.setdefault(node.name, {})[k] = ";".join(parts)
    return out


def plan(
    model: str,
    pose_names: list[str],
    poses_file: Path | str | None = None,
    symbol_files: Mapping[str, dict] | None = None,
) -> Plan:
    """The document of ``model`` listing ``pose_names`` (one layout).

    Args:
        model: the model.
        pose_names: its poses, in the order of the sheet's rows (a scene's
            must share one ``count``).
        poses_file: their file; default ``poses/<model>.json``.
        symbol_files: symbol -> ``{"kind": "csg"|"brep", "path": ...}``;
            default none (filled by :func:`write`).

    Raises:
        PoseError: a pose is refused.
        ValueError: the poses do not share a count, or a joint the sheet cannot drive.
    """
    table = {name: poses.resolve(model, name, poses_file) for name in pose_names}
    params = joints.parameters(model)
    names = [p.name for p in params]
    first = table[pose_names[0]]
    root = models.get(model).build(first)
    nodes_of_first = [n.name for n in root.walk()]
    for name in pose_names[1:]:
        if [n.name for n in models.get(model).build(table[name]).walk()] != nodes_of_first:
            raise InvalidValue(f"{model}: the poses {', '.join(pose_names)} do not share one count")
    layout = _layout_expressions(model, root, first)
    driver = models.get(model).freecad_joint
    nodes: list[dict] = []

    def joint_expr_for(node: Node) -> Callable[[Joint], str | None]:
        def expr(joint: Joint) -> str | None:
            if joint.parameter in names:
                value = first[joint.parameter] * joint.ratio
                if not math.isclose(value, joint.value, rel_tol=1e-9, abs_tol=1e-9):
                    raise InvalidValue(
                        f"{model}: joint {joint.name} = {joint.value:g} is not {joint.ratio:g} * {joint.parameter}"
                    )
                cell = f"Pose.{joint.parameter}"
                return cell if joint.ratio == 1 else f"{_number(joint.ratio)} * {cell}"
            made = driver(joint, node.name) if driver is not None else None
            if made is None:
                raise InvalidValue(f"{model}: joint {joint.name} is driven by {joint.parameter}, not on the sheet")
            return None if isinstance(made, float) else made

        return expr

    def visit(node: Node, parent: str | None) -> None:
        fr = frames_of(node, joint_expr_for(node), layout.get(node.name))
        nodes.append(
            {
                "name": node.name,
                "parent": parent,
                "symbol": node.symbol if node.drawn else None,
                "color": list(_rgba(node.color)),
                "frames": [
                    {
                        "label": f.label,
                        "matrix": np.asarray(f.matrix).tolist(),
                        "axis": f.axis,
                        "expressions": f.expressions,
                    }
                    for f in fr
                ],
            }
        )
        for child in node.children:
            visit(child, node.name)

    visit(root, None)
    drawn = {n.symbol: n for n in root.walk() if n.drawn}
    symbols = [
        {"name": s, "color": list(_rgba(n.color)), **(dict(symbol_files or {}).get(s, {}))}
        for s, n in sorted(drawn.items())
    ]
    header = ["pose", *names]
    rows = [[name, *(table[name][p] for p in names)] for name in pose_names]
    joint_rows: list[list] = [["parameter", "minimum", "maximum", "step", "default", "description", "tab"]]
    joint_rows += [[p.name, p.minimum, p.maximum, p.step, p.default, p.description, p.tab] for p in params]
    return Plan(model, header, rows, joint_rows, symbols, nodes)


def _rgba(name: str) -> tuple[float, float, float, float]:
    from armature.hierarchy import colors

    return colors.rgba(name)
