"""armature.robots.mjcf and armature.robots.simulate: MuJoCo loads every model's MJCF, its
bodies, joints, servos and constraints are the robot view's (the URDF's), its
forward kinematics equal the tree's in every shipped pose, one second under
gravity breaks nothing, the servos take the robot arm and the humanoid to
every pose within 2 mm, and ``armature simulate`` tracks an animation."""

import csv
import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco's first import in this process: offscreen renders

import numpy as np
import pytest

from armature import models
from armature.hierarchy import colors, joints, poses, tree
from armature.hierarchy.joints import is_scene
from armature.robots import mjcf, robot, simulate

from conftest import cli_main

ROBOTS = [m for m in models.names() if not is_scene(m)]
SCENES = [m for m in models.names() if is_scene(m)]
FK_ATOL = 1e-6  # metres, and for the rotation's entries
PAST_RANGE = 0.05  # radians (or metres) a joint may be past its range after a second under gravity
SETTLE_MM = 2.0


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """Every robot's MJCF, written once in this process."""
    out = tmp_path_factory.mktemp("mjcf")
    return {m: mjcf.write(m, out) for m in ROBOTS}


@pytest.fixture(scope="module")
def sims(written):
    return {m: simulate.Simulation.load(m, xml) for m, xml in written.items()}


def test_the_file_and_its_meshes(written):
    for model, xml in written.items():
        assert xml == xml.parent.parent / model / f"{model}.xml"
        view = robot.view(model)
        assert sorted(p.name for p in (xml.parent / "meshes").iterdir()) == sorted(f"{s}.stl" for s in view.shapes)


@pytest.mark.parametrize("model", ROBOTS)
def test_bodies_joints_servos_and_constraints_are_the_robot_views(sims, model):
    sim = sims[model]
    mj, view = sim.mj, robot.view(model)
    nodes = list(models.get(model).build(poses.resolve(model, poses.available(model)[0])).walk())
    assert [mj.body(i).name for i in range(1, mj.nbody)] == [n.name for n in nodes]
    for node in nodes:
        inertial = view.link(node.name).mass_properties
        body = mj.body(node.name)
        assert body.mass[0] == pytest.approx(inertial.mass, rel=1e-9)
        np.testing.assert_allclose(body.ipos, inertial.com, atol=1e-12)
        np.testing.assert_allclose(np.sort(body.inertia), np.sort(np.linalg.eigvalsh(inertial.inertia)), rtol=1e-6)
        if not node.drawn:  # a frame without a part (the solar system's orbits): a body with no geom
            assert mj.body_geomnum[body.id] == 0, node.name
            continue
        geom = mj.geom(node.name)
        assert mj.material(geom.matid[0]).name == node.color
        np.testing.assert_allclose(mj.mat_rgba[geom.matid[0]], colors.rgba(node.color), atol=1e-6)
    moving = [j for j in view.joints if j.moves]
    assert sorted(mj.joint(i).name for i in range(mj.njnt)) == sorted(j.name for j in moving)
    for j in moving:
        joint = mj.joint(j.name)
        assert bool(mj.jnt_limited[joint.id]) == (j.limits is not None)
        if j.limits is not None:
            np.testing.assert_allclose(joint.range, j.limits, rtol=0, atol=1e-12)
    sliders = joints.joints(model)
    assert [mj.actuator(i).name for i in range(mj.nu)] == [p.name for p in sliders]
    for p in sliders:
        actuator = mj.actuator(p.name)
        assert mj.joint(actuator.trnid[0]).name == p.name
        si = (lambda v: v / 1000) if view.joint(p.name).kind == "prismatic" else math.radians
        low, high, _ = p.slider
        np.testing.assert_allclose(actuator.ctrlrange, (si(low), si(high)), rtol=0, atol=1e-12)
        effort = view.joint(p.name).effort
        assert effort is not None
        np.testing.assert_allclose(actuator.forcerange, (-effort, effort))
        assert actuator.gainprm[0] > 0 and actuator.biasprm[2] < 0  # a servo: kp, and a damping kv
    followers = [j for j in moving if j.master is not None]
    driven = [j for n in nodes for j in n.joints if j.name != j.parameter]  # the tree's joints driven by another's
    assert mj.neq == len(followers) == len(driven)
    for i, j in enumerate(followers):
        assert mj.joint(mj.eq_obj1id[i]).name == j.name and mj.joint(mj.eq_obj2id[i]).name == j.master
        np.testing.assert_allclose(mj.eq_data[i][:5], [0, j.multiplier, 0, 0, 0])
    assert mj.opt.gravity[2] == pytest.approx(-9.81)


def _world_in_metres(model, pose):
    out = {}
    for node in tree.describe(models.get(model).build(pose)):
        world = np.array(node["world"])
        world[:3, 3] /= 1000
        out[node["name"]] = world
    return out


@pytest.mark.parametrize("model, pose_name", [(m, p) for m in ROBOTS for p in poses.available(m)])
def test_each_poses_key_puts_every_body_where_the_tree_puts_its_node(sims, model, pose_name):
    import mujoco

    sim = sims[model]
    mujoco.mj_resetDataKeyframe(sim.mj, sim.data, sim.mj.key(pose_name).id)
    mujoco.mj_kinematics(sim.mj, sim.data)
    for name, world in _world_in_metres(model, poses.resolve(model, pose_name)).items():
        body = sim.data.body(name)
        got = np.eye(4)
        got[:3, :3], got[:3, 3] = body.xmat.reshape(3, 3), body.xpos
        np.testing.assert_allclose(got, world, atol=FK_ATOL, err_msg=f"{model} {pose_name}: {name}")
    np.testing.assert_allclose(
        sim.data.ctrl, [sim.data.qpos[sim.mj.joint(p.name).qposadr[0]] for p in joints.joints(model)]
    )


def _second_under_gravity(sim):
    for _ in range(10):
        sim.step(0.1)
        assert sim.finite(), sim.model
        excess = sim.joint_excess()
        assert max(excess.values()) <= PAST_RANGE, excess


@pytest.mark.parametrize("model", ROBOTS)
def test_one_second_under_gravity_from_the_first_pose(sims, model):
    sim = sims[model]
    first = poses.resolve(model, poses.available(model)[0])
    sim.set_pose(first)
    _second_under_gravity(sim)
    # The servos hold it within the settling bound, 2 mm (measured: the robot arm, the car and the
    # humanoid within 0.1 mm; the tray 1.4 mm, its objects at the end of the arm's chain, against gravity).
    assert max(sim.errors(first).values()) < 2e-3


@pytest.mark.parametrize("model, pose_name", [(m, p) for m in ROBOTS for p in poses.available(m)])
def test_one_second_limp_from_each_pose_the_joint_limits_hold(sims, model, pose_name):
    """No servo force at all: what falls is caught by the joint limits, within PAST_RANGE."""
    sim = sims[model]
    sim.set_pose(poses.resolve(model, pose_name))
    saved = sim.mj.actuator_forcerange.copy()
    sim.mj.actuator_forcerange[:] = 0
    try:
        _second_under_gravity(sim)
    finally:
        sim.mj.actuator_forcerange[:] = saved


@pytest.mark.parametrize("model, pose_name", [(m, p) for m in ("robot_arm", "humanoid") for p in poses.available(m)])
def test_driven_to_each_pose_every_body_settles_within_2_mm(sims, model, pose_name):
    sim = sims[model]
    pose = poses.resolve(model, pose_name)
    sim.set_pose(poses.resolve(model, poses.available(model)[0]))
    sim.target(pose)
    sim.step(3.0)
    errors = {name: 1000 * e for name, e in sim.errors(pose).items()}
    assert max(errors.values()) < SETTLE_MM, errors


def test_simulate_tracks_pick_and_place(tmp_path, capsys):
    """The command (in this process, MuJoCo's offscreen EGL): the report, the CSV, the plot, the renders."""
    out = tmp_path / "sim"
    code = cli_main("simulate", "robot_arm", "pick_and_place", "--out", str(out), "--render")
    printed = capsys.readouterr()
    assert code == 0, printed.err
    lines = printed.out.splitlines()
    assert lines[0] == "robot_arm pick_and_place: each body's distance from the kit's tree (mm)"
    from armature.hierarchy import animation

    anim = animation.resolve("robot_arm", "pick_and_place")
    rows = [line.split() for line in lines[2:-1]]
    assert [r[0] for r in rows] == [str(i) for i in range(1, len(anim.keyframes) + 1)] + ["settled"]
    assert [r[2] for r in rows] == [k.pose for k in anim.keyframes] + [anim.keyframes[-1].pose]
    assert [float(r[1]) for r in rows[:-1]] == pytest.approx([k.time for k in anim.keyframes], abs=1e-3)
    assert all(float(r[3]) < SETTLE_MM for r in rows), printed.out
    assert lines[-1].startswith("settled: ") and lines[-1].endswith("under 2 mm"), printed.out
    with open(out / "robot_arm-pick_and_place.csv", newline="") as f:
        table = list(csv.DictReader(f))
    assert list(table[0]) == ["time_s", "pose", "largest_mm", "base_mm", "lower_arm_mm", "upper_arm_mm", "gripper_mm"]
    times = [float(r["time_s"]) for r in table]
    assert times == sorted(times) and times[-1] == pytest.approx(anim.duration + 1.0)
    settling = [t for t in times if t > anim.duration + 1e-9]
    assert len(table) == len(anim.sample_times(24.0)) + len(settling)
    np.testing.assert_allclose(np.array(settling[:-1]) * 24, np.round(np.array(settling[:-1]) * 24), atol=1e-6)
    assert [r["pose"] for r in table if r["pose"] not in ("between", "settling")] == [k.pose for k in anim.keyframes]
    assert 0 < max(float(r["largest_mm"]) for r in table) < 0.5  # feed-forward: within 0.5 mm at every frame
    from PIL import Image

    for png in [out / "robot_arm-pick_and_place.png"] + [
        out / f"robot_arm-pick_and_place-{i}-{k.pose}.png" for i, k in enumerate(anim.keyframes, start=1)
    ]:
        with Image.open(png) as image:
            pixels = np.asarray(image.convert("RGB"))
        assert pixels.shape[0] > 300 and pixels.std() > 10, png  # a picture, not a blank
    assert sorted(p.name for p in out.iterdir() if p.is_dir()) == ["robot_arm"]


@pytest.mark.parametrize("command", ["mjcf", "simulate"])
@pytest.mark.parametrize("scene", SCENES)
def test_a_scene_is_not_one_robot(tmp_path, capsys, command, scene):
    from armature.hierarchy import animation

    args = [command, scene] + ([animation.available(scene)[0]] if command == "simulate" else [])
    assert cli_main(*args, "--out", str(tmp_path / "out")) == 2
    end = {
        "mjcf": "MJCF meaning; write the MJCF of the model it places",
        "simulate": "simulation meaning; simulate the model it places",
    }[command]
    assert capsys.readouterr().err.strip() == (
        f"armature: error: {scene} is a scene (its Customizer has a Scene tab), many models in one: it has no {end}"
    )
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    "args, message",
    [
        (
            ["robot_arm", "nope"],
            "animation 'nope': no such animation or pose for robot_arm (animations: pick_and_place; "
            "poses: rest, reach, wave, fold, pick, lift, place)",
        ),
        (["robot_arm", "pick_and_place", "--settle", "-1"], "--settle -1.0: seconds must be a number from 0 to 600"),
        (["robot_arm", "pick_and_place", "--fps", "0"], "--fps 0.0: frames per second must be a positive number"),
        (["dragon", "wave"], f"unknown model 'dragon' (models: {', '.join(models.names())})"),
    ],
)
def test_simulate_refuses_in_one_line_and_writes_nothing(tmp_path, capsys, args, message):
    assert cli_main("simulate", *args, "--out", str(tmp_path / "out")) == 2
    err = capsys.readouterr().err
    assert err.startswith("armature: error: ") and err.rstrip().endswith(message) and err.count("\n") == 1, err
    assert not (tmp_path / "out").exists()


def _place(rng):
    """A random rigid placement (4, 4), metres."""
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    m = np.eye(4)
    m[:3, :3] = q * np.sign(np.linalg.det(q))
    m[:3, 3] = rng.normal(scale=0.05, size=3)
    return m


def test_a_chain_with_fixed_factors_between_and_after_its_joints_is_one_body_in_mujoco():
    """O1 M1(q1) O2 M2(q2) O3 (a turn, a slide, fixed factors between and after, which no model has yet): MuJoCo's
    body, written by mjcf.body_frame, is at the chain's product for any joint values."""
    import mujoco

    rng = np.random.default_rng(23)
    origins = [_place(rng) for _ in range(3)]
    axes = [tuple(v / np.linalg.norm(v)) for v in rng.normal(size=(2, 3))]
    chain = [
        robot.RobotJoint("a", "revolute", "world", "a_link", origins[0], axes[0], (-3, 3)),
        robot.RobotJoint("b", "prismatic", "a_link", "b_link", origins[1], axes[1], (-1, 1)),
        robot.RobotJoint("n_mount", "fixed", "b_link", "n", origins[2]),
    ]
    frame, placed = mjcf.body_frame(chain)

    def text(values):
        return " ".join(repr(float(v)) for v in values)

    joints_xml = "".join(
        f'<joint name="{j.name}" type="{"slide" if j.kind == "prismatic" else "hinge"}" '
        f'axis="{text(axis)}" pos="{text(anchor)}"/>'
        for j, axis, anchor in placed
    )
    xml = (
        f'<mujoco><worldbody><body name="n" pos="{text(frame[:3, 3])}" '
        f'quat="{text(mjcf.quaternion(frame[:3, :3]))}">'
        f'<inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>{joints_xml}</body></worldbody></mujoco>'
    )
    mj = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(mj)
    for q in rng.uniform(-1, 1, size=(5, 2)):
        data.qpos[:] = q
        mujoco.mj_kinematics(mj, data)
        want = origins[0] @ robot.motion(chain[0], q[0]) @ origins[1] @ robot.motion(chain[1], q[1]) @ origins[2]
        got = np.eye(4)
        got[:3, :3], got[:3, 3] = data.body("n").xmat.reshape(3, 3), data.body("n").xpos
        np.testing.assert_allclose(got, want, atol=1e-9)


def test_the_quaternion_is_mujocos_for_every_kind_of_rotation():
    import mujoco

    rng = np.random.default_rng(5)
    rotations = [_place(rng)[:3, :3] for _ in range(50)]
    rotations += [np.diag(d) for d in ((1, -1, -1), (-1, 1, -1), (-1, -1, 1))]  # half turns: trace -1
    rotations += [np.array([[0, -1, 0], [0, 0, -1], [1, 0, 0.0]])]  # the gripper's mount: trace 0
    for r in rotations:
        want = np.zeros(4)
        mujoco.mju_mat2Quat(want, r.flatten())
        got = mjcf.quaternion(r)
        assert got[0] >= 0 and (np.allclose(got, want, atol=1e-12) or np.allclose(got, -want, atol=1e-12)), (r, got)
        back = np.zeros(9)
        mujoco.mju_quat2Mat(back, got)
        np.testing.assert_allclose(back.reshape(3, 3), r, atol=1e-12)
