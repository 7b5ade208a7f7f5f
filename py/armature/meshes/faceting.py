"""OpenSCAD's faceting rule, and the error it allows against exact surfaces.

OpenSCAD turns a circle of radius ``r`` into ``fragments(r)`` straight sides
with their corners on the circle; build123d keeps the exact circle. The
comparison allows the largest gap faceting opens between them (:func:`sagitta`).
:data:`FN`, :data:`FA`, :data:`FS` are ``scad/lib/armature.scad``'s ``$fn``,
``$fa``, ``$fs``.
"""

from __future__ import annotations

import math

FN = 0.0
FA = 6.0
FS = 1.0

TESSELLATION_TOLERANCE = 0.02
"""Linear deflection (mm, absolute) asked of every build123d tessellation
(build123d's side of the faceting; :mod:`armature.meshes.mesh` tessellates)."""

ANGULAR_TOLERANCE = 0.1
"""Angular deflection (radians) of every build123d tessellation: about 63
segments a circle, as OpenSCAD's 60 at ``$fa = 6``."""


def fragments(r: float, fn: float = FN, fa: float = FA, fs: float = FS) -> int:
    """The number of sides OpenSCAD gives a circle of radius ``r``.

    ``$fn`` wins when positive (at least 3); else
    ``ceil(max(min(360 / $fa, 2 pi r / $fs), 5))``.

    Raises:
        ValueError: a negative radius.
    """
    if r < 0:
        raise ValueError(f"radius {r} is negative")
    if fn > 0:
        return max(int(fn), 3)
    return math.ceil(max(min(360.0 / fa, 2 * math.pi * r / fs), 5))


def sagitta(r: float, fn: float = FN, fa: float = FA, fs: float = FS) -> float:
    """Largest distance between a circle of radius ``r`` and OpenSCAD's polygon
    for it: ``r (1 - cos(pi / n))``."""
    return r * (1.0 - math.cos(math.pi / fragments(r, fn, fa, fs)))


def surface_bound(r: float) -> float:
    """Largest distance between a curved surface of radius ``r`` (cylinder,
    sphere, ellipsoid of largest semi-axis ``r``) and its OpenSCAD mesh.

    A sphere's facets bend both ways (along a ring and across rings), so the
    gap can reach about twice a circle's sagitta; the bound takes twice.
    """
    return 2.0 * sagitta(r)


def torus_bound(r_maj: float, r_min: float, fn: float = FN, fa: float = FA, fs: float = FS) -> float:
    """Largest distance between a torus and OpenSCAD's mesh of
    ``rotate_extrude() translate([r_maj, 0]) circle(r_min)``.

    OpenSCAD facets the tube's circle by ``r_min`` and steps the sweep in
    ``fragments(r_maj + r_min)`` (the outline's largest X), every corner on
    the torus. A point of the torus is within the circle's sagitta of the
    swept polygon, and that within the sweep's chord gap at radius
    ``r_maj + r_min`` of the faces: the bound is their sum.
    """
    outer = r_maj + r_min
    return sagitta(r_min, fn, fa, fs) + outer * (1.0 - math.cos(math.pi / fragments(outer, fn, fa, fs)))
