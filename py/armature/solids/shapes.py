"""Symbols: the primitives the models are built from, on the build123d side.

Each function is the build123d twin of an OpenSCAD primitive or of a module
of ``scad/lib/armature.scad``, with OpenSCAD's conventions (``cylinder`` spans
z = 0..h and ``cube`` sits in the first octant unless ``center``). The solids
are exact where OpenSCAD facets them (:mod:`armature.meshes.faceting`), but for
the ellipsoid and the geosphere, made of planar faces in
:mod:`armature.solids.polyhedra` and named here too. Millimetres throughout.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache
from typing import TYPE_CHECKING

from armature.hierarchy.frames import rotate, translate
from armature.solids.polyhedra import ellipsoid, geosphere, polyhedron

__all__ = [
    "cube",
    "cylinder",
    "ellipsoid",
    "geosphere",
    "hub",
    "intersection",
    "linear_array",
    "polyhedron",
    "radial_array",
    "slab",
    "sphere",
    "teapot",
    "torus",
    "tube",
    "union",
]

if TYPE_CHECKING:  # build123d is imported where a solid is made: a tree's frames need none
    from build123d import Shape


def _align(center: bool, z_min: bool = True):
    """build123d's alignment: centred, centred in X and Y on z = 0 (``z_min``), or the first octant."""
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


def tube(h: float, r: float, ir: float, center: bool = False) -> Shape:
    """``tube(h, r, ir, center)`` of the OpenSCAD lib: :func:`cylinder` with a coaxial bore right through.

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
    """``torus(r_maj, r_min)`` of the OpenSCAD lib: a ring about Z, centred on the origin, exact
    (OpenSCAD's facets: :func:`armature.meshes.faceting.torus_bound`).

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


@cache
def teapot(size: float) -> Shape:
    """``teapot(size)`` of the OpenSCAD lib: a teapot built from the other symbols.

    Standing on z = 0, its spout toward +X and its handle toward -X; ``size``
    is the body's radius ``s``: a foot cylinder, the body
    ``ellipsoid((s, s, 0.75 s))``, a cone for the spout, a torus segment for
    the handle, a disc and a cone for the lid and a sphere for the knob, with
    the lib's dimensions.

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
    """The lecture's linear array (the lib's ``linear_array()``): ``count`` instances of ``symbol``
    sharing its geometry, the i-th moved by ``i * spacing`` mm along ``axis``.

    Raises:
        ValueError: ``count`` below 1.
    """
    if count < 1:
        raise ValueError(f"linear_array: count {count} must be at least 1")
    ax = tuple(float(c) for c in axis)
    return [symbol.moved(translate(tuple(i * spacing * c for c in ax)).to_location()) for i in range(count)]


def radial_array(symbol: Shape, count: int, radius: float) -> list[Shape]:
    """The lecture's radial array (the lib's ``radial_array()``): ``count`` instances of ``symbol``,
    the i-th moved ``radius`` mm along +X, then turned ``360 i / count`` degrees about Z.

    Raises:
        ValueError: ``count`` below 1.
    """
    if count < 1:
        raise ValueError(f"radial_array: count {count} must be at least 1")
    return [symbol.moved((rotate(360.0 * i / count) * translate((radius, 0, 0))).to_location()) for i in range(count)]


def union(*shapes: Shape | Sequence[Shape]) -> Shape:
    """Fuse shapes (or lists of shapes) into one solid, like OpenSCAD's union().

    Raises:
        ValueError: no shape.
    """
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
