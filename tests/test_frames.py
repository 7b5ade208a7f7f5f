"""armature.hierarchy.frames: translate/rotate equal OpenSCAD's, and the rotation-order trap."""

import numpy as np
from build123d import Rot

from armature.hierarchy import frames
from armature.scad import csg, openscad

ANGLES = [(30, 40, 50), (90, -90, 0), (-120, 15, 170), (0, 0, 33)]


def test_rotate_equals_openscads_matrices(tmp_path):
    scad = tmp_path / "r.scad"
    scad.write_text(
        "".join(f'translate([1, 2, 3]) rotate([{x}, {y}, {z}]) text("r{i}@r");\n' for i, (x, y, z) in enumerate(ANGLES))
    )
    out = tmp_path / "r.csg"
    openscad.run(scad, out)
    found = {f.name: f.matrix for f in csg.parse_frames(out.read_text())}
    for i, a in enumerate(ANGLES):
        ours = frames.matrix(frames.translate((1, 2, 3)) * frames.rotate(a))
        np.testing.assert_allclose(ours, found[f"r{i}"], atol=2e-6)


def test_reference_values_and_the_trap():
    x_axis = (1, 0, 0, 1)
    np.testing.assert_allclose(
        frames.matrix(frames.rotate((30, 40, 50))) @ x_axis, (0.4924, 0.5868, -0.6428, 1), atol=1e-4
    )
    np.testing.assert_allclose(frames.matrix(Rot(30, 40, 50)) @ x_axis, (0.4924, 0.8700, 0.0252, 1), atol=1e-4)


def test_single_number_turns_about_z():
    np.testing.assert_allclose(frames.matrix(frames.rotate(90)) @ (1, 0, 0, 1), (0, 1, 0, 1), atol=1e-12)


def test_numpy_placements_equal_the_locations_build123d_makes_of_them():
    """A :class:`frames.Place` is numpy; its :meth:`to_location` is build123d's
    own Location of the same factors (and a joint's, OCCT's gp_Trsf): the
    two agree to 1e-12, so a tree needs no build123d for its matrices."""
    chain = (
        [frames.translate((1, -2, 3))]
        + [frames.rotate(a) for a in ANGLES]
        + [frames.turn("j", 37, (0, 0.6, 0.8)).place, frames.slide("s", 12.5, (1, 0, 0)).place]
    )
    place = frames.compose(chain)
    np.testing.assert_allclose(place.matrix, frames.matrix(place.to_location()), atol=1e-12)
    for factor in chain:
        np.testing.assert_allclose(factor.matrix, frames.matrix(factor.to_location()), atol=1e-12)
    joint = frames.turn("k", -71, (0, 1, 0))
    np.testing.assert_allclose(joint.place.matrix, frames.matrix(joint.location), atol=1e-12)
