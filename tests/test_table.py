"""armature.hierarchy.table: the linear model table, from Python and from OpenSCAD's own tree."""

import numpy as np
import pytest

from armature import models
from armature.hierarchy import frames, poses, table
from armature.scad import csg

from conftest import model_poses


@pytest.mark.parametrize("angles", [(30, 40, 50), (0, 90, 0), (-170, -20, 95), (10, -90, 30)])
@pytest.mark.parametrize("scale", [(1, 1, 1), (2, 0.5, 3), (-1, 1, 1)])
def test_decompose_inverts_compose(angles, scale):
    m = table.compose(scale, angles, (1.5, -2, 3))
    s, r, t = table.decompose(m)
    np.testing.assert_allclose(s, scale, atol=1e-6)
    np.testing.assert_allclose(t, (1.5, -2, 3), atol=1e-6)
    np.testing.assert_allclose(table.compose(s, r, t), m, atol=1e-5)


def test_rotate_columns_are_openscads_rotate():
    m = frames.matrix(frames.rotate((30, 40, 50)))
    assert table.decompose(m)[1] == pytest.approx((30, 40, 50), abs=1e-6)


def test_decompose_refuses_a_degenerate_matrix():
    with pytest.raises(ValueError, match="degenerate"):
        table.decompose(np.diag([1, 0, 1, 1]))


@pytest.mark.parametrize("model, pose_name", model_poses())
def test_python_table_equals_openscads_row_by_row(model, pose_name):
    pose = poses.resolve(model, pose_name)
    ours, theirs = table.of_tree(models.get(model).build(pose)), csg.table(model, pose)
    assert [(r.node, r.symbol) for r in ours] == [(r.node, r.symbol) for r in theirs]
    for a, b in zip(ours, theirs):
        np.testing.assert_allclose(a.scale, b.scale, atol=1e-4, err_msg=a.node)
        np.testing.assert_allclose(a.translate, b.translate, atol=2e-3, err_msg=a.node)
        np.testing.assert_allclose(a.matrix()[:3, :3], b.matrix()[:3, :3], atol=1e-4, err_msg=a.node)


def test_format_has_the_lectures_columns():
    text = table.format_table(table.of_tree(models.get("robot_arm").build(poses.resolve("robot_arm", "wave"))))
    head = text.splitlines()[0]
    for column in ("symbol", "scale", "rotate", "translate"):
        assert column in head
    assert len(text.splitlines()) == 5
