"""armature.comparison.compare: the two implementations agree, and the comparison can fail.

The fault tests change ONE side only and require the comparison to report
exactly the parts the fault moves, naming them, and, where a test is about
one figure, exactly that figure. Each figure of the comparison (per part and
whole: both surface figures and the symmetric difference) has a test in
which it alone fails.
"""

import json
import shutil

import pytest
import trimesh
from build123d import Location

from armature import models, paths
from armature.comparison import compare, surfaces
from armature.comparison import report as reports
from armature.comparison.figures import PLACEMENT_FIGURE, SURFACE_FIGURES, VOLUME_FIGURE
from armature.comparison.tolerance import FILE_PRECISION
from armature.hierarchy import frames, joints, poses
from armature.models import humanoid, robot_arm
from armature.scad import engine_choice
from armature.solids.shapes import cube, union

from conftest import (
    REPORTS,
    checkout_copy,
    edit_once,
    export_pose,
    format_models,
    model_poses,
    run_in_copy,
    scad_copy,
)

A_TO_B, B_TO_A = SURFACE_FIGURES
PLANE_LIMIT = 0.005
"""A plane that meets no curved edge is held to at most this (mm)."""

CGAL_WHOLE = {"robot_arm": "openscad", "car": "openscad"}
"""Where 2021.01's whole CGAL union is cheap enough for the suite (a few
seconds); the humanoid's takes 30-70 s and a scene's more: their wholes are
held against the union of the CGAL part meshes."""


@pytest.mark.parametrize("model, pose_name", model_poses())
def test_every_model_in_every_pose_agrees(model, pose_name, record):
    """Every part, then the whole against the union of OpenSCAD's parts; the
    whole against OpenSCAD's own render is held in test_export (one pose a
    model: that render is the slow CGAL union). A mismatch writes its report
    and pictures to reports/<model>-<pose>/ and names them."""
    scene = joints.is_scene(model)
    # A scene's whole is compared instance pose by instance pose (armature.comparison.scene).
    report = compare.compare(model, pose_name, whole="parts", keep_meshes=True)
    try:
        written = [] if report.ok else reports.write(report, REPORTS / f"{model}-{pose_name}")
    finally:
        report.meshes = {}  # the session keeps the report for its summary, not the meshes
        record(report)
    if not report.ok:
        pytest.fail(
            f"{model} {pose_name}: out of tolerance: {', '.join(report.failed)}\n"
            + "\n".join(f"  see {p}" for p in written)
            + "\n"
            + report.table(),
            pytrace=False,
        )
    assert report.whole is not None and report.whole.ok
    assert report.whole.name.startswith("whole (by instance pose") == scene, report.whole.name
    for part in report.parts:
        assert [f.name for f in part.figures] == [A_TO_B, B_TO_A, VOLUME_FIGURE, PLACEMENT_FIGURE]
        for f in part.figures:
            assert 0 <= f.value <= f.tolerance, (part.name, f)
        assert part.distance.tolerance < 0.5, part.name
        # each side's samples cover its own vertices (the teapot's polyhedral body gives build123d
        # more vertices than a small part's OpenSCAD samples: the sides are held each to its own)
        assert part.samples[0] > part.vertices[0] and part.samples[1] > part.vertices[1], (
            "the samples cover more than the vertices"
        )
        for row in part.kinds:  # a plane that meets no curved edge: the files' precision
            if row.kind == "plane":
                assert row.tolerance[1] <= PLANE_LIMIT, (part.name, row)


GUI_MODELS = format_models([m for m in models.names() if m != "crowd"])
"""Every model but the crowd, whose shape modules are the humanoid's (held
here) and whose frames come from 2021.01's CSG tree in every comparison."""


@pytest.mark.parametrize("model", GUI_MODELS)
def test_the_gui_engine_agrees_too(model, record):
    """The suite renders with the fast engine; here OpenSCAD 2021.01's CGAL, the
    GUI's engine, draws every model in one pose, held to the same comparison,
    so the GUI never drifts from the exports."""
    pose_name = export_pose(model)
    with engine_choice.using("cgal"):
        assert engine_choice.choose().engine.version[:2] == (2021, 1)
        report = record(compare.compare(model, pose_name, whole=CGAL_WHOLE.get(model, "parts")))
    report.pose = f"{pose_name} (CGAL)"
    assert report.ok, report.table()
    assert report.whole is not None and report.whole.ok


# -- the faults of the earlier versions: joints, links, rotation order -------------------


def test_a_one_degree_joint_error_on_one_side_is_found():
    """The placement alone fails: the symbols agree, the upper arm and the
    gripper are placed 1 degree apart."""
    report = compare.compare("robot_arm", "wave", python_pose={"psi": -49.0}, whole="parts")
    assert report.failed == ["upper_arm", "gripper", "whole"], report.table()
    assert "upper_arm" in report.table() and "MISMATCH" in report.table()
    for part in report.parts[2:]:
        assert part.failed_figures == [PLACEMENT_FIGURE], part.figures
        assert part.figure(PLACEMENT_FIGURE).value > 0.5  # about 80 mm x 1 degree


def test_a_half_millimetre_link_error_on_one_side_is_found():
    report = compare.compare("robot_arm", "reach", openscad_overrides={"LOWER_ARM_LENGTH": 100.5}, whole="parts")
    assert report.failed == ["lower_arm", "upper_arm", "gripper", "whole"], report.table()
    lower = next(p for p in report.parts if p.name == "lower_arm")
    assert lower.distance.value == pytest.approx(0.5, abs=0.05)


def test_the_swapped_rotation_order_is_found(monkeypatch):
    """build123d's default Rot(x, y, z) is intrinsic XYZ, OpenSCAD's rotate() extrinsic."""

    def intrinsic(a):
        return frames.from_location(Location((0, 0, 0), (0, 0, a) if isinstance(a, (int, float)) else tuple(a)))

    monkeypatch.setattr(frames, "rotate", intrinsic)
    report = compare.compare("robot_arm", "rest", whole=None)
    assert report.failed == ["gripper"], report.table()


def test_the_base_turn_is_seen_on_the_base_itself():
    report = compare.compare("robot_arm", "wave", python_pose={"theta": -34.0}, whole=None, parts=["base"])
    assert report.failed == ["base"], report.table()


# -- features in one implementation only: holes, slots, a removed nose, a moved face -------


def _compare_cli(root, *args):
    """``armature compare`` run from the edited copy (its py/ and its scad/)."""
    return run_in_copy(root, "-m", "armature", "compare", *args, "--json")


def _failed_parts(proc):
    assert proc.returncode == 1, proc.stdout[-3000:] + proc.stderr[-3000:]
    (report,) = json.loads(proc.stdout)
    return [p for p in report["failed"] if p != "whole"], report


def test_a_2_mm_hole_through_the_base_plate_in_the_scad_alone_is_found(tmp_path, monkeypatch):
    """The blind spot of a vertex comparison: the hole's vertices lie on faces
    both meshes have. Drilled in scad/robot_arm.scad only (read from a copy by
    this process: conftest.scad_copy)."""
    edit_once(
        scad_copy(tmp_path, monkeypatch) / "robot_arm.scad",
        "    cylinder(h = BASE_PLATE_HEIGHT, r = BASE_RADIUS);\n",
        "    difference() {\n        cylinder(h = BASE_PLATE_HEIGHT, r = BASE_RADIUS);\n"
        "        translate([35, 0, -1]) cylinder(h = BASE_PLATE_HEIGHT + 2, r = 1);\n    }\n",
    )
    report = compare.compare("robot_arm", "wave", whole="parts")
    assert report.failed == ["base", "whole"]
    (base,) = [p for p in report.parts if p.name == "base"]
    assert set(base.failed_figures) == {A_TO_B, B_TO_A}, base.figures  # the walls, and the plate over the hole
    assert VOLUME_FIGURE not in base.failed_figures, "37.7 mm3 hides in the volume bound: the surfaces find it"


def test_a_2_by_2_mm_slot_through_the_car_body_in_car_py_alone_is_found(tmp_path):
    root = checkout_copy(tmp_path)
    edit_once(
        root / "py" / "armature" / "models" / "car.py",
        "    return union(pieces)\n",
        "    slot = frames.translate((40, 0, BODY_BOTTOM + BODY_SIZE[2] / 2)) * cube((2, 2, BODY_SIZE[2] + 2),"
        " center=True)\n    return union(pieces).cut(slot)\n",
    )
    failed, _report = _failed_parts(_compare_cli(root, "car", "cruise", "--whole", "parts"))
    assert failed == ["chassis"]


def test_the_nose_removed_on_one_side_is_found(monkeypatch):
    monkeypatch.setattr(
        humanoid,
        "_head_shape",
        lambda: frames.translate((0, 0, humanoid.HEAD_CENTER)) * humanoid.ellipsoid(humanoid.HEAD_RADII),
    )
    report = compare.compare("humanoid", "stand", whole=None, parts=["head", "torso"])
    assert report.failed == ["head"], report.table()
    assert A_TO_B in report.parts[0].failed_figures  # OpenSCAD's nose lies far from build123d's head


def test_a_flat_face_moved_by_0_05_mm_on_one_side_is_found():
    """Each finger 0.05 mm out, in OpenSCAD only: the gripper is all planes,
    held to the files' precision, not to the worst curved face of the arm."""
    report = compare.compare(
        "robot_arm", "wave", openscad_overrides={"GRIP_OPENING": robot_arm.GRIP_OPENING + 0.1}, whole=None
    )
    assert report.failed == ["gripper"], report.table()
    gripper = report.parts[-1]
    assert {A_TO_B, B_TO_A} <= set(gripper.failed_figures)
    for name in (A_TO_B, B_TO_A):
        f = gripper.figure(name)
        assert f.kind == "plane" and f.tolerance <= PLANE_LIMIT
        assert f.value == pytest.approx(0.05, abs=0.01)


def test_the_report_shows_the_tolerance_per_face_kind():
    report = compare.compare("robot_arm", "wave", whole=None)
    kinds = {k["kind"]: k for k in report.face_kinds()}
    assert {"plane", "cylinder", "plane near curved edge"} <= set(kinds)
    assert kinds["plane"]["tolerance"] == [FILE_PRECISION, FILE_PRECISION]
    assert kinds["cylinder"]["tolerance"][1] > 10 * FILE_PRECISION
    gripper = next(p for p in report.parts if p.name == "gripper")
    assert {r.kind for r in gripper.kinds} == {"plane"}  # a flat-faced part
    assert all(r.tolerance[1] <= PLANE_LIMIT for r in gripper.kinds)
    text = report.table()
    assert "tolerance per face kind" in text and "plane near curved edge" in text


# -- each figure alone ---------------------------------------------------------------


def _scad_copy(tmp_path, monkeypatch, old, new, model="robot_arm"):
    """The model's .scad edited in a copy of scad/ that the kit then reads."""
    scad_dir = tmp_path / "scad"
    shutil.copytree(paths.SCAD_DIR, scad_dir, symlinks=True)
    edit_once(scad_dir / f"{model}.scad", old, new)
    monkeypatch.setattr(paths, "SCAD_DIR", scad_dir)
    return scad_dir


STRAY = "translate([0, 0, 30]) cube(1);"  # 1 mm3, 9 mm off the gripper's jaws
"""A stray body far from every surface: 1 mm3 is inside every volume bound."""


def test_part_surface_openscad_to_build123d_alone_fails(tmp_path, monkeypatch):
    """A stray 1 mm cube in OpenSCAD's gripper only: build123d's surface is
    all on OpenSCAD's, the volumes agree within the bound; one figure sees it."""
    _scad_copy(
        tmp_path,
        monkeypatch,
        "    translate([0, -PALM_SIZE[1] / 2, -PALM_SIZE[2] / 2]) cube(PALM_SIZE);\n",
        f"    translate([0, -PALM_SIZE[1] / 2, -PALM_SIZE[2] / 2]) cube(PALM_SIZE);\n    {STRAY}\n",
    )
    report = compare.compare("robot_arm", "wave", whole=None)
    assert report.failed == ["gripper"], report.table()
    assert report.parts[-1].failed_figures == [A_TO_B]


def test_part_surface_build123d_to_openscad_alone_fails(monkeypatch):
    stray = frames.translate((0, 0, 30)) * cube((1, 1, 1))
    shape = robot_arm._gripper_shape()
    monkeypatch.setattr(robot_arm, "_gripper_shape", lambda: shape.fuse(stray))
    report = compare.compare("robot_arm", "wave", whole=None)
    assert report.failed == ["gripper"], report.table()
    assert report.parts[-1].failed_figures == [B_TO_A]


def _openscad_posed(model, pose_name, parts):
    """OpenSCAD's posed parts, name -> mesh: each symbol's mesh (the run's, cached: the instanced mesh is
    OpenSCAD's own render of the part, test_symbols) placed by OpenSCAD's world matrix of the node (one CSG
    run for all of them)."""
    from armature.exports import symbols

    placed = compare.openscad_parts(model, poses.resolve(model, pose_name), list(parts))
    assert sorted(placed) == sorted(parts), f"OpenSCAD's tree lacks {sorted(set(parts) - set(placed))}"
    return {n: symbols.place(mesh, matrix) for n, (mesh, matrix) in placed.items()}


def _inside_out(mesh):
    return trimesh.Trimesh(mesh.vertices, mesh.faces[:, ::-1], process=False)


def test_part_symmetric_difference_alone_fails():
    """An inside-out mesh lies exactly on the other surface: only the volume sees it."""
    from armature.hierarchy.tree import posed_parts

    solid = posed_parts(robot_arm.build(poses.resolve("robot_arm", "wave")))["upper_arm"]
    report = surfaces.compare_shape(
        "upper_arm", _inside_out(_openscad_posed("robot_arm", "wave", ["upper_arm"])["upper_arm"]), solid
    )
    assert report.failed_figures == [VOLUME_FIGURE], report.figures


def test_whole_surface_openscad_to_build123d_alone_fails(tmp_path, monkeypatch):
    """Geometry OpenSCAD draws only in the whole model (outside every part):
    every part agrees; the whole's first figure alone fails."""
    _scad_copy(
        tmp_path,
        monkeypatch,
        "robot_arm(theta, phi, psi);\n",
        'robot_arm(theta, phi, psi);\nif (part == "all") translate([0, 0, -10]) cube(1);\n',
    )
    report = compare.compare("robot_arm", "wave", whole="openscad")
    assert report.failed == ["whole"], report.table()
    assert report.whole is not None and report.whole.failed_figures == [A_TO_B]


def test_whole_surface_build123d_to_openscad_alone_fails():
    from armature.hierarchy.tree import posed_parts

    solids = posed_parts(robot_arm.build(poses.resolve("robot_arm", "wave")))
    scad_whole = surfaces.union_meshes(list(_openscad_posed("robot_arm", "wave", solids).values()))
    fused = union([*list(solids.values()), frames.translate((0, 0, -10)) * cube((1, 1, 1))])
    report = surfaces.compare_shape("whole", scad_whole, fused, compare.WHOLE_SAMPLE_SPACING)
    assert report.failed_figures == [B_TO_A], report.figures


def test_whole_symmetric_difference_alone_fails():
    from armature.hierarchy.tree import posed_parts

    solids = posed_parts(robot_arm.build(poses.resolve("robot_arm", "wave")))
    scad_whole = surfaces.union_meshes(list(_openscad_posed("robot_arm", "wave", solids).values()))
    report = surfaces.compare_shape(
        "whole", _inside_out(scad_whole), union(list(solids.values())), compare.WHOLE_SAMPLE_SPACING
    )
    assert report.failed_figures == [VOLUME_FIGURE], report.figures


GRIPPER = '        node("gripper") _gripper_shape();\n'
WHOLE_ONLY = {
    "a part left out": (GRIPPER, '        if (part != "all" || show_frames) node("gripper") _gripper_shape();\n'),
    "a part moved": (
        GRIPPER,
        '        node("gripper") translate(part == "all" ? [0, 0, 0.05] : [0, 0, 0]) _gripper_shape();\n',
    ),
    "a hole": (
        "robot_arm(theta, phi, psi);\n",
        'difference() { robot_arm(theta, phi, psi); if (part == "all") translate([35, 0, -1]) cylinder(h = 14, r = 1); }\n',
    ),
    "a void": (
        "robot_arm(theta, phi, psi);\n",
        'difference() { robot_arm(theta, phi, psi); if (part == "all") translate([0, 0, 6]) sphere(r = 3); }\n',
    ),
}
"""Faults in OpenSCAD's whole model only (``part == "all"``), its parts as they
were: the gripper left out of the union or moved 0.05 mm in it, a 2 mm hole
through the base plate, a 6 mm void inside it."""


@pytest.mark.parametrize("fault", list(WHOLE_ONLY))
def test_a_fault_in_openscads_whole_alone_fails_the_whole(fault, tmp_path, monkeypatch):
    """Where the whole is held by the parts that meet (armature.comparison.seams)
    it still sees what only the whole has: every part agrees, the whole fails."""
    _scad_copy(tmp_path, monkeypatch, *WHOLE_ONLY[fault])
    report = compare.compare("robot_arm", "wave", whole="openscad")
    assert report.failed == ["whole"], report.table()
    assert report.whole is not None and report.whole.failed_figures, report.table()


def test_a_part_left_out_of_build123ds_union_alone_fails_the_whole(monkeypatch):
    """build123d's whole without the gripper (its part compared as ever):
    the whole fails, both surface figures, and nothing else."""
    from armature.comparison import whole

    real = whole.union_faced
    monkeypatch.setattr(whole, "union_faced", lambda placed: real([p for p in placed if p.name != "gripper"]))
    report = compare.compare("robot_arm", "wave", whole="parts")
    assert report.failed == ["whole"], report.table()
    assert report.whole is not None
    assert set(SURFACE_FIGURES) <= set(report.whole.failed_figures), report.table()


def test_report_table_and_json_carry_every_figure():
    report = compare.compare("robot_arm", "rest", whole=None, parts=["gripper"])
    data = report.as_dict()
    figures = data["parts"][0]["figures"]
    assert [f["name"] for f in figures] == [A_TO_B, B_TO_A, VOLUME_FIGURE, PLACEMENT_FIGURE]
    assert all(f["tolerance"] > 0 and f["value"] >= 0 and f["ok"] for f in figures)
    assert figures[0]["kind"] == "plane" and len(figures[0]["where"]) == 3
    assert data["tolerance_per_face_kind"][0]["kind"] == "plane"
    assert "tolerance" in report.table() and "gripper" in report.table()
