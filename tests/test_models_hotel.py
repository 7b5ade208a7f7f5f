"""The hotel: 200 rooms, each one instance of a room group of instances.

From the tree (the same the comparison holds equal to OpenSCAD's): every
shipped pose is 10 floors of 20 rooms, each room the same seven parts at
the same places in the room's frame but for its door, and the doors open in
sequence along every corridor as ``phase`` runs. ``armature table hotel``,
the lecture's linear model table at depth, prints a row for every room and
every part of it. One chair of one room moved 0.2 mm in a copy of
scad/hotel.scad alone fails ``armature compare hotel open`` on that chair
alone. (The per-model tests hold the rest: tests/test_compare.py compares
every shipped pose at 200 rooms, tests/test_step.py reads the 200-room
STEP, its room groups shared, in FreeCAD.)"""

import itertools
import json

import numpy as np
import pytest

from armature import models, paths
from armature.comparison.figures import PLACEMENT_FIGURE
from armature.hierarchy import poses
from armature.hierarchy.tree import world_matrices_recursive
from armature.models import hotel

from conftest import checkout_copy, cli_main, edit_once

PARTS = ("slab", "walls", "door", "bed", "table", "chair_1", "chair_2")
"""A room's parts, in tree order."""
ROOMS = [hotel.room_name(f, r) for f in range(10) for r in range(20)]


def _tree(pose_name: str):
    root = models.get("hotel").build(poses.resolve("hotel", pose_name))
    return root, world_matrices_recursive(root)


def test_every_shipped_pose_is_200_rooms_of_seven_parts_at_depth():
    for pose_name in poses.available("hotel"):
        pose = poses.resolve("hotel", pose_name)
        assert (pose["floors"], pose["rooms_per_floor"]) == (10, 20), pose_name
    root, _ = _tree("opening")
    assert [n.name for n in root.children] == ROOMS
    assert {n.symbol for n in root.children} == {"room"} and not any(n.drawn for n in root.children)
    room = root.find("room_3_07")
    assert [n.name for n in room.walk() if n.drawn] == [f"room_3_07_{p}" for p in PARTS]
    # instancing at depth: hotel > room > slab > table > chair, the door in the walls
    chair = ["hotel", "room_3_07", "room_3_07_slab", "room_3_07_table", "room_3_07_chair_1"]
    assert [root.find(a).children.count(root.find(b)) for a, b in itertools.pairwise(chair)] == [1] * 4
    assert root.find("room_3_07_walls").children == [root.find("room_3_07_door")]
    assert {n.symbol for n in room.walk() if n.drawn} == {"slab", "walls", "door", "bed", "table", "chair"}


def test_the_doors_open_in_sequence_along_every_corridor():
    """At phase 150 the first seven rooms of each floor are open (90
    degrees), the next eight opening less and less, the last five shut;
    every floor alike; every other part of a room sits where it sits in
    every room."""
    _, world = _tree("opening")

    def in_room(room: str, part: str) -> np.ndarray:
        return np.linalg.inv(world[room]) @ world[f"{room}_{part}"]

    swing = [hotel.door_swing(90, 150, r) for r in range(20)]
    assert swing[:7] == [pytest.approx(90)] * 7 and swing[15:] == [0.0] * 5
    assert all(a > b for a, b in itertools.pairwise(swing[6:16]))
    for f in range(10):
        for r in range(20):
            room = hotel.room_name(f, r)
            door = in_room(room, "door")
            angle = np.degrees(np.arctan2(door[1, 0], door[0, 0]))
            assert angle == pytest.approx(swing[r], abs=1e-9), room
            for part in PARTS:
                if part != "door":
                    np.testing.assert_allclose(in_room(room, part), in_room("room_0_00", part), atol=1e-9)
            np.testing.assert_allclose(world[room][:3, 3], (0, r * hotel.ROOM_PITCH, f * hotel.FLOOR_PITCH))
    closed, _ = _tree("closed")
    assert all(j.value == 0 for n in closed.walk() for j in n.joints)


def test_armature_table_prints_every_rooms_rows(capsys):
    """The lecture's linear model table at depth: one row per node, the
    scene's root, then each room (symbol ``room``, its instance transform)
    followed by its seven parts, all 200 rooms."""
    assert cli_main("table", "hotel", "--pose", "opening") == 0
    lines = capsys.readouterr().out.splitlines()
    head, rows = lines[0], [line.split() for line in lines[1:]]
    assert "symbol" in head and "translate" in head
    assert len(rows) == 1 + 200 * (1 + len(PARTS))
    assert rows[0][:2] == ["hotel", "hotel"]
    expected = [name for room in ROOMS for name in (room, *(f"{room}_{p}" for p in PARTS))]
    assert [r[0] for r in rows[1:]] == expected
    by_name = {r[0]: r for r in rows}
    for f in range(10):
        for r in range(20):
            row = by_name[hotel.room_name(f, r)]
            assert row[1] == "room"
            assert [float(v) for v in row[-3:]] == pytest.approx([0, r * hotel.ROOM_PITCH, f * hotel.FLOOR_PITCH])
    assert by_name["room_3_07_chair_2"][1] == "chair"


def test_one_chair_of_one_room_moved_in_the_scad_alone_fails_on_that_chair(tmp_path, monkeypatch, capsys):
    """``armature compare hotel open`` (its own code, in this process: the
    tree's symbols stay meshed; on the GUI's engine, OpenSCAD 2021.01, which
    renders the copy's six symbols in 2 s, not 8: test_compare holds both
    engines equal) on a copy of the checkout whose scad/hotel.scad moves
    room 7's first chair on floor 3 by 0.2 mm: exactly that part fails, on
    its placement (its symbol is every chair's, which agrees)."""
    root = checkout_copy(tmp_path)
    old = "translate([i == 1 ? -CHAIR_OFFSET : CHAIR_OFFSET, 0, 0])"
    moved = old.replace("0, 0])", '0, 0] + [prefix == "room_3_07_" && i == 1 ? 0.2 : 0, 0, 0])')
    edit_once(root / "scad" / "hotel.scad", old, moved)
    monkeypatch.setattr(paths, "SCAD_DIR", root / "scad")
    monkeypatch.setattr(paths, "POSES_DIR", root / "poses")
    assert cli_main("compare", "hotel", "open", "--json", "--engine", "cgal") == 1  # 2021.01's: 0.3 s a symbol
    (report,) = json.loads(capsys.readouterr().out)
    assert report["failed"] == ["room_3_07_chair_1"], report["failed"][:10]
    (part,) = [p for p in report["parts"] if p["name"] == "room_3_07_chair_1"]
    failing = [f for f in part["figures"] if not f["ok"]]
    assert [f["name"] for f in failing] == [PLACEMENT_FIGURE] and failing[0]["value"] == pytest.approx(0.2, abs=1e-3)
    assert len(report["parts"]) == 1400
