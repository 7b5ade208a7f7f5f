"""Polyhedral symbols: solids of planar faces, the same polyhedron on both sides.

:func:`polyhedron` (OpenSCAD's ``polyhedron``), and the two symbols made of
it: :func:`ellipsoid` (OpenSCAD's facets of a scaled sphere, the one
primitive the build123d side cannot keep exact) and :func:`geosphere` (an
icosphere by definition). :mod:`armature.solids.shapes` names them beside the exact
primitives.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cache
from typing import TYPE_CHECKING, Any

import numpy as np

from armature.meshes import faceting

if TYPE_CHECKING:  # build123d is imported where a solid is made
    from build123d import Shape


@cache
def ellipsoid(r: tuple[float, float, float]) -> Shape:
    """``ellipsoid([rx, ry, rz])`` of the OpenSCAD lib, faceted as OpenSCAD facets it.

    OCCT has no ellipsoid, and meshes a scaled sphere's B-spline surface badly
    (docs/comparison.md), so this is the polyhedron OpenSCAD makes: the sphere
    of radius ``max(r)`` with ``n = fragments(max(r))`` sides and
    ``(n + 1) div 2`` rings (ring i at polar angle ``180 (i + 0.5) / rings``,
    point j at azimuth ``360 j / n``), scaled to the semi-axes. A sphere
    (``rx == ry == rz``) stays exact.

    Args:
        r: the semi-axes (rx, ry, rz), mm, all positive (a tuple: it is cached).

    Raises:
        ValueError: a semi-axis that is not positive.
    """
    rx, ry, rz = (float(c) for c in r)
    if min(rx, ry, rz) <= 0:
        raise ValueError(f"ellipsoid({list(r)}): every semi-axis must be positive")
    big = max(rx, ry, rz)
    if rx == ry == rz:  # shapes.sphere's solid (that module names this one)
        from build123d import Sphere

        return Sphere(big)
    n = faceting.fragments(big)
    rings = (n + 1) // 2
    ring = []
    for i in range(rings):
        polar = math.pi * (i + 0.5) / rings
        ring.append(
            [
                (
                    rx * math.sin(polar) * math.cos(2 * math.pi * j / n),
                    ry * math.sin(polar) * math.sin(2 * math.pi * j / n),
                    rz * math.cos(polar),
                )
                for j in range(n)
            ]
        )
    polygons = [ring[0]]  # counter-clockwise seen from outside: normals point out
    for i in range(rings - 1):
        for j in range(n):
            k = (j + 1) % n
            polygons.append([ring[i][j], ring[i + 1][j], ring[i + 1][k], ring[i][k]])
    polygons.append(list(reversed(ring[-1])))
    return polyhedron(polygons)


def polyhedron(polygons: Sequence[Sequence[tuple[float, float, float]]]) -> Shape:
    """A closed solid from planar polygons (OpenSCAD's ``polyhedron``) whose
    neighbours share their edges.

    OCCT's topology is built directly: one vertex per distinct point, one edge
    per pair of neighbouring points, used by both its faces (reversed in one),
    each face on the plane of its polygon's (Newell) normal. Not sewn: OCCT's
    sewing finds the same shared edges by distance, and slower (bench/shortcuts.py).

    Args:
        polygons: each face's corners, ``(k, 3) float`` with k >= 3, in order,
            counter-clockwise seen from outside; corners that are one point
            are the same float triple.

    Raises:
        ValueError: a polygon that is not planar, or polygons that do not close
            into a solid with outward faces.
    """
    from build123d import Solid
    from OCP.BRep import BRep_Builder
    from OCP.BRepBuilderAPI import (
        BRepBuilderAPI_MakeEdge,
        BRepBuilderAPI_MakeFace,
        BRepBuilderAPI_MakeSolid,
        BRepBuilderAPI_MakeVertex,
        BRepBuilderAPI_MakeWire,
    )
    from OCP.gp import gp_Dir, gp_Pln, gp_Pnt
    from OCP.TopoDS import TopoDS, TopoDS_Shell

    Point = tuple[float, float, float]
    vertices: dict[Point, Any] = {}
    edges: dict[tuple[Point, Point], Any] = {}  # (start, end) as first made -> the edge
    builder = BRep_Builder()
    shell = TopoDS_Shell()
    builder.MakeShell(shell)
    for poly in polygons:
        corners = [(float(p[0]), float(p[1]), float(p[2])) for p in poly]
        for c in corners:
            if c not in vertices:
                vertices[c] = BRepBuilderAPI_MakeVertex(gp_Pnt(*c)).Vertex()
        pairs = list(zip(corners, corners[1:] + corners[:1]))
        normal = np.zeros(3)
        for a, b in pairs:  # Newell's normal: the polygon's area vector
            normal += ((a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1]))
        length = float(np.linalg.norm(normal))
        centre = np.mean(corners, axis=0)
        size = max(float(np.ptp(np.asarray(corners), axis=0).max()), 1e-9)
        if length <= 1e-12 * size * size or any(
            abs(float(np.dot(np.subtract(c, centre), normal))) / length > 1e-7 * size + 1e-9 for c in corners
        ):
            raise ValueError(f"polyhedron(): the polygon {corners[:4]}... is not planar")
        wire = BRepBuilderAPI_MakeWire()
        for a, b in pairs:
            if (a, b) in edges:
                wire.Add(TopoDS.Edge(edges[(a, b)]))
            elif (b, a) in edges:
                wire.Add(TopoDS.Edge(edges[(b, a)].Reversed()))
            else:
                edge = edges[(a, b)] = BRepBuilderAPI_MakeEdge(vertices[a], vertices[b]).Edge()
                wire.Add(edge)
        plane = gp_Pln(gp_Pnt(*(float(c) for c in centre)), gp_Dir(*(float(c) for c in normal)))
        face = BRepBuilderAPI_MakeFace(plane, wire.Wire(), True)
        if not face.IsDone():
            raise ValueError(f"polyhedron(): the polygon {corners[:4]}... makes no face")
        builder.Add(shell, face.Face())
    solid = Solid(BRepBuilderAPI_MakeSolid(shell).Solid())
    if not solid.is_valid or solid.volume <= 0:
        raise ValueError("polyhedron(): the polygons do not close into a solid with outward faces")
    return solid


GOLDEN = (1 + math.sqrt(5)) / 2
ICOSAHEDRON_CORNERS = (
    (-1, GOLDEN, 0),
    (1, GOLDEN, 0),
    (-1, -GOLDEN, 0),
    (1, -GOLDEN, 0),
    (0, -1, GOLDEN),
    (0, 1, GOLDEN),
    (0, -1, -GOLDEN),
    (0, 1, -GOLDEN),
    (GOLDEN, 0, -1),
    (GOLDEN, 0, 1),
    (-GOLDEN, 0, -1),
    (-GOLDEN, 0, 1),
)
"""The regular icosahedron's corners before they are put on the unit sphere
(the same list, in the same order, as ``_ICOSAHEDRON_CORNERS`` of the lib)."""
ICOSAHEDRON_FACES = (
    (0, 11, 5),
    (0, 5, 1),
    (0, 1, 7),
    (0, 7, 10),
    (0, 10, 11),
    (1, 5, 9),
    (5, 11, 4),
    (11, 10, 2),
    (10, 7, 6),
    (7, 1, 8),
    (3, 9, 4),
    (3, 4, 2),
    (3, 2, 6),
    (3, 6, 8),
    (3, 8, 9),
    (4, 9, 5),
    (2, 4, 11),
    (6, 2, 10),
    (8, 6, 7),
    (9, 8, 1),
)
"""Its 20 triangles, counter-clockwise seen from outside."""
GEOSPHERE_MAX_SUBDIVISIONS = 5


def _unit(v: tuple[float, float, float]) -> tuple[float, float, float]:
    n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])  # OpenSCAD's norm(), in its order
    return (v[0] / n, v[1] / n, v[2] / n)


def geosphere_triangles(r: float, subdivisions: int) -> list[tuple[tuple[float, float, float], ...]]:
    """The triangles of ``geosphere(r, subdivisions)``, as the OpenSCAD lib's
    ``geosphere_triangles`` computes them (no build123d).

    The icosahedron on the unit sphere, each triangle ``(a, b, c)`` split
    ``subdivisions`` times into ``(a, ab, ca), (ab, b, bc), (ca, bc, c),
    (ab, bc, ca)`` at its edges' midpoints pushed out onto the sphere, then
    scaled by ``r``.

    Returns:
        ``20 * 4 ** subdivisions`` triangles of three (x, y, z) points, mm,
        counter-clockwise seen from outside.

    Raises:
        ValueError: a radius that is not positive, or subdivisions not a whole 0 to 5.
    """
    if not (r > 0 and isinstance(subdivisions, int) and 0 <= subdivisions <= GEOSPHERE_MAX_SUBDIVISIONS):
        raise ValueError(
            f"geosphere(r={r}, subdivisions={subdivisions!r}): need r > 0 and a whole 0 to {GEOSPHERE_MAX_SUBDIVISIONS}"
        )
    corners = [_unit(p) for p in ICOSAHEDRON_CORNERS]
    tris = [(corners[f[0]], corners[f[1]], corners[f[2]]) for f in ICOSAHEDRON_FACES]
    for _ in range(subdivisions):
        split = []
        for a, b, c in tris:
            ab, bc, ca = (_unit((p[0] + q[0], p[1] + q[1], p[2] + q[2])) for p, q in ((a, b), (b, c), (c, a)))
            split += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
        tris = split
    return [tuple((r * p[0], r * p[1], r * p[2]) for p in t) for t in tris]


@cache
def geosphere(r: float, subdivisions: int = 2) -> Shape:
    """``geosphere(r, subdivisions)`` of the OpenSCAD lib: an icosphere, centred.

    The same polyhedron on both sides (:func:`geosphere_triangles`): OpenSCAD's
    faceting rule does not touch it.

    Args:
        r: radius of the sphere through every corner, mm (> 0).
        subdivisions: 0 (the icosahedron) to 5. Default: 2 (320 faces).

    Raises:
        ValueError: a radius that is not positive, or subdivisions not a whole 0 to 5.
    """
    return polyhedron(geosphere_triangles(r, subdivisions))
