"""Symbols: the primitives the models are built from, on the build123d side.

Each function is the build123d twin of an OpenSCAD primitive or of a module
of ``scad/lib/armature.scad``, with OpenSCAD's conventions, so that a part
reads the same in both languages (``cylinder`` spans z = 0..h unless
``center``; ``cube`` sits in the first octant unless ``center``). The solids
are exact: build123d keeps true cylinders and spheres where OpenSCAD facets
them (see :mod:`armature.faceting`); the ellipsoid is the one exception (see
:func:`ellipsoid`).
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import TYPE_CHECKING, Sequence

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


def cylinder(h: float, r: float | None = None, *, r1: float | None = None,
             r2: float | None = None, center: bool = False) -> Shape:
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


@lru_cache(maxsize=None)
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
        ring.append([(rx * math.sin(polar) * math.cos(2 * math.pi * j / n),
                      ry * math.sin(polar) * math.sin(2 * math.pi * j / n),
                      rz * math.cos(polar)) for j in range(n)])
    polygons = [ring[0]]  # counter-clockwise seen from outside: normals point out
    for i in range(rings - 1):
        for j in range(n):
            k = (j + 1) % n
            polygons.append([ring[i][j], ring[i + 1][j], ring[i + 1][k], ring[i][k]])
    polygons.append(list(reversed(ring[-1])))
    return polyhedron(polygons)


def polyhedron(polygons: Sequence[Sequence[tuple[float, float, float]]]) -> Shape:
    """A closed solid from planar polygons (OpenSCAD's ``polyhedron``), sewn so
    that neighbours share their edges.

    Raises:
        ValueError: the polygons do not close into a solid.
    """
    from build123d import Solid
    from OCP.BRepBuilderAPI import (BRepBuilderAPI_MakeFace, BRepBuilderAPI_MakePolygon, BRepBuilderAPI_MakeSolid,
                                    BRepBuilderAPI_Sewing)
    from OCP.gp import gp_Pnt
    from OCP.TopoDS import TopoDS

    # OCCT's own polygon and planar face makers: the same faces as build123d's
    # Face(Wire.make_polygon(...)) without its per-face ShapeFix, about 3x
    # faster for the humanoid's 1742-facet ellipsoids (the first build of the
    # humanoid, hence its cold glTF export, is mostly these).
    sewing = BRepBuilderAPI_Sewing(1e-6)
    for poly in polygons:
        wire = BRepBuilderAPI_MakePolygon()
        for p in poly:
            wire.Add(gp_Pnt(*(float(c) for c in p)))
        wire.Close()
        face = BRepBuilderAPI_MakeFace(wire.Wire(), True)
        if not face.IsDone():
            raise ValueError(f"polyhedron(): the polygon {list(poly)[:4]}... is not planar")
        sewing.Add(face.Face())
    sewing.Perform()
    shell = TopoDS.Shell(sewing.SewedShape())
    solid = Solid(BRepBuilderAPI_MakeSolid(shell).Solid())
    if not solid.is_valid or solid.volume <= 0:
        raise ValueError("polyhedron(): the polygons do not close into a solid with outward faces")
    return solid


def linear_array(symbol: Shape, count: int, spacing: float,
                 axis: Sequence[float] = (1, 0, 0)) -> list[Shape]:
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
    return [symbol.moved((rotate(360.0 * i / count) * translate((radius, 0, 0))).to_location())
            for i in range(count)]


def union(*shapes: Shape | Sequence[Shape]) -> Shape:
    """Fuse shapes (or lists of shapes) into one solid, like OpenSCAD's union()."""
    flat: list[Shape] = []
    for s in shapes:
        flat.extend(s if isinstance(s, (list, tuple)) else [s])
    if not flat:
        raise ValueError("union() of nothing")
    if len(flat) == 1:
        return flat[0]
    fused = flat[0].fuse(*flat[1:]).clean()
    solids = fused.solids()
    return solids[0] if len(solids) == 1 else fused
