"""armature.comparison.mismatch: a mismatch's picture shows where a part is off and which way.

The worst point, the offset and the turn are found from both meshes of a
part (the elbow 1 degree off on one side), and the camera is placed so the
offset lies in the image plane. tests/test_report.py renders the pictures.
"""

from __future__ import annotations

import numpy as np
import pytest

from armature.comparison import compare, mismatch


def test_the_offset_is_measured_where_it_is_largest_and_points_the_right_way():
    """build123d's elbow 1 degree further than OpenSCAD's: the worst point is
    at the far end of the arm, the offset is the rotation's own (towards +X),
    the turn is found about the elbow's axis, and the camera looks along it."""
    r = compare.compare("robot_arm", "rest", python_pose={"psi": 1.0}, whole=None, parts=["gripper"], keep_meshes=True)
    (gripper,) = r.parts
    where = mismatch.locate(r, "gripper")
    assert np.linalg.norm(where.point - where.other) == pytest.approx(where.figure.value, rel=1e-3)
    assert where.figure.value == max(f.value for f in gripper.figures if f.where is not None)
    # rest pose: the elbow turns about Y; +1 degree moves the far end towards +X
    assert abs(where.vector[1]) < 0.05 * np.linalg.norm(where.vector) and where.vector[0] > 0, where.vector
    assert where.turned and where.angle == pytest.approx(1.0, abs=0.02)
    assert where.axis @ [0, 1, 0] == pytest.approx(1.0, abs=1e-3)  # +1 degree about +Y, right-handed
    meshes = r.meshes["gripper"]
    direction = mismatch.view_direction(
        np.vstack([m.vertices for m in meshes]), where.vector, where.point - meshes[0].vertices.mean(axis=0), where.axis
    )
    assert abs(direction @ where.vector) < 1e-9 * np.linalg.norm(where.vector)  # the offset lies in the image
    assert abs(direction[1]) > 0.999  # the camera looks along the elbow's axis


@pytest.mark.parametrize(
    "axis, degrees, shift",
    [((0, 0, 1), 1.0, (0, 0, 0)), ((1, 2, 3), 0.5, (0.3, -0.2, 0.1)), ((1, 0, 0), 0.0, (0.5, 0, 0))],
)
def test_rotation_axis_finds_the_turn_between_two_meshes(axis, degrees, shift):
    """Iterative closest points between two meshes of different tessellation
    (as OpenSCAD's and OCCT's are): a turn is found with its axis, a pure
    shift is no turn."""
    import trimesh

    scad = trimesh.creation.box((60, 12, 8))
    b123d = trimesh.creation.box((60, 12, 8)).subdivide().subdivide()
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    turn = trimesh.transformations.rotation_matrix(np.radians(degrees), axis, point=(-30, 0, 0))
    turn[:3, 3] += shift
    b123d.apply_transform(turn)
    found, angle = mismatch.rotation_axis((scad, b123d))
    assert angle == pytest.approx(degrees, abs=0.02)
    if degrees:
        assert found @ axis == pytest.approx(1.0, abs=1e-3)
    else:
        assert angle < mismatch.MIN_TURN_DEGREES


@pytest.mark.parametrize("seed", range(20))
def test_the_view_is_perpendicular_to_the_offset(seed):
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(50, 3)) * [40, 5, 3] @ np.linalg.qr(rng.normal(size=(3, 3)))[0]
    vector, outward, turn = rng.normal(size=3), rng.normal(size=3), rng.normal(size=3)
    d = mismatch.view_direction(points, vector, outward, turn / np.linalg.norm(turn) if seed % 2 else None)
    assert np.linalg.norm(d) == pytest.approx(1)
    assert abs(d @ vector) < 1e-9 * np.linalg.norm(vector)
    assert d @ outward + 0.25 * d @ mismatch.ISO >= 0  # seen from the side the worst point stands out on
