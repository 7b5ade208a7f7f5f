"""armature.urdf: check_urdf accepts every model's URDF, yourdfpy's forward
kinematics puts every link where the tree puts its node in every shipped pose,
and the joint limits are the Customizer's sliders."""

import math
import subprocess

import numpy as np
import pytest
import trimesh

from armature import joints, models, poses, tree, urdf
from armature.joints import is_scene
from conftest import run_cli, tool

ROBOTS = [m for m in models.names() if not is_scene(m)]
FK_ATOL = 1e-6  # metres, and for the rotation's entries


@pytest.fixture(scope="session")
def urdf_dir(tmp_path_factory):
    """The URDF of every model that is not a scene (in this process: the command
    line's own path is tested below, by the robot arm)."""
    out = tmp_path_factory.mktemp("urdf")
    for model in ROBOTS:
        assert urdf.write(model, out) == out / model / f"{model}.urdf"
    return out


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
    proc = subprocess.run([tool("check_urdf", "liburdfdom-tools"), str(urdf_dir / model / f"{model}.urdf")], capture_output=True, text=True,
                          timeout=60, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Successfully Parsed XML" in proc.stdout and "root Link: world" in proc.stdout
    root = models.get(model).build(poses.resolve(model, poses.available(model)[0]))
    for node in root.walk():
        assert f"child(" in proc.stdout and f":  {node.name}\n" in proc.stdout, node.name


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
        np.testing.assert_allclose(robot.get_transform(node["name"], "world"), world, atol=FK_ATOL,
                                   err_msg=f"{model} {pose_name}: {node['name']}")


@pytest.mark.parametrize("model", ROBOTS)
def test_each_link_carries_its_symbols_mesh_in_metres(urdf_dir, loaded, model):
    root = models.get(model).build(poses.resolve(model, poses.available(model)[0]))
    robot = loaded[model]
    for node in root.walk():
        (visual,) = robot.link_map[node.name].visuals
        assert visual.geometry.mesh.filename == f"meshes/{node.symbol}.stl"
        assert visual.origin is None or np.allclose(visual.origin, np.eye(4))
        mesh = trimesh.load(urdf_dir / model / "meshes" / f"{node.symbol}.stl")
        assert mesh.is_watertight
        bb = node.shape.bounding_box()
        np.testing.assert_allclose(mesh.bounds, np.array([tuple(bb.min), tuple(bb.max)]) / 1000, atol=5e-5)
    assert len(robot.scene.geometry) >= len({n.symbol for n in root.walk()})


@pytest.mark.parametrize("model", ROBOTS)
def test_a_value_outside_the_slider_is_outside_the_urdf_limits(loaded, model):
    robot = loaded[model]
    driven = {}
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
                assert joint.mimic is not None and joint.limit is None, joint.name
                continue
            lo, hi = joint.limit.lower, joint.limit.upper
            for inside in (p.minimum, p.maximum, p.default):
                assert lo <= multiplier * si(inside) <= hi, (joint.name, inside)
            for outside in (p.minimum - p.step, p.maximum + p.step, p.minimum - 1e-6, p.maximum + 1e-6):
                assert not lo <= multiplier * si(outside) <= hi, (joint.name, outside)
                with pytest.raises(poses.PoseError, match="outside the range"):
                    poses.validate(model, "probe", {p.name: outside}, "probe.json")


def test_a_scene_has_no_urdf(tmp_path):
    proc = run_cli("urdf", "traffic", "--out", str(tmp_path / "out"))
    assert proc.returncode == 2
    assert proc.stderr.strip() == ("armature: error: traffic is a scene (its Customizer has a Scene tab), many "
                                   "models in one: it has no URDF meaning; write the URDF of the model it places")
    assert not (tmp_path / "out").exists()


def test_writing_again_replaces_the_folder_whole(urdf_dir, tmp_path):
    out = tmp_path / "out"
    proc = run_cli("urdf", "robot_arm", "--out", str(out))
    assert proc.returncode == 0 and proc.stdout.strip() == str(out / "robot_arm" / "robot_arm.urdf"), proc.stderr
    (out / "robot_arm" / "meshes" / "stale.stl").write_text("from an older version")
    urdf.write("robot_arm", out)  # again, in this process: the command line's path is the one above
    assert sorted(p.name for p in (out / "robot_arm" / "meshes").iterdir()) == [
        "base.stl", "gripper.stl", "lower_arm.stl", "upper_arm.stl"]
    assert sorted(p.name for p in out.iterdir()) == ["robot_arm"]
    assert (out / "robot_arm" / "robot_arm.urdf").read_bytes() == (urdf_dir / "robot_arm" / "robot_arm.urdf").read_bytes()
