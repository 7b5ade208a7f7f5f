"""The lecture's linear model table: one row per instance, M = T * R * S.

Each node of a posed model is an instance of a symbol (a wheel, a chassis);
its world matrix is split into the table's columns: the symbol, the scale
``(sx, sy, sz)``, the rotation as OpenSCAD's ``rotate([x, y, z])`` angles
(``Rz(z) Ry(y) Rx(x)``) and the translation ``(dx, dy, dz)``. The same table
is made from the Python tree and from OpenSCAD's evaluated tree
(:func:`armature.scad.csg.table`), so the two can be held equal row by row.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from armature.hierarchy.tree import Node


@dataclass(frozen=True)
class Row:
    """One instance of the linear model table.

    Attributes:
        node: the node (instance) name.
        symbol: the symbol it instances.
        scale: (3,) scale factors.
        rotate: (3,) degrees, OpenSCAD's ``rotate([x, y, z])``.
        translate: (3,) mm.
    """

    node: str
    symbol: str
    scale: tuple[float, float, float]
    rotate: tuple[float, float, float]
    translate: tuple[float, float, float]

    def matrix(self) -> np.ndarray:
        """The row's (4, 4) instance matrix ``T * R * S``."""
        return compose(self.scale, self.rotate, self.translate)

    def as_dict(self) -> dict:
        return asdict(self)


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def compose(scale, rotate, translate) -> np.ndarray:
    """``T(translate) * Rz * Ry * Rx * S(scale)`` as a (4, 4) float matrix."""
    x, y, z = (math.radians(a) for a in rotate)
    m = np.eye(4)
    m[:3, :3] = _rz(z) @ _ry(y) @ _rx(x) @ np.diag(scale)
    m[:3, 3] = translate
    return m


Triple = tuple[float, float, float]
"""Three numbers: a scale, rotate angles or a translation."""


def decompose(m: np.ndarray) -> tuple[Triple, Triple, Triple]:
    """Split a (4, 4) instance matrix into scale, rotate angles and translation.

    The scale is the length of each column (the first made negative for a
    mirror); the angles are OpenSCAD's extrinsic X, Y, Z with y in
    [-90, 90] (at y = +-90, x is taken as 0).

    Raises:
        ValueError: a degenerate matrix (a zero scale).
    """
    m = np.asarray(m, dtype=float)
    linear = m[:3, :3]
    scale = np.linalg.norm(linear, axis=0)
    if np.any(scale < 1e-12):
        raise ValueError("degenerate instance matrix: a scale is zero")
    if np.linalg.det(linear) < 0:
        scale[0] = -scale[0]
    r = linear / scale
    y = math.asin(max(-1.0, min(1.0, -r[2, 0])))
    if abs(math.cos(y)) > 1e-9:
        x = math.atan2(r[2, 1], r[2, 2])
        z = math.atan2(r[1, 0], r[0, 0])
    else:
        x = 0.0
        z = math.atan2(-r[0, 1], r[1, 1])
    angles = _triple(math.degrees(a) for a in (x, y, z))
    return _triple(scale), angles, _triple(m[:3, 3])


def _triple(values: Iterable[float]) -> Triple:
    """Three numbers, each :func:`_clean`."""
    a, b, c = (_clean(v) for v in values)
    return (a, b, c)


def _clean(v: float, digits: int = 6) -> float:
    v = round(float(v), digits)
    return 0.0 if v == 0 else v  # no -0


def rows_from_matrices(matrices: Mapping[str, np.ndarray], symbols: Mapping[str, str]) -> list[Row]:
    """Table rows from node -> world matrix and node -> symbol."""
    return [Row(name, symbols[name], *decompose(m)) for name, m in matrices.items()]


def of_tree(root: Node) -> list[Row]:
    """The table of a posed tree (the Python side; :func:`armature.scad.csg.table` is OpenSCAD's)."""
    from armature.hierarchy.tree import world_matrices_recursive

    return rows_from_matrices(world_matrices_recursive(root), {n.name: n.symbol for n in root.walk()})


def format_table(rows: list[Row]) -> str:
    """The table as text, as in the lecture: symbol, scale, rotate, translate."""

    def vec(v, fmt):
        return "  ".join(format(c, fmt) for c in v)

    lines = [
        f"{'instance':<24}{'symbol':<12}{'scale sx sy sz':<24}{'rotate ux uy uz (deg)':<30}translate dx dy dz (mm)"
    ]
    for r in rows:
        lines.append(
            f"{r.node:<24}{r.symbol:<12}{vec(r.scale, '6.3f'):<24}{vec(r.rotate, '8.2f'):<30}{vec(r.translate, '9.3f')}"
        )
    return "\n".join(lines)
