"""armature.hierarchy.poses: pose files are read strictly; every refusal names file, set, key, value."""

import json

import pytest

from armature import paths
from armature.hierarchy import poses

from conftest import pose_set, run_cli, snapshot


def test_robot_arm_poses_resolve_in_joint_order():
    pose = poses.resolve("robot_arm", "wave")
    assert list(pose) == ["theta", "phi", "psi"]
    assert all(isinstance(v, float) for v in pose.values())
    assert set(poses.available("robot_arm")) >= {"rest", "reach", "wave", "fold"}


def test_the_gui_finds_the_pose_file_next_to_the_scad_file():
    link = paths.SCAD_DIR / "robot_arm.json"
    assert link.resolve() == paths.pose_file("robot_arm").resolve()


def test_missing_joints_take_their_defaults_and_numbers_are_accepted(pose_file):
    path = pose_file(pose_set(p={"phi": 12.5}))
    assert poses.resolve("robot_arm", "p", path) == {"theta": 0.0, "phi": 12.5, "psi": 0.0}


BAD = {
    "unknown set": (pose_set(wave={"phi": "1"}), "nope", "set 'nope': no such pose"),
    "unknown joint": (pose_set(p={"elbow": "1"}), "p", "set 'p': elbow = '1': unknown parameter"),
    "out of range": (pose_set(p={"phi": "500"}), "p", "set 'p': phi = '500': is outside the range of phi, [-90, 90]"),
    "not a number": (pose_set(p={"psi": "abc"}), "p", "set 'p': psi = 'abc': is not a number"),
    "units": (pose_set(p={"psi": "30deg"}), "p", "psi = '30deg': is not a number"),
    "nan": (pose_set(p={"psi": "nan"}), "p", "psi = 'nan': is not a number"),
    "huge": (pose_set(p={"psi": 1e308}), "p", "psi = 1e+308: is outside the range"),
    "boolean": (pose_set(p={"theta": True}), "p", "theta = true: is a JSON boolean"),
    "malformed": ('{"parameterSets": {', "p", "malformed JSON"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_refusals_name_the_file_set_key_and_value(case, pose_file):
    content, set_name, message = BAD[case]
    path = pose_file(content)
    with pytest.raises(poses.PoseError) as err:
        poses.resolve("robot_arm", set_name, path)
    assert str(err.value).startswith(str(path))
    assert message in str(err.value)


@pytest.mark.parametrize("case", sorted(BAD))
def test_cli_refusal_is_one_line_nonzero_and_writes_nothing(case, pose_file, exports_dir):
    content, set_name, message = BAD[case]
    path = pose_file(content)
    before = snapshot(exports_dir)
    proc = run_cli("export", "robot_arm", set_name, "--poses", str(path), "--out", str(exports_dir))
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0] and message in lines[0]
    assert proc.stdout == ""
    assert snapshot(exports_dir) == before


def test_every_pose_of_every_pose_file_is_valid():
    for model_file in sorted(paths.POSES_DIR.glob("*.json")):
        doc = json.loads(model_file.read_text())
        assert doc["fileFormatVersion"] == "1"
        assert poses.resolve_all(model_file.stem)


def test_a_set_saved_by_the_gui_is_read(pose_file):
    """The GUI writes every assignment before the first '{', as strings: the
    hidden ones and the dimensions too. They are accepted when unchanged."""
    from armature.hierarchy import joints

    body = {name: text.strip('"') for name, text in joints.fixed("robot_arm").items()}
    body.update(theta="12", phi="-15", psi="-50")
    path = pose_file(pose_set(gui_pose=dict(sorted(body.items()))))
    assert poses.resolve("robot_arm", "gui_pose", path) == {"theta": 12.0, "phi": -15.0, "psi": -50.0}
