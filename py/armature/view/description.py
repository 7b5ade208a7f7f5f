"""The joint description: what the browser page computes every ``M_local`` and ``M_world`` from.

:func:`describe` turns a model's tree into plain JSON: per node its name,
symbol and colour, its children, and its chain's factors in order, each as
the page composes it (:mod:`armature.hierarchy.frames`' conventions):

- ``{"translate": [x, y, z]}``: OpenSCAD's ``translate``, mm;
- ``{"rotate": [x, y, z]}``: OpenSCAD's ``rotate``, ``Rz(z) Ry(y) Rx(x)``, degrees;
- ``{"joint": name, "kind": k, "axis": [x, y, z], "value": v}``: a turn of
  ``v`` degrees about the unit axis (``revolute``, ``continuous``) or a
  slide of ``v`` mm along it (``prismatic``);
- ``{"matrix": [16 numbers, row-major]}``: a fixed placement of no other kind.

Every number may be a formula of the parameters (:mod:`armature.view.formula`):
a joint's value is ``ratio * parameter`` where a parameter of the model
drives it (``phi``; the car's wheel spin, the solar system's periods), else
the model's ``joint_formula(joint)`` (:class:`armature.models.Model`: the
crowd's wave, the hotel's doors). A scene (a model with a ``Scene`` tab) is
its root and one instance template, ``"instances"``, from its Model's
``instances``: how many (a
formula), each one's name (literal parts and ``{"formula", "digits"}``) and
placement (a translation, formulas of the instance's index ``i``), and the
body every instance holds (the first instance's subtree, names without the
instance's prefix). The page builds ``count`` instances itself, so the Scene
tab's sliders rebuild the layout with no kit behind the page.

:func:`expand` is the Python reading of a description at a pose, and
:func:`check` holds it equal to the tree the model builds (names, parents,
symbols, every ``M_local`` to 1e-9): :func:`describe` checks its own
output, and tests/test_view_description.py every model at every shipped pose
and at random ones, count changes included. No matrix of a pose is ever
in a description: only the factors.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from armature import models
from armature.errors import Refused
from armature.hierarchy import colors, frames, joints
from armature.hierarchy.frames import Joint
from armature.hierarchy.tree import Node
from armature.view import formula as fm

FORMAT = 1
"""The description's format version (``"format"``)."""

TOLERANCE = 1e-9
"""mm (and unitless for a rotation's entries): how closely :func:`check` holds each ``M_local``."""


class DescriptionError(Refused):
    """A model the page cannot describe: a joint no formula drives, a scene without ``INSTANCES``, a
    description that does not give the tree back."""


# --- the tree as factors -----------------------------------------------------------------------------------


def _numbers(v: Sequence[float] | np.ndarray) -> list[float]:
    return [0.0 if abs(float(c)) == 0 else float(c) for c in v]


def _joint(joint: Joint, parameters: set[str], module: Any) -> dict[str, Any]:
    if joint.parameter in parameters:
        value: fm.Formula = fm.scaled(joint.ratio, joint.parameter)
    else:
        value = module.joint_formula(joint) if module.joint_formula is not None else None
        if value is None:
            raise DescriptionError(
                f"{module.name}: joint {joint.name} is driven by {joint.parameter}, which is no parameter of the "
                f"model, and its Model's joint_formula gives it no formula"
            )
    return {"joint": joint.name, "kind": joint.kind, "axis": _numbers(joint.axis), "value": value}


def _factors(node: Node, parameters: set[str], module: Any) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = []
    for item in node.chain:
        if isinstance(item, Joint):
            out.append(_joint(item, parameters, module))
            continue
        if not item.factors and not np.allclose(item.matrix, np.eye(4), atol=0):
            out.append({"matrix": _numbers(item.matrix.ravel())})
        for kind, v in item.factors:
            if kind in ("translate", "rotate"):
                out.append({kind: _numbers(v)})
            elif kind == "joint":
                out.append(_joint(v, parameters, module))
            else:  # a build123d Location: its matrix
                out.append({"matrix": _numbers(frames.matrix(v).ravel())})
    return out


def _node(node: Node, parameters: set[str], module: Any, strip: str = "", children: bool = True) -> dict[str, Any]:
    if strip and not node.name.startswith(strip):
        raise DescriptionError(f"{module.name}: node {node.name} of an instance is not named {strip}...")
    return {
        "name": node.name[len(strip) :],
        "symbol": node.symbol,
        "drawn": node.drawn,
        "color": node.color,
        "factors": _factors(node, parameters, module),
        "children": [_node(c, parameters, module, strip) for c in node.children] if children else [],
    }


def instance_name(parts: Sequence[Any], env: Mapping[str, float]) -> str:
    """The name an instance takes: ``INSTANCES["name"]``'s literal parts and
    ``{"formula": F, "digits": n}`` parts (the value as an integer, zero-padded to n digits)."""
    out = []
    for part in parts:
        if isinstance(part, str):
            out.append(part)
        else:
            value = fm.evaluate(part["formula"], env)
            out.append(f"{round(value):0{int(part.get('digits', 1))}d}")
    return "".join(out)


def _scene(root: Node, parameters: set[str], module: Any, pose: Mapping[str, float]) -> dict[str, Any]:
    spec = module.instances
    if spec is None:
        raise DescriptionError(
            f"{module.name} has a Scene tab, so it is an array of instances, and its Model gives no instances "
            "(count, name, place) to build them from"
        )
    if not root.children:
        raise DescriptionError(f"{module.name}: the scene's root has no instances")
    first = root.children[0]
    name = instance_name(spec["name"], {**pose, "i": 0})
    if first.name != name or len(first.children) != 1:
        raise DescriptionError(f"{module.name}: instance 0 is {first.name}, one body expected under {name}")
    described = _node(root, parameters, module, children=False)
    described["instances"] = {
        "symbol": first.symbol,
        "count": spec["count"],
        "name": list(spec["name"]),
        "place": list(spec["place"]),
        "body": _node(first.children[0], parameters, module, strip=f"{first.name}_"),
    }
    return described


def describe(model: str, pose: Mapping[str, float]) -> dict[str, Any]:
    """The joint description of ``model``, taken from its tree in ``pose`` and checked against it.

    Args:
        model: the model.
        pose: a checked, complete pose (:func:`armature.hierarchy.poses.resolve`).

    Returns:
        ``{"format", "model", "scene", "parameters", "symbols", "tree"}``:
        the parameters as ``armature joints --json`` gives them, symbol ->
        its colour (a CSS name and RGBA 0..1), the tree as above.

    Raises:
        DescriptionError: a joint no formula drives, a scene without
            ``INSTANCES``, or a description that does not give back the tree.
    """
    module = models.get(model)
    params = joints.parameters(model)
    names = {p.name for p in params}
    root = module.build(pose)
    scene = joints.is_scene(model)
    tree = _scene(root, names, module, pose) if scene else _node(root, names, module)
    symbols = {n.symbol: {"color": n.color, "rgba": list(colors.rgba(n.color))} for n in root.walk() if n.drawn}
    out = {
        "format": FORMAT,
        "model": model,
        "scene": scene,
        "parameters": [p.as_dict() for p in params],
        "symbols": dict(sorted(symbols.items())),
        "tree": tree,
    }
    check(out, pose, root)
    return out


# --- the description read back ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Expanded:
    """One node of a description at a pose.

    Attributes:
        name: the node's name.
        parent: its parent's name (``None`` for the root).
        symbol: the symbol it instances.
        drawn: whether it has geometry.
        local: (4, 4) float, ``M_local`` at the pose.
    """

    name: str
    parent: str | None
    symbol: str
    drawn: bool
    local: np.ndarray


def _axis_turn(axis: Sequence[float], degrees: float) -> np.ndarray:
    return frames.axis_matrix(axis, degrees)


def factor_matrix(factor: Mapping[str, Any], env: Mapping[str, float]) -> np.ndarray:
    """The (4, 4) float matrix of one described factor at the values of ``env``."""
    if "translate" in factor:
        return frames.translate([fm.evaluate(c, env) for c in factor["translate"]]).matrix
    if "rotate" in factor:
        return frames.rotate(tuple(fm.evaluate(c, env) for c in factor["rotate"])).matrix
    if "matrix" in factor:
        return np.asarray(factor["matrix"], dtype=float).reshape(4, 4)
    value = fm.evaluate(factor["value"], env)
    if factor["kind"] == "prismatic":
        m = np.eye(4)
        m[:3, 3] = [value * float(c) for c in factor["axis"]]
        return m
    return _axis_turn(factor["axis"], value)


def _local(node: Mapping[str, Any], env: Mapping[str, float]) -> np.ndarray:
    m = np.eye(4)
    for factor in node["factors"]:
        m = m @ factor_matrix(factor, env)
    return m


def expand(description: Mapping[str, Any], pose: Mapping[str, float]) -> list[Expanded]:
    """Every node of ``description`` at ``pose``, depth first, parents before children, as the page builds them.

    Args:
        description: a :func:`describe` result.
        pose: parameter -> value (a scene's count may differ from the one described).

    Raises:
        FormulaError: a formula reads a variable the pose lacks.
    """
    out: list[Expanded] = []

    def visit(node: Mapping[str, Any], parent: str | None, prefix: str, env: Mapping[str, float]) -> None:
        name = prefix + node["name"]
        out.append(Expanded(name, parent, node["symbol"], node["drawn"], _local(node, env)))
        for child in node["children"]:
            visit(child, name, prefix, env)
        spec = node.get("instances")
        if spec is None:
            return
        for i in range(round(fm.evaluate(spec["count"], env))):
            inner = {**env, "i": float(i)}
            inst = instance_name(spec["name"], inner)
            place = frames.translate([fm.evaluate(c, inner) for c in spec["place"]]).matrix
            out.append(Expanded(inst, name, spec["symbol"], False, place))
            visit(spec["body"], inst, f"{inst}_", inner)

    visit(description["tree"], None, "", dict(pose))
    return out


def check(description: Mapping[str, Any], pose: Mapping[str, float], root: Node | None = None) -> None:
    """Hold ``description`` at ``pose`` equal to the model's tree in that pose.

    Args:
        description: a :func:`describe` result.
        pose: a complete pose of its model.
        root: the tree in ``pose``; default built by the model.

    Raises:
        DescriptionError: another node list (names, parents, symbols) or an
            ``M_local`` off by more than :data:`TOLERANCE`; the message names the node.
    """
    model = description["model"]
    if root is None:
        root = models.get(model).build(pose)
    tree = [(n, p) for n, p in _with_parents(root)]
    got = expand(description, pose)
    if len(got) != len(tree):
        raise DescriptionError(f"{model}: the description gives {len(got)} nodes, the tree has {len(tree)}")
    for e, (node, parent) in zip(got, tree):
        want = (node.name, parent, node.symbol, node.drawn)
        if (e.name, e.parent, e.symbol, e.drawn) != want:
            raise DescriptionError(
                f"{model}: the description's node {e.name} (parent {e.parent}, symbol {e.symbol}) is the tree's "
                f"{node.name} (parent {parent}, symbol {node.symbol})"
            )
        off = float(np.max(np.abs(e.local - node.local_matrix())))
        if not math.isfinite(off) or off > TOLERANCE:
            raise DescriptionError(f"{model}: node {e.name}: the description's M_local is {off:.3g} off the tree's")


def _with_parents(root: Node) -> list[tuple[Node, str | None]]:
    out: list[tuple[Node, str | None]] = []

    def visit(node: Node, parent: str | None) -> None:
        out.append((node, parent))
        for c in node.children:
            visit(c, node.name)

    visit(root, None)
    return out
