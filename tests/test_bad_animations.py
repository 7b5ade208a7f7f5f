"""Hostile animations: every one is refused in one line that names the file,
the animation, the keyframe and the value; exit status 2, nothing written and
no earlier export changed.

The corpus is ``tests/bad_animations/``, whole pose files (poses and
animations). EXPECTED holds, for each file, the model and the animation asked
for and what the message must say after the file's path. A file in the folder
without an entry here fails the suite, so the two cannot drift.
"""

import pytest

from conftest import ROOT, cli_main, run_cli, snapshot

CORPUS = ROOT / "tests" / "bad_animations"

NOD = "animation 'nod': "
K2 = NOD + "keyframe 2: "
EXPECTED = {
    "unknown_pose.json": ("robot_arm", "nod", K2 + "pose = 'dance': no such pose for robot_arm (it has: rest, pick)"),
    "pose_not_a_string.json": ("robot_arm", "nod", K2 + "pose = 3: is a JSON number, not a pose name"),
    "times_not_increasing.json": (
        "robot_arm",
        "nod",
        NOD + "keyframe 3: time = '1': times must increase (keyframe 2 is at 1.5 s)",
    ),
    "times_equal.json": ("robot_arm", "nod", NOD + "keyframe 3: time = '1': times must increase"),
    "time_negative.json": ("robot_arm", "nod", K2 + "time = '-1': times must increase (keyframe 1 is at 0 s)"),
    "first_time_not_zero.json": ("robot_arm", "nod", NOD + "keyframe 1: time = '0.5': the first keyframe is at time 0"),
    "one_keyframe.json": ("robot_arm", "nod", NOD + "has 1 keyframe; an animation needs at least 2"),
    "no_keyframes.json": ("robot_arm", "nod", NOD + "has 0 keyframes; an animation needs at least 2"),
    "keyframes_object.json": ("robot_arm", "nod", NOD + '"keyframes" is a JSON object, not an array'),
    "keyframes_missing.json": ("robot_arm", "nod", NOD + 'has no "keyframes"'),
    "keyframe_is_a_string.json": ("robot_arm", "nod", K2 + "is a JSON string, not an object"),
    "bad_easing.json": ("robot_arm", "nod", K2 + "easing = 'bounce': is not an easing (easings: linear, smooth)"),
    "easing_number.json": ("robot_arm", "nod", K2 + "easing = 1: is not an easing"),
    "easing_missing.json": ("robot_arm", "nod", K2 + 'has no "easing"'),
    "time_missing.json": ("robot_arm", "nod", K2 + 'has no "time"'),
    "time_with_units.json": ("robot_arm", "nod", K2 + "time = '1s': is not a number"),
    "time_nan_string.json": ("robot_arm", "nod", K2 + "time = 'NaN': is not a number"),
    "time_nan_literal.json": ("robot_arm", "nod", K2 + "time = NaN: is a bare NaN"),
    "time_boolean.json": ("robot_arm", "nod", K2 + "time = true: is a JSON boolean, not a number"),
    "time_too_long.json": ("robot_arm", "nod", NOD + "keyframe 3: time = '1e6': is past 600 s"),
    "unknown_keyframe_key.json": ("robot_arm", "nod", K2 + "speed = '2': unknown key in a keyframe"),
    "duplicate_keyframe_key.json": ("robot_arm", "nod", K2 + "pose = 'rest': the key appears twice in the keyframe"),
    "unknown_animation_key.json": ("robot_arm", "nod", NOD + "loop = 'true': unknown key in an animation"),
    "duplicate_animation.json": ("robot_arm", "nod", NOD + 'appears twice in "animations"'),
    "animations_array.json": ("robot_arm", "nod", '"animations" is a JSON array, not an object of animations'),
    "animation_is_a_string.json": ("robot_arm", "nod", NOD + 'is a JSON string, not an object with "keyframes"'),
    "animation_name_with_space.json": (
        "robot_arm",
        "my nod",
        "animation 'my nod': an animation name may hold only letters, digits and _",
    ),
    "unknown_animation.json": (
        "robot_arm",
        "moonwalk",
        "animation 'moonwalk': no such animation for robot_arm (it has: nod)",
    ),
    "pose_out_of_range.json": (
        "robot_arm",
        "nod",
        K2 + "set 'pick': psi = '500': is outside the range of psi, [-150, 150]",
    ),
    "another_models_animation.json": (
        "robot_arm",
        "nod",
        NOD + "keyframe 1: set 'parked': distance = '0': unknown parameter for robot_arm",
    ),
    "keyframe_without_pose.json": ("robot_arm", "nod", K2 + 'has no "pose" (or "reach", a target)'),
    "reach_unknown_key.json": ("robot_arm", "nod", K2 + "reach.speed = '2': unknown key in a target"),
    "reach_to_two_numbers.json": ("robot_arm", "nod", K2 + "reach.to = [150, 0]: is not an array of three numbers"),
    "reach_to_text.json": ("robot_arm", "nod", K2 + 'reach.to = [150, "abc", 60]: a coordinate is not a number'),
    "reach_no_node.json": ("robot_arm", "nod", K2 + 'reach = {"to": [150, 0, 60]}: has no "node"'),
    "reach_level_yes.json": ("robot_arm", "nod", K2 + "reach.level = 'yes': is not true or false"),
    "reach_facing_zero.json": ("robot_arm", "nod", K2 + "reach.facing = [0.0, 0.0, 0.0]: is the zero vector"),
    "reach_unknown_node.json": ("robot_arm", "nod", K2 + "no node 'hand' in base's tree"),
    "reach_out_of_reach.json": (
        "robot_arm",
        "nod",
        K2 + "robot_arm: gripper to (500, 0, 60): out of reach; the nearest reachable point is (223.464, 0, 57.809), "
        "276.545 mm away",
    ),
    "reach_cannot_hold.json": (
        "robot_arm",
        "nod",
        K2 + "robot_arm: gripper to (150, 0, 60): the chain cannot hold it level there",
    ),
    "reach_line_leaves.json": (
        "robot_arm",
        "nod",
        NOD + "keyframe 3: the line from gripper@(150, 14.5, 60) to gripper@(-150, 14.5, 60) leaves the reach at",
    ),
    "reach_line_holds_another.json": ("robot_arm", "nod", NOD + "keyframe 3: continues the line of gripper"),
    "reach_line_with_pose.json": (
        "robot_arm",
        "nod",
        NOD
        + 'keyframe 3: continues the line of gripper from keyframe 2: its pose is where the line ends, so it takes no "pose"',
    ),
    "traffic_count_changes.json": (
        "traffic",
        "nod",
        K2 + "pose 'few' has count = 3, keyframe 1's 10: the scene's "
        "layout (count, spacing) cannot change during an animation",
    ),
}


def test_every_corpus_file_has_an_expectation():
    assert sorted(p.name for p in CORPUS.iterdir()) == sorted(EXPECTED)


SUBPROCESS_CASES = ["unknown_pose.json", "times_not_increasing.json", "bad_easing.json", "time_nan_literal.json"]
"""Run as a user runs them (a fresh ``python -m armature``); the rest in this
process (``cli.main``, the same code, about 0.4 s cheaper each)."""


def refused(capsys, model, anim, path, *extra):
    code = cli_main("animate", model, anim, "--poses", str(path), *extra)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("name", sorted(EXPECTED))
@pytest.mark.parametrize("output", ["glb", "scad"])
def test_animate_refuses(name, output, exports_dir, capsys):
    model, anim, message = EXPECTED[name]
    path = CORPUS / name
    before = snapshot(exports_dir)
    extra = ["--out", str(exports_dir)] + (["--scad", str(exports_dir / "a.scad")] if output == "scad" else [])
    code, out, err = refused(capsys, model, anim, path, *extra)
    assert code == 2
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"armature: error: {path}: "), lines[0]
    assert message in lines[0], lines[0]
    assert snapshot(exports_dir) == before


@pytest.mark.parametrize("name", SUBPROCESS_CASES)
def test_the_command_refuses(name, exports_dir):
    model, anim, message = EXPECTED[name]
    path = CORPUS / name
    before = snapshot(exports_dir)
    proc = run_cli("animate", model, anim, "--poses", str(path), "--out", str(exports_dir))
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.splitlines() == [proc.stderr.strip()] and message in proc.stderr
    assert proc.stderr.startswith(f"armature: error: {path}: ")
    assert snapshot(exports_dir) == before


@pytest.mark.parametrize(
    "name",
    [
        "unknown_pose.json",
        "times_not_increasing.json",
        "bad_easing.json",
        "reach_out_of_reach.json",
        "reach_line_leaves.json",
    ],
)
def test_animations_refuses(name, capsys):
    model, _, message = EXPECTED[name]
    code = cli_main("animations", model, "--poses", str(CORPUS / name), "--json")
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert len(err.splitlines()) == 1 and message in err
