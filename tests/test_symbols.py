"""armature.exports.symbols: symbol meshes rendered once, placed by OpenSCAD's own matrices,
equal to OpenSCAD's own render of the whole model."""

import shutil
from pathlib import Path

import numpy as np
import pytest

from armature import models
from armature.comparison import surfaces
from armature.exports import symbols
from armature.hierarchy import poses
from armature.meshes import posed
from armature.meshes.mesh import read
from armature.scad import openscad

from conftest import ROOT, format_models, suite_pose

# The run's one kit cache (conftest.kit_cache), not one of this module's own:
# every symbol's key is the content of the files it comes from, so a mesh
# another test cached is the one this module would render (and rendering every
# model's symbols again would cost the run seconds a model).


TURNED = {"robot_arm": "fold", "car": "turn_left", "humanoid": "cheer", "traffic": "turning", "crowd": "single"}
"""A pose of each model with its joints well turned. (Not the car's and the
traffic's far drives: OpenSCAD's CSG tree prints 6 significant digits, so a
car 1000 mm out is placed to 0.005 mm, and the instanced mesh drifts by that.)"""


def _last_pose(model: str) -> str:
    return TURNED.get(model) or poses.available(model)[-1]


@pytest.mark.parametrize("model", format_models())
def test_the_instanced_mesh_is_openscads_own_render(model, tmp_path):
    """Each node's symbol mesh times OpenSCAD's world matrix of the node,
    unioned with manifold3d, against OpenSCAD's render of the whole posed
    model: the same surface to 1e-3 mm, the same volume to the files' float32 rounding."""
    pose = suite_pose(model, _last_pose(model))
    instanced = symbols.instanced_openscad(model, pose)
    out = tmp_path / "whole.stl"
    openscad.run(models.scad(model), out, pose)
    whole = read(out)
    assert instanced.is_watertight
    assert surfaces.vertex_distances(instanced.vertices, whole).max() < 1e-3
    assert surfaces.vertex_distances(whole.vertices, instanced).max() < 1e-3
    assert np.abs(instanced.bounds - whole.bounds).max() < 1e-3
    # both are float32 binary STL: each coordinate rounded by up to 2**-24 of the extent, so the volume by up
    # to the area times that (a thin model's volume is small beside its area: no bound relative to the volume)
    rounding = whole.area * np.abs(whole.bounds).max() * 2.0**-24
    assert abs(instanced.volume - whole.volume) <= rounding, (instanced.volume, whole.volume, rounding)
    (a, _), (b, _) = posed.solid(instanced), posed.solid(whole)
    sym = (a - b).volume() + (b - a).volume()
    assert sym < 1e-4 * whole.area  # a mean gap under 0.1 um


def test_two_asking_for_one_symbol_at_once_render_it_once(monkeypatch, tmp_path):
    """Two threads (as two workers of the suite, or two exports) asking for the
    same uncached symbol at the same moment: one OpenSCAD run, the other waits on
    the symbol's lock and reads its mesh; two symbols still render side by side."""
    from concurrent.futures import ThreadPoolExecutor

    monkeypatch.setenv("ARMATURE_CACHE", str(tmp_path / "cache"))
    rendered: list[str] = []
    real = openscad.run

    def counted(scad, out, *args, **kwargs):  # the real OpenSCAD, its runs counted
        rendered.append(Path(out).stem)
        return real(scad, out, *args, **kwargs)

    monkeypatch.setattr(openscad, "run", counted)
    asked = ["wheel", "wheel", "chassis", "wheel"]
    with ThreadPoolExecutor(max_workers=len(asked)) as pool:
        meshes = list(pool.map(lambda s: symbols.openscad_symbol("car", s), asked))
    assert sorted(rendered) == ["chassis", "wheel"]
    assert all(np.array_equal(m.vertices, meshes[0].vertices) for m in (meshes[1], meshes[3]))


def test_a_cached_symbol_is_not_rendered_again(monkeypatch):
    first = symbols.openscad_symbol("car", "wheel")

    def no_openscad(*args, **kwargs):
        raise AssertionError("OpenSCAD ran for a cached symbol")

    monkeypatch.setattr(openscad, "run", no_openscad)
    again = symbols.openscad_symbol("car", "wheel")
    assert np.array_equal(again.vertices, first.vertices) and np.array_equal(again.faces, first.faces)


def test_the_key_follows_the_content_of_every_file_a_symbol_comes_from(tmp_path):
    copy = tmp_path / "scad"
    shutil.copytree(ROOT / "scad", copy)
    scad = copy / "traffic.scad"
    assert {p.name for p in symbols.scad_sources(scad)} == {"traffic.scad", "car.scad", "armature.scad"}
    before = symbols.openscad_key("traffic", "wheel", scad)
    assert symbols.openscad_key("traffic", "wheel", scad) == before
    lib = copy / "lib" / "armature.scad"
    lib.write_text(lib.read_text() + "\n// an edit two includes away\n")
    assert symbols.openscad_key("traffic", "wheel", scad) != before
    assert symbols.openscad_key("traffic", "chassis", scad) != symbols.openscad_key("traffic", "wheel", scad)


def test_a_source_edit_in_any_package_changes_the_keys_that_come_from_it(tmp_path, monkeypatch):
    """The package's modules copied, one module of each package (and a top-level one) edited in turn: the kept
    results' key follows every edit; a build123d mesh's key follows an edit in the twin's packages and the
    top-level modules, and no other (an edit of the command line keeps every mesh)."""
    copy = tmp_path / "armature"
    shutil.copytree(symbols.PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(symbols, "PACKAGE", copy)
    digest = symbols.kit_digest.__wrapped__  # the run's own is computed once (functools.cache)
    mesh, kept = symbols.build123d_key("robot_arm", "base"), digest()
    folders = [copy, *sorted(p for p in copy.iterdir() if (p / "__init__.py").is_file())]
    assert {f.name for f in folders} >= {"armature", *symbols.TWIN_PACKAGES, "cli", "comparison", "scad"}
    for folder in folders:
        module = sorted(folder.glob("*.py"))[-1]
        original = module.read_bytes()
        module.write_bytes(original + b"\n# an edit\n")
        edited_mesh, edited_kept = symbols.build123d_key("robot_arm", "base"), digest()
        module.write_bytes(original)
        assert edited_kept != kept, module
        assert (edited_mesh != mesh) == (folder == copy or folder.name in symbols.TWIN_PACKAGES), module


def test_the_twin_imports_only_the_packages_its_key_covers():
    """Every module of the twin's packages imports only from them and the kit's top-level modules, so
    :func:`armature.exports.symbols.twin_sources` covers every file a build123d mesh comes from."""
    import grimp

    graph = grimp.build_graph("armature")
    top = {p.stem for p in symbols.PACKAGE.glob("*.py")} - {"__init__", "__main__"}
    allowed = {*symbols.TWIN_PACKAGES, *top}
    outside = sorted(
        (module, imported)
        for module in graph.modules
        if module.split(".")[1:2] and module.split(".")[1] in symbols.TWIN_PACKAGES
        for imported in graph.find_modules_directly_imported_by(module)
        if imported.startswith("armature.") and imported.split(".")[1] not in allowed
    )
    assert not outside, outside


def test_frame_only_nodes_have_no_symbol_mesh():
    instances = symbols.openscad_instances("traffic", poses.resolve("traffic", "single"))
    assert {i.symbol for i in instances} == {"chassis", "wheel"}
    assert len(instances) == 5
    with pytest.raises(KeyError, match="car"):
        symbols.shape_module("traffic", "car")


def test_the_build123d_symbol_is_the_node_solid_meshed_once(monkeypatch):
    """The cached mesh of a symbol is OCCT's mesh of a node's solid, placed
    by the Python tree's world matrix it lies on the posed part; a second call
    meshes nothing."""
    from armature.hierarchy import tree
    from armature.meshes import faceting, mesh

    wheel = symbols.build123d_symbol("car", "wheel")
    root = models.get("car").build(poses.resolve("car", "reverse"))
    world = tree.world_matrices_recursive(root)
    node = root.find("front_left_wheel")
    posed = tree.posed_parts(root)["front_left_wheel"]
    placed = symbols.place(wheel, world[node.name])
    exact = mesh.tessellate(posed)
    assert surfaces.vertex_distances(placed.vertices, exact).max() < 1e-6 + 2 * faceting.TESSELLATION_TOLERANCE
    assert placed.volume == pytest.approx(exact.volume, rel=1e-6)

    monkeypatch.setattr(mesh, "tessellate", lambda *a, **k: pytest.fail("meshed a cached symbol"))
    again = symbols.build123d_symbol("car", "wheel")
    assert np.array_equal(again.vertices, wheel.vertices)


def test_a_solids_faced_mesh_is_made_once_a_run_keyed_by_its_geometry(monkeypatch, tmp_path):
    """The build123d side of a symbol (its faced mesh and tolerance) is made
    once and kept for every process that asks with the same geometry (the
    suite's other worker, a command in a copy): asked again with this process's
    memory cleared, nothing is meshed; a solid of other geometry is meshed."""
    from build123d import Box

    from armature.comparison import compare

    monkeypatch.setenv("ARMATURE_CACHE", str(tmp_path / "cache"))
    first, _ = compare.symbol_mesh(Box(10, 20, 30))
    monkeypatch.setattr(compare, "_SYMBOL_MESHES", {})  # as a process of its own

    def meshed(shape):
        raise AssertionError("meshed a solid whose faced mesh was kept")

    monkeypatch.setattr(compare, "tessellate_faces", meshed)
    again, _ = compare.symbol_mesh(Box(10, 20, 30))  # another solid, the same geometry
    assert np.array_equal(again.mesh.vertices, first.mesh.vertices) and np.array_equal(
        again.face_index, first.face_index
    )
    with pytest.raises(AssertionError, match="meshed a solid"):
        compare.symbol_mesh(Box(10, 20, 31))
