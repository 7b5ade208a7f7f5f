"""The humanoid: the lecture's tree, anatomical ranges, poses that look like
their names (checked on the world matrices), and faults the comparison finds."""

import numpy as np
import pytest

from armature.comparison import compare
from armature.hierarchy import frames, joints, poses
from armature.hierarchy.tree import Node, posed_parts, world_matrices_recursive
from armature.meshes.mesh import tessellate
from armature.models import humanoid


def _worlds(pose_name):
    return world_matrices_recursive(humanoid.build(poses.resolve("humanoid", pose_name)))


def _point(worlds, node, local):
    return (worlds[node] @ np.array([*local, 1.0]))[:3]


def _hand(worlds, side):
    return _point(worlds, f"{side}_lower_arm", (0, 0, -(humanoid.LOWER_ARM_LENGTH + humanoid.HAND_CENTER)))


def _shoulder(worlds, side):
    return _point(worlds, f"{side}_upper_arm", (0, 0, 0))


def test_the_tree_is_the_lectures():
    root = humanoid.build(poses.resolve("humanoid", "stand"))
    assert root.name == "torso"
    assert [c.name for c in root.children] == [
        "head",
        "left_upper_arm",
        "right_upper_arm",
        "left_upper_leg",
        "right_upper_leg",
    ]
    for limb in ("arm", "leg"):
        for side in ("left", "right"):
            (lower,) = root.find(f"{side}_upper_{limb}").children
            assert lower.name == f"{side}_lower_{limb}" and not lower.children


def test_at_least_the_lectures_eleven_angles_and_anatomical_ranges():
    params = {j.name: j for j in joints.joints("humanoid")}
    assert len(params) >= 11
    for side in ("left", "right"):
        assert params[f"{side}_knee"].slider[0] == 0, "a knee does not bend forward"
        assert params[f"{side}_elbow"].slider[0] == 0, "an elbow does not bend backwards"
        assert params[f"{side}_shoulder_raise"].slider[1] > 90, "the arm rises above the shoulder"


def test_standing_it_is_180_mm_tall_on_the_ground():
    parts = posed_parts(humanoid.build(poses.resolve("humanoid", "stand")))
    bounds = np.array([tessellate(s).bounds for s in parts.values()])
    assert bounds[:, 0, 2].min() == pytest.approx(0, abs=0.05)
    assert bounds[:, 1, 2].max() == pytest.approx(180, abs=2)


def test_wave_raises_the_right_hand_above_the_shoulder_and_out_to_the_side():
    w = _worlds("wave")
    hand, shoulder = _hand(w, "right"), _shoulder(w, "right")
    assert hand[2] > shoulder[2] + humanoid.UPPER_ARM_LENGTH * 0.5  # well above the shoulder
    assert hand[1] < shoulder[1]  # out to the right (-Y)
    assert _hand(w, "left")[2] < _shoulder(w, "left")[2]  # the other arm hangs


def test_walk_swings_arms_opposite_to_the_legs():
    pose = poses.resolve("humanoid", "walk")
    assert np.sign(pose["left_hip"]) == -np.sign(pose["right_hip"]) != 0
    assert np.sign(pose["left_shoulder"]) == -np.sign(pose["left_hip"])
    assert np.sign(pose["right_shoulder"]) == -np.sign(pose["right_hip"])
    w = _worlds("walk")

    def knee(side):
        return _point(w, f"{side}_lower_leg", (0, 0, 0))

    front, back = sorted(("left", "right"), key=lambda s: -knee(s)[0])
    assert knee(front)[0] - knee(back)[0] > 10  # mid-stride


def test_sit_has_level_thighs_and_hanging_shins():
    w = _worlds("sit")
    for side in ("left", "right"):
        thigh = w[f"{side}_upper_leg"][:3, 2]
        shin = w[f"{side}_lower_leg"][:3, 2]
        assert abs(thigh[2]) < 0.2 and abs(shin[2]) > 0.9


def test_a_one_degree_left_elbow_on_one_side_is_found():
    pose = poses.resolve("humanoid", "walk")
    report = compare.compare("humanoid", "walk", python_pose={"left_elbow": pose["left_elbow"] + 1}, whole=None)
    assert report.failed == ["left_lower_arm"], report.table()


def test_the_head_turned_about_the_wrong_axis_is_found(monkeypatch):
    def head(nod, turn, *children, prefix=""):
        loc = frames.translate((0, 0, humanoid.NECK_HEIGHT)) * frames.rotate((turn, 0, 0)) * frames.rotate((0, nod, 0))
        return Node(f"{prefix}head", loc, humanoid._head_shape(), list(children), "bisque", "head")

    monkeypatch.setattr(humanoid, "head", head)
    report = compare.compare("humanoid", "wave", whole=None)
    assert report.failed == ["head"], report.table()
