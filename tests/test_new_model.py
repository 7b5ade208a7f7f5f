"""A new model is three files (and the pose file's link), for the suite too.

A copy of the checkout gains a model, ``still_arm``: the robot arm's .scad
and Python twin under a new name, its poses without an animation. The suite
collects in that copy (no IndexError from the animation tests' tables),
leaves the model out of the animation tests, and says so in one line."""

import json
import shutil

import pytest

from conftest import ROOT, checkout_copy, run_in_copy

ANIMATION_TESTS = ("tests/test_gltf.py", "tests/test_animation_frames.py", "tests/test_animation_scad.py")


def _copy_with_a_still_arm(tmp_path):
    root = checkout_copy(tmp_path, "tests")
    shutil.copy(ROOT / "pyproject.toml", root)
    shutil.copy(ROOT / "scad" / "robot_arm.scad", root / "scad" / "still_arm.scad")
    source = (ROOT / "py" / "armature" / "models" / "robot_arm.py").read_text()
    assert source.count('NAME = "robot_arm"') == 1
    (root / "py" / "armature" / "models" / "still_arm.py").write_text(
        source.replace('NAME = "robot_arm"', 'NAME = "still_arm"')
    )
    doc = json.loads((ROOT / "poses" / "robot_arm.json").read_text())
    del doc["animations"]
    (root / "poses" / "still_arm.json").write_text(json.dumps(doc, indent=4))
    (root / "scad" / "still_arm.json").symlink_to("../poses/still_arm.json")
    return root


def test_a_model_without_an_animation_gets_one_line_not_a_collection_error(tmp_path):
    root = _copy_with_a_still_arm(tmp_path)
    proc = run_in_copy(
        root, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider", "-n", "0", *ANIMATION_TESTS, timeout=300
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    ids = [line for line in proc.stdout.splitlines() if "::" in line]
    assert any("robot_arm" in i for i in ids) and not any("still_arm" in i for i in ids), ids
    lines = [line for line in proc.stdout.splitlines() if line.startswith("still_arm:")]
    assert lines == [
        'still_arm: no animation in poses/still_arm.json ("animations"): the animation tests '
        "(glTF, OpenSCAD's $t, frames) leave it out"
    ], proc.stdout[-2000:]


def test_a_scene_may_take_another_size_in_the_whole_file_checks_and_the_suite_says_so(monkeypatch):
    """``SUITE_SIZE`` in a scene's module (the hotel's 200 rooms): the
    whole-file checks read a pose file of that size, every set, animations as
    they were; the suite says so in one line; a name that is no Scene
    parameter is refused. (The traffic given one here, in this process.)"""
    from armature import models
    from armature.hierarchy import animation, poses

    from conftest import suite_animation, suite_pose, suite_poses, suite_size, suite_size_line

    assert suite_poses("traffic") is None and suite_size("traffic") == {}
    monkeypatch.setattr(models.get("traffic"), "SUITE_SIZE", {"count": 2}, raising=False)
    path = suite_poses("traffic")
    assert path is not None and path == suite_poses("traffic")
    assert list(poses.read_sets(path)) == poses.available("traffic")
    for name in poses.available("traffic"):
        assert suite_pose("traffic", name) == {**poses.resolve("traffic", name), "count": 2.0}, name
    anim = suite_animation("traffic", "move_off")
    assert anim.keyframes == animation.resolve("traffic", "move_off").keyframes
    assert {p["count"] for p in anim.poses.values()} == {2.0}
    assert suite_size_line("traffic").startswith("traffic: the whole-file checks") and "count = 2" in suite_size_line(
        "traffic"
    )
    monkeypatch.setattr(models.get("traffic"), "SUITE_SIZE", {"steer": 2}, raising=False)
    with pytest.raises(AssertionError, match=r"traffic.SUITE_SIZE: \['steer'\] are not Scene parameters"):
        suite_size("traffic")
