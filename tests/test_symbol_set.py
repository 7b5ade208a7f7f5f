"""The lecture's symbol set beyond boxes, cylinders, cones and spheres: tube,
torus, geosphere and teapot, drawn by scad/lib/armature.scad and built by
armature.solids.shapes, compared mesh against mesh as a model's parts are
(surfaces.compare_shape: both surface figures and the symmetric difference,
each point held to its own face's tolerance). Each fault test changes ONE
side and requires the samples of the face kind the fault is on to fail.
An OpenSCAD source is rendered once a test session (about 1 s each)."""

import numpy as np
import pytest
import trimesh

from armature import paths
from armature.comparison import figures, surfaces
from armature.meshes.mesh import read
from armature.scad import openscad
from armature.scad.engines import OpenSCADError
from armature.solids import polyhedra, shapes

LIB = paths.SCAD_DIR / "lib" / "armature.scad"


@pytest.fixture(scope="module")
def render(tmp_path_factory):
    """source -> OpenSCAD's mesh of ``include <lib> source``, each rendered once."""
    done: dict[str, trimesh.Trimesh] = {}

    def get(source: str, lib=LIB) -> trimesh.Trimesh:
        key = f"{lib}\n{source}"
        if key not in done:
            folder = tmp_path_factory.mktemp("symbol")
            (folder / "symbol.scad").write_text(f"include <{lib}>\n{source}\n")
            openscad.run(folder / "symbol.scad", folder / "symbol.stl")
            done[key] = read(folder / "symbol.stl")
        return done[key]

    return get


def _failing_kinds(report: figures.PartReport) -> set[str]:
    """The face kinds whose samples failed, either way (a kind's edge band counts as the kind)."""
    return {r.kind.removesuffix(" near curved edge") for r in report.kinds if not r.ok}


def _figures(report: figures.PartReport) -> list:
    return [(f.name, f.value, f.tolerance, f.kind) for f in report.figures]


SYMBOLS = {
    "tube": (
        "tube(h = 20, r = 10, ir = 8, center = true);",
        lambda: shapes.tube(20, 10, 8, center=True),
        {"cylinder", "plane"},
    ),
    "torus": ("torus(r_maj = 20, r_min = 4);", lambda: shapes.torus(20, 4), {"torus"}),
    "small_torus": ("torus(r_maj = 2, r_min = 1);", lambda: shapes.torus(2, 1), {"torus"}),  # 19 x 7 facets
    "geosphere": ("geosphere(r = 10, subdivisions = 2);", lambda: shapes.geosphere(10, 2), {"plane"}),
    "teapot": ("teapot(size = 20);", lambda: shapes.teapot(20), {"plane", "cylinder", "cone", "torus", "sphere"}),
}


@pytest.mark.parametrize("name", list(SYMBOLS))
def test_each_symbol_agrees(render, name):
    source, make, kinds = SYMBOLS[name]
    report = surfaces.compare_shape(name, render(source), make())
    assert report.ok, _figures(report)
    assert {r.kind.removesuffix(" near curved edge") for r in report.kinds} == kinds


def test_the_geosphere_is_the_same_polyhedron_on_both_sides(render):
    """Corner for corner: OpenSCAD's mesh has exactly the Python triangles' corners."""
    mesh = render("geosphere(r = 10, subdivisions = 2);")
    ours = np.unique(np.round(np.array(polyhedra.geosphere_triangles(10, 2)).reshape(-1, 3), 4), axis=0)
    theirs = np.unique(np.round(mesh.vertices, 4), axis=0)
    assert len(mesh.faces) == 20 * 4**2 and len(ours) == 10 * 4**2 + 2
    assert np.array_equal(ours, theirs)


@pytest.mark.parametrize(
    "source, make, kind",
    [
        # the torus 0.2 mm farther out in OpenSCAD only (its tolerance is 0.07 mm)
        ("torus(r_maj = 20.2, r_min = 4);", lambda: shapes.torus(20, 4), "torus"),
        # its tube 0.2 mm thinner in build123d only
        ("torus(r_maj = 20, r_min = 4);", lambda: shapes.torus(20, 3.8), "torus"),
        # the bore 0.2 mm wider in OpenSCAD only (the cylinder's tolerance is 0.02 mm)
        ("tube(h = 20, r = 10, ir = 8.2, center = true);", lambda: shapes.tube(20, 10, 8, center=True), "cylinder"),
        # the geosphere 0.05 mm larger in OpenSCAD only: planes, held to 0.002 mm
        ("geosphere(r = 10.05, subdivisions = 2);", lambda: shapes.geosphere(10, 2), "plane"),
        # one subdivision fewer in build123d: the same sphere, other planes
        ("geosphere(r = 10, subdivisions = 2);", lambda: shapes.geosphere(10, 1), "plane"),
    ],
    ids=["torus_out", "torus_thin", "bore_wide", "geosphere_big", "geosphere_coarse"],
)
def test_a_one_sided_change_fails_on_its_own_face_kind(render, source, make, kind):
    report = surfaces.compare_shape("symbol", render(source), make())
    assert set(report.failed_figures) & set(figures.SURFACE_FIGURES), _figures(report)
    assert kind in _failing_kinds(report), (report.kinds, _figures(report))


def test_the_teapots_handle_edited_in_the_lib_alone_fails_on_the_torus(tmp_path, render):
    """The handle's tube 0.3 mm thicker in a copy of scad/lib/armature.scad
    only: the torus's samples fail (and the cut ends' planes, which grew)."""
    lib = tmp_path / "armature.scad"
    old = "torus(r_maj = 0.4 * s, r_min = 0.08 * s)"
    text = LIB.read_text()
    assert text.count(old) == 1
    lib.write_text(text.replace(old, "torus(r_maj = 0.4 * s, r_min = 0.08 * s + 0.3)"))
    report = surfaces.compare_shape("teapot", render("teapot(size = 20);", lib), shapes.teapot(20))
    assert set(report.failed_figures) & set(figures.SURFACE_FIGURES), _figures(report)
    assert "torus" in _failing_kinds(report) <= {"torus", "plane"}, report.kinds


@pytest.mark.parametrize(
    "call",
    [
        lambda: shapes.tube(10, 5, 5),
        lambda: shapes.tube(0, 5, 1),
        lambda: shapes.torus(3, 3),
        lambda: shapes.geosphere(10, 6),
        lambda: shapes.geosphere(10, 1.5),
        lambda: shapes.geosphere(0),
        lambda: shapes.teapot(-1),
    ],
)
def test_bad_arguments_are_refused_in_python(call):
    with pytest.raises(ValueError):
        call()


def test_bad_arguments_are_refused_in_openscad(render):
    with pytest.raises(OpenSCADError, match="need h > 0 and 0 < ir < r"):
        render("tube(h = 10, r = 5, ir = 5);")
