"""armature.meshes.posed (and the export paths it makes): a scene unioned instance pose by
instance pose and streamed equals its union made whole; the 3MF of a large scene
holds symbols once and parts as components; a cached export imports neither
build123d nor trimesh."""

import re
import subprocess
import sys
import zipfile

import numpy as np
import pytest
import trimesh

from armature import models
from armature.exports import export, symbols
from armature.hierarchy import layout, poses
from armature.hierarchy.tree import world_matrices_recursive
from armature.meshes import posed
from armature.scad import csg

from conftest import tool

SCENE = ("crowd", "small")


SAME = 1.0
"""mm3 two STLs of the same 10 figures (588,671 mm3) may differ by: an STL's
corners are float32 (6e-5 mm at 1 m out), and manifold3d meshes a union in
the instance's frame a few facets differently from the world's (measured
0.18 mm3)."""


def _difference(a, b) -> float:
    """The symmetric difference (mm3) of two STL files' solids."""
    from armature.comparison.surfaces import symmetric_difference

    return symmetric_difference(trimesh.load_mesh(a), trimesh.load_mesh(b))


@pytest.fixture(scope="module")
def scene():
    """The small crowd's tree, OpenSCAD's world matrices and its symbol meshes."""
    model, pose_name = SCENE
    pose = poses.resolve(model, pose_name)
    root = models.get(model).build(pose)
    world = {n: f.matrix for n, f in csg.node_frames(model, pose).items()}
    return root, world, posed.cleaned(lambda symbol: symbols.openscad_mesh(model, symbol))


def test_a_scene_streamed_by_instance_pose_is_its_union_made_whole(scene, tmp_path):
    """10 figures in 2 or more instance poses: each pose unioned once, placed per
    figure, streamed, has the facets of one manifold3d union of all 100 placed
    parts (their symmetric difference under 1 mm3), each instance's facets sorted."""
    root, world, mesh = scene
    lay = layout.layout(root, world, lambda s: mesh(s).bounds)
    assert len(lay.instances) == 10 and 2 <= len(lay.groups) < 10
    stl = tmp_path / "by_instance.stl"
    count = posed.write_stl(stl, lay, posed.group_unions(lay, mesh))

    whole = layout.Layout(
        [[layout.Drawn(n.name, n.symbol, world[n.name]) for n in root.walk() if n.drawn]], [("crowd", 0, np.eye(4))]
    )
    reference = tmp_path / "whole.stl"
    assert abs(posed.write_stl(reference, whole, posed.group_unions(whole, mesh)) - count) < 1e-3 * count
    assert _difference(stl, reference) < SAME
    assert trimesh.load_mesh(stl).is_watertight

    data = stl.read_bytes()
    records = [data[i : i + 50] for i in range(84, len(data), 50)]
    size = len(posed.group_unions(layout.Layout([lay.groups[lay.instances[0][1]]], lay.instances[:1]), mesh)[0].faces)
    assert records[:size] == sorted(records[:size]), "an instance's facets are not sorted"
    assert records != sorted(records), "the scene is sorted whole, not instance by instance"


def test_one_instance_placed_wrong_is_seen(scene, tmp_path):
    """The check above can fail: the last figure placed 0.1 mm off is seen."""
    root, world, mesh = scene
    lay = layout.layout(root, world, lambda s: mesh(s).bounds)
    name, group, m = lay.instances[-1]
    moved = m.copy()
    moved[0, 3] += 0.1
    wrong = layout.Layout(lay.groups, [*lay.instances[:-1], (name, group, moved)])
    a, b = tmp_path / "a.stl", tmp_path / "b.stl"
    unions = posed.group_unions(lay, mesh)
    posed.write_stl(a, lay, unions)
    posed.write_stl(b, wrong, unions)
    assert _difference(a, b) > 100 * SAME


def test_a_model_that_is_not_a_scene_is_one_instance():
    root = models.get("robot_arm").build(poses.resolve("robot_arm", "wave"))
    lay = layout.layout(root, world_matrices_recursive(root), lambda s: np.zeros((2, 3)))
    assert len(lay.groups) == 1 and [d.name for d in lay.groups[0]] == ["base", "lower_arm", "upper_arm", "gripper"]
    assert [(name, g) for name, g, _ in lay.instances] == [("base", 0)]
    np.testing.assert_array_equal(lay.instances[0][2], np.eye(4))


def test_instances_that_meet_are_unioned_whole(scene):
    root, world, mesh = scene
    crowded = dict(world)
    onto_figure0 = world["figure0"] @ np.linalg.inv(world["figure1"])
    for n in root.children[1].walk():  # figure1 stands where figure0 does
        crowded[n.name] = onto_figure0 @ world[n.name]
    lay = layout.layout(root, crowded, lambda s: mesh(s).bounds)
    assert len(lay.groups) == 1 and len(lay.groups[0]) == 100
    assert [(name, g) for name, g, _ in lay.instances] == [("crowd", 0)]
    np.testing.assert_array_equal(lay.instances[0][2], np.eye(4))


def test_clean_merges_equal_points_and_drops_zero_area_facets():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1e-9, 0, 0], [2, 0, 0]], dtype=float)
    f = np.array([[0, 2, 1], [4, 1, 3], [0, 3, 2], [1, 2, 3], [0, 1, 5]])
    out = posed.clean(posed.Mesh(v, f))
    assert len(out.vertices) == 4 and len(out.faces) == 4  # 4 == 0 merged; [0, 1, 5] has no area
    assert trimesh.Trimesh(out.vertices, out.faces, process=False).is_watertight


def test_a_large_scenes_3mf_holds_each_symbol_once_and_every_part_as_a_component(monkeypatch, tmp_path):
    """Above export.MESH_PARTS parts (set to 0 here, for the 100 parts of the small
    crowd) the 3MF holds one mesh per symbol and colour and one named component
    per part (the kit writes this XML itself); lib3mf's reader finds the parts by
    name, PrusaSlicer loads 100 manifold objects, and trimesh reads it as the
    same placed parts as the 3MF of one mesh object per part (volume to 1e-6,
    box to 1e-4 mm)."""
    (job,) = export.plan(SCENE[1], SCENE[0])
    export.export(job, tmp_path / "meshes", implementations=("openscad",), formats=("3mf",))
    monkeypatch.setattr(export, "MESH_PARTS", 0)
    export.export(job, tmp_path / "components", implementations=("openscad",), formats=("3mf",))
    name = export.export_name(*SCENE, "openscad", "3mf")
    with zipfile.ZipFile(tmp_path / "components" / name) as z:
        xml = z.read(next(n for n in z.namelist() if n.endswith(".model"))).decode()
    assert xml.count("<mesh>") == 6 and xml.count("<component ") == 100
    root = models.get(SCENE[0]).build(poses.resolve(*SCENE))
    parts = [n.name for n in root.walk() if n.drawn]
    assert re.findall(r'<object id="\d+" name="([^"]+)" type="model"[^>]*>\s*<components>', xml) == parts
    by_part = trimesh.load_scene(tmp_path / "meshes" / name)
    by_symbol = trimesh.load_scene(tmp_path / "components" / name)
    assert len(by_symbol.geometry) == 6 and len(by_part.geometry) == 100
    assert _lib3mf_components(tmp_path / "components" / name) == parts
    info = subprocess.run(
        [tool("prusa-slicer"), "--info", str(tmp_path / "components" / name)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert info.returncode == 0 and info.stdout.count("manifold = yes") == 100, info.stdout[-2000:]
    a, b = by_part.to_mesh(), by_symbol.to_mesh()
    assert b.volume == pytest.approx(a.volume, rel=1e-6)  # float32 corners, placed before or after writing
    np.testing.assert_allclose(a.bounds, b.bounds, atol=1e-4)


def _lib3mf_components(path) -> list[str]:
    """The names of a 3MF's components objects, as lib3mf's reader finds them."""
    import lib3mf

    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    model.QueryReader("3mf").ReadFromFile(str(path))
    found, it = [], model.GetComponentsObjects()
    while it.MoveNext():
        found.append(it.GetCurrentComponentsObject().GetName())
    return found


def test_a_model_unioned_whole_beyond_the_limit_is_refused_by_name(monkeypatch, tmp_path):
    from armature.hierarchy.poses import PoseError

    monkeypatch.setattr(export, "MAX_EXPORT_PARTS", 5)
    (job,) = export.plan("wave", "humanoid")
    with pytest.raises(PoseError, match=r"humanoid.json: set 'wave': that makes 10 parts unioned whole"):
        export.export(job, tmp_path / "out")
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_an_export_whose_symbols_are_cached_imports_neither_build123d_nor_trimesh(tmp_path):
    """A pose edit costs one CSG evaluation and one union: with the symbol meshes
    cached (the first export makes them), ``armature export`` loads neither
    build123d (2 to 4 s to import) nor trimesh (0.7 s)."""
    args = ["export", "humanoid", "wave", "--out", str(tmp_path / "first")]
    code = (
        "import sys; from armature.cli import app; rc = app.main(sys.argv[1:]); "
        "print(rc, 'build123d' in sys.modules, 'trimesh' in sys.modules, file=sys.stderr)"
    )
    first = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True)
    assert first.returncode == 0, first.stderr
    args[-1] = str(tmp_path / "second")
    second = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True)
    assert second.returncode == 0, second.stderr
    assert second.stderr.strip().splitlines()[-1] == "0 False False", second.stderr
    assert len(list((tmp_path / "second").iterdir())) == 4
