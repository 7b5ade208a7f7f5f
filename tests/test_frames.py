"""armature.frames: translate/rotate equal OpenSCAD's, and the rotation-order trap."""

import numpy as np
from build123d import Rot

from armature import csg, frames, openscad

ANGLES = [(30, 40, 50), (90, -90, 0), (-120, 15, 170), (0, 0, 33)]


def test_rotate_equals_openscads_matrices(tmp_path):
    scad = tmp_path / "r.scad"
    scad.write_text("".join(
        f'translate([1, 2, 3]) rotate([{x}, {y}, {z}]) text("r{i}@r");\n' for i, (x, y, z) in enumerate(ANGLES)))
    out = tmp_path / "r.csg"
    openscad.run(scad, out)
    found = {f.name: f.matrix for f in csg.parse_frames(out.read_text())}
    for i, a in enumerate(ANGLES):
        ours = frames.matrix(frames.translate((1, 2, 3)) * frames.rotate(a))
        np.testing.assert_allclose(ours, found[f"r{i}"], atol=2e-6)


def test_reference_values_and_the_trap():
    x_axis = (1, 0, 0, 1)
    np.testing.assert_allclose(frames.matrix(frames.rotate((30, 40, 50))) @ x_axis,
                               (0.4924, 0.5868, -0.6428, 1), atol=1e-4)
    np.testing.assert_allclose(frames.matrix(Rot(30, 40, 50)) @ x_axis, (0.4924, 0.8700, 0.0252, 1), atol=1e-4)


def test_single_number_turns_about_z():
    np.testing.assert_allclose(frames.matrix(frames.rotate(90)) @ (1, 0, 0, 1), (0, 1, 0, 1), atol=1e-12)
