"""armature.kinematics: poses by target, each solution checked by an implementation nobody here wrote.

Targets made by the tree's forward kinematics of random poses inside the
sliders (so each is reachable) are solved from the model's first pose, and
Pinocchio's forward kinematics of the kit's URDF at the solved pose puts the
point on the target; targets beyond any chain's reach are refused with the
nearest point found; ``level`` holds the tray's Z axis vertical; the robot
arm's square is drawn on the square at every frame and the tray carried
level on its line.
"""

import dataclasses
import json
import math
import random
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from armature import models
from armature.hierarchy import joints, poses
from armature.hierarchy.targets import TargetError
from armature.hierarchy.tree import world_matrices_recursive
from armature.kinematics import animations, chain, solver

from conftest import SEED, cli_main, run_cli

TIPPED = [(m, node) for m in ("robot_arm", "humanoid") for node in models.get(m).tips]
"""The robot arm's gripper and each of the humanoid's limbs: the nodes their modules name a tip of."""
TARGETS = 50
REACHED_MM = 0.01
ON_PATH_MM = 0.05
LEVEL_DEGREES = 0.1


def first_pose(model: str) -> poses.Pose:
    return poses.resolve(model, poses.available(model)[0])


def point_of(model: str, pose: poses.Pose, node: str, point) -> np.ndarray:
    """(3,) float: ``point`` of ``node`` in the world, by the kit's tree."""
    world = world_matrices_recursive(models.get(model).build(pose))[node]
    return world[:3, :3] @ np.asarray(point, dtype=float) + world[:3, 3]


def random_targets(model: str, node: str, count: int, rng: random.Random) -> list[np.ndarray]:
    """Where the node's tip is in ``count`` random poses of its chain's joints, each inside its slider."""
    start = first_pose(model)
    ch = chain.of(model, node, start)
    sliders = {p.name: p for p in joints.joints(model)}
    out = []
    for _ in range(count):
        pose = dict(start)
        pose.update({n: rng.uniform(*sliders[n].slider[:2]) for n in ch.names})
        out.append(point_of(model, pose, node, chain.tip(model, node)))
    return out


def pinocchio_point(pm, model: str, pose: poses.Pose, node: str, point) -> np.ndarray:
    """(3,) float mm: ``point`` of ``node`` by Pinocchio's forward kinematics of the URDF at ``pose``."""
    import pinocchio

    data = pm.createData()
    q = pinocchio.neutral(pm)
    for n in models.get(model).build(pose).walk():
        for j in n.joints:
            joint = pm.joints[pm.getJointId(j.name)]
            value = j.value / 1000 if j.kind == "prismatic" else math.radians(j.value)
            if joint.nq == 2:  # a continuous joint: (cos, sin)
                q[joint.idx_q : joint.idx_q + 2] = math.cos(value), math.sin(value)
            else:
                q[joint.idx_q] = value
    pinocchio.forwardKinematics(pm, data, q)
    pinocchio.updateFramePlacements(pm, data)
    return 1000 * data.oMf[pm.getFrameId(node)].act(np.asarray(point, dtype=float) / 1000)


@pytest.fixture(scope="module")
def pinocchio_models(urdfs):
    import pinocchio

    return {m: pinocchio.buildModelFromUrdf(str(urdfs(m))) for m in ("robot_arm", "humanoid")}


@pytest.mark.parametrize("model, node", TIPPED)
def test_random_reachable_targets_are_reached_inside_the_sliders_as_pinocchio_sees(pinocchio_models, model, node):
    rng = random.Random(f"{SEED}-{model}-{node}")
    start = first_pose(model)
    sliders = {p.name: p for p in joints.joints(model)}
    tip = chain.tip(model, node)
    for i, target in enumerate(random_targets(model, node, TARGETS, rng)):
        where = f"{model} {node} target {i} {target.round(3).tolist()} (ARMATURE_SEED={SEED})"
        try:
            solution = solver.solve(model, node, target, start)
        except solver.Unreachable as exc:
            pytest.fail(f"{where}: {exc}")
        for name, p in sliders.items():
            lo, hi, _ = p.slider
            assert lo <= solution.pose[name] <= hi, f"{where}: {name} = {solution.pose[name]}"
        assert set(solution.changed) <= set(chain.of(model, node, start).names), where
        theirs = pinocchio_point(pinocchio_models[model], model, solution.pose, node, tip)
        assert np.linalg.norm(theirs - target) <= REACHED_MM, f"{where}: Pinocchio puts it at {theirs}"
        assert solution.residual <= REACHED_MM, where


NEAR_THE_HIPS_LIMITS = [
    ("left_lower_leg", (-71.597, -56.78, 108.977)),
    ("left_lower_leg", (-67.911, -61.955, 129.775)),
    ("left_lower_leg", (-26.428, 2.595, 110.666)),
    ("left_lower_leg", (-75.014, -54.41, 110.344)),
    ("left_lower_leg", (-65.953, -63.759, 120.806)),
    ("right_lower_leg", (-4.296, 36.479, 105.652)),
    ("right_lower_leg", (-4.086, 32.452, 103.216)),
    ("right_lower_leg", (3.724, 28.359, 109.781)),
]
"""Reachable targets (the foot's tip in random poses inside the sliders) that 16 starts did not reach: one of
them failed make test's random targets once; 20,000 such targets drawn afterwards gave these eight."""


def test_the_targets_near_the_hips_limits_that_16_starts_missed_are_reached():
    for node, target in NEAR_THE_HIPS_LIMITS:
        solution = solver.solve("humanoid", node, target, first_pose("humanoid"))
        assert solution.residual <= REACHED_MM, (node, target)


def test_pinocchios_check_fails_on_a_wrong_pose(pinocchio_models):
    """The check can fail: a solved pose with one joint 0.01 degree off is 0.02 mm off the target."""
    target = random_targets("robot_arm", "gripper", 1, random.Random(SEED))[0]
    solution = solver.solve("robot_arm", "gripper", target, first_pose("robot_arm"))
    wrong = {**solution.pose, "phi": solution.pose["phi"] + 0.01}
    theirs = pinocchio_point(
        pinocchio_models["robot_arm"], "robot_arm", wrong, "gripper", models.get("robot_arm").tips["gripper"]
    )
    assert np.linalg.norm(theirs - target) > REACHED_MM


def reach_bound(ch: chain.Chain, point) -> tuple[np.ndarray, float]:
    """(the first joint's origin, a distance from it no pose of the chain's turns can pass): the lengths of
    the fixed offsets after the first joint and of the point, added up (a turn keeps lengths)."""
    assert not any(link.prismatic for link in ch.links)
    lengths = [float(np.linalg.norm(link.offset)) for link in ch.links]
    return np.array(ch.offset), sum(lengths) + float(np.linalg.norm(point))


@pytest.mark.parametrize("model, node", TIPPED)
def test_targets_beyond_reach_are_refused_with_the_nearest_point(model, node):
    rng = random.Random(f"{SEED}-beyond-{model}-{node}")
    start = first_pose(model)
    ch = chain.of(model, node, start)
    tip = chain.tip(model, node)
    origin, bound = reach_bound(ch, tip)
    for _ in range(2):
        direction = np.array([rng.gauss(0, 1) for _ in range(3)])
        target = origin + direction / np.linalg.norm(direction) * (bound + rng.uniform(20, 200))
        with pytest.raises(solver.Unreachable) as refused:
            solver.solve(model, node, target, start)
        exc = refused.value
        assert len(str(exc).splitlines()) == 1 and f"{exc.distance:.3f} mm away" in str(exc), str(exc)
        assert exc.distance >= np.linalg.norm(target - origin) - bound - 1e-6, str(exc)
        nearest = point_of(model, exc.pose, node, tip)  # the nearest point is reached by the pose given with it
        assert np.linalg.norm(nearest - np.array(exc.nearest)) < 1e-6
        assert exc.distance == pytest.approx(float(np.linalg.norm(nearest - target)), abs=1e-6)
        assert solver.solve(model, node, exc.nearest, start).residual <= REACHED_MM


def test_level_holds_the_trays_z_axis_vertical_and_the_comparison_passes():
    """``armature reach tray tray 60 -40 180 --level``: the tray's Z axis within 0.1 degree of vertical,
    its origin on the target, and OpenSCAD's parts and placements equal build123d's at the pose."""
    from armature.comparison import compare

    solution = solver.solve("tray", "tray", (60, -40, 180), first_pose("tray"), solver.Options(level=True))
    world = world_matrices_recursive(models.get("tray").build(solution.pose))["tray"]
    tilt = math.degrees(math.acos(min(1.0, world[2, 2])))
    assert tilt <= LEVEL_DEGREES and np.linalg.norm(world[:3, 3] - (60, -40, 180)) <= REACHED_MM, solution
    free = solver.solve("tray", "tray", (60, -40, 180), first_pose("tray"))  # the check can fail: without level
    free_world = world_matrices_recursive(models.get("tray").build(free.pose))["tray"]
    assert math.degrees(math.acos(min(1.0, free_world[2, 2]))) > LEVEL_DEGREES
    report = compare.compare_pose("tray", solution.pose, "reach_level", whole=None)
    assert report.ok, report.table()


def test_a_node_that_cannot_hold_its_axis_is_refused():
    """Three joints cannot put the gripper's tips on a point and point it straight down there."""
    with pytest.raises(solver.CannotHold, match=r"cannot hold it facing \(0, 0, -1\) there"):
        solver.solve("robot_arm", "gripper", (150, 0, 60), first_pose("robot_arm"), solver.Options(facing=(0, 0, -1)))


def test_the_refusals_are_one_line():
    start = first_pose("robot_arm")
    with pytest.raises(chain.UnknownNode, match="no node 'hand' in base's tree"):
        solver.solve("robot_arm", "hand", (0, 0, 100), start)
    with pytest.raises(chain.UnknownJoint, match="--keep 'elbow' is not a joint"):
        solver.solve("robot_arm", "gripper", (0, 0, 100), start, solver.Options(keep=("elbow",)))
    with pytest.raises(TargetError, match="is not three finite numbers"):
        solver.solve("robot_arm", "gripper", (0, float("nan"), 100), start)
    with pytest.raises(TargetError, match="is not three numbers"):
        solver.solve("robot_arm", "gripper", ("x", 0, 100), start)  # type: ignore[arg-type]  # not numbers, on purpose
    with pytest.raises(chain.NoJoint, match="no joint moves 'gripper'"):
        solver.solve("robot_arm", "gripper", (0, 0, 100), start, solver.Options(keep=("theta", "phi", "psi")))
    unmoved = [
        (m, n.name)
        for m in models.names()
        if not joints.is_scene(m)
        for n in models.get(m).build(first_pose(m)).walk()
        if not any(
            f.parameter in {p.name for p in joints.joints(m)}
            for x in chain.path_to(models.get(m).build(first_pose(m)), n.name)
            for f in x.joints
        )
    ]
    assert unmoved, "no node of any model without a joint above it"
    model, node = unmoved[0]
    with pytest.raises(chain.NoJoint, match=f"no joint moves {node!r}"):
        solver.solve(model, node, (0, 0, 0), first_pose(model))


def test_kept_joints_stay_and_only_the_chain_moves():
    start = first_pose("humanoid")
    target = point_of(
        "humanoid",
        {**start, "left_shoulder": -60, "left_elbow": 40},
        "left_lower_arm",
        models.get("humanoid").tips["left_lower_arm"],
    )
    solution = solver.solve("humanoid", "left_lower_arm", target, start, solver.Options(keep=("torso_turn",)))
    assert solution.pose["torso_turn"] == start["torso_turn"]
    assert set(solution.changed) <= {"left_shoulder", "left_shoulder_raise", "left_elbow"}
    assert {k: v for k, v in solution.pose.items() if k not in solution.changed} == {
        k: v for k, v in start.items() if k not in solution.changed
    }


@pytest.mark.parametrize("model, node", [*TIPPED, ("tray", "tray")])
def test_the_chains_jacobian_is_its_derivative(model, node):
    """The analytic Jacobian (w x (p - o), w x u) against central differences of the chain's own forward
    kinematics, and the chain's forward kinematics against the tree's, at random poses."""
    start = first_pose(model)
    ch = chain.of(model, node, start)
    rng = np.random.default_rng(SEED % 2**32)
    point = chain.tip(model, node) or (0.0, 0.0, 0.0)
    lower, upper = np.array(ch.lower), np.array(ch.upper)

    def measured(q) -> np.ndarray:
        p, (x, z), _ = ch.measure(list(q), point, [0, 2])
        return np.concatenate([p, x, z])

    for _ in range(5):
        q = lower + rng.random(len(ch.names)) * (upper - lower)
        tree_world = world_matrices_recursive(models.get(model).build(ch.pose(start, q)))[node]
        np.testing.assert_allclose(ch.forward(list(q)), tree_world, atol=1e-9)
        np.testing.assert_allclose(measured(q)[:3], tree_world[:3, :3] @ point + tree_world[:3, 3], atol=1e-9)
        analytic = np.array(ch.measure(list(q), point, [0, 2])[2])
        numeric = np.empty_like(analytic)
        for k in range(len(q)):
            h = np.zeros(len(q))
            h[k] = 1e-5
            numeric[:, k] = (measured(q + h) - measured(q - h)) / 2e-5
        np.testing.assert_allclose(analytic, numeric, atol=1e-6, rtol=1e-6)


def square_distance(points: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """(n,) mm: each point's distance from the closed polygon through ``corners``."""
    out = np.full(len(points), np.inf)
    for a, b in zip(corners, np.roll(corners, -1, axis=0)):
        u = np.clip(((points - a) @ (b - a)) / ((b - a) @ (b - a)), 0.0, 1.0)
        out = np.minimum(out, np.linalg.norm(points - (a + u[:, None] * (b - a)), axis=1))
    return out


def drawn(anim) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(the times at 24 fps between the first and the last target keyframe, the gripper's tips there, the
    targets' corners)."""
    targets = [(k.time, k.reach) for k in anim.keyframes if k.reach is not None]
    corners = np.array([r.to for _, r in targets[:-1]])
    times = np.array([t for t in anim.sample_times(24) if targets[0][0] <= t <= targets[-1][0]])
    tip = models.get(anim.model).tips["gripper"]
    points = np.array([point_of(anim.model, anim.pose_at(float(t)), "gripper", tip) for t in times])
    return times, points, corners


def test_the_arm_draws_a_square_on_the_square_at_every_frame():
    anim = animations.resolve("robot_arm", "draw_square")
    times, points, corners = drawn(anim)
    sides = np.linalg.norm(np.roll(corners, -1, axis=0) - corners, axis=1)
    assert sides == pytest.approx([60.0] * 4) and np.ptp(corners[:, 0]) == 0  # 60 mm a side, in a vertical plane
    assert len(times) > 4 * 24 and not set(times) <= {k.time for k in anim.keyframes}
    far = square_distance(points, corners)
    assert far.max() <= ON_PATH_MM, f"frame at {times[far.argmax()]:g} s is {far.max():.4f} mm off the square"
    for a, b in zip(corners, np.roll(corners, -1, axis=0)):  # every side drawn, not a corner only
        along = (points - a) @ (b - a) / 3600
        assert (along > 0.45).any() and (along < 0.55).any()


def test_the_square_blended_in_joint_space_leaves_it():
    """The check can fail: the same keyframes' poses blended joint by joint (no solve between them) leave
    the square by more than 0.05 mm."""
    anim = animations.resolve("robot_arm", "draw_square")
    blended = dataclasses.replace(anim, between={})
    _, points, corners = drawn(blended)
    assert square_distance(points, corners).max() > ON_PATH_MM


def test_the_tray_is_carried_level_on_its_line():
    anim = animations.resolve("tray", "carry_level")
    lines = [(i, seg) for i, seg in anim.between.items()]
    assert lines, "carry_level has no line"
    for i, line in lines:
        assert isinstance(line, animations.Line)
        start, end = anim.keyframes[i].time, anim.keyframes[i + 1].time
        a, b = np.array(line.start), np.array(line.end)
        for t in anim.sample_times(24):
            if not start <= t <= end:
                continue
            world = world_matrices_recursive(models.get("tray").build(anim.pose_at(float(t))))["tray"]
            u = float(np.clip((world[:3, 3] - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1))
            assert np.linalg.norm(world[:3, 3] - (a + u * (b - a))) <= ON_PATH_MM, t
            assert math.degrees(math.acos(min(1.0, world[2, 2]))) <= LEVEL_DEGREES, t


def test_an_animation_that_names_a_target_is_not_played_unsolved():
    from armature.hierarchy import animation

    raw = animation.resolve("robot_arm", "draw_square")
    with pytest.raises(animation.AnimationError, match="keyframe 2: names a target"):
        raw.pose_at(1.5)
    assert animations.resolve("robot_arm", "draw_square").pose_at(1.5)


def copied_poses(model: str, folder: Path) -> Path:
    from armature import paths

    path = folder / f"{model}.json"
    shutil.copyfile(paths.pose_file(model), path)
    return path


def test_the_command_prints_the_chains_joints_and_writes_the_pose(tmp_path, capsys):
    path = copied_poses("robot_arm", tmp_path)
    before = json.loads(path.read_text())
    code = cli_main(
        "reach", "robot_arm", "gripper", "150", "-30", "60", "--poses", str(path), "--name", "over_cup", "--write"
    )
    out, err = capsys.readouterr()
    assert code == 0, err
    head, header, *rows = out.splitlines()
    assert head.startswith("robot_arm: gripper's tip (38, 0, 0) to (150, -30, 60) from rest: 0.00000")
    assert header.split() == ["joint", "value", "was"]
    assert [r.split()[0] for r in rows] == ["theta", "phi", "psi"] and all(r.endswith("changed") for r in rows)
    assert err.strip() == f"wrote {path} (over_cup)"
    after = json.loads(path.read_text())
    assert after["animations"] == before["animations"]
    assert list(after["parameterSets"]) == [*before["parameterSets"], "over_cup"]
    written = poses.resolve("robot_arm", "over_cup", path)
    assert (
        np.linalg.norm(
            point_of("robot_arm", written, "gripper", models.get("robot_arm").tips["gripper"]) - (150, -30, 60)
        )
        <= REACHED_MM
    )


def test_the_command_holds_the_tray_level(capsys):
    assert cli_main("reach", "tray", "tray", "60", "-40", "180", "--level", "--json") == 0
    solution = json.loads(capsys.readouterr().out)
    world = world_matrices_recursive(models.get("tray").build(solution["pose"]))["tray"]
    assert math.degrees(math.acos(min(1.0, world[2, 2]))) <= LEVEL_DEGREES and solution["tilt"] <= LEVEL_DEGREES


@pytest.mark.parametrize("model, node", TIPPED)
def test_targets_beyond_reach_are_refused_by_the_command_and_the_file_kept(tmp_path, capsys, model, node):
    """Four a chain, twenty in all: exit 2, one line naming the nearest reachable distance, the pose file's
    bytes as they were, nothing else written."""
    rng = random.Random(f"{SEED}-command-{model}-{node}")
    path = copied_poses(model, tmp_path)
    data = path.read_bytes()
    origin, bound = reach_bound(chain.of(model, node, first_pose(model)), chain.tip(model, node))
    for _ in range(4):
        direction = np.array([rng.gauss(0, 1) for _ in range(3)])
        target = origin + direction / np.linalg.norm(direction) * (bound + rng.uniform(20, 200))
        args = [model, node, *(f"{c:.3f}" for c in target), "--poses", str(path), "--name", "far", "--write"]
        code = cli_main("reach", *args)
        out, err = capsys.readouterr()
        assert code == 2 and out == "", err
        assert len(err.splitlines()) == 1 and re.search(
            r"nearest reachable point is .*, [0-9.]+ mm away$", err.strip()
        ), err
        assert path.read_bytes() == data and [p.name for p in tmp_path.iterdir()] == [path.name]


def test_a_refusal_is_exit_2_from_a_real_process(tmp_path):
    path = copied_poses("robot_arm", tmp_path)
    data = path.read_bytes()
    proc = run_cli("reach", "robot_arm", "gripper", "500", "0", "60", "--poses", str(path), "--name", "far", "--write")
    assert proc.returncode == 2 and proc.stdout == "" and "mm away" in proc.stderr
    assert len(proc.stderr.splitlines()) == 1 and path.read_bytes() == data


@pytest.mark.parametrize(
    "args, words",
    [
        (["robot_arm", "hand", "150", "0", "60"], "no node 'hand' in base's tree"),
        (["robot_arm", "gripper", "150", "abc", "60"], "Y = 'abc': is not a number"),
        (["robot_arm", "gripper", "150", "0", "nan"], "Z = 'nan': is not a number"),
        (["solar_system", "ecliptic", "0", "0", "0"], "no joint moves 'ecliptic'"),
        (["robot_arm", "gripper", "150", "0", "60", "--level"], "cannot hold it level there"),
        (["robot_arm", "gripper", "150", "0", "60", "--keep", "elbow"], "--keep 'elbow' is not a joint"),
        (["robot_arm", "gripper", "150", "0", "60", "--point", "1,2"], "--point = '1,2': give three numbers x,y,z"),
        (["robot_arm", "gripper", "150", "0", "60", "--facing", "0,0,0"], "is the zero vector"),
        (["robot_arm", "gripper", "150", "0", "60", "--write"], "--write adds the solved pose as --name NEW"),
        (["robot_arm", "gripper", "150", "0", "60", "--name", "rest", "--write"], "--name 'rest': the file has a pose"),
        (["robot_arm", "gripper", "150", "0", "60", "--from", "dance"], "set 'dance': no such pose for robot_arm"),
    ],
)
def test_the_command_refuses_in_one_line(tmp_path, capsys, args, words):
    path = copied_poses(args[0], tmp_path)
    data = path.read_bytes()
    code = cli_main("reach", *args, "--poses", str(path))
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and len(err.splitlines()) == 1 and words in err, err
    assert path.read_bytes() == data
