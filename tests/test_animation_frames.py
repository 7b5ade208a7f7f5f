"""armature.comparison.animation_frames: an animation's frames from both implementations,
compared like poses (OpenSCAD against build123d, the real programs)."""

import json
import math
import os

import pytest

from armature import models
from armature.comparison import animation_frames
from armature.hierarchy import animation, poses

from conftest import animated_models, first_animation, format_models, run_cli, suite_animation

MATRIX_TOLERANCE = 2e-3  # the .csg's 6 significant digits
MESH_MODELS = ("robot_arm",) if os.environ.get("ARMATURE_ANIMATION_FRAMES") != "all" else animated_models()
"""Meshes of the first, middle and last frame: the robot arm's by default;
ARMATURE_ANIMATION_FRAMES=all compares every model's three (16.6 s for the
crowd's, cold). Every other model's middle frame is compared always
(:func:`test_every_animations_middle_frame_meshes_agree`): its first and last
frames are keyframe poses, which the per-pose comparison holds already
(:func:`test_the_first_and_last_frames_are_keyframe_poses`), so the suite
stays under five minutes and still compares a sampled frame of every
animation."""


def shifted(anim: animation.Animation, index: int, factor: float) -> animation.Animation:
    """The animation with keyframe ``index``'s time multiplied by ``factor``."""
    k = anim.keyframes[index]
    frames = (
        *anim.keyframes[:index],
        animation.Keyframe(k.pose, k.time * factor, k.easing),
        *anim.keyframes[index + 1 :],
    )
    return animation.Animation(anim.model, anim.name, frames, anim.poses, anim.path)


@pytest.mark.parametrize("model", animated_models())
def test_every_frames_world_matrices_are_openscads(model):
    anim = suite_animation(model, first_animation(model))
    fps = max(2, math.ceil(6 / anim.duration))  # 2 fps, or more for a short animation: at least 7 frames
    errors = animation_frames.matrix_errors(anim, fps)
    assert len(errors) == len(animation_frames.frames(anim, fps)) >= 7
    assert max(errors) <= MATRIX_TOLERANCE, errors


def test_a_keyframe_shifted_on_the_openscad_side_moves_its_matrices():
    anim = animation.resolve("robot_arm", "pick_and_place")
    errors = animation_frames.matrix_errors(anim, 2, shifted(anim, 2, 1.1))
    assert max(errors) > 1.0 and errors[0] <= MATRIX_TOLERANCE and errors[-1] <= MATRIX_TOLERANCE


@pytest.mark.parametrize("model", MESH_MODELS)
def test_the_first_middle_and_last_frames_meshes_agree(model, record):
    anim = suite_animation(model, first_animation(model))
    reports = [record(r) for r in animation_frames.compare_frames(anim, 24)]
    assert [r.pose for r in reports] == [f.name for f in animation_frames.chosen(animation_frames.frames(anim, 24))]
    for r in reports:
        assert r.ok, r.table()


@pytest.mark.parametrize("model", format_models([m for m in animated_models() if m not in MESH_MODELS]))
def test_every_animations_middle_frame_meshes_agree(model, record):
    """The middle frame of every model's animation: a pose between keyframes,
    in no pose file, compared as poses are."""
    anim = suite_animation(model, first_animation(model))
    every = animation_frames.frames(anim, 24)
    (report,) = animation_frames.compare_frames(anim, 24, which=[len(every) // 2])
    record(report)
    assert report.ok, report.table()


@pytest.mark.parametrize("model", animated_models())
def test_the_first_and_last_frames_are_keyframe_poses(model):
    """Every shipped animation starts and ends on a keyframe's pose, a pose of
    the model's file that test_compare's per-pose comparison holds."""
    from armature.kinematics import animations

    for name in animation.available(model):
        anim = animations.resolve(model, name)
        every = animation_frames.frames(anim, 24)
        for frame, key in ((every[0], anim.keyframes[0]), (every[-1], anim.keyframes[-1])):
            assert key.pose in poses.available(model)
            expected = poses.resolve(model, key.pose)
            assert {k: pytest.approx(v, abs=1e-9) for k, v in expected.items()} == dict(frame.pose), (name, key.pose)


def test_the_middle_frame_fails_when_openscad_eases_otherwise():
    """One keyframe's time shifted by 10 % on the OpenSCAD side only."""
    anim = animation.resolve("robot_arm", "pick_and_place")
    middle = len(animation_frames.frames(anim, 24)) // 2
    (report,) = animation_frames.compare_frames(anim, 24, shifted(anim, 2, 1.1), which=[middle])
    assert not report.ok
    assert "whole" in report.failed and "lower_arm" in report.failed, report.table()


def test_animate_frames_writes_every_frame_from_both_sides(tmp_path):
    doc = json.loads((models.scad("robot_arm").parents[1] / "poses" / "robot_arm.json").read_text())
    doc["animations"] = {
        "dip": {
            "keyframes": [
                {"pose": "rest", "time": "0", "easing": "smooth"},
                {"pose": "pick", "time": "1", "easing": "smooth"},
            ]
        }
    }
    pose_file = tmp_path / "robot_arm.json"
    pose_file.write_text(json.dumps(doc))
    out = tmp_path / "out"
    proc = run_cli(
        "animate", "robot_arm", "dip", "--poses", str(pose_file), "--fps", "1", "--frames", "--out", str(out)
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr
    assert sorted(p.name for p in out.iterdir()) == sorted(
        ["robot_arm-dip.glb"]
        + [
            f"robot_arm-dip_f{i:04d}-{side}.{ext}"
            for i in (0, 1)
            for side in ("openscad", "build123d")
            for ext in ("stl", "3mf")
        ]
    )
    assert "world matrices of 2 frames" in proc.stdout and " ok" in proc.stdout
    assert [p for p in out.iterdir() if p.name.startswith(".")] == []  # no temporary left
    assert proc.stdout.count("whole (parts):") == 2
