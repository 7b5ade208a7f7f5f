"""armature.models.crowd and armature.comparison.scene: a stadium wave of humanoids,
compared symbol by symbol, node by node and instance pose by instance pose."""

import itertools

import numpy as np
import pytest

from armature.comparison import compare, figures, scene
from armature.hierarchy import joints, layout, poses
from armature.hierarchy.tree import world_matrices_recursive
from armature.models import crowd
from armature.scad import csg

from conftest import edit_once, scad_copy


def test_the_crowd_has_the_issues_parameters_and_a_stadium_of_1000():
    names = {p.name: p for p in joints.parameters("crowd")}
    assert set(names) == {"count", "spacing", "phase"}
    assert [p.name for p in joints.joints("crowd")] == ["phase"]
    assert names["count"].maximum == 1000
    assert poses.resolve("crowd", "stadium")["count"] == 1000
    assert poses.resolve("crowd", "small")["count"] == 10


def test_the_wave_swings_each_columns_arms_in_turn():
    """At phase 90 the first column is at the crest, each next one 20 degrees
    of phase behind, the columns the wave has not reached at rest; a column's
    figures, row after row, are posed alike."""
    swing = [crowd.wave_swing(90, c) for c in range(crowd.COLUMNS)]
    assert swing[0] == pytest.approx(crowd.WAVE_SWING)
    assert all(a > b for a, b in itertools.pairwise(swing[:5]))
    assert swing[5:] == [0.0] * (crowd.COLUMNS - 5)
    assert crowd.wave_swing(90 + 180 + 1, 0) == pytest.approx(0.0, abs=1e-9)  # passed: down again
    root = crowd.build(poses.resolve("crowd", "stadium"))
    world = world_matrices_recursive(root)
    groups = layout.instance_poses(root, world)
    assert groups is not None
    assert sum(len(g.instances) for g in groups) == 1000
    assert 2 < len(groups) <= crowd.COLUMNS
    # figure 17 and figure 57 stand in one column, one row apart
    assert np.allclose(world["figure57"][:3, 3] - world["figure17"][:3, 3], (-100, 0, 0))
    assert any({"figure17", "figure57"} <= set(g.instances) for g in groups)


def test_openscads_frames_are_pythons_for_every_figure():
    """OpenSCAD's own world matrix of every node of the 1000 figures (its CSG
    tree) is the Python tree's, to the CSG file's 6 significant digits."""
    pose = poses.resolve("crowd", "stadium")
    frames = csg.node_frames("crowd", pose)
    world = world_matrices_recursive(crowd.build(pose))
    assert len(frames) == len(world) == 1 + 1000 * 11
    for name, frame in frames.items():
        assert np.allclose(frame.matrix, world[name], atol=compare.placement_tolerance(world[name][None, :3, 3])), name


def test_one_joint_of_one_figure_among_1000_off_on_one_side_is_found(tmp_path, monkeypatch):
    """Figure 537's left elbow bent 1 degree in the .scad file alone: the
    comparison of the stadium (its 10,000 parts; the whole is the next
    test's) fails on that figure's forearm's placement, and on nothing else."""
    old = "humanoid(left_shoulder = swing, right_shoulder = swing,"
    edit_once(scad_copy(tmp_path, monkeypatch) / "crowd.scad", old, old + " left_elbow = i == 537 ? 1 : 0,")
    report = compare.compare("crowd", "stadium", whole=None)
    assert report.failed == ["figure537_left_lower_arm"], report.failed[:10]
    (part,) = [p for p in report.parts if not p.ok]
    assert part.failed_figures == [figures.PLACEMENT_FIGURE]
    assert len(report.parts) == 10000


def _instances(raw):
    from armature.exports import symbols

    pose = poses.validate("crowd", "three", raw, "<test>")
    root = crowd.build(pose)
    world = world_matrices_recursive(root)
    nodes = {n.name: n for n in root.walk()}
    scad_world = {n: f.matrix for n, f in csg.node_frames("crowd", pose).items()}
    scad_mesh = lambda n: symbols.openscad_symbol("crowd", nodes[n].symbol)  # noqa: E731
    py_mesh = lambda n: compare.symbol_mesh(nodes[n].shape)  # noqa: E731
    return root, world, scad_world, scad_mesh, py_mesh


def test_the_whole_by_instance_pose_fails_on_a_moved_node_and_gives_way_where_instances_meet():
    """The scene's whole, pose by pose (as shipped it passes: test_compare's
    crowd poses): OpenSCAD's head of the first figure of a pose moved
    0.1 mm (its placement figure aside) fails both surface figures; and two
    figures' boxes meeting hand the whole back to one union (``None``)."""
    root, world, scad_world, scad_mesh, py_mesh = _instances({"count": 3, "spacing": 100, "phase": 20})
    groups = layout.instance_poses(root, world)
    assert groups is not None
    assert [len(g.instances) for g in groups] == [1, 2]  # figure 0 on the wave, 1 and 2 at rest
    moved = dict(scad_world)
    shift = np.eye(4)
    shift[0, 3] = 0.1
    moved["figure0_head"] = shift @ moved["figure0_head"]
    bad = scene.compare_instances(groups[:1], root, world, moved, scad_mesh, py_mesh, compare.WHOLE_SAMPLE_SPACING)
    assert bad is not None
    assert set(bad.failed_figures) >= set(figures.SURFACE_FIGURES), bad.figures
    assert bad.name == "whole (by instance pose: 1 of 1 instances)"
    crowded = dict(scad_world)
    crowded["figure1_torso"] = scad_world["figure0_torso"]
    assert (
        scene.compare_instances(groups, root, world, crowded, scad_mesh, py_mesh, compare.WHOLE_SAMPLE_SPACING) is None
    )
