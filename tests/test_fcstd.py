"""armature.freecad.fcstd: the parametric FreeCAD document, checked by the real freecadcmd.

The documents of the robot arm, the car and the traffic (every model's with
``ARMATURE_LARGE=1``, the crowd's 1000-figure stadium aside: bench/fcstd.py)
are written once and opened by ONE freecadcmd run, which chooses every
pose of each document's ``Pose`` list, recomputes, and reports every
``App::Part``'s global placement: FreeCAD's own nesting and expressions,
held to the tree's world matrices (``armature tree MODEL --pose P --json``)
to 1e-6 mm.
"""

import json
import os
import time

import numpy as np
import pytest

from armature import models
from armature.freecad import fcstd, third_side
from armature.freecad import plan as fcstd_plan
from armature.hierarchy import joints, poses
from armature.hierarchy.tree import describe

from conftest import model_poses, run_cli, tool

SUITE_COUNTS = {"crowd": [1, 10]}
"""The scenes' documents in the suite: the crowd's stadium (1000 figures) is
bench/fcstd.py's."""

LARGE = os.environ.get("ARMATURE_LARGE") == "1"
MODELS = sorted({m for m, _ in model_poses()}) if LARGE else ["car", "crowd", "humanoid", "robot_arm", "traffic"]
"""The models whose documents the suite writes, opens, poses and compares in
every shipped pose: the robot arm, the car, the humanoid, the traffic and
the crowd (its documents of 1 and 10 figures); with ``ARMATURE_LARGE=1``
every model's (the tray's, the solar system's, the hotel's too). The
humanoid's and the crowd's cost the file 12 s more on one core (25 s -> 37 s,
2026-12-19: their polyhedral torso and head take 0.6 s each to build since
shapes.polyhedron stopped sewing; 10 to 25 s before)."""


@pytest.fixture(scope="session")
def documents(tmp_path_factory):
    """Every model's FCStd documents, written, then opened and posed in every
    pose by one freecadcmd run.

    Returns:
        {"docs": model -> [(path, what FreeCAD reported)], "log": the run's
        log, "seconds": (write, probe)}.
    """
    tool("freecadcmd", "freecad")
    out = tmp_path_factory.mktemp("fcstd")
    started = time.time()
    written = fcstd.write_many([(m, SUITE_COUNTS.get(m)) for m in MODELS], out)
    wrote = time.time() - started
    specs = [
        {"path": str(p), "model": m, "poses": None, "breps": str(out / "breps" / p.stem)}
        for m, paths in written.items()
        for p in paths
    ]
    report, log = fcstd.probe(specs)
    seconds = (wrote, time.time() - started - wrote)
    print(f"fcstd fixture: write {seconds[0]:.1f} s, freecadcmd probe {seconds[1]:.1f} s")
    return {
        "docs": {m: [(p, report[str(p)]) for p in paths] for m, paths in written.items()},
        "log": log,
        "seconds": seconds,
    }


def test_freecad_opens_every_document_without_an_error_line(documents):
    assert fcstd.error_lines(documents["log"]) == []


def _labels(reported, kind):
    return [o["label"] for o in reported["objects"] if o["type"] == kind]


@pytest.mark.parametrize("model", MODELS)
def test_every_node_is_an_app_part_labelled_with_its_name_nested_as_the_tree(documents, model):
    for path, reported in documents["docs"][model]:
        pose_name = reported["enum"][0]
        root = models.get(model).build(poses.resolve(model, pose_name))
        parts = {o["label"]: o for o in reported["objects"] if o["type"] == "App::Part"}
        assert len(parts) == len(_labels(reported, "App::Part")), f"{path.name}: two parts share a label"
        outer = [o for o in parts.values() if o["parent"] is None]
        names = {n.name for n in root.walk()}
        label = fcstd_plan.plan(model, reported["enum"]).as_dict()["label"]  # the plan's (below): FreeCAD's is it
        assert [o["label"] for o in outer] == [label], f"{path.name}: the outermost part is not {label}"
        for node in root.walk():
            assert node.name in parts, f"{path.name}: no App::Part labelled {node.name}"
            up = parts[node.name]["parent"]  # through the node's extra frames (<node>__<joint>) to its parent node
            while up is not None and up not in names:
                up = parts[up]["parent"]
            parent = next((p.name for p in root.walk() if node in p.children), None)
            if node is not root:
                assert up == parent, f"{path.name}: {node.name} hangs from {up}, not {parent}"
            else:
                assert up in (None, model), f"{path.name}: the root {node.name} hangs from {up}"


@pytest.mark.parametrize("model", MODELS)
def test_pose_lists_exactly_the_shipped_poses(documents, model):
    listed = [name for _, reported in documents["docs"][model] for name in reported["enum"]]
    shipped = poses.available(model)
    if model in SUITE_COUNTS:
        shipped = [n for n in shipped if int(poses.resolve(model, n)["count"]) in SUITE_COUNTS[model]]
    assert sorted(listed) == sorted(shipped)
    for _, reported in documents["docs"][model]:
        assert reported["enum"] == [n for n in shipped if n in reported["enum"]], "not in the file's order"
        assert {p: r["chosen"] for p, r in reported["poses"].items()} == {p: p for p in reported["enum"]}


@pytest.mark.parametrize("model", MODELS)
def test_every_pose_places_every_part_where_the_tree_does(documents, model):
    for path, reported in documents["docs"][model]:
        assert reported["poses"], f"{path.name}: no pose recomputed"
        assert fcstd.placement_errors(model, reported) == [], path.name


def test_the_placements_are_armature_tree_s_world_matrices():
    """The world matrices the placements are held to are ``armature tree --json``'s (one pose here)."""
    proc = run_cli("tree", "car", "--pose", "turn_left", "--json")
    assert proc.returncode == 0, proc.stderr
    cli = {d["name"]: np.array(d["world"]) for d in json.loads(proc.stdout)}
    root = models.get("car").build(poses.resolve("car", "turn_left"))
    here = {d["name"]: np.array(d["world"]) for d in describe(root)}
    assert cli.keys() == here.keys() and all(np.allclose(cli[k], here[k], atol=1e-9) for k in cli)


@pytest.mark.parametrize("model", MODELS)
def test_freecad_passes_the_comparison_against_openscad_in_every_pose(documents, model):
    """The third side: each symbol's FreeCAD solid against OpenSCAD's mesh of
    it (the comparison's per-face figures), each part where FreeCAD's
    expressions put it against OpenSCAD's own world matrix."""
    for _path, reported in documents["docs"][model]:
        for pose_name in reported["enum"]:
            report = third_side.pose_report(model, pose_name, reported, poses.resolve(model, pose_name))
            assert report.ok, report.table()
            drawn = {n.name for n in models.get(model).build(poses.resolve(model, pose_name)).walk() if n.drawn}
            assert {p.name for p in report.parts} == drawn


def _frame(job, label):
    return next(f for n in job["nodes"] for f in n["frames"] if f["label"] == label)


def test_a_wrong_cell_or_a_factor_left_out_fails_naming_the_part(tmp_path):
    """Two faults in the robot arm's document: the lower arm's angle bound to
    ``psi``'s cell instead of ``phi``'s, and the upper arm's translation
    (its chain's first factor) left out."""

    def wrong_cell(job):
        frame = _frame(job, "lower_arm")
        frame["expressions"][".Placement.Rotation.Angle"] = "(Pose.psi) * 1 deg"

    def factor_left_out(job):
        frame = _frame(job, "upper_arm")
        for row in frame["matrix"][:3]:
            row[3] = 0.0

    (a,) = fcstd.write("robot_arm", tmp_path / "a", edit=wrong_cell)
    (b,) = fcstd.write("robot_arm", tmp_path / "b", edit=factor_left_out)
    report, _ = fcstd.probe(
        [
            {"path": str(p), "model": "robot_arm", "poses": ["wave"], "breps": str(tmp_path / f"{p.parent.name}-breps")}
            for p in (a, b)
        ]
    )
    errors_a = fcstd.placement_errors("robot_arm", report[str(a)])
    errors_b = fcstd.placement_errors("robot_arm", report[str(b)])
    assert errors_a and "part lower_arm " in errors_a[0], errors_a
    assert not any("part base " in e for e in errors_a)
    assert errors_b and "part upper_arm " in errors_b[0], errors_b
    assert not any("part lower_arm " in e or "part base " in e for e in errors_b)
    wave = poses.resolve("robot_arm", "wave")
    failed_a = third_side.pose_report("robot_arm", "wave", report[str(a)], wave).failed
    failed_b = third_side.pose_report("robot_arm", "wave", report[str(b)], wave).failed
    assert failed_a[0] == "lower_arm" and "base" not in failed_a, failed_a  # the comparison names them too
    assert failed_b[0] == "upper_arm" and "lower_arm" not in failed_b, failed_b


def test_a_scene_s_spacing_is_bound_to_its_cell(documents, tmp_path):
    """The traffic's jam with spacing 300 set in FreeCAD: every car moves where the tree puts it."""
    import shutil

    (doc,) = [p for p, _ in documents["docs"]["traffic"] if p.name == "traffic-count10.FCStd"]
    edited = tmp_path / doc.name
    shutil.copyfile(doc, edited)
    header = fcstd_plan.plan("traffic", ["jam"]).header
    cell = f"{fcstd_plan.column(header.index('spacing'))}3"  # row 3: jam
    report, _ = fcstd.probe([{"path": str(edited), "model": "traffic", "poses": ["jam"], "set": {cell: "300"}}])
    jam = {**poses.resolve("traffic", "jam"), "spacing": 300.0}
    assert fcstd.placement_errors("traffic", report[str(edited)], table={"jam": jam}) == []
    errors = fcstd.placement_errors("traffic", report[str(edited)])  # the file's 225: every car but the first is off
    assert errors and not any("part car0 " in e for e in errors) and any("part car1 " in e for e in errors)


def test_the_joints_sheet_and_the_layouts(documents):
    assert fcstd_plan.layouts("traffic") == {1: ["single"], 10: ["jam", "moving_off"], 3: ["turning"]}
    assert [p.name for p in joints.parameters("robot_arm")] == ["theta", "phi", "psi"]
    plan = fcstd_plan.plan("robot_arm", poses.available("robot_arm"))
    assert plan.header == ["pose", "theta", "phi", "psi"]
    assert [r[0] for r in plan.rows] == poses.available("robot_arm")
    assert plan.joint_rows[1][:5] == ["theta", -180.0, 180.0, 1.0, 0.0]


def test_a_scenes_count_is_its_number_of_instances_and_one_document_one_tree(monkeypatch):
    """A document of a scene holds the poses whose trees have one count of
    instances and the same nodes: a pose of as many instances under other
    names (a hotel of 20 x 10 rooms beside one of 10 x 20) is refused in one line."""
    from armature.models import traffic

    assert fcstd_plan.layouts("crowd") == {
        1: ["single"],
        10: ["small", "small_calm", "small_passed"],
        1000: ["stadium"],
    }
    build = traffic.build

    def renamed(pose):  # moving_off's ten cars named otherwise than the jam's
        root = build(pose)
        if pose["distance"] == 600:
            for n in root.walk():
                n.name = n.name.replace("car", "auto")
        return root

    import dataclasses

    monkeypatch.setattr(traffic, "MODEL", dataclasses.replace(traffic.MODEL, build=renamed))
    with pytest.raises(
        ValueError, match="traffic: the poses jam and moving_off have 10 instances each, but other nodes"
    ):
        fcstd_plan.layouts("traffic")
    with pytest.raises(ValueError, match="traffic: the poses jam, moving_off do not share one count"):
        fcstd_plan.plan("traffic", ["jam", "moving_off"])
    monkeypatch.setattr(traffic, "MODEL", dataclasses.replace(traffic.MODEL, build=build))
    assert fcstd_plan.layouts("traffic") == {1: ["single"], 10: ["jam", "moving_off"], 3: ["turning"]}


def test_a_model_drives_its_formula_joints_from_its_own_module(monkeypatch):
    """A joint driven by no cell (the crowd's arms, a function of ``phase``; the hotel's doors) takes its
    expression from the model's own ``freecad_joint``; without it the plan is refused."""
    import dataclasses

    from armature.models import crowd

    made = fcstd_plan.plan("crowd", ["small"])
    monkeypatch.setattr(crowd, "MODEL", dataclasses.replace(crowd.MODEL, freecad_joint=None))
    with pytest.raises(ValueError, match="joint figure0_torso_turn is driven by torso_turn, not on the sheet"):
        fcstd_plan.plan("crowd", ["small"])
    monkeypatch.setattr(crowd, "MODEL", dataclasses.replace(crowd.MODEL, freecad_joint=crowd.freecad_joint))
    assert fcstd_plan.plan("crowd", ["small"]).nodes == made.nodes


EDITS = {
    "changed": {"C5": "-42"},  # wave's phi (row 5: the 3rd pose), a value within the slider
    "past": {"C5": "95"},  # phi's slider is [-90, 90]
    "text": {"C5": "abc"},
    "empty": {"C5": ""},
    "duplicate": {"A5": "rest"},
    "unknown": {"D1": "omega"},
}
"""Cells of the robot arm's Pose sheet set in FreeCAD, then saved (row 3 is rest)."""


@pytest.fixture(scope="module")
def edited(documents, tmp_path_factory):
    """Copies of the robot arm's document, each with one edit made in FreeCAD and saved."""
    import shutil

    ((original, _),) = documents["docs"]["robot_arm"]
    folder = tmp_path_factory.mktemp("edited")
    paths = {}
    for name in EDITS:
        paths[name] = folder / f"{name}.FCStd"
        shutil.copyfile(original, paths[name])
    fcstd.probe([{"path": str(p), "model": "robot_arm", "poses": [], "set": EDITS[n]} for n, p in paths.items()])
    return paths


def test_a_cell_changed_in_freecad_comes_back_as_exactly_that_change(edited, tmp_path):
    proc = run_cli("poses", "robot_arm", "--from", str(edited["changed"]), "--json")
    assert proc.returncode == 0, proc.stderr
    expected = poses.resolve_all("robot_arm")
    pose_name = list(expected)[2]
    expected[pose_name]["phi"] = -42.0
    assert json.loads(proc.stdout) == expected
    target = tmp_path / "robot_arm.json"
    original = (models.scad("robot_arm").parents[1] / "poses" / "robot_arm.json").read_text()
    target.write_text(original)
    proc = run_cli("poses", "robot_arm", "--from", str(edited["changed"]), "--write", "--poses", str(target))
    assert proc.returncode == 0, proc.stderr
    before, after = json.loads(original), json.loads(target.read_text())
    assert after["animations"] == before["animations"]
    changed = [
        (s, k)
        for s in before["parameterSets"]
        for k in before["parameterSets"][s]
        if before["parameterSets"][s][k] != after["parameterSets"][s][k]
    ]
    assert changed == [(pose_name, "phi")] and after["parameterSets"][pose_name]["phi"] == "-42"
    assert list(after["parameterSets"]) == list(before["parameterSets"])


@pytest.mark.parametrize(
    "edit, words",
    [
        ("past", ["Pose.C5 (phi)", "'wave'", "outside the range of phi"]),
        ("text", ["Pose.C5 (phi)", "'wave'", "not a number"]),
        ("empty", ["Pose.C5 (phi)", "'wave'", "is empty"]),
        ("duplicate", ["Pose.A5", "'rest'", "appears twice"]),
        ("unknown", ["Pose.D1", "'omega'", "no parameter of robot_arm"]),
    ],
)
def test_a_bad_cell_is_refused_in_one_line_naming_file_pose_and_cell(edited, tmp_path, edit, words):
    target = tmp_path / "robot_arm.json"
    original = (models.scad("robot_arm").parents[1] / "poses" / "robot_arm.json").read_text()
    target.write_text(original)
    proc = run_cli("poses", "robot_arm", "--from", str(edited[edit]), "--write", "--poses", str(target))
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and str(edited[edit]) in lines[0], proc.stderr
    for w in words:
        assert w in lines[0], lines[0]
    assert target.read_text() == original
    assert [p.name for p in tmp_path.iterdir()] == ["robot_arm.json"]


@pytest.mark.parametrize("model, label", [("robot_arm", "robot_arm"), ("traffic", "traffic"), ("tray", "tray_model")])
def test_the_outermost_part_is_the_model_unless_a_node_has_its_name(model, label):
    """The traffic's root is named as the model and is the outermost part itself;
    the tray has a node ``tray``, so the outermost part is ``tray_model``."""
    names = poses.available(model)
    if joints.is_scene(model):
        names = next(iter(fcstd_plan.layouts(model).values()))
    plan = fcstd_plan.plan(model, names).as_dict()
    assert plan["label"] == label
    first = plan["nodes"][0]
    merged = first["name"] == model and len(first["frames"]) == 1  # the root is the outermost part
    labels = [f["label"] for n in plan["nodes"] for f in n["frames"] if not (merged and n is first)]
    assert plan["label"] not in labels and len(set(labels)) == len(labels)  # every part's label its own
