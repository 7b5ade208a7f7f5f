"""Symbols: the primitives the models are built from, on the build123d side.

Each function is the build123d twin of an OpenSCAD primitive or of a module
of ``scad/lib/armature.scad``, with OpenSCAD's conventions, so that a part
reads the same in both languages (``cylinder`` spans z = 0..h unless
``center``; ``cube`` sits in the first octant unless ``center``). The solids
are exact: build123d keeps true cylinders and spheres where OpenSCAD facets
them (see :mod:`armature.faceting`); the ellipsoid is the one exception (see
:func:`ellipsoid`). The geosphere is a polyhedron on both sides by
definition (:func:`geosphere`), and the teapot is built from the others.

The symbol set of the lecture: :func:`cylinder` (a cone with ``r1``,
``r2``), :func:`sphere`, :func:`geosphere`, :func:`teapot`, :func:`cube`,
:func:`tube`, :func:`torus`; the lib's helpers :func:`hub`, :func:`slab`,
:func:`ellipsoid`, :func:`polyhedron`, the arrays, :func:`union` and :func:`intersection`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cache
from typing import TYPE_CHECKING, Any

import numpy as np

from armature import faceting
from armature.frames import rotate, translate

if TYPE_CHECKING:  # build123d is imported where a solid is made: a tree's frames need none
    from build123d import Shape


def _align(center: bool, z_min: bool = True):
    """build123d's alignment: centred, or centred in X and Y on z = 0 (``z_min``),
    or in the first octant (neither)."""
    from build123d import Align

    if center:
        return (Align.CENTER, Align.CENTER, Align.CENTER)
    return (Align.CENTER, Align.CENTER, Align.MIN) if z_min else (Align.MIN, Align.MIN, Align.MIN)


def cylinder(
    h: float, r: float | None = None, *, r1: float | None = None, r2: float | None = None, center: bool = False
) -> Shape:
    """OpenSCAD's ``cylinder(h, r, r1, r2, center)``: along Z, from z = 0 to h.

    Args:
        h: height, mm (> 0).
        r: radius of both ends; or give ``r1`` (bottom) and ``r2`` (top).
        center: centre it on z = 0 instead. Default: False.

    Raises:
        ValueError: a height or radius that is not positive.
    """
    r1 = r if r1 is None else r1
    r2 = r if r2 is None else r2
    if r1 is None or r2 is None or h <= 0 or r1 < 0 or r2 < 0 or r1 == r2 == 0:
        raise ValueError(f"cylinder(h={h}, r1={r1}, r2={r2}): need h > 0 and a positive radius")
    from build123d import Cone, Cylinder

    align = _align(center)
    if r1 == r2:
        return Cylinder(r1, h, align=align)
    return Cone(r1, r2, h, align=align)


def sphere(r: float) -> Shape:
    """OpenSCAD's ``sphere(r)``, centred on the origin.

    Raises:
        ValueError: a radius that is not positive.
    """
    if r <= 0:
        raise ValueError(f"sphere(r={r}): the radius must be positive")
    from build123d import Sphere

    return Sphere(r)


def cube(size: Sequence[float], center: bool = False) -> Shape:
    """OpenSCAD's ``cube([x, y, z], center)``: from the origin into +X+Y+Z.

    Raises:
        ValueError: a size that is not positive.
    """
    x, y, z = (float(c) for c in size)
    if min(x, y, z) <= 0:
        raise ValueError(f"cube({list(size)}): every size must be positive")
    from build123d import Box

    return Box(x, y, z, align=_align(center, z_min=False))


def hub(r: float, w: float) -> Shape:
    """``hub(r, w)`` of the OpenSCAD lib: a cylinder on the Y axis, centred."""
    return rotate((90, 0, 0)) * cylinder(w, r, center=True)


def slab(size: Sequence[float]) -> Shape:
    """``slab([x, y, z])`` of the OpenSCAD lib: a box centred in X and Y on z = 0."""
    x, y, z = (float(c) for c in size)
    return translate((-x / 2, -y / 2, 0)) * cube((x, y, z))


@cache
def ellipsoid(r: tuple[float, float, float]) -> Shape:
    """``ellipsoid([rx, ry, rz])`` of the OpenSCAD lib, faceted as OpenSCAD facets it.

    The one primitive here that is not exact, and why: OCCT has no ellipsoid;
    a non-uniformly scaled sphere becomes a B-spline surface that OCCT meshes
    up to 0.17 mm off at the kit's 0.02 mm deflection, and not always closed
    where another solid cuts it. So this is the polyhedron OpenSCAD makes
    (matched facets, design.md's second method): the sphere of radius
    ``max(r)`` with ``n = fragments(max(r))`` sides and ``(n + 1) div 2``
    rings (ring i at polar angle ``180 (i + 0.5) / rings``, point j at
    azimuth ``360 j / n``), scaled to the semi-axes, with planar faces that
    share their edges. A sphere (``rx == ry == rz``) stays exact.

    Args:
        r: the semi-axes (rx, ry, rz), mm, all positive (a tuple: it is cached).

    Raises:
        ValueError: a semi-axis that is not positive.
    """
    rx, ry, rz = (float(c) for c in r)
    if min(rx, ry, rz) <= 0:
        raise ValueError(f"ellipsoid({list(r)}): every semi-axis must be positive")
    big = max(rx, ry, rz)
    if rx == ry == rz:
        return sphere(big)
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

    Built as OCCT's topology directly, not sewn: one vertex per distinct
    point, one edge per pair of neighbouring points, used by both its faces
    (reversed in one), each face on the plane of its polygon's (Newell)
    normal, so that a polygon counter-clockwise seen from outside faces out.
    BRepBuilderAPI_Sewing found the same shared edges by distance, ten times
    slower (a 1742-facet ellipsoid of the humanoid: 6.1 s against 0.64 s,
    2026-12-19; the same faces, edges, vertices and volume).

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


def tube(h: float, r: float, ir: float, center: bool = False) -> Shape:
    """``tube(h, r, ir, center)`` of the OpenSCAD lib: a cylinder with a bore.

    The cylinder of radius ``r`` along Z, from z = 0 to ``h`` (or centred),
    with a coaxial hole of radius ``ir`` right through it.

    Args:
        h: height, mm (> 0).
        r: outer radius, mm.
        ir: inner radius (the bore), mm; ``0 < ir < r``.
        center: centre it on z = 0 instead. Default: False.

    Raises:
        ValueError: a height that is not positive, or not ``0 < ir < r``.
    """
    if not (h > 0 and 0 < ir < r):
        raise ValueError(f"tube(h={h}, r={r}, ir={ir}): need h > 0 and 0 < ir < r")
    bore = translate((0, 0, -1)) * cylinder(h + 2, ir)
    solid = cylinder(h, r).cut(bore)
    return translate((0, 0, -h / 2)) * solid if center else solid


def torus(r_maj: float, r_min: float) -> Shape:
    """``torus(r_maj, r_min)`` of the OpenSCAD lib: a ring about Z, centred on the origin.

    OpenSCAD sweeps the circle of radius ``r_min`` at ``x = r_maj`` round
    the axis (``rotate_extrude``), faceting the circle by ``r_min`` and the
    sweep by ``r_maj + r_min`` (:func:`armature.faceting.torus_bound`);
    build123d keeps the exact torus.

    Args:
        r_maj: distance of the tube's centre from the axis, mm.
        r_min: radius of the tube, mm; ``0 < r_min < r_maj``.

    Raises:
        ValueError: not ``0 < r_min < r_maj``.
    """
    if not 0 < r_min < r_maj:
        raise ValueError(f"torus(r_maj={r_maj}, r_min={r_min}): need 0 < r_min < r_maj")
    from build123d import Torus

    return Torus(r_maj, r_min)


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

    The same polyhedron on both sides (:func:`geosphere_triangles`), plane
    for plane: OpenSCAD's faceting rule does not touch it, and each of its
    ``20 * 4 ** subdivisions`` faces is held to the files' precision.

    Args:
        r: radius of the sphere through every corner, mm (> 0).
        subdivisions: 0 (the icosahedron) to 5. Default: 2 (320 faces).

    Raises:
        ValueError: a radius that is not positive, or subdivisions not a whole 0 to 5.
    """
    return polyhedron(geosphere_triangles(r, subdivisions))


@cache
def teapot(size: float) -> Shape:
    """``teapot(size)`` of the OpenSCAD lib: a teapot built from the other symbols.

    Standing on z = 0, its spout toward +X and its handle toward -X; ``size``
    is the body's radius ``s``: a foot cylinder, the body
    ``ellipsoid((s, s, 0.75 s))``, a cone for the spout, a torus segment
    for the handle (the torus cut by a box, its cut ends inside the body),
    a disc and a cone for the lid and a sphere for the knob. The lib's doc
    block gives every dimension; these are the same.

    Raises:
        ValueError: a size that is not positive.
    """
    if size <= 0:
        raise ValueError(f"teapot(size={size}): the size must be positive")
    s = float(size)
    handle = intersection(
        translate((-0.9 * s, 0, 0.8 * s)) * rotate((90, 0, 0)) * torus(0.4 * s, 0.08 * s),
        translate((-1.5 * s, -0.1 * s, 0.3 * s)) * cube((0.75 * s, 0.2 * s, s)),
    )
    return union(
        cylinder(0.12 * s, 0.6 * s),
        translate((0, 0, 0.8 * s)) * ellipsoid((s, s, 0.75 * s)),
        translate((0.6 * s, 0, 0.55 * s)) * rotate((0, 50, 0)) * cylinder(0.95 * s, r1=0.2 * s, r2=0.08 * s),
        handle,
        translate((0, 0, 1.45 * s)) * cylinder(0.06 * s, 0.56 * s),
        translate((0, 0, 1.5 * s)) * cylinder(0.11 * s, r1=0.45 * s, r2=0.2 * s),
        translate((0, 0, 1.66 * s)) * sphere(0.1 * s),
    )


def linear_array(symbol: Shape, count: int, spacing: float, axis: Sequence[float] = (1, 0, 0)) -> list[Shape]:
    """The lecture's linear array: ``count`` instances of ``symbol``, the i-th
    moved by ``i * spacing`` along ``axis``.

    The instances share ``symbol``'s geometry (build123d ``moved`` keeps the
    same underlying shape). Twin of ``linear_array()`` in the OpenSCAD lib.

    Raises:
        ValueError: ``count`` below 1.
    """
    if count < 1:
        raise ValueError(f"linear_array: count {count} must be at least 1")
    ax = tuple(float(c) for c in axis)
    return [symbol.moved(translate(tuple(i * spacing * c for c in ax)).to_location()) for i in range(count)]


def radial_array(symbol: Shape, count: int, radius: float) -> list[Shape]:
    """The lecture's radial array: ``count`` instances of ``symbol`` about the
    local Z axis, each moved out by ``radius`` along +X, then turned by
    ``360 i / count`` degrees. Twin of ``radial_array()`` in the OpenSCAD lib.

    Raises:
        ValueError: ``count`` below 1.
    """
    if count < 1:
        raise ValueError(f"radial_array: count {count} must be at least 1")
    return [symbol.moved((rotate(360.0 * i / count) * translate((radius, 0, 0))).to_location()) for i in range(count)]


def union(*shapes: Shape | Sequence[Shape]) -> Shape:
    """Fuse shapes (or lists of shapes) into one solid, like OpenSCAD's union()."""
    flat: list[Shape] = []
    for s in shapes:
        flat.extend(s if isinstance(s, Sequence) else [s])
    if not flat:
        raise ValueError("union() of nothing")
    if len(flat) == 1:
        return flat[0]
    fused = flat[0].fuse(*flat[1:]).clean()
    solids = fused.solids()
    return solids[0] if len(solids) == 1 else fused


def intersection(first: Shape, *others: Shape) -> Shape:
    """What every shape has in common, as one solid, like OpenSCAD's intersection().

    Raises:
        ValueError: the shapes have nothing in common.
    """
    common = first
    for other in others:
        found = common.intersect(other)
        solids = (
            []
            if found is None
            else [s for item in (found if isinstance(found, list) else [found]) for s in item.solids()]
        )
        if not solids:
            raise ValueError("intersection() of shapes with nothing in common")
        common = solids[0] if len(solids) == 1 else union(solids)
    return common
