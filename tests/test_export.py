"""armature.exports.export: the files per model and pose, watertight, named parts, atomic."""

import functools
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
import trimesh

from armature import models
from armature.comparison import figures, seams, surfaces
from armature.exports import export
from armature.hierarchy import poses

from conftest import cli_main, export_pose, format_models, snapshot, suite_pose

PARTS = {"base", "lower_arm", "upper_arm", "gripper"}
POSE = export_pose("robot_arm")


@pytest.fixture
def robot_arm_wave(exported):
    """The session's export of the robot arm (shared with test_printable): (folder, files)."""
    files = list(exported("robot_arm").values())
    return files[0].parent, files


def _3mf_objects(path):
    with zipfile.ZipFile(path) as z:
        model = next(n for n in z.namelist() if n.endswith(".model"))
        root = ET.fromstring(z.read(model))
    return [o for o in root.iter() if o.tag.endswith("}object")], root


def test_writes_four_named_files(robot_arm_wave):
    out, written = robot_arm_wave
    assert sorted(p.name for p in written) == sorted(
        f"robot_arm-{POSE}-{i}.{e}" for i in ("openscad", "build123d") for e in ("stl", "3mf")
    )
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in written)


@pytest.mark.parametrize("impl", ["openscad", "build123d"])
def test_stl_is_watertight_and_one_body(robot_arm_wave, impl):
    out, _ = robot_arm_wave
    mesh = trimesh.load_mesh(out / f"robot_arm-{POSE}-{impl}.stl", process=True)
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume > 0
    assert len(mesh.split(only_watertight=False)) == 1


def test_build123d_3mf_has_one_named_object_per_part(robot_arm_wave):
    out, _ = robot_arm_wave
    objects, root = _3mf_objects(out / f"robot_arm-{POSE}-build123d.3mf")
    by_id = {o.get("id"): o for o in objects}
    built = [by_id[item.get("objectid")] for item in root.iter() if item.tag.endswith("}item")]
    assert sorted(o.get("name") for o in built) == sorted(PARTS)
    assert all(any(c.tag.endswith("}mesh") for c in o) for o in built)
    assert root.get("unit") == "millimeter"
    scene = trimesh.load_scene(out / f"robot_arm-{POSE}-build123d.3mf")
    assert all(g.is_watertight for g in scene.geometry.values())


def _named_colours(path):
    """Object name -> display colour of every build item of a 3MF."""
    objects, root = _3mf_objects(path)
    by_id = {o.get("id"): o for o in objects}
    colours = {}
    for group in (e for e in root.iter() if e.tag.endswith("}basematerials")):
        for i, base in enumerate(c for c in group if c.tag.endswith("}base")):
            colours[(group.get("id"), str(i))] = base.get("displaycolor")
    built = [by_id[item.get("objectid")] for item in root.iter() if item.tag.endswith("}item")]
    return {o.get("name"): colours[(o.get("pid"), o.get("pindex"))] for o in built}


@pytest.mark.parametrize("model", format_models())
def test_openscad_3mf_has_the_parts_named_and_coloured_as_build123d(model, exported):
    """One object per part, OpenSCAD's own mesh of it, with the build123d 3MF's names and colours."""
    files = exported(model)
    root = models.get(model).build(suite_pose(model, export_pose(model)))
    parts = [n.name for n in root.walk() if n.shape is not None]
    ours = _named_colours(files["openscad.3mf"])
    assert sorted(ours) == sorted(parts)
    assert ours == _named_colours(files["build123d.3mf"])
    _, xml = _3mf_objects(files["openscad.3mf"])
    assert xml.get("unit") == "millimeter"
    scene = trimesh.load_scene(files["openscad.3mf"], process=False)
    assert sorted(scene.geometry) == sorted(parts)
    for name, mesh in scene.geometry.items():
        mesh.merge_vertices()
        assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0, name


AGREED = format_models([m for m in models.names() if m != "crowd"])
"""The models whose exported STLs are compared against OCCT's fused solid
here: not the crowd, whose one-figure export pose is the humanoid's parts
under prefixed names (15 s for what the humanoid's already shows; the
crowd's wholes are compared pose by pose in test_compare). The union of
every model's OpenSCAD 3MF, the crowd's too, is compared below."""


@functools.cache
def _build123d_whole(model: str):
    """build123d's whole of the model's export pose: (its placed symbols, their
    union, OpenSCAD's parts), made once a worker: the tests below read it,
    none changes it."""
    from armature.comparison import compare
    from armature.comparison.whole import PlacedSymbol, union_faced
    from armature.hierarchy.tree import world_matrices_recursive

    pose = suite_pose(model, export_pose(model))
    root = models.get(model).build(pose)
    world = world_matrices_recursive(root)
    placed = [
        PlacedSymbol(n.name, *compare.symbol_mesh(n.shape), world[n.name]) for n in root.walk() if n.shape is not None
    ]
    return placed, union_faced(placed), compare.openscad_parts(model, pose, [p.name for p in placed])


@pytest.mark.parametrize("model", format_models())
def test_the_union_of_the_openscad_3mfs_parts_agrees_with_build123d(model, exported):
    """manifold3d's union of the OpenSCAD 3MF's objects against build123d's
    whole (the union of its placed symbols, :mod:`armature.comparison.whole`, OCCT's
    fused solid to within the deflection: test_whole): the comparison the
    whole STL passes (test_exported_whole_meshes_agree)."""
    from armature.comparison import compare

    files = exported(model)
    scene = trimesh.load_scene(files["openscad.3mf"], process=False)
    meshes = []
    for mesh in scene.geometry.values():
        mesh.merge_vertices()
        meshes.append(mesh)
    placed, whole, scad_parts = _build123d_whole(model)
    report = seams.compare_whole(
        "whole (openscad 3mf)", surfaces.union_meshes(meshes), whole, placed, scad_parts, compare.WHOLE_SAMPLE_SPACING
    )
    assert report.ok, [(f.name, f.value, f.tolerance, f.kind) for f in report.figures]


def test_plan_refuses_before_anything_is_written(exports_dir, pose_file):
    before = snapshot(exports_dir)
    with pytest.raises(poses.PoseError, match="no model has this pose"):
        export.plan("moonwalk")
    with pytest.raises(ValueError, match="needs a model"):
        export.plan("wave", None, pose_file({}))
    with pytest.raises(KeyError, match="unknown model"):
        export.plan("wave", "spaceship")
    assert snapshot(exports_dir) == before


def test_plan_finds_every_model_with_the_pose():
    assert "robot_arm" in [job.model for job in export.plan("wave")]


@pytest.mark.parametrize("model", AGREED)
def test_exported_whole_meshes_agree(model, exported, record):
    """OpenSCAD's union of the whole model, read back from the exported STL,
    against build123d's whole (as the per-pose comparison makes it); and
    build123d's exported STL is OCCT's fused solid's mesh: two meshes of one
    exact surface, each within its deflection of it, so every point of one
    within the sum of the other (plus the float32 file's precision and
    export.EXPORT_SEAM, where the union's seams stray), both ways, and the
    volumes apart by at most the area times the export's deflection. The
    mesh comparison CI prints."""
    from armature.comparison import compare
    from armature.comparison.tolerance import FILE_PRECISION
    from armature.hierarchy.tree import posed_parts
    from armature.meshes.faceting import TESSELLATION_TOLERANCE
    from armature.meshes.mesh import read, surface_samples, tessellate
    from armature.solids.shapes import union

    files = exported(model)
    placed, whole, scad_parts = _build123d_whole(model)
    report = seams.compare_whole(
        "whole (openscad)", read(files["openscad.stl"]), whole, placed, scad_parts, compare.WHOLE_SAMPLE_SPACING
    )
    record(figures.Report(model, export_pose(model) + " (export)", [], report))
    print(model, "\n".join(f"  {f.name}: {f.value:.5f} <= {f.tolerance:.5f}" for f in report.figures))
    assert report.ok, [(f.name, f.value, f.tolerance, f.kind, f.where) for f in report.figures]
    fused = union(list(posed_parts(models.get(model).build(suite_pose(model, export_pose(model)))).values()))
    exported_b123d, faced = read(files["build123d.stl"]), tessellate(fused)
    bound = TESSELLATION_TOLERANCE + export.EXPORT_DEFLECTION[0] + export.EXPORT_SEAM + FILE_PRECISION
    assert exported_b123d.is_watertight
    assert abs(exported_b123d.volume - faced.volume) <= faced.area * export.EXPORT_DEFLECTION[0]
    np.testing.assert_allclose(exported_b123d.bounds, faced.bounds, atol=bound)
    for a, b in ((exported_b123d, faced), (faced, exported_b123d)):
        assert surfaces.vertex_distances(surface_samples(a, 1.0)[0], b).max() <= bound


def test_a_coarser_deflection_is_asked_for_by_option_and_a_bad_one_refused(tmp_path, capsys):
    """``--deflection 0.5``: fewer triangles than the default (0.1 mm),
    ``--deflection 0.02`` (the comparison's) more; nonsense refused in one
    line, exit 2, nothing written. (``cli.main`` in this process: the same
    code as the command.)"""
    base = ("export", "robot_arm", "rest", "--only", "build123d", "--out")
    assert cli_main(*base, str(tmp_path / "default")) == 0
    assert cli_main(*base, str(tmp_path / "coarse"), "--deflection", "0.5") == 0
    assert cli_main(*base, str(tmp_path / "fine"), "--deflection", "0.02") == 0
    faces = {
        k: len(trimesh.load_mesh(tmp_path / k / "robot_arm-rest-build123d.stl").faces)
        for k in ("default", "coarse", "fine")
    }
    assert faces["fine"] > 1.5 * faces["default"] and faces["default"] > faces["coarse"], faces
    capsys.readouterr()
    for bad in ("0", "nan", "ten"):
        assert cli_main(*base, str(tmp_path / "bad"), "--deflection", bad) == 2
        err = capsys.readouterr().err
        assert "--deflection" in err and len(err.strip().splitlines()) <= 2, err  # usage line, then the error
        assert not (tmp_path / "bad").exists()


def test_an_unwritable_exports_folder_is_a_clear_error_before_any_work(tmp_path):
    from conftest import run_cli

    blocker = tmp_path / "exports"
    blocker.write_text("a file where the folder should be")
    proc = run_cli("export", "robot_arm", "wave", "--out", str(blocker / "robot"))
    assert proc.returncode == 2
    line = proc.stderr.strip()
    assert line == (
        f"armature: error: cannot write to {blocker / 'robot'}: Not a directory; choose another "
        "folder (--out DIR, or OUT=DIR for make) or make it writable"
    )


def test_the_default_deflection_is_the_exports_own_and_a_finer_one_the_comparisons():
    """The exports' default mesh is coarser than the comparison's; a
    ``--deflection`` at least as coarse takes the exports' angle, a finer one
    the comparison's (``0.02`` is the comparison's own mesh)."""
    from armature.meshes import faceting

    assert export.deflection(None) == export.EXPORT_DEFLECTION == (0.1, export.COARSE_ANGULAR)
    assert export.EXPORT_DEFLECTION[0] > faceting.TESSELLATION_TOLERANCE
    assert export.deflection(0.5) == (0.5, export.COARSE_ANGULAR)
    assert export.deflection(0.02) == (faceting.TESSELLATION_TOLERANCE, faceting.ANGULAR_TOLERANCE)


@pytest.mark.parametrize("model", format_models())
def test_the_build123d_export_has_at_most_twice_openscads_triangles(model, exported):
    """The exports' own tessellation (export.EXPORT_DEFLECTION) is within twice
    OpenSCAD's triangle count for the same model and pose (the comparison's
    0.02 mm mesh is 5.2 times a humanoid's), and no coarser than half of it."""
    files = exported(model)
    counts = {impl: len(trimesh.load_mesh(files[f"{impl}.stl"]).faces) for impl in ("openscad", "build123d")}
    assert 0.5 * counts["openscad"] <= counts["build123d"] <= 2 * counts["openscad"], counts


def test_the_build123d_side_stops_at_its_next_symbol_when_told(tmp_path):
    """``export`` hands build123d's side a checkpoint (a signal, or OpenSCAD's
    side failed): raised at a symbol, nothing more is built nor written."""
    from armature import atomic

    (job,) = export.plan(POSE, "robot_arm")
    calls: list[int | str] = []

    def checkpoint():
        calls.append(len(calls))
        if len(calls) == 2:
            raise atomic.Cancelled("stopped")

    with pytest.raises(atomic.Cancelled):
        export.export_build123d(job, tmp_path, formats=("stl", "3mf", "step"), checkpoint=checkpoint)
    assert calls == [0, 1] and list(tmp_path.iterdir()) == []
    export.export_build123d(job, tmp_path, formats=("step",), checkpoint=lambda: calls.append("step"))
    assert calls[-1] == "step" and [p.name for p in tmp_path.iterdir()] == [f"robot_arm-{POSE}-build123d.step"]
