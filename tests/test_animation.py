"""armature.hierarchy.animation: keyframes read strictly, the pose at any time, in joint space."""

import itertools
import json
import random
from pathlib import Path

import numpy as np
import pytest

from armature import models
from armature.hierarchy import animation, joints, poses
from armature.hierarchy.animation import Animation, Keyframe, blend, ease, sample_times

from conftest import SEED, run_cli


@pytest.mark.parametrize("model", models.names())
def test_at_each_keyframe_the_pose_is_the_keyframes(model):
    """A pose keyframe's pose is its named pose; a target keyframe's puts its node's point on the target
    (the animation as every reader takes it, solved: armature.kinematics.animations)."""
    from armature.hierarchy.tree import world_matrices_recursive
    from armature.kinematics import animations, chain

    for anim in animations.resolve_all(model).values():
        for i, k in enumerate(anim.keyframes):
            assert anim.pose_at(k.time) == anim.keyframe_pose(i), (anim.name, k)
            if k.reach is None:
                assert anim.keyframe_pose(i) == poses.resolve(model, k.pose), (anim.name, k)
                continue
            world = world_matrices_recursive(models.get(model).build(anim.keyframe_pose(i)))[k.reach.node]
            point = k.reach.point or chain.tip(model, k.reach.node) or (0, 0, 0)
            reached = world[:3, :3] @ np.array(point) + world[:3, 3]
            assert np.linalg.norm(reached - np.array(k.reach.to)) < 0.01, (anim.name, k)


def test_easings():
    assert ease("linear", 0.25) == 0.25
    assert ease("smooth", 0.0) == 0.0 and ease("smooth", 1.0) == 1.0 and ease("smooth", 0.5) == 0.5
    # smooth in and out: the rate is zero at both ends, 1.5 in the middle
    h = 1e-6
    assert ease("smooth", h) / h < 1e-5 and (1 - ease("smooth", 1 - h)) / h < 1e-5
    assert (ease("smooth", 0.5 + h) - ease("smooth", 0.5 - h)) / (2 * h) == pytest.approx(1.5)
    with pytest.raises(ValueError, match="unknown easing 'bounce'"):
        ease("bounce", 0.5)


def test_a_segment_is_eased_as_its_first_keyframe_says():
    anim = Animation(
        "robot_arm",
        "t",
        (Keyframe("a", 0, "smooth"), Keyframe("b", 2, "linear"), Keyframe("c", 3, "linear")),
        {"a": {"theta": 0.0}, "b": {"theta": 100.0}, "c": {"theta": 0.0}},
        Path("t.json"),
    )
    assert anim.pose_at(0.5)["theta"] == pytest.approx(100 * ease("smooth", 0.25))
    assert anim.pose_at(1.0)["theta"] == pytest.approx(50)
    assert anim.pose_at(2.5)["theta"] == pytest.approx(50)  # linear from b to c
    assert anim.pose_at(-1)["theta"] == 0 and anim.pose_at(9)["theta"] == 0
    with pytest.raises(ValueError, match="not a finite number"):
        anim.pose_at(float("nan"))


def test_a_joint_between_two_in_range_values_stays_in_range():
    """Random keyframes over the humanoid's joints, their ends often exactly at a
    slider's ends, sampled at random times: every value lies between its
    segment's two keyframe values, hence within the joint's range."""
    rng = random.Random(SEED)
    params = joints.parameters("humanoid")
    for trial in range(40):
        count = rng.randint(2, 6)
        times = [0.0, *sorted(rng.uniform(0.01, 10) for _ in range(count - 1))]
        if len(set(times)) < count:
            continue
        sets = {}
        for i in range(count):
            sets[f"k{i}"] = {p.name: rng.choice([p.slider[0], p.slider[1], rng.uniform(*p.slider[:2])]) for p in params}
        frames = tuple(Keyframe(f"k{i}", t, rng.choice(animation.EASINGS)) for i, t in enumerate(times))
        anim = Animation("humanoid", "random", frames, sets, Path("random.json"))
        for t in [rng.uniform(-1, 11) for _ in range(200)] + times:
            pose = anim.pose_at(t)
            i = min(max(int(np.searchsorted(times, t, side="right")) - 1, 0), count - 2)
            a, b = sets[f"k{i}"], sets[f"k{i + 1}"]
            for p in params:
                v = pose[p.name]
                p.check(v)  # within the slider
                if 0 <= t <= times[-1]:
                    assert min(a[p.name], b[p.name]) <= v <= max(a[p.name], b[p.name]), (SEED, trial, t, p.name)


def test_blend_never_leaves_its_ends():
    rng = random.Random(SEED)
    for _ in range(10000):
        a, b, e = rng.uniform(-180, 180), rng.uniform(-180, 180), rng.random()
        assert min(a, b) <= blend(a, b, e) <= max(a, b)
    assert blend(0.1, 0.3, 1.0) == 0.3 and blend(0.1, 0.3, 0.0) == 0.1


def test_sample_times():
    t = sample_times(2.0, 24)
    assert len(t) == 49 and t[0] == 0 and t[-1] == 2.0
    np.testing.assert_allclose(np.diff(t), 1 / 24)
    t = sample_times(4.6, 24)
    assert t[-1] == 4.6 and np.all(np.diff(t) > 0) and len(t) == 112
    with pytest.raises(ValueError, match="positive"):
        sample_times(2, 0)


def _series(model, name, n=97):
    anim = animation.resolve(model, name)
    return anim, [anim.pose_at(t) for t in np.linspace(0, anim.duration, n)]


def test_the_robot_arm_picks_something_up_and_puts_it_down():
    from armature.hierarchy.tree import world_matrices_recursive

    anim = animation.resolve("robot_arm", "pick_and_place")
    build = models.get("robot_arm").build

    def tip(pose):
        return (world_matrices_recursive(build(pose))["gripper"] @ [38, 0, 0, 1])[:3]

    at = {k.pose: tip(anim.pose_at(k.time)) for k in anim.keyframes}
    assert at["pick"][2] < 15 and at["place"][2] < 15  # down to the table, twice
    assert at["lift"][2] > 60  # lifted in between
    assert np.linalg.norm(at["pick"][:2] - at["place"][:2]) > 100  # put down somewhere else


def test_the_car_drives_off_and_turns():
    _anim, series = _series("car", "drive_off")
    distance = [p["distance"] for p in series]
    assert all(b > a for a, b in itertools.pairwise(distance))  # always forward
    assert series[0]["steer"] == 0 and series[-1]["steer"] > 10 and series[-1]["heading"] > 10


def test_the_humanoid_waves_hello():
    _anim, series = _series("humanoid", "wave_hello", 361)
    raise_ = [p["right_shoulder_raise"] for p in series]
    elbow = np.array([p["right_elbow"] for p in series])
    assert raise_[0] == 0 and max(raise_) >= 80 and raise_[-1] == 0  # the arm goes up and down again
    turns = np.sum(np.diff(np.sign(np.diff(elbow[np.abs(np.diff(elbow, prepend=elbow[0])) > 1e-9]))) != 0)
    assert turns >= 4, turns  # the forearm swings to and fro


def test_the_traffic_moves_off():
    _anim, series = _series("traffic", "move_off")
    assert series[0]["distance"] == 0 and series[-1]["distance"] > 300
    assert {p["count"] for p in series} == {10}


def test_the_cli_lists_animations_as_json():
    proc = run_cli("animations", "robot_arm", "--json")
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert [a["name"] for a in data] == ["pick_and_place", "draw_square"]
    assert data[0]["keyframes"][0] == {"pose": "rest", "time": 0.0, "easing": "smooth"}
    assert all(set(k) == {"pose", "time", "easing"} for k in data[0]["keyframes"])
    square = data[1]["keyframes"]
    assert square[1]["reach"] == {"node": "gripper", "to": [150.0, -30.0, 60.0]}
    assert set(square[1]) == {"time", "easing", "reach", "values"}  # a target, and the values solved for it
    assert set(square[1]["values"]) == {"theta", "phi", "psi"}
    text = run_cli("animations", "robot_arm").stdout
    assert text.startswith("pick_and_place") and "pick@1s smooth" in text
    assert "gripper@(150, -30, 60)@1s smooth" in text and "keyframe 2: theta=" in text


@pytest.mark.parametrize("model", [m for m in models.names() if animation.available(m)])
def test_the_rate_is_the_exact_derivative_of_the_pose(model):
    """``rate_at`` (velocity, acceleration) against central differences of ``pose_at`` and of itself, inside
    every segment of every animation (solved, as every reader takes it), easing included; still before 0 and
    from the end on. A segment the solver poses is held to 1e-3 of its rate, and to 0.01 (velocity) or 0.1
    (acceleration) per second: its poses are solved and rounded to 1e-6, so its differences are taken
    1e-3 s apart."""
    from armature.kinematics import animations

    for anim in animations.resolve_all(model).values():
        times = [k.time for k in anim.keyframes]
        for i, (start, end) in enumerate(itertools.pairwise(times)):
            solved = i in anim.between
            h, rel = (1e-3, 1e-3) if solved else (1e-6, 1e-5)
            for t in np.linspace(start, end, 7)[1:-1]:
                for order, f in ((1, anim.pose_at), (2, anim.rate_at)):
                    rate = anim.rate_at(float(t), order)
                    # a solved segment's acceleration is a second difference of poses rounded to 1e-6, RATE_STEP
                    # apart in the line's fraction: 4e-6 / RATE_STEP**2 = 0.04 per unit fraction squared
                    tol = (1e-2 if order == 1 else 0.1) if solved else 1e-4
                    for name in anim.parameters:
                        diff = (f(t + h)[name] - f(t - h)[name]) / (2 * h)
                        assert rate[name] == pytest.approx(diff, rel=rel, abs=tol), (anim.name, t, order, name)
        assert set(anim.rate_at(-1.0).values()) == set(anim.rate_at(anim.duration, 2).values()) == {0.0}
