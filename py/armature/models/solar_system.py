"""A solar system, in build123d: the twin of ``scad/solar_system.scad``.

::

    M_orbit = M_parent_orbit * rotate((inclination, 0, ascending_node))
              * R_z(day * 360 / period) * T(radius, 0, 0)       (<body>_orbit: at the body's centre)
    M_body  = M_orbit * R_y(axial_tilt) * R_z(day * 360 / spin)    (the body, spinning)

The lecture's "moons and planets orbiting around in a solar system": motion
all the way down a hierarchy, driven by one parameter. Each body has an orbit
frame (:func:`orbit`, node ``<body>_orbit``, no part: at the body's centre,
turning with its orbit) and a spin frame (:func:`body`, the body itself, a
leaf). A moon's orbit hangs from its planet's orbit frame, not from the
spinning planet, so that a spin turns its own body alone::

    ecliptic -> sun
             -> earth_orbit  -> earth, moon_orbit -> moon
             -> mars_orbit   -> mars, phobos_orbit -> phobos, deimos_orbit -> deimos
             -> saturn_orbit -> saturn, saturn_ring, titan_orbit -> titan

One joint, ``day`` (the Customizer's one slider), drives every turn: the
earth's orbit is ``day`` itself (a year of 360 days, one degree a day, in the
ecliptic), and each other orbit ``<body>_revolution`` and each spin
``<body>_spin`` is a continuous joint driven by ``day`` at ``360 / period``
degrees a day (``parameter="day"``, ``ratio=``), as ``distance`` drives the
car's wheels. Every period counts in its parent's frame; a moon's spin divides
its period, so after one period it is back where it was relative to its
planet's orbit frame (tests/test_models_solar_system.py, from the meshes).
The periods are the orrery's gear ratios, not nature's (chosen so that each
turn shows in the poses and the animation, the tilts exaggerated).

A robot, not a scene: a desk orrery is a mechanism of one degree of freedom,
its crank ``day`` and a gear train, which the URDF says exactly (``day`` a
revolute joint over the slider's year, 0 to 2 pi; every other turn a
continuous ``mimic`` of it with its ratio) and the MJCF as equality
constraints, with MuJoCo's servo on the crank; PLA parts (``DENSITY``) on
frames of a milligram (the orbit frames: :mod:`armature.robots.robot` weighs a frame without a part as a gimbal link).

Dimensions, periods and colours are the .scad file's (``solar_system_colours()``,
:func:`armature.hierarchy.colors.of`); the comparison holds each part where OpenSCAD puts it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from functools import cache
from typing import TYPE_CHECKING

from armature.hierarchy import colors, frames
from armature.hierarchy.tree import Node
from armature.models import Model
from armature.solids.shapes import geosphere, tube

if TYPE_CHECKING:
    from build123d import Shape

NAME = "solar_system"

YEAR = 360
"""Days in the earth's orbit: the joint ``day`` turns it one degree a day (ratio 1)."""

# Orbits: (inclination, ascending node, radius mm, period days), as the .scad file's.
EARTH_ORBIT = (0, 0, 32, YEAR)
MOON_ORBIT = (10, 30, 10.5, 30)
MARS_ORBIT = (8, 40, 64, 720)
PHOBOS_ORBIT = (12, 0, 8.5, 20)
DEIMOS_ORBIT = (-15, 60, 13.5, 40)
SATURN_ORBIT = (12, -30, 107, 1440)
TITAN_ORBIT = (8, 0, 21, 24)

# Bodies: (radius mm, axial tilt about Y degrees, spin period days).
SUN = (16, 7, 25)
EARTH = (6, 23, 12)
MOON = (2.5, 0, 15)
MARS = (5.5, 25, 10)
MOONLET_RADIUS = 2
PHOBOS = (MOONLET_RADIUS, 0, 10)
DEIMOS = (MOONLET_RADIUS, 0, 20)
SATURN = (9, 27, 16)
TITAN = (3, 0, 12)
SATURN_RING = (16, 11.5, 0.8)
BODY_SUBDIVISIONS = 2
MOON_SUBDIVISIONS = 1

DENSITY = 1240
"""kg/m^3 (PLA): every part's, as ``DENSITY`` in the .scad file (the URDF's and the MJCF's masses)."""

Z = (0, 0, 1)


def build(pose: Mapping[str, float]) -> Node:
    """The posed system: ``solar_system(day)``.

    Args:
        pose: ``day``, days since day 0 (:func:`armature.hierarchy.poses.resolve` gives a checked one).

    Returns:
        The root node, ``ecliptic``.
    """
    return solar_system(pose["day"])


def solar_system(day: float) -> Node:
    """The whole system on day ``day``: the sun, and each planet's orbit frame carrying it and its moons' orbits.

    Args:
        day: days since day 0.

    Returns:
        The root node, ``ecliptic``.
    """
    return ecliptic(
        body("sun", SUN, day, _sun_shape),
        orbit(
            "earth",
            EARTH_ORBIT,
            day,
            body("earth", EARTH, day, _earth_shape),
            orbit("moon", MOON_ORBIT, day, body("moon", MOON, day, _moon_shape)),
            joint="day",
        ),
        orbit(
            "mars",
            MARS_ORBIT,
            day,
            body("mars", MARS, day, _mars_shape),
            orbit("phobos", PHOBOS_ORBIT, day, body("phobos", PHOBOS, day, _moonlet_shape, "moonlet")),
            orbit("deimos", DEIMOS_ORBIT, day, body("deimos", DEIMOS, day, _moonlet_shape, "moonlet")),
        ),
        orbit(
            "saturn",
            SATURN_ORBIT,
            day,
            body("saturn", SATURN, day, _saturn_shape),
            saturn_ring(),
            orbit("titan", TITAN_ORBIT, day, body("titan", TITAN, day, _titan_shape)),
        ),
    )


def ecliptic(*children: Node) -> Node:
    """Node ``ecliptic``: the root frame (no part), the sun's centre, the earth's orbit plane."""
    return Node("ecliptic", frames.IDENTITY, None, list(children))


def _driven(name: str, day: float, period: float) -> frames.Joint:
    """The continuous turn ``name`` about Z, ``360 / period`` degrees a day, driven by ``day``."""
    ratio = 360 / period
    return frames.turn(name, day * 360 / period, Z, parameter="day", ratio=ratio, continuous=True)


def orbit(name: str, o: Sequence[float], day: float, *children: Node, joint: str = "") -> Node:
    """Node ``<name>_orbit`` (no part): the orbit plane tilted, turned about its normal, out to the body's centre.

    Args:
        name: the body's name.
        o: (inclination, ascending node, radius, period): degrees, degrees, mm, days.
        day: days since day 0.
        *children: what hangs from the body's centre (the body, its moons' orbits).
        joint: the turn's joint; default ``<name>_revolution``, driven by ``day``. ``"day"``: the joint
            ``day`` itself, which needs a period of :data:`YEAR` (one degree a day).

    Returns:
        The node, which draws nothing.

    Raises:
        ValueError: ``joint="day"`` with a period other than :data:`YEAR`.
    """
    inclination, ascending_node, radius, period = o
    if joint == "day":
        if period != YEAR:
            raise ValueError(f"{name}: the joint day turns one degree a day; a period of {period} days is not {YEAR}")
        turn: frames.Joint = frames.turn("day", day, Z)
    else:
        turn = _driven(joint or f"{name}_revolution", day, period)
    chain = (frames.rotate((inclination, 0, ascending_node)), turn, frames.translate((radius, 0, 0)))
    return Node(f"{name}_orbit", chain, None, list(children))


def body(name: str, b: Sequence[float], day: float, shape: Callable[[], Shape], symbol: str = "") -> Node:
    """Node ``<name>`` (symbol ``symbol``, default the name): the body, its axis tilted about Y, spun about it.

    Args:
        name: the body's name.
        b: (radius, axial tilt, spin period): mm, degrees, days.
        day: days since day 0.
        shape: its shape (a cached function).
        symbol: the symbol it instances; default the name.

    Returns:
        The node, a leaf (its spin carries nothing), in its symbol's colour.
    """
    chain = (frames.rotate((0, b[1], 0)), _driven(f"{name}_spin", day, b[2]))
    return Node(name, chain, shape, [], colors.of(NAME, symbol or name), symbol)


def saturn_ring() -> Node:
    """Node ``saturn_ring``: fixed in saturn's orbit frame, in its equator (a ring does not show a spin)."""
    return Node("saturn_ring", frames.rotate((0, SATURN[1], 0)), _saturn_ring_shape, [], colors.of(NAME, "saturn_ring"))


@cache
def _sun_shape() -> Shape:
    return geosphere(SUN[0], BODY_SUBDIVISIONS)


@cache
def _earth_shape() -> Shape:
    return geosphere(EARTH[0], BODY_SUBDIVISIONS)


@cache
def _moon_shape() -> Shape:
    return geosphere(MOON[0], MOON_SUBDIVISIONS)


@cache
def _mars_shape() -> Shape:
    return geosphere(MARS[0], BODY_SUBDIVISIONS)


@cache
def _moonlet_shape() -> Shape:
    return geosphere(MOONLET_RADIUS, MOON_SUBDIVISIONS)


@cache
def _saturn_shape() -> Shape:
    return geosphere(SATURN[0], BODY_SUBDIVISIONS)


@cache
def _saturn_ring_shape() -> Shape:
    return tube(SATURN_RING[2], SATURN_RING[0], SATURN_RING[1], center=True)


@cache
def _titan_shape() -> Shape:
    return geosphere(TITAN[0], MOON_SUBDIVISIONS)


MODEL = Model(NAME, build, density=DENSITY)
"""What the kit reads of this model (:class:`armature.models.Model`)."""
