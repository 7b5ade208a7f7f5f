"""The lecture's hotel of 200 rooms in build123d: the twin of ``scad/hotel.scad``.

::

    M_room<f,r> = T(0, r * ROOM_PITCH, f * FLOOR_PITCH)          (the instance transform)
    M_slab      = M_room                                          (the room group's root)
    M_walls     = M_slab  * T(0, 0, SLAB - SINK)
    M_door      = M_walls * T(HINGE_AT) * R_z(door_swing(r))     (the hinge: + opens inwards)
    M_bed       = M_slab  * T(BED_AT[0], BED_AT[1], SLAB - SINK)
    M_table     = M_slab  * T(TABLE_AT[0], TABLE_AT[1], SLAB - SINK)
    M_chair_1   = M_table * T(-CHAIR_OFFSET, 0, 0)
    M_chair_2   = M_table * T(CHAIR_OFFSET, 0, 0) * R_z(180)
    door_swing(r) = door * sin(clamp(phase - r * DOOR_STEP, 0, 90))

Instancing at depth: a room is ONE compound symbol, a group of instances
(the slab, the walls with the door on its hinge, a bed, a table and two
chairs, each an instance of a symbol of its own, whose shapes are built
once), and the hotel places it ``floors`` x ``rooms_per_floor`` times
(:func:`armature.hierarchy.tree.instance_array`), room ``r`` of floor ``f`` named
``room_<f>_<rr>`` and its parts prefixed so: ``room_3_07_chair_1`` is the
first chair of room 7 on floor 3. The doors open in sequence along each
corridor as ``phase`` runs, to ``door`` degrees (:func:`door_swing`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from functools import cache
from typing import TYPE_CHECKING

from armature.errors import InvalidValue
from armature.hierarchy import colors, frames
from armature.hierarchy.frames import Joint
from armature.hierarchy.tree import Node, instance_array
from armature.models import Model
from armature.solids.shapes import cube, cylinder, union

if TYPE_CHECKING:
    from build123d import Shape

NAME = "hotel"

ROOM_SIZE = (40, 26)
"""The slab, back to front (X) and along the corridor (Y), mm."""
ROOM_GAP = 2
ROOM_PITCH = ROOM_SIZE[1] + ROOM_GAP
SLAB = 2
WALL = 1.5
WALL_HEIGHT = 22
FLOOR_GAP = 4.5
FLOOR_PITCH = SLAB - 0.5 + WALL_HEIGHT + FLOOR_GAP
SINK = 0.5
"""Walls and furniture stand this far into the slab: parts overlap, never just touch."""
DOOR_SIZE = (1, 9, 16)
DOOR_LIFT = 0.5
HINGE_Y = 3
HINGE_RADIUS = 0.8
HINGE_AT = (ROOM_SIZE[0] - WALL / 2, HINGE_Y, SINK)
OPENING = (HINGE_Y + 0.3, HINGE_Y + DOOR_SIZE[1] + 0.7, DOOR_SIZE[2] + 1)
HANDLE = (2.4, 2.5, 0.8)
BED_AT = (2.5, 13)
BED_SIZE = (22, 11, 3)
MATTRESS = (21, 10, 2)
PILLOW = (3.5, 7, 1.5)
HEADBOARD = (1, 11, 7)
TABLE_AT = (15, 7)
TABLE_TOP = (4.5, 1)
TABLE_HEIGHT = 8
TABLE_STEM = 1.6
TABLE_FOOT = (3, 0.8)
CHAIR_OFFSET = 7
CHAIR_SEAT = (4, 4, 0.8)
SEAT_HEIGHT = 4
CHAIR_LEG = 0.7
CHAIR_BACK = (0.8, 4, 5)
DOOR_STEP = 10.0
"""Phase (degrees) from one room's door to the next's along the corridor."""

Z = (0, 0, 1)

SUITE_SIZE = {"floors": 1, "rooms_per_floor": 2}
"""The hotel's size in the suite's whole-file checks (conftest.suite_poses,
docs/new-model.md): two rooms, two instances of the room group. Each of
those checks is of a file format or of another program, the same at any
count of rooms, and at 200 rooms each costs what 1400 parts cost (minutes:
docs/engines.md). Every shipped pose (200 rooms) is compared part by part
and whole in test_compare, as are random poses of 1 to 600 rooms, the
linear model table, both traversals and the STEP."""


def door_swing(door: float, phase: float, r: int) -> float:
    """``door_swing(door, phase, r)`` of the .scad file: room ``r``'s door
    about its hinge, degrees: 0 until ``phase`` reaches ``r * DOOR_STEP``,
    then ``door * sin()`` up to ``door``, reached 90 degrees of phase later.

    Args:
        door: how far the doors open, degrees.
        phase: how far the opening has run along the corridor, degrees.
        r: the room's place along the corridor, 0 first.
    """
    return door * math.sin(math.radians(min(max(phase - r * DOOR_STEP, 0.0), 90.0)))


def freecad_joint(joint: Joint, node_name: str) -> str | None:
    """The FreeCAD document's expression of a door's turn (:mod:`armature.freecad.plan`):
    :func:`door_swing` of the ``Pose`` sheet's ``door`` and ``phase`` for
    the room of ``node_name`` (``room_3_07_door``: r = 7); ``None`` for
    any other joint."""
    if joint.parameter != "door_swing":
        return None
    r = int(node_name.split("_")[2])
    return f"Pose.door * sin(max(0; min(90; Pose.phase - {r * DOOR_STEP:g})) * 1 deg)"


INSTANCES = {
    "count": ["*", "floors", "rooms_per_floor"],
    "name": [
        "room_",
        {"formula": ["floor", ["/", "i", "rooms_per_floor"]]},
        "_",
        {"formula": ["mod", "i", "rooms_per_floor"], "digits": 2},
    ],
    "place": [
        0,
        ["*", ["mod", "i", "rooms_per_floor"], ROOM_PITCH],
        ["*", ["floor", ["/", "i", "rooms_per_floor"]], FLOOR_PITCH],
    ],
}
"""The layout as formulas for the browser page (:mod:`armature.view.description`): ``floors x
rooms_per_floor`` rooms floor by floor, room ``r`` of floor ``f`` (``i = f * rooms_per_floor + r``) named
:func:`room_name` and placed as :func:`hotel` places it."""


def joint_formula(joint: Joint) -> list | None:
    """A door's turn as a formula of ``door``, ``phase`` and the instance's index ``i`` for the browser
    page (:mod:`armature.view.description`): :func:`door_swing` of the room's place along its corridor,
    ``i % rooms_per_floor``; ``None`` for any other joint."""
    if joint.parameter != "door_swing":
        return None
    reached = ["-", "phase", ["*", ["mod", "i", "rooms_per_floor"], DOOR_STEP]]
    return ["*", "door", ["sin", ["min", ["max", reached, 0.0], 90.0]]]


def room_name(f: int, r: int) -> str:
    """``room_name(f, r)`` of the .scad file: ``room_<f>_<rr>`` (``room_3_07``)."""
    return f"room_{f}_{r:02d}"


def build(pose: Mapping[str, float]) -> Node:
    """The posed hotel: ``hotel(floors, rooms_per_floor, door, phase)``.

    Args:
        pose: ``floors``, ``rooms_per_floor``, ``door`` and ``phase``
            (degrees) (:func:`armature.hierarchy.poses.resolve` gives a checked one).

    Returns:
        The root node, ``hotel``.
    """
    return hotel(int(pose["floors"]), int(pose["rooms_per_floor"]), pose["door"], pose["phase"])


def hotel(floors: int, rooms_per_floor: int, door: float, phase: float) -> Node:
    """Node ``hotel``, the scene's frame, and ``floors`` x ``rooms_per_floor``
    rooms, floor by floor: node ``room_<f>_<rr>`` (symbol ``room``, no
    geometry) is room ``r``'s instance transform on floor ``f``, the room
    group hanging from it.

    Args:
        floors: number of floors (at least 1).
        rooms_per_floor: rooms on each floor (at least 1).
        door: how far the doors open, degrees.
        phase: how far the opening has run along the corridors, degrees.

    Raises:
        ValueError: ``floors`` or ``rooms_per_floor`` below 1.
    """
    if floors < 1 or rooms_per_floor < 1:
        raise InvalidValue(f"hotel: {floors} floors of {rooms_per_floor} rooms: at least one of each")
    n = rooms_per_floor
    return instance_array(
        "hotel",
        "room",
        floors * n,
        lambda i: frames.translate((0, (i % n) * ROOM_PITCH, (i // n) * FLOOR_PITCH)),
        lambda i, prefix: room(door_swing(door, phase, i % n), prefix),
        lambda i: room_name(i // n, i % n),
    )


def room(swing: float, prefix: str = "") -> Node:
    """The room group: the slab (its root) and on it the walls (the door in
    them), the bed and the table (the two chairs hanging from it).

    Args:
        swing: the door's turn about its hinge, degrees (+ inwards).
        prefix: put before every node and joint name (``"room_3_07_"``).
    """
    return slab(
        walls(room_door(swing, prefix), prefix=prefix),
        bed(prefix),
        table(chair(1, prefix), chair(2, prefix), prefix=prefix),
        prefix=prefix,
    )


def _part(
    symbol: str, location: frames.Place, shape: Callable[[], Shape], children: Iterable[Node], prefix: str
) -> Node:
    """Node ``<prefix><symbol>`` of the room, drawing its own symbol in the symbol's colour."""
    return Node(f"{prefix}{symbol}", location, shape, list(children), colors.of(NAME, symbol), symbol)


def slab(*children: Node, prefix: str = "") -> Node:
    """Node ``slab``, the room's floor slab, at the room's frame."""
    return _part("slab", frames.IDENTITY, _slab_shape, children, prefix)


def walls(*children: Node, prefix: str = "") -> Node:
    """Node ``walls``: the four walls on the slab, sunk :data:`SINK` into it; the door hangs from it."""
    return _part("walls", _WALLS_AT, _walls_shape, children, prefix)


def room_door(swing: float, prefix: str = "") -> Node:
    """Node ``door``: the leaf on its hinge in the front wall, turned by ``swing`` about Z.

    The joint is ``<prefix>door``, driven by ``door`` (and ``phase``: :func:`door_swing`).
    """
    chain = (_HINGE, frames.turn(f"{prefix}door", swing, Z, parameter="door_swing"))
    return Node(f"{prefix}door", chain, _door_shape, [], colors.of(NAME, "door"), "door")


def bed(prefix: str = "") -> Node:
    """Node ``bed``, its head against the back wall, on the slab."""
    return _part("bed", _BED_AT, _bed_shape, (), prefix)


def table(*children: Node, prefix: str = "") -> Node:
    """Node ``table``, round, on the slab; the chairs hang from its frame (its centre, on the floor)."""
    return _part("table", _TABLE_AT, _table_shape, children, prefix)


def chair(i: int, prefix: str = "") -> Node:
    """Node ``chair_<i>`` (symbol ``chair``): 1 behind the table (-X) facing
    it, 2 across it, turned to face it from the other side.

    Raises:
        ValueError: ``i`` is not 1 or 2.
    """
    if i not in (1, 2):
        raise ValueError(f"chair {i}: a room has chairs 1 and 2")
    return Node(f"{prefix}chair_{i}", _CHAIRS_AT[i - 1], _chair_shape, [], colors.of(NAME, "chair"), "chair")


_WALLS_AT = frames.translate((0, 0, SLAB - SINK))
_HINGE = frames.translate(HINGE_AT)
_BED_AT = frames.translate((BED_AT[0], BED_AT[1], SLAB - SINK))
_TABLE_AT = frames.translate((TABLE_AT[0], TABLE_AT[1], SLAB - SINK))
_CHAIRS_AT = (
    (frames.translate((-CHAIR_OFFSET, 0, 0)), frames.rotate((0, 0, 0))),
    (frames.translate((CHAIR_OFFSET, 0, 0)), frames.rotate((0, 0, 180))),
)
"""The room group's fixed places, made once: every room's nodes share them."""


@cache
def _slab_shape():
    return cube((ROOM_SIZE[0], ROOM_SIZE[1], SLAB))


@cache
def _walls_shape():
    t = frames.translate
    shell = union(
        cube((WALL, ROOM_SIZE[1], WALL_HEIGHT)),
        t((ROOM_SIZE[0] - WALL, 0, 0)) * cube((WALL, ROOM_SIZE[1], WALL_HEIGHT)),
        cube((ROOM_SIZE[0], WALL, WALL_HEIGHT)),
        t((0, ROOM_SIZE[1] - WALL, 0)) * cube((ROOM_SIZE[0], WALL, WALL_HEIGHT)),
    )
    opening = t((ROOM_SIZE[0] - WALL - 1, OPENING[0], -1)) * cube(
        (WALL + 2, OPENING[1] - OPENING[0], OPENING[2] + SINK + 1)
    )
    return shell.cut(opening)


@cache
def _door_shape():
    t = frames.translate
    return union(
        t((0, 0, -SINK)) * cylinder(DOOR_SIZE[2] + 2 * SINK + 1, HINGE_RADIUS),
        t((-DOOR_SIZE[0] / 2, 0, DOOR_LIFT)) * cube((DOOR_SIZE[0], DOOR_SIZE[1], DOOR_SIZE[2] - DOOR_LIFT)),
        t((-HANDLE[0] / 2, DOOR_SIZE[1] - 1 - HANDLE[1], DOOR_SIZE[2] / 2)) * cube(HANDLE),
    )


@cache
def _bed_shape():
    t = frames.translate
    return union(
        cube(BED_SIZE),
        t(((BED_SIZE[0] - MATTRESS[0]) / 2, (BED_SIZE[1] - MATTRESS[1]) / 2, BED_SIZE[2] - SINK)) * cube(MATTRESS),
        t((HEADBOARD[0] + 0.5, (BED_SIZE[1] - PILLOW[1]) / 2, BED_SIZE[2] + MATTRESS[2] - 2 * SINK)) * cube(PILLOW),
        t((-0.5, 0, 0)) * cube(HEADBOARD),
    )


@cache
def _table_shape():
    return union(
        cylinder(TABLE_FOOT[1], TABLE_FOOT[0]),
        frames.translate((-TABLE_STEM / 2, -TABLE_STEM / 2, 0)) * cube((TABLE_STEM, TABLE_STEM, TABLE_HEIGHT + SINK)),
        frames.translate((0, 0, TABLE_HEIGHT)) * cylinder(TABLE_TOP[1], TABLE_TOP[0]),
    )


@cache
def _chair_shape():
    t = frames.translate
    half = CHAIR_SEAT[0] / 2 - CHAIR_LEG / 2
    legs = [
        t((x - CHAIR_LEG / 2, y - CHAIR_LEG / 2, 0)) * cube((CHAIR_LEG, CHAIR_LEG, SEAT_HEIGHT + SINK))
        for x in (-half, half)
        for y in (-half, half)
    ]
    return union(
        *legs,
        t((-CHAIR_SEAT[0] / 2, -CHAIR_SEAT[1] / 2, SEAT_HEIGHT)) * cube(CHAIR_SEAT),
        t((-CHAIR_SEAT[0] / 2, -CHAIR_BACK[1] / 2, SEAT_HEIGHT + CHAIR_SEAT[2] - SINK)) * cube(CHAIR_BACK),
    )


MODEL = Model(
    NAME, build, freecad_joint=freecad_joint, suite_size=SUITE_SIZE, instances=INSTANCES, joint_formula=joint_formula
)
"""What the kit reads of this model (:class:`armature.models.Model`)."""
