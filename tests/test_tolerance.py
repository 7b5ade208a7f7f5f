"""armature.comparison.tolerance: a tolerance per face, and near curved edges only where they are."""

import math

import numpy as np
import pytest

from armature.comparison.tolerance import FILE_PRECISION, SHALLOW_ANGLE_CAP, surface_tolerance
from armature.hierarchy.frames import translate
from armature.meshes import faceting
from armature.meshes.mesh import tessellate_faces
from armature.solids.shapes import cube, cylinder, sphere, union


def _tolerance(shape):
    faced = tessellate_faces(shape)
    return faced, surface_tolerance(shape, faced)


def test_a_box_is_all_planes_held_to_the_precision():
    faced, tol = _tolerance(cube((10, 20, 30)))
    assert [f.kind for f in tol.faces] == ["plane"] * 6
    assert len(tol.zones.points) == 0
    values, kinds = tol.at(faced.mesh.vertices[:10], np.zeros(10, dtype=int))
    assert np.all(values == FILE_PRECISION) and set(kinds) == {"plane"}


def test_a_cylinder_is_held_to_its_sagitta_and_its_caps_only_near_the_rim():
    _faced, tol = _tolerance(cylinder(10, 20))
    kinds = sorted(f.kind for f in tol.faces)
    assert kinds == ["cylinder", "plane", "plane"]
    side = next(f for f in tol.faces if f.kind == "cylinder")
    assert faceting.sagitta(20) < side.bound < faceting.sagitta(20) + 0.03  # plus OCCT's deflection
    cap = next(f for f in tol.faces if f.kind == "plane")
    centre, rim = np.array([[0.0, 0, 10], [19.99, 0, 10]]), None
    values, kinds = tol.at(centre[:1], np.array([cap.index]))
    assert values[0] == FILE_PRECISION and kinds[0] == "plane"
    rim = np.array([[20 * math.cos(0.3) - 0.01, 20 * math.sin(0.3), 10.0]])
    values, kinds = tol.at(rim, np.array([cap.index]))
    assert values[0] == pytest.approx(side.bound + FILE_PRECISION) and kinds[0] == "plane near curved edge"
    inside = np.array([[20 * math.cos(0.3) - 1.0, 20 * math.sin(0.3), 10.0]])  # 1 mm in from the rim
    assert tol.at(inside, np.array([cap.index]))[0][0] == FILE_PRECISION


def test_a_sphere_is_held_to_twice_its_sagitta():
    _, tol = _tolerance(sphere(5))
    (face,) = tol.faces
    assert face.kind == "sphere" and face.bound >= faceting.surface_bound(5)


def test_a_shallow_cut_widens_the_band_along_it_and_nowhere_else():
    """Two spheres that barely overlap cut each other at a shallow angle:
    near that circle the bound is widened (at most SHALLOW_ANGLE_CAP times),
    away from it each sphere keeps its own."""
    a, b = sphere(10), translate((19.5, 0, 0)) * sphere(10)
    _faced, tol = _tolerance(union(a, b))
    bound = max(f.bound for f in tol.faces)
    assert tol.zones.tolerance.max() > 2 * bound
    assert tol.zones.tolerance.max() <= FILE_PRECISION + SHALLOW_ANGLE_CAP * 2 * bound + 1e-9
    far = np.array([[-10.0, 0, 0]])
    values, kinds = tol.at(far, np.array([0]))
    assert values[0] == pytest.approx(tol.faces[0].tolerance) and kinds[0] == "sphere"


def test_gap_volume_counts_curved_area_times_bound():
    _, tol = _tolerance(cylinder(10, 20))
    side = next(f for f in tol.faces if f.kind == "cylinder")
    assert tol.gap_volume == pytest.approx(sum(f.area * (f.bound + FILE_PRECISION / 2) for f in tol.faces))
    assert tol.gap_volume > side.area * side.bound


def test_a_torus_is_held_to_its_tube_and_sweep_sagittas():
    from armature.solids.shapes import torus

    _, tol = _tolerance(torus(20, 4))
    (face,) = tol.faces
    assert face.kind == "torus"
    bound = faceting.torus_bound(20, 4)
    assert bound == pytest.approx(faceting.sagitta(4) + 24 * (1 - math.cos(math.pi / faceting.fragments(24))))
    assert bound < face.bound < bound + 0.03  # plus OCCT's deflection
    assert len(tol.zones.points) == 0  # its seams are the face meeting itself


def test_a_cut_torus_zones_its_cut_and_keeps_its_kind():
    """The teapot's handle: a torus cut by a box has planes on its cut ends
    and a curved edge (zoned) where they meet the torus."""
    from armature.solids.shapes import intersection, torus

    _faced, tol = _tolerance(intersection(torus(20, 4), translate((-30, -30, -10)) * cube((40, 60, 20))))
    assert sorted({f.kind for f in tol.faces}) == ["plane", "torus"]
    assert len(tol.zones.points) > 0


def test_a_geosphere_is_all_planes_held_to_the_precision():
    """The same polyhedron on both sides: 320 planes, no curved edge."""
    from armature.solids.shapes import geosphere

    _faced, tol = _tolerance(geosphere(10, 2))
    assert len(tol.faces) == 320 and {f.kind for f in tol.faces} == {"plane"}
    assert len(tol.zones.points) == 0 and tol.largest == FILE_PRECISION


def test_a_zone_point_within_its_reach_counts_however_many_are_nearer():
    """Every zone point within its own reach raises the tolerance, not only the
    nearest few: twenty points of a narrow edge's zone lie nearer than one of
    a wide edge's, whose reach holds the point."""
    from armature.comparison.tolerance import NEAREST_ZONES, EdgeZone, FaceTolerance, SurfaceTolerance

    narrow = np.column_stack([np.linspace(-0.01, 0.01, 2 * NEAREST_ZONES + 4), np.zeros((2 * NEAREST_ZONES + 4, 2))])
    zones = EdgeZone(
        np.vstack([narrow + np.array([0.05, 0, 0]), [(1.0, 0, 0)]]),
        np.r_[np.full(len(narrow), 0.01), 0.3],
        np.r_[np.full(len(narrow), 0.1), 1.5],
    )
    field = SurfaceTolerance((FaceTolerance(0, "plane", 0.0, 1.0),), zones)
    tol, kind = field.at(np.zeros((1, 3)), np.zeros(1, dtype=int))
    assert tol[0] == pytest.approx(0.3) and kind[0] == "plane near curved edge"
