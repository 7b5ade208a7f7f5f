"""armature.freecad.fcstd: the parametric FreeCAD document, checked by the real freecadcmd.

Every model's documents (the crowd's of 1 and 10 figures; the stadium's
too with ``ARMATURE_LARGE=1``) are written once and opened by ONE
freecadcmd run, which chooses every pose of each document's ``Pose`` list,
recomputes, and reports every frame's global placement (the model's
``App::Part``, a node's ``App::LinkGroup``): FreeCAD's own nesting and
expressions, held to the tree's world matrices (``armature tree MODEL
--pose P --json``) to 1e-6 mm.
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

LARGE = os.environ.get("ARMATURE_LARGE") == "1"
SUITE_COUNTS = {} if LARGE else {"crowd": [1, 10]}
"""The scenes' documents in the suite: the crowd's stadium (1000 figures) only with ``ARMATURE_LARGE=1``
(and in bench/fcstd.py's table)."""
MODELS = sorted({m for m, _ in model_poses()})
"""The models whose documents the suite writes, opens, poses and compares in
every shipped pose: every model (the crowd's documents of 1 and 10 figures;
its stadium's 1000 with ``ARMATURE_LARGE=1``)."""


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


FRAMES = ("App::Part", "App::LinkGroup")
"""The frames of a document: the model's App::Part, an App::LinkGroup per node and extra frame."""


@pytest.mark.parametrize("model", MODELS)
def test_every_node_is_a_frame_of_its_own_labelled_with_its_name_nested_as_the_tree(documents, model):
    for path, reported in documents["docs"][model]:
        pose_name = reported["enum"][0]
        root = models.get(model).build(poses.resolve(model, pose_name))
        labels = [o["label"] for o in reported["objects"] if o["type"] in FRAMES]
        parts = {o["label"]: o for o in reported["objects"] if o["type"] in FRAMES}
        assert len(parts) == len(labels), f"{path.name}: two frames share a label"
        outer = [o for o in parts.values() if o["parent"] is None]
        names = {n.name for n in root.walk()}
        label = fcstd_plan.plan(model, reported["enum"]).as_dict()["label"]  # the plan's (below): FreeCAD's is it
        assert [o["label"] for o in outer] == [label], f"{path.name}: the outermost part is not {label}"
        apps = [o["label"] for o in reported["objects"] if o["type"] == "App::Part"]
        assert apps == [label], f"{path.name}: App::Parts {apps}: each brings an App::Origin of six"
        parent_of = {c.name: n.name for n in root.walk() for c in n.children}
        for node in root.walk():
            assert node.name in parts, f"{path.name}: no frame labelled {node.name}"
            up = parts[node.name]["parent"]  # through the node's extra frames (<node>__<joint>) to its parent node
            while up is not None and up not in names:
                up = parts[up]["parent"]
            parent = parent_of.get(node.name)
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
            pose = poses.resolve(model, pose_name)
            report = third_side.pose_report(model, pose_name, reported, pose)
            assert report.ok, report.table()
            drawn = {n.name for n in models.get(model).build(pose).walk() if n.drawn}
            sampled = third_side.sampled_nodes(model, pose)  # a scene past 50 instances: its sample in full
            assert {p.name for p in report.parts} == (drawn if sampled is None else drawn & sampled)


def test_a_scene_past_the_sample_shows_its_sample_in_full_and_names_any_other_part_out_of_place(documents, monkeypatch):
    """The crowd's 10 figures as a scene of more instances than the sample. The sample: the first instance
    of each instance pose (the small wave's four: columns 0, 1, 2 and the still rest), then others spread
    evenly. Held to the calm pose instead, with a sample of one: figure0 in full, every other part's
    placement checked, and the swinging arms of figures 1 and 2, outside the sample, named all the same."""
    monkeypatch.setattr(third_side, "SAMPLE", 3)
    small = third_side.sampled_nodes("crowd", poses.resolve("crowd", "small"))
    assert small is not None and {n.split("_", 1)[0] for n in small} == {"figure0", "figure1", "figure2"}
    monkeypatch.setattr(third_side, "SAMPLE", 5)
    five = third_side.sampled_nodes("crowd", poses.resolve("crowd", "small"))
    assert five is not None and {n.split("_", 1)[0] for n in five} == {
        "figure0", "figure1", "figure2", "figure3", "figure4"  # the four poses' first, then the rest spread (one: its first)
    }  # fmt: skip
    ((_, doc),) = [(p, r) for p, r in documents["docs"]["crowd"] if "small" in r["enum"]]
    monkeypatch.setattr(third_side, "SAMPLE", 1)
    report = third_side.pose_report("crowd", "small", doc, poses.resolve("crowd", "small_calm"))
    arms = {
        f"figure{i}_{side}_{seg}_arm" for i in (0, 1, 2) for side in ("left", "right") for seg in ("upper", "lower")
    }
    assert set(report.failed) == arms, report.failed
    figure0 = {p.name for p in report.parts if p.name.startswith("figure0_")}
    assert len(figure0) == 10 and {p.name for p in report.parts} == arms | figure0
    assert "1 instance in full; the placements of 82 more parts within tolerance" in report.pose, report.pose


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


@pytest.mark.parametrize(
    "model, label, merged",
    [("robot_arm", "robot_arm", False), ("traffic", "traffic", True), ("tray", "tray_model", False)],
)
def test_the_outermost_part_is_the_model_unless_a_node_has_its_name(model, label, merged):
    """The traffic's root is named as the model and is the outermost part itself;
    the tray has a node ``tray``, so the outermost part is ``tray_model``; a root that draws would keep a
    frame of its own (a symbol is an element of LinkGroups)."""
    names = poses.available(model)
    if joints.is_scene(model):
        names = next(iter(fcstd_plan.layouts(model).values()))
    plan = fcstd_plan.plan(model, names).as_dict()
    assert plan["label"] == label
    first = plan["nodes"][0]
    assert plan["merged"] == merged  # the root is the outermost part
    drawing = {**first, "symbol": "a_symbol"}
    assert not fcstd_plan.root_merged(model, [drawing, *plan["nodes"][1:]])
    labels = [f["label"] for n in plan["nodes"] for f in n["frames"] if not (merged and n is first)]
    assert plan["label"] not in labels and len(set(labels)) == len(labels)  # every part's label its own
