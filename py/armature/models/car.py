"""The car of the lecture, in build123d: the twin of ``scad/car.scad``.

::

    M_chassis     = R_z(heading) * T(distance, 0, 0)
    M_front_wheel = M_chassis * T(pos) * R_z(steer) * R_y(spin)
    M_rear_wheel  = M_chassis * T(pos) * R_y(spin)
    spin          = distance / WHEEL_RADIUS radians

The joints (:class:`armature.hierarchy.frames.Joint`): ``heading`` (a turn
about Z) and ``distance`` (a slide along the turned X) place the chassis;
``steer`` turns the front left wheel and ``front_right_wheel_steer`` (driven by
``steer`` too) the front right one; ``<wheel>_spin`` turns each wheel about its
axle, :data:`SPIN_PER_MM` degrees per millimetre of ``distance``.

One wheel symbol is placed four times (the lecture's DAG). Each node function
mirrors the OpenSCAD module of its name: the joint values and the child nodes
(``children()``) in, the node out. The dimensions equal the .scad file's.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from functools import cache
from typing import TYPE_CHECKING

from armature.hierarchy import colors, frames
from armature.hierarchy.tree import Node
from armature.models import Model
from armature.solids.shapes import cube, cylinder, hub, radial_array, slab, union

if TYPE_CHECKING:
    from build123d import Shape

NAME = "car"

WHEEL_RADIUS = 20
TYRE_WIDTH = 14
TYRE_INNER_RADIUS = 14
RIM_RADIUS = 15
RIM_INNER_RADIUS = 12
RIM_WIDTH = 6
HUB_RADIUS = 5
HUB_WIDTH = 10
SPOKE_COUNT = 5
SPOKE_SIZE = (10, 4, 8)
SPOKE_CENTRE = 8
WHEELBASE = 130
TRACK = 106
BODY_SIZE = (200, 70, 26)
BODY_BOTTOM = 12
CABIN_SIZE = (96, 62, 25)
CABIN_X = -12
BUMPER_SIZE = (6, 74, 10)
BUMPER_BOTTOM = 14
HEADLIGHT_RADIUS = 6
HEADLIGHT_DEPTH = 3
HEADLIGHT_Y = 22
HEADLIGHT_Z = 31
TAIL_LIGHT_SIZE = (3, 14, 7)
TAIL_LIGHT_Y = 24
TAIL_LIGHT_Z = 27
DENSITY = 1240
"""kg/m^3 (PLA) of every part, as ``DENSITY`` in the .scad file (the URDF's and the MJCF's masses)."""

FRONT_AXLE_X = WHEELBASE / 2
REAR_AXLE_X = -WHEELBASE / 2

EFFORT = {"distance": 100.0, "heading": 100.0}
"""N and N m of the drive and the turn about the origin, which move the whole car: more than the robot
view's hobby-servo default (docs/simulation.md)."""


def build(pose: Mapping[str, float]) -> Node:
    """The posed car, root node ``chassis``: ``distance`` (mm), ``steer`` and ``heading`` (degrees)
    of ``pose`` (:func:`armature.hierarchy.poses.resolve` gives a checked one)."""
    return car(pose["distance"], pose["steer"], pose["heading"])


SPIN_PER_MM = math.degrees(1 / WHEEL_RADIUS)
"""Degrees a wheel turns per millimetre driven (rolling without slipping)."""

X = (1, 0, 0)
Y = (0, 1, 0)
Z = (0, 0, 1)


def _spin(wheel: str, spin: float) -> frames.Joint:
    """The continuous joint ``<wheel>_spin`` about the axle (+Y), driven by ``distance``."""
    return frames.turn(f"{wheel}_spin", spin, Y, parameter="distance", ratio=SPIN_PER_MM, continuous=True)


def wheel_spin(distance: float) -> float:
    """Degrees a wheel turns about +Y when it has rolled ``distance`` mm without slipping
    (``distance / WHEEL_RADIUS`` radians: forward, +X, moves its top forward)."""
    return SPIN_PER_MM * distance


def car(distance: float = 0, steer: float = 0, heading: float = 0, prefix: str = "") -> Node:
    """The whole car: the chassis and its four wheels.

    Args:
        distance: distance driven along the heading, mm.
        steer: front wheel steering, degrees; positive turns left (+Y).
        heading: turn of the whole car about Z at the origin, degrees.
        prefix: put before every node name (``"car0_"``).

    Returns:
        The root node, ``<prefix>chassis``.
    """
    wheel = _wheel_shape
    spin = wheel_spin(distance)
    return chassis(
        distance,
        heading,
        front_left_wheel(steer, spin, wheel, prefix=prefix),
        front_right_wheel(steer, spin, wheel, prefix=prefix),
        rear_left_wheel(spin, wheel, prefix=prefix),
        rear_right_wheel(spin, wheel, prefix=prefix),
        prefix=prefix,
    )


def chassis(distance: float, heading: float, *children: Node, prefix: str = "") -> Node:
    """Node ``chassis``, symbol ``chassis``: turned by ``heading`` degrees about Z, then moved
    ``distance`` mm along its +X; ``children`` hang from it (the wheels), every name after ``prefix``."""
    chain = (
        frames.turn(f"{prefix}heading", heading, Z, parameter="heading"),
        frames.slide(f"{prefix}distance", distance, X, parameter="distance"),
    )
    return Node(f"{prefix}chassis", chain, _chassis_shape, list(children), colors.of(NAME, "chassis"), "chassis")


def front_left_wheel(
    steer: float, spin: float, wheel: Shape | Callable[[], Shape], *children: Node, prefix: str = ""
) -> Node:
    """Node ``front_left_wheel``, symbol ``wheel``: front axle, left (+Y), steered about Z, then spun about Y.

    Args:
        steer: steering angle, degrees; positive turns left.
        spin: wheel turn about its axle, degrees (:func:`wheel_spin`).
        wheel: the wheel symbol's geometry (shared, not copied).
        *children: nodes that hang from the wheel.
        prefix: node name prefix.
    """
    chain = (
        frames.translate((FRONT_AXLE_X, TRACK / 2, WHEEL_RADIUS)),
        frames.turn(f"{prefix}steer", steer, Z, parameter="steer"),
        _spin(f"{prefix}front_left_wheel", spin),
    )
    return Node(f"{prefix}front_left_wheel", chain, wheel, list(children), colors.of(NAME, "wheel"), "wheel")


def front_right_wheel(
    steer: float, spin: float, wheel: Shape | Callable[[], Shape], *children: Node, prefix: str = ""
) -> Node:
    """Node ``front_right_wheel``, symbol ``wheel``: front axle, right (-Y), steered about Z, then spun about Y.

    Args:
        steer: steering angle, degrees; positive turns left.
        spin: wheel turn about its axle, degrees (:func:`wheel_spin`).
        wheel: the wheel symbol's geometry (shared, not copied).
        *children: nodes that hang from the wheel.
        prefix: node name prefix.
    """
    chain = (
        frames.translate((FRONT_AXLE_X, -TRACK / 2, WHEEL_RADIUS)),
        frames.turn(f"{prefix}front_right_wheel_steer", steer, Z, parameter="steer"),
        _spin(f"{prefix}front_right_wheel", spin),
    )
    return Node(f"{prefix}front_right_wheel", chain, wheel, list(children), colors.of(NAME, "wheel"), "wheel")


def rear_left_wheel(spin: float, wheel: Shape | Callable[[], Shape], *children: Node, prefix: str = "") -> Node:
    """Node ``rear_left_wheel``, symbol ``wheel``: rear axle, left (+Y), spun about Y (arguments as
    :func:`front_left_wheel`'s)."""
    chain = (frames.translate((REAR_AXLE_X, TRACK / 2, WHEEL_RADIUS)), _spin(f"{prefix}rear_left_wheel", spin))
    return Node(f"{prefix}rear_left_wheel", chain, wheel, list(children), colors.of(NAME, "wheel"), "wheel")


def rear_right_wheel(spin: float, wheel: Shape | Callable[[], Shape], *children: Node, prefix: str = "") -> Node:
    """Node ``rear_right_wheel``, symbol ``wheel``: rear axle, right (-Y), spun about Y (arguments as
    :func:`front_left_wheel`'s)."""
    chain = (frames.translate((REAR_AXLE_X, -TRACK / 2, WHEEL_RADIUS)), _spin(f"{prefix}rear_right_wheel", spin))
    return Node(f"{prefix}rear_right_wheel", chain, wheel, list(children), colors.of(NAME, "wheel"), "wheel")


@cache
def _wheel_shape() -> Shape:
    """The wheel symbol (``wheel_shape()`` of the .scad), centred, axle along Y: a tyre, a rim,
    a hub and ``SPOKE_COUNT`` spokes, symmetric about y = 0."""
    tyre = hub(WHEEL_RADIUS, TYRE_WIDTH).cut(hub(TYRE_INNER_RADIUS, TYRE_WIDTH + 2))
    rim = hub(RIM_RADIUS, RIM_WIDTH).cut(hub(RIM_INNER_RADIUS, RIM_WIDTH + 2))
    spokes = union(radial_array(cube(SPOKE_SIZE, center=True), SPOKE_COUNT, SPOKE_CENTRE))
    return union(tyre, rim, hub(HUB_RADIUS, HUB_WIDTH), frames.rotate((90, 0, 0)) * spokes)


@cache
def _chassis_shape() -> Shape:
    """The chassis symbol (``_chassis_shape()`` of the .scad), frame on the ground."""
    pieces = [
        frames.translate((0, 0, BODY_BOTTOM)) * slab(BODY_SIZE),
        frames.translate((CABIN_X, 0, BODY_BOTTOM + BODY_SIZE[2] - 1)) * slab(CABIN_SIZE),
    ]
    for end in (-1, 1):
        x = end * (BODY_SIZE[0] + BUMPER_SIZE[0]) / 2 - end
        pieces.append(frames.translate((x, 0, BUMPER_BOTTOM)) * slab(BUMPER_SIZE))
    for side in (-1, 1):
        pieces.append(
            frames.translate((BODY_SIZE[0] / 2 - 1, side * HEADLIGHT_Y, HEADLIGHT_Z))
            * frames.rotate((0, 90, 0))
            * cylinder(HEADLIGHT_DEPTH, HEADLIGHT_RADIUS)
        )
        pieces.append(
            frames.translate(
                (-BODY_SIZE[0] / 2 + 1 - TAIL_LIGHT_SIZE[0], side * TAIL_LIGHT_Y - TAIL_LIGHT_SIZE[1] / 2, TAIL_LIGHT_Z)
            )
            * cube(TAIL_LIGHT_SIZE)
        )
    return union(pieces)


MODEL = Model(NAME, build, density=DENSITY, efforts=EFFORT)
"""What the kit reads of this model (:class:`armature.models.Model`)."""
