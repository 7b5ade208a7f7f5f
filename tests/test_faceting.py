"""armature.faceting: the Python rule equals OpenSCAD's own faceting."""

import re

import pytest
import trimesh

from armature import csg, faceting, openscad, paths, poses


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
