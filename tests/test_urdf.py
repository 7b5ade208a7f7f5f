"""armature.robots.urdf: check_urdf accepts every model's URDF, yourdfpy's, MuJoCo's and
Pinocchio's forward kinematics put every link where the tree puts its node in
every shipped pose, the joint limits are the Customizer's sliders, and every
link's inertial is its exact solid's mass properties (and agrees with its mesh's)."""

import math
import os
import subprocess

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco's first import in this process (test_mjcf renders)

import numpy as np
import pytest
import trimesh

from armature import models
from armature.hierarchy import joints, poses, tree
from armature.hierarchy.joints import is_scene
from armature.robots import inertia, robot, urdf

from conftest import run_cli, tool

ROBOTS = [m for m in models.names() if not is_scene(m)]
FK_ATOL = 1e-6  # metres, and for the rotation's entries


@pytest.fixture(scope="session")
def urdf_dir(urdfs):
    """The URDF of every model that is not a scene (in this process: the command
    line's own path is tested below, by the robot arm)."""
    for model in ROBOTS:
        assert urdfs(model) == urdfs.folder / model / f"{model}.urdf"
    return urdfs.folder


@pytest.fixture(scope="session")
def loaded(urdf_dir):
    import yourdfpy

    return {m: yourdfpy.URDF.load(str(urdf_dir / m / f"{m}.urdf")) for m in ROBOTS}


def test_the_robots():
    """Every model is a robot (its URDF written) or a scene (refused): none is left out."""
    scenes = [m for m in models.names() if is_scene(m)]
    assert ROBOTS and sorted(ROBOTS + scenes) == sorted(models.names())
    assert all(joints.joints(m) for m in ROBOTS), "a robot without a joint"


@pytest.mark.parametrize("model", ROBOTS)
def test_check_urdf_accepts_it(urdf_dir, model):
    proc = subprocess.run(
        [tool("check_urdf", "liburdfdom-tools"), str(urdf_dir / model / f"{model}.urdf")],
        capture_output=True,
        text=True,
        timeout=60,
        stdin=subprocess.DEVNULL,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Successfully Parsed XML" in proc.stdout and "root Link: world" in proc.stdout
    root = models.get(model).build(poses.resolve(model, poses.available(model)[0]))
    for node in root.walk():
        assert "child(" in proc.stdout and f":  {node.name}\n" in proc.stdout, node.name


def _cfg(robot, pose):
    """The pose's joint values in the URDF's units, for every actuated joint (named as its slider)."""
    cfg = {}
    for name in robot.actuated_joint_names:
        kind = robot.joint_map[name].type
        cfg[name] = pose[name] / 1000 if kind == "prismatic" else math.radians(pose[name])
    return cfg


@pytest.mark.parametrize("model", ROBOTS)
def test_a_tool_has_exactly_the_customizers_sliders(loaded, model):
    assert sorted(loaded[model].actuated_joint_names) == sorted(p.name for p in joints.joints(model))


@pytest.mark.parametrize("model, pose_name", [(m, p) for m in ROBOTS for p in poses.available(m)])
def test_forward_kinematics_equal_the_trees_world_matrices(loaded, model, pose_name):
    robot = loaded[model]
    pose = poses.resolve(model, pose_name)
    robot.update_cfg(_cfg(robot, pose))
    nodes = tree.describe(models.get(model).build(pose))  # what `armature tree --json` prints
    for node in nodes:
        world = np.array(node["world"])
        world[:3, 3] /= 1000
        np.testing.assert_allclose(
            robot.get_transform(node["name"], "world"),
            world,
            atol=FK_ATOL,
            err_msg=f"{model} {pose_name}: {node['name']}",
        )


@pytest.mark.parametrize("model", ROBOTS)
def test_each_link_carries_its_symbols_mesh_in_metres(urdf_dir, loaded, model):
    root = models.get(model).build(poses.resolve(model, poses.available(model)[0]))
    robot = loaded[model]
    for node in root.walk():
        if not node.drawn:  # a frame without a part (the solar system's orbits): a link with no visual
            assert not robot.link_map[node.name].visuals, node.name
            continue
        (visual,) = robot.link_map[node.name].visuals
        assert visual.geometry.mesh.filename == f"meshes/{node.symbol}.stl"
        assert visual.origin is None or np.allclose(visual.origin, np.eye(4))
        mesh = trimesh.load_mesh(urdf_dir / model / "meshes" / f"{node.symbol}.stl")
        assert mesh.is_watertight
        assert node.shape is not None, node.name
        bb = node.shape.bounding_box()
        np.testing.assert_allclose(mesh.bounds, np.array([tuple(bb.min), tuple(bb.max)]) / 1000, atol=5e-5)
    assert len(robot.scene.geometry) >= len({n.symbol for n in root.walk() if n.drawn})


@pytest.mark.parametrize("model", ROBOTS)
def test_a_value_outside_the_slider_is_outside_the_urdf_limits(loaded, model):
    robot = loaded[model]
    driven: dict[str, list] = {}
    for joint in robot.robot.joints:
        if joint.type == "fixed":
            continue
        driver = joint.mimic.joint if joint.mimic is not None else joint.name
        multiplier = joint.mimic.multiplier if joint.mimic is not None else 1.0
        driven.setdefault(driver, []).append((joint, multiplier))
    assert sorted(driven) == sorted(p.name for p in joints.joints(model))
    for p in joints.joints(model):
        for joint, multiplier in driven[p.name]:
            master = robot.joint_map[p.name]
            si = (lambda v: v / 1000) if master.type == "prismatic" else math.radians
            if joint.type == "continuous":  # a wheel's spin: driven by distance, no slider of its own
                assert joint.mimic is not None and joint.limit.lower is None and joint.limit.upper is None, joint.name
                continue
            lo, hi = joint.limit.lower, joint.limit.upper
            low, high, step = p.slider
            for inside in (low, high, p.default):
                assert lo <= multiplier * si(inside) <= hi, (joint.name, inside)
            for outside in (low - step, high + step, low - 1e-6, high + 1e-6):
                assert not lo <= multiplier * si(outside) <= hi, (joint.name, outside)
                with pytest.raises(poses.PoseError, match="outside the range"):
                    poses.validate(model, "probe", {p.name: outside}, "probe.json")


def test_a_scene_has_no_urdf(tmp_path):
    proc = run_cli("urdf", "traffic", "--out", str(tmp_path / "out"))
    assert proc.returncode == 2
    assert proc.stderr.strip() == (
        "armature: error: traffic is a scene (its Customizer has a Scene tab), many "
        "models in one: it has no URDF meaning; write the URDF of the model it places"
    )
    assert not (tmp_path / "out").exists()


def test_writing_again_replaces_the_folder_whole(urdf_dir, tmp_path):
    out = tmp_path / "out"
    proc = run_cli("urdf", "robot_arm", "--out", str(out))
    assert proc.returncode == 0 and proc.stdout.strip() == str(out / "robot_arm" / "robot_arm.urdf"), proc.stderr
    (out / "robot_arm" / "meshes" / "stale.stl").write_text("from an older version")
    urdf.write("robot_arm", out)  # again, in this process: the command line's path is the one above
    assert sorted(p.name for p in (out / "robot_arm" / "meshes").iterdir()) == [
        "base.stl",
        "gripper.stl",
        "lower_arm.stl",
        "upper_arm.stl",
    ]
    assert sorted(p.name for p in out.iterdir()) == ["robot_arm"]
    assert (out / "robot_arm" / "robot_arm.urdf").read_bytes() == (
        urdf_dir / "robot_arm" / "robot_arm.urdf"
    ).read_bytes()


def _density(model):
    """The model's density as its .scad file writes it (kg/m^3): the Python twin's must be the same."""
    fixed = joints.fixed(model)
    assert "DENSITY" in fixed, (
        f"scad/{model}.scad states no DENSITY: a robot (a model with no Scene tab) weighs its parts; add "
        "`DENSITY = 1240;` (kg/m^3) as docs/new-model.md says"
    )
    return float(fixed["DENSITY"])


@pytest.mark.parametrize("model", ROBOTS)
def test_the_density_is_the_scad_files_and_the_python_twins(model):
    assert _density(model) == models.get(model).density == robot.view(model).density, (
        f"the density of scad/{model}.scad is not the Python twin's (Model(density=...), docs/new-model.md)"
    )


@pytest.mark.parametrize("model", ROBOTS)
def test_every_inertial_is_the_exact_solids_mass_properties(loaded, model):
    """Mass, centre of mass and inertia tensor, from build123d's own properties of the part's solid."""
    from build123d import CenterOf

    rho = _density(model)
    for node in models.get(model).build(poses.resolve(model, poses.available(model)[0])).walk():
        got = loaded[model].link_map[node.name].inertial
        if not node.drawn:  # a frame without a part: a link between two turns' milligram
            assert got.mass == inertia.GIMBAL_MASS, node.name
            np.testing.assert_array_equal(got.inertia, np.eye(3) * inertia.GIMBAL_INERTIA)
            continue
        solid = node.shape
        assert solid is not None, node.name
        size = solid.bounding_box().diagonal / 1000
        assert got.mass == pytest.approx(solid.volume * 1e-9 * rho, rel=1e-6), node.name
        np.testing.assert_allclose(
            got.origin[:3, 3],
            np.array(tuple(solid.center(CenterOf.MASS)), dtype=float) / 1000,
            rtol=0,
            atol=1e-6 * size,
            err_msg=node.name,
        )
        np.testing.assert_allclose(got.origin[:3, :3], np.eye(3), atol=1e-12)
        want = np.array(solid.matrix_of_inertia) * 1e-15 * rho
        assert np.abs(got.inertia - want).max() <= 1e-6 * np.abs(want).max(), (node.name, got.inertia, want)


@pytest.mark.parametrize("model", ROBOTS)
def test_every_inertial_agrees_with_its_mesh(urdf_dir, loaded, model):
    """trimesh's mass properties of the link's own STL: centre of mass within 0.5 mm, inertia within 2 %."""
    rho = _density(model)
    for node in models.get(model).build(poses.resolve(model, poses.available(model)[0])).walk():
        if not node.drawn:  # a frame without a part has no mesh (its milligram: the test above)
            continue
        got = loaded[model].link_map[node.name].inertial
        mesh = trimesh.load_mesh(urdf_dir / model / "meshes" / f"{node.symbol}.stl")
        mesh.density = rho
        assert got.mass == pytest.approx(mesh.mass, rel=0.02), node.name
        assert np.linalg.norm(got.origin[:3, 3] - mesh.center_mass) <= 0.5e-3, node.name
        tensor = mesh.moment_inertia
        assert np.linalg.norm(got.inertia - tensor) <= 0.02 * np.linalg.norm(tensor), (node.name, got.inertia, tensor)


@pytest.mark.parametrize("model", ROBOTS)
def test_a_link_between_two_turns_has_a_milligram_and_every_inertia_is_physical(loaded, model):
    root = models.get(model).build(poses.resolve(model, poses.available(model)[0]))
    nodes = {n.name for n in root.walk()}
    between = [name for name in loaded[model].link_map if name not in nodes | {"world"}]
    assert between == [n for n in between if n.endswith("_link")], between
    # a link after a turn exactly where a node's chain goes on past one of its joints: a second turn (the
    # humanoid's shoulders) or a fixed step after it (the solar system's orbits turn, then reach out)
    assert bool(between) == any(
        (n.joints and n.chain[-1] is not n.joints[-1]) or len(n.joints) > 1 for n in root.walk()
    ), between
    for name, link in loaded[model].link_map.items():
        if name == "world":
            assert link.inertial is None
            continue
        if name in between:
            assert link.inertial.mass == inertia.GIMBAL_MASS and not link.visuals, name
            np.testing.assert_array_equal(link.inertial.inertia, np.eye(3) * inertia.GIMBAL_INERTIA)
        moments = np.linalg.eigvalsh(link.inertial.inertia)
        assert link.inertial.mass > 0 and moments.min() > 0, name
        assert 2 * moments.max() <= moments.sum() * (1 + 1e-9), name  # the triangle inequality MuJoCo checks


@pytest.mark.parametrize("model", ROBOTS)
def test_effort_and_velocity_are_the_named_constants(loaded, model):
    described = models.get(model)
    for joint in loaded[model].robot.joints:
        if joint.type == "fixed":
            continue
        assert joint.limit.effort == described.efforts.get(joint.name, robot.DEFAULT_EFFORT[joint.type])
        assert joint.limit.velocity == described.velocities.get(joint.name, robot.DEFAULT_VELOCITY[joint.type])


def _world_in_metres(model, pose):
    out = {}
    for node in tree.describe(models.get(model).build(pose)):
        world = np.array(node["world"])
        world[:3, 3] /= 1000
        out[node["name"]] = world
    return out


def _configuration(model, pose):
    """Every moving URDF joint's value (radians, metres): a slider's own, a mimic's its master's times the ratio."""
    return robot.view(model).configuration(pose)


@pytest.fixture(scope="module")
def mujoco_models(urdf_dir):
    import mujoco

    return {m: mujoco.MjModel.from_xml_path(str(urdf_dir / m / f"{m}.urdf")) for m in ROBOTS}


@pytest.mark.parametrize("model, pose_name", [(m, p) for m in ROBOTS for p in poses.available(m)])
def test_mujocos_forward_kinematics_equal_the_trees_world_matrices(mujoco_models, model, pose_name):
    import mujoco

    mj = mujoco_models[model]
    data = mujoco.MjData(mj)
    pose = poses.resolve(model, pose_name)
    q = _configuration(model, pose)
    assert sorted(q) == sorted(mj.joint(i).name for i in range(mj.njnt))
    for name, value in q.items():
        data.qpos[mj.joint(name).qposadr[0]] = value
    mujoco.mj_kinematics(mj, data)
    for name, world in _world_in_metres(model, pose).items():
        body = data.body(name)
        got = np.eye(4)
        got[:3, :3], got[:3, 3] = body.xmat.reshape(3, 3), body.xpos
        np.testing.assert_allclose(got, world, atol=FK_ATOL, err_msg=f"{model} {pose_name}: {name}")


@pytest.mark.parametrize("model", ROBOTS)
def test_mujoco_reads_the_urdfs_inertials_and_mimics(urdf_dir, mujoco_models, loaded, model):
    mj = mujoco_models[model]
    for name, link in loaded[model].link_map.items():
        if name != "world":
            assert mj.body(name).mass[0] == pytest.approx(link.inertial.mass, rel=1e-9), name
    mimics = [j for j in loaded[model].robot.joints if j.mimic is not None]
    assert mj.neq == len(mimics)


@pytest.fixture(scope="module")
def pinocchio_models(urdf_dir):
    import pinocchio

    return {m: pinocchio.buildModelFromUrdf(str(urdf_dir / m / f"{m}.urdf")) for m in ROBOTS}


@pytest.mark.parametrize("model, pose_name", [(m, p) for m in ROBOTS for p in poses.available(m)])
def test_pinocchios_forward_kinematics_equal_the_trees_world_matrices(pinocchio_models, model, pose_name):
    import pinocchio

    pm = pinocchio_models[model]
    data = pm.createData()
    pose = poses.resolve(model, pose_name)
    q = pinocchio.neutral(pm)
    values = _configuration(model, pose)
    assert sorted(values) == sorted(list(pm.names)[1:])
    for name, value in values.items():
        joint = pm.joints[pm.getJointId(name)]
        if joint.nq == 2:  # a continuous joint: (cos, sin)
            q[joint.idx_q : joint.idx_q + 2] = math.cos(value), math.sin(value)
        else:
            q[joint.idx_q] = value
    pinocchio.forwardKinematics(pm, data, q)
    pinocchio.updateFramePlacements(pm, data)
    for name, world in _world_in_metres(model, pose).items():
        got = data.oMf[pm.getFrameId(name)].homogeneous
        np.testing.assert_allclose(got, world, atol=FK_ATOL, err_msg=f"{model} {pose_name}: {name}")
