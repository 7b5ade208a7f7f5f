"""armature.compare: the two implementations agree, and the comparison can fail.

The fault tests change ONE side only and require the comparison to report
exactly the parts the fault moves, naming them.
"""

import pytest
from build123d import Location

from armature import compare, engines, frames, models
from conftest import export_pose, model_poses

CGAL_WHOLE = {"robot_arm": "openscad", "car": "openscad"}
"""Where 2021.01's whole CGAL union is cheap enough for the suite (a few
seconds); the humanoid's takes 30-70 s and a scene's more: their wholes are
held against the union of the CGAL part meshes."""


@pytest.mark.parametrize("model, pose_name", model_poses())
def test_every_model_in_every_pose_agrees(model, pose_name, record):
    """Every part, then the whole against the union of OpenSCAD's parts; the
    whole against OpenSCAD's own render is held in test_export (one pose a
    model: that render is the slow CGAL union)."""
    report = record(compare.compare(model, pose_name, whole="parts"))
    assert report.ok, report.table()
    assert report.whole is not None and report.whole.ok
    for part in report.parts:
        d = part.distance
        assert 0 <= d.value <= d.tolerance < 0.5, part.name
        assert min(part.vertices) > 0


@pytest.mark.parametrize("model", models.names())
def test_the_gui_engine_agrees_too(model, record):
    """The suite renders with the fast engine; here OpenSCAD 2021.01's CGAL, the
    GUI's engine, draws every model in one pose, held to the same comparison,
    so the GUI never drifts from the exports."""
    pose_name = export_pose(model)
    with engines.using("cgal"):
        assert engines.choose().engine.version[:2] == (2021, 1)
        report = record(compare.compare(model, pose_name, whole=CGAL_WHOLE.get(model, "parts")))
    report.pose = f"{pose_name} (CGAL)"
    assert report.ok, report.table()
    assert report.whole is not None and report.whole.ok


def test_a_one_degree_joint_error_on_one_side_is_found():
    report = compare.compare("robot_arm", "wave", python_pose={"psi": -49.0}, whole="parts")
    assert report.failed == ["upper_arm", "gripper", "whole"], report.table()
    assert "upper_arm" in report.table() and "MISMATCH" in report.table()


def test_a_half_millimetre_link_error_on_one_side_is_found():
    report = compare.compare("robot_arm", "reach", openscad_overrides={"LOWER_ARM_LENGTH": 100.5}, whole="parts")
    assert report.failed == ["lower_arm", "upper_arm", "gripper", "whole"], report.table()
    lower = next(p for p in report.parts if p.name == "lower_arm")
    assert lower.distance.value == pytest.approx(0.5, abs=0.05)


def test_the_swapped_rotation_order_is_found(monkeypatch):
    """build123d's default Rot(x, y, z) is intrinsic XYZ, OpenSCAD's rotate() extrinsic."""
    def intrinsic(a):
        return Location((0, 0, 0), (0, 0, a) if isinstance(a, (int, float)) else tuple(a))

    monkeypatch.setattr(frames, "rotate", intrinsic)
    report = compare.compare("robot_arm", "rest", whole=None)
    assert report.failed == ["gripper"], report.table()


def test_the_base_turn_is_seen_on_the_base_itself():
    report = compare.compare("robot_arm", "wave", python_pose={"theta": -34.0}, whole=None, parts=["base"])
    assert report.failed == ["base"], report.table()


def test_report_table_and_json_carry_distance_and_tolerance():
    report = compare.compare("robot_arm", "rest", whole=None, parts=["gripper"])
    data = report.as_dict()
    figures = data["parts"][0]["figures"]
    assert {f["name"] for f in figures} == {"vertex openscad->build123d", "vertex build123d->openscad"}
    assert all(f["tolerance"] > 0 and f["value"] >= 0 for f in figures)
    assert "tolerance" in report.table() and "gripper" in report.table()
