"""The car: one wheel symbol, four instances, wheels that roll with the distance.

Rolling is measured from the meshes, not from the formula that made them:
each wheel is placed at two distances (OpenSCAD: its wheel mesh by its own
matrices; build123d: tessellated at both), and the turn between the two
vertex sets is found by fitting a rotation about the axle.
"""

import copy
import math

import igl
import numpy as np
import pytest

from armature.comparison import compare
from armature.hierarchy import colors, frames, poses
from armature.hierarchy.tree import Node, posed_parts, to_assembly, world_matrices_recursive
from armature.meshes.mesh import tessellate
from armature.models import car
from armature.solids.shapes import cube

WHEELS = ["front_left_wheel", "front_right_wheel", "rear_left_wheel", "rear_right_wheel"]


def _pose(**values):
    pose = poses.resolve("car", "parked")
    pose.update(values)
    return poses.validate("car", "test", pose, "<test>")


def _openscad_wheels(distance):
    """Each wheel as OpenSCAD places it: OpenSCAD's own mesh of the wheel
    symbol times OpenSCAD's world matrix of the wheel's node (its CSG tree;
    tests/test_symbols.py holds that equal to OpenSCAD's render)."""
    from armature.exports import symbols
    from armature.scad import csg

    frames = csg.node_frames("car", _pose(distance=distance))
    wheel = symbols.openscad_symbol("car", "wheel")
    return {w: symbols.place(wheel, frames[w].matrix) for w in WHEELS}


def _build123d_wheels(distance):
    parts = posed_parts(car.build(_pose(distance=distance)))
    return {w: tessellate(parts[w]) for w in WHEELS}


def _rotation_y(deg):
    a = math.radians(deg)
    return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])


def measured_turn(before, after):
    """The turn (degrees, about +Y, within (-36, 36): five spokes repeat every
    72) that carries the ``before`` wheel's vertices onto the ``after`` wheel."""
    a = before.vertices - before.vertices.mean(axis=0)
    a = a[:: max(1, len(a) // 400)]  # 400 vertices pin the turn down as well as all
    v = np.ascontiguousarray(after.vertices - after.vertices.mean(axis=0), dtype=float)
    f = np.ascontiguousarray(after.faces, dtype=np.int64)
    tree = igl.AABB()  # built once: the search below asks about a hundred turns
    tree.init(v, f)

    def misfit(deg):
        squared = tree.squared_distance(v, f, np.ascontiguousarray(a @ _rotation_y(deg).T))[0]
        return float(np.sqrt(squared).mean())

    grid = np.arange(-36.0, 36.0, 1.0)
    best = grid[int(np.argmin([misfit(d) for d in grid]))]
    lo, hi = best - 1.0, best + 1.0
    for _ in range(24):  # golden section, to about 1e-4 degree
        m1, m2 = lo + 0.382 * (hi - lo), lo + 0.618 * (hi - lo)
        if misfit(m1) < misfit(m2):
            hi = m2
        else:
            lo = m1
    return (lo + hi) / 2


@pytest.mark.parametrize("d1, d2", [(0.0, 10.0), (250.0, 262.0)])
@pytest.mark.parametrize("side", ["openscad", "build123d"])
def test_wheels_roll_without_slipping(side, d1, d2):
    meshes = _openscad_wheels if side == "openscad" else _build123d_wheels
    first, second = meshes(d1), meshes(d2)
    expected = math.degrees((d2 - d1) / car.WHEEL_RADIUS)
    for wheel in WHEELS:
        assert measured_turn(first[wheel], second[wheel]) == pytest.approx(expected, abs=0.1), wheel


def test_the_four_wheels_are_instances_of_one_shape():
    root = car.build(poses.resolve("car", "turn_left"))
    wheels = [root.find(w) for w in WHEELS]
    assert all(w.shape is wheels[0].shape and w.symbol == "wheel" for w in wheels)
    posed = posed_parts(root)
    assert all(posed[w].wrapped.IsPartner(posed[WHEELS[0]].wrapped) for w in WHEELS)
    assembly = to_assembly(root, "car")
    geometry = {c.parent.label: c for c in assembly.descendants if c.label == "wheel_shape"}
    assert sorted(geometry) == sorted(WHEELS)  # each wheel holds the symbol's geometry, labelled as the symbol
    first = geometry["front_left_wheel"].wrapped
    assert all(g.wrapped.IsPartner(first) for g in geometry.values())


def test_an_edited_copy_leaves_the_instances_alone():
    root = car.build(poses.resolve("car", "parked"))
    symbol = root.find("front_left_wheel").solid
    volume = symbol.volume
    duplicate = copy.deepcopy(symbol)  # a copy: a geometry of its own
    assert not duplicate.wrapped.IsPartner(symbol.wrapped)
    edited = duplicate.fuse(frames.translate((0, 0, car.WHEEL_RADIUS)) * cube((6, 6, 6), center=True))
    assert edited.volume > volume + 100
    for w in WHEELS:  # the instances are as they were
        assert root.find(w).solid.wrapped.IsPartner(symbol.wrapped)
        assert root.find(w).solid.volume == pytest.approx(volume)


def test_a_wrong_spin_on_one_side_is_found(monkeypatch):
    monkeypatch.setattr(car, "wheel_spin", lambda distance: distance / car.WHEEL_RADIUS * 180 / math.pi * 1.02)
    report = compare.compare("car", "cruise", whole=None)
    assert report.failed == WHEELS, report.table()


def test_steered_rear_wheels_on_one_side_are_found(monkeypatch):
    def steered_rear(side):
        def wheel(spin, shape, *children, prefix=""):
            y = car.TRACK / 2 if side == "left" else -car.TRACK / 2
            loc = (
                frames.translate((car.REAR_AXLE_X, y, car.WHEEL_RADIUS))
                * frames.rotate((0, 0, 25))
                * frames.rotate((0, spin, 0))
            )
            return Node(f"{prefix}rear_{side}_wheel", loc, shape, list(children), colors.of("car", "wheel"), "wheel")

        return wheel

    monkeypatch.setattr(car, "rear_left_wheel", steered_rear("left"))
    monkeypatch.setattr(car, "rear_right_wheel", steered_rear("right"))
    report = compare.compare("car", "turn_left", whole=None)
    assert report.failed == ["rear_left_wheel", "rear_right_wheel"], report.table()


def test_steer_turns_only_the_front_wheels_about_their_vertical_axes():
    straight = world_matrices_recursive(car.build(_pose(steer=0)))
    turned = world_matrices_recursive(car.build(_pose(steer=30)))
    for w in ("rear_left_wheel", "rear_right_wheel", "chassis"):
        np.testing.assert_allclose(turned[w], straight[w], atol=1e-12)
    for w in ("front_left_wheel", "front_right_wheel"):
        axle = turned[w][:3, 1]  # the wheel's Y axis: its axle
        assert axle[2] == pytest.approx(0, abs=1e-12)  # stays horizontal
        assert math.degrees(math.atan2(-axle[0], axle[1])) == pytest.approx(30, abs=1e-9)
