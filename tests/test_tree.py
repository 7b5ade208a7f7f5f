"""armature.hierarchy.tree: the model tree, both traversals, the assembly, OpenSCAD's own matrices."""

import numpy as np
import pytest

from armature import models
from armature.hierarchy import joints, poses
from armature.hierarchy.frames import matrix
from armature.hierarchy.tree import Node, to_assembly, world_locations, world_matrices_recursive, world_matrices_stack
from armature.scad import csg

from conftest import model_poses

MATRIX_ATOL = 1e-4  # csg numbers have 6 significant digits
TRANSLATION_ATOL = 2e-3


def _tree(model, pose_name):
    return models.get(model).build(poses.resolve(model, pose_name))


def test_robot_arm_tree_is_the_lectures_chain():
    root = _tree("robot_arm", "rest")
    assert [n.name for n in root.walk()] == ["base", "lower_arm", "upper_arm", "gripper"]
    assert root.find("upper_arm").children[0].name == "gripper"


@pytest.mark.parametrize("model, pose_name", model_poses())
def test_recursive_and_stack_traversals_agree(model, pose_name):
    root = _tree(model, pose_name)
    rec, stack = world_matrices_recursive(root), world_matrices_stack(root)
    assert list(rec) == list(stack) == [n.name for n in root.walk()]
    worlds = world_locations(root)
    for name in rec:
        np.testing.assert_allclose(rec[name], stack[name], atol=1e-12)
        np.testing.assert_allclose(rec[name], matrix(worlds[name]), atol=1e-9)


@pytest.mark.parametrize("model, pose_name", model_poses())
def test_openscads_world_matrices_equal_the_python_ones(model, pose_name):
    pose = poses.resolve(model, pose_name)
    ours = world_matrices_recursive(models.get(model).build(pose))
    theirs = csg.node_frames(model, pose)
    assert list(theirs) == list(ours)
    for name, frame in theirs.items():
        np.testing.assert_allclose(frame.matrix[:3, :3], ours[name][:3, :3], atol=MATRIX_ATOL, err_msg=name)
        np.testing.assert_allclose(frame.matrix[:3, 3], ours[name][:3, 3], atol=TRANSLATION_ATOL, err_msg=name)


@pytest.mark.parametrize("model", models.names())
def test_every_joint_moves_some_node(model):
    """A joint the Python model ignored would leave every matrix as it was."""
    pose = poses.resolve(model, poses.available(model)[0])
    base = world_matrices_recursive(models.get(model).build(pose))
    for joint in joints.joints(model):
        moved = dict(pose)
        lo, hi, _ = joint.slider
        moved[joint.name] = lo + (hi - lo) / 3 if pose[joint.name] != lo + (hi - lo) / 3 else lo + (hi - lo) / 2
        after = world_matrices_recursive(models.get(model).build(moved))
        assert any(not np.allclose(base[n], after[n]) for n in base), f"{model}.{joint.name} moves nothing"


def test_the_assembly_has_one_labelled_node_per_part():
    root = _tree("robot_arm", "wave")
    assembly = to_assembly(root, "robot_arm")
    parts = {c.label: c for c in assembly.descendants if c.label in {n.name for n in root.walk()}}
    assert set(parts) == {"base", "lower_arm", "upper_arm", "gripper"}
    assert parts["lower_arm"].parent is parts["base"]
    assert {c.label for c in parts["base"].children} == {"base_shape", "lower_arm"}
    ours = world_matrices_recursive(root)
    for name, part in parts.items():
        np.testing.assert_allclose(matrix(part.global_location), ours[name], atol=1e-9)


def test_find_reports_a_missing_node():
    with pytest.raises(KeyError, match="no node 'tail'"):
        _tree("robot_arm", "rest").find("tail")


def test_stack_traversal_of_a_branching_tree():
    from armature.hierarchy.frames import translate

    def leaf(n, x):
        return Node(n, translate((x, 0, 0)))

    root = Node(
        "r",
        translate((1, 0, 0)),
        children=[Node("a", translate((0, 1, 0)), children=[leaf("a1", 1), leaf("a2", 2)]), leaf("b", 5)],
    )
    stack = world_matrices_stack(root)
    assert list(stack) == ["r", "a", "a1", "a2", "b"]
    assert stack["a2"][:3, 3].tolist() == [3, 1, 0]
    assert stack["b"][:3, 3].tolist() == [6, 0, 0]


def test_a_node_whose_shape_is_a_bare_primitive_makes_an_assembly():
    """A shape function may return cylinder(...) itself (a build123d Cylinder, whose class
    takes dimensions): the assembly's instance of it is a Part of the same TShape."""
    from armature.hierarchy import frames
    from armature.hierarchy.tree import Node, to_assembly
    from armature.solids.shapes import cylinder, torus

    root = Node("plate", frames.IDENTITY, cylinder(1, 6), [Node("ring", frames.translate((0, 0, 2)), torus(5, 1))])
    assembly = to_assembly(root)
    volumes = sorted(round(s.volume, 3) for s in assembly.solids())
    assert volumes == sorted(round(s.volume, 3) for s in (cylinder(1, 6), torus(5, 1)))


def test_an_instance_array_names_its_instances_and_prefixes_their_nodes():
    """``<symbol><i>`` by default (the traffic's car3), or the scene's own
    names (the hotel's room_3_07), each instance's nodes prefixed with its
    name; two instances of one name are refused, naming the scene."""
    from armature.hierarchy.frames import translate
    from armature.hierarchy.tree import instance_array

    def body(i, prefix):
        return Node(f"{prefix}seat", translate((0, 0, i)), children=[Node(f"{prefix}back", translate((0, 0, 1)))])

    default = instance_array("row", "chair", 3, lambda i: translate((i, 0, 0)), body)
    assert [n.name for n in default.walk()] == [
        "row",
        *[name for i in range(3) for name in (f"chair{i}", f"chair{i}_seat", f"chair{i}_back")],
    ]
    assert {n.symbol for n in default.children} == {"chair"}
    named = instance_array(
        "hall", "chair", 4, lambda i: translate((i, 0, 0)), body, lambda i: f"chair_{i // 2}_{i % 2}"
    )
    assert [n.name for n in named.children] == ["chair_0_0", "chair_0_1", "chair_1_0", "chair_1_1"]
    assert named.find("chair_1_0_back").name == "chair_1_0_back"
    with pytest.raises(ValueError, match="hall: two instances have one name"):
        instance_array("hall", "chair", 2, lambda i: translate((i, 0, 0)), body, lambda i: "chair")
    with pytest.raises(ValueError, match="hall: count 0"):
        instance_array("hall", "chair", 0, lambda i: translate((i, 0, 0)), body)
