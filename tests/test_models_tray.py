"""The tray scene: the tray stays level and carries its objects.

From the tree's world matrices (the same the comparison holds equal to
OpenSCAD's): in every shipped pose and every frame of every animation the
tray's up axis is within 1 degree of world Z, and each object's placement
relative to the tray is the same. A cup moved 0.2 mm on the tray in a copy
of scad/tray.scad alone fails the comparison on that cup alone."""

import numpy as np

from armature import models
from armature.comparison import animation_frames, compare
from armature.hierarchy import animation, poses
from armature.hierarchy.tree import world_matrices_recursive
from armature.kinematics import animations

from conftest import edit_once, scad_copy

OBJECTS = ("teapot", "cup0", "cup1", "plate")
LEVEL_DEGREES = 1.0


def _worlds():
    """(label, world matrices) of every shipped pose and every animation frame at 4 fps."""
    build = models.get("tray").build
    out = [(p, world_matrices_recursive(build(poses.resolve("tray", p)))) for p in poses.available("tray")]
    for name in animation.available("tray"):
        for frame in animation_frames.frames(animations.resolve("tray", name), 4):
            out.append((frame.name, world_matrices_recursive(build(frame.pose))))
    return out


def _tilt(matrix: np.ndarray) -> float:
    """Degrees between a frame's Z axis and world Z."""
    up = matrix[:3, 2] / np.linalg.norm(matrix[:3, 2])
    return float(np.degrees(np.arccos(np.clip(up[2], -1.0, 1.0))))


def test_the_tray_is_level_in_every_pose_and_frame():
    worlds = _worlds()
    assert len(worlds) > len(poses.available("tray"))
    tilts = {label: _tilt(w["tray"]) for label, w in worlds}
    assert max(tilts.values()) <= LEVEL_DEGREES, {k: v for k, v in tilts.items() if v > LEVEL_DEGREES}


def test_the_objects_keep_their_place_on_the_tray():
    worlds = _worlds()
    first = {o: np.linalg.inv(worlds[0][1]["tray"]) @ worlds[0][1][o] for o in OBJECTS}
    for label, w in worlds:
        for o in OBJECTS:
            np.testing.assert_allclose(np.linalg.inv(w["tray"]) @ w[o], first[o], atol=1e-9, err_msg=f"{label} {o}")
    moved = [label for label, w in worlds if not np.allclose(w["tray"], worlds[0][1]["tray"], atol=1e-3)]
    assert moved, "the tray never moves"


def test_a_tilted_tray_is_found():
    """The check can fail: the wrist 2 degrees off in one pose tilts the tray past 1 degree."""
    pose = poses.resolve("tray", "offer")
    w = world_matrices_recursive(models.get("tray").build({**pose, "wrist": pose["wrist"] + 2}))
    assert _tilt(w["tray"]) > LEVEL_DEGREES


def test_a_cup_moved_on_the_tray_in_the_scad_alone_fails_on_that_cup(tmp_path, monkeypatch):
    edit_once(
        scad_copy(tmp_path, monkeypatch) / "tray.scad",
        "CUPS_AT = [[-6, 11], [6, 12]];",
        "CUPS_AT = [[-6, 11], [6.2, 12]];",
    )
    report = compare.compare("tray", "offer", whole=None, parts=["tray", "teapot", "cup0", "cup1", "plate"])
    assert report.failed == ["cup1"]
