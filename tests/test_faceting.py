"""armature.meshes.faceting: the Python rule equals OpenSCAD's own faceting."""

import re

import pytest
import trimesh

from armature import paths
from armature.hierarchy import poses
from armature.meshes import faceting
from armature.scad import csg, openscad


@pytest.mark.parametrize("r", [0.4, 3, 10, 45])
def test_fragments_match_openscads_circles(tmp_path, r):
    scad = tmp_path / "c.scad"
    scad.write_text(f"include <{paths.SCAD_DIR / 'lib' / 'armature.scad'}>\ncylinder(h = 1, r = {r});\n")
    out = tmp_path / "c.stl"
    openscad.run(scad, out)
    mesh = trimesh.load_mesh(out, process=True)
    assert len(mesh.vertices) == 2 * faceting.fragments(r)


def test_settings_equal_the_libs(tmp_path):
    tree = csg.evaluated_tree("robot_arm", poses.resolve("robot_arm", "rest"), show_frames=False)
    found = set(re.findall(r"\$fn = ([\d.]+), \$fa = ([\d.]+), \$fs = ([\d.]+)", tree))
    assert found == {(f"{faceting.FN:g}", f"{faceting.FA:g}", f"{faceting.FS:g}")}


def test_sagitta():
    assert faceting.sagitta(10) == pytest.approx(10 * (1 - __import__("math").cos(__import__("math").pi / 60)))
    assert faceting.surface_bound(10) == pytest.approx(2 * faceting.sagitta(10))
    with pytest.raises(ValueError):
        faceting.fragments(-1)


@pytest.mark.parametrize("r_maj, r_min", [(20, 3), (4, 1), (2, 1)])
def test_a_torus_steps_round_by_its_outer_radius_and_its_tube_by_its_own(tmp_path, r_maj, r_min):
    """rotate_extrude's rule, as torus_bound assumes it: fragments(r_maj + r_min)
    steps round the axis (the outline's largest X), fragments(r_min) round the tube."""
    import numpy as np

    scad = tmp_path / "t.scad"
    scad.write_text(f"include <{paths.SCAD_DIR / 'lib' / 'armature.scad'}>\ntorus(r_maj = {r_maj}, r_min = {r_min});\n")
    out = tmp_path / "t.stl"
    openscad.run(scad, out)
    v = trimesh.load_mesh(out, process=True).vertices
    steps = len(np.unique(np.round(np.degrees(np.arctan2(v[:, 1], v[:, 0])) % 360, 3)))
    assert steps == faceting.fragments(r_maj + r_min)  # not fragments(r_maj): 32 and 26, 19 and 13
    assert len(v) == steps * faceting.fragments(r_min)
