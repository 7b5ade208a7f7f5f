"""armature.comparison.seams: where parts meet, a sample of the whole is held by
the parts that meet there; far from every seam, by its own face's bound."""

import functools

import numpy as np
import pytest

from armature import models
from armature.comparison import compare, seams, surfaces
from armature.comparison.whole import PlacedSymbol, union_faced
from armature.hierarchy import poses
from armature.hierarchy.tree import world_matrices_recursive

SEAM_POSE = {
    "torso_turn": -69.062,
    "head_nod": 54.416,
    "head_turn": -26.691,
    "left_shoulder": -62.166,
    "left_shoulder_raise": 60.902,
    "left_elbow": 48.073,
    "right_shoulder": -81.257,
    "right_shoulder_raise": -19.848,
    "right_elbow": 124.828,
    "left_hip": -94.226,
    "left_hip_raise": -4.52,
    "left_knee": 146.445,
    "right_hip": -84.165,
    "right_hip_raise": -9.688,
    "right_knee": 9.807,
    "wrist": -36.269,
}
"""The tray's random pose of ARMATURE_SEED=3252773483, example 0: the left lower
leg lies across the right upper leg, the teapot cuts the right upper arm."""


@functools.cache
def _seam_pose():
    """(placed parts, build123d's union, OpenSCAD's parts and union, both surface
    figures' samples), once a worker."""
    pose = poses.validate("tray", "seam", SEAM_POSE, "<test>")
    root = models.get("tray").build(pose)
    world = world_matrices_recursive(root)
    placed = [PlacedSymbol(n.name, *compare.symbol_mesh(n.shape), world[n.name]) for n in root.walk() if n.drawn]
    whole = union_faced(placed)
    scad_parts = compare.openscad_parts("tray", pose, [p.name for p in placed])
    from armature.exports.symbols import place

    scad = surfaces.union_meshes([place(m, matrix) for m, matrix in scad_parts.values()])
    samples = seams.whole_samples(scad, whole, placed, scad_parts, compare.WHOLE_SAMPLE_SPACING)
    return placed, whole, scad_parts, scad, samples


def test_the_seam_that_failed_lies_on_both_parts_within_their_bounds():
    """The OpenSCAD sample that failed the whole (0.41 mm from build123d's
    whole, its face's bound 0.21) lies where the left lower leg crosses the
    right upper leg, inside build123d's two legs by less than each one's
    bound: held by them it passes; by its face's bound alone it does not."""
    placed, whole, _, _, (a, _) = _seam_pose()
    own, _ = whole.tolerance.at(a.points, _nearest_face(whole, a.points))
    worst = int(np.argmax(np.where(a.distance > own, a.distance, 0.0)))  # the farthest past its own bound
    assert a.distance[worst] > 0.3 and a.distance[worst] > 1.5 * own[worst], (a.distance[worst], own[worst])
    assert a.value[worst] <= a.tolerance[worst] and a.kind[worst].endswith(seams.SEAM), a.kind[worst]
    depth = {p.name: _signed(p, a.points[worst]) for p in placed}
    legs = {n: d for n, d in depth.items() if abs(d) < 0.1}
    assert set(legs) == {"left_lower_leg", "right_upper_leg"}, depth
    assert all(-0.05 < d < 0 for d in legs.values()), legs  # inside both, by a few hundredths
    assert a.value[worst] == pytest.approx(-min(legs.values()))  # the depth in the deeper leg


ALONE = 1.0
"""mm beyond the farthest reach of any part's curved-edge zones: a sample this
far from every part but its own is far from every seam."""


def test_a_sample_far_from_every_seam_keeps_its_faces_own_bound():
    """Samples of either whole far from every part but their own: the parts'
    rule gives them their face's own bound (the union's field), never a
    seam's, and the figures keep it."""
    placed, whole, scad_parts, scad, (a, b) = _seam_pose()
    reach = max(float(p.tolerance.zones.reach.max(initial=0.0)) for p in placed)
    py_parts = [(p.faced.mesh, p.matrix) for p in placed]
    for samples, other, other_parts in ((a, whole.faced.mesh, py_parts), (b, scad, list(scad_parts.values()))):
        pick = np.arange(0, len(samples.points), 15)
        near = np.array([np.abs(_signed(p, samples.points[pick])) < ALONE + reach for p in placed]).sum(axis=0)
        alone = pick[near == 1]
        assert len(alone) > 500
        held = seams.held_by_parts(samples.points[alone], samples.distance[alone], other, other_parts, placed)
        own, _ = whole.tolerance.at(samples.points[alone], _nearest_face(whole, samples.points[alone]))
        assert not any(k.endswith(seams.SEAM) for k in held.kind)
        for got in (held.tolerance, samples.tolerance[alone]):
            differ = np.flatnonzero(~np.isclose(got, own, rtol=1e-9, atol=0))
            assert len(differ) <= len(alone) // 1000, (len(differ), len(alone))
            for i in differ:  # a sample as near two faces: either face's bound is its own
                assert got[i] in _bounds_of_nearest_faces(whole, samples.points[alone[i]]), (got[i], own[i])


def _bounds_of_nearest_faces(whole, point, tie=1e-6) -> set[float]:
    """The union's bound at ``point`` by each face as near it as the nearest, to ``tie`` mm."""
    import trimesh

    triangles = whole.faced.mesh.triangles
    on = trimesh.triangles.closest_point(triangles, np.repeat(point[None], len(triangles), axis=0))
    d = np.linalg.norm(on - point, axis=1)
    faces = np.unique(whole.faced.face_index[d <= d.min() + tie])
    bounds, _ = whole.tolerance.at(np.repeat(point[None], len(faces), axis=0), faces)
    return set(bounds.tolist())


def _nearest_face(whole, points):
    _, triangle = surfaces.point_distances(points, whole.faced.mesh)
    return whole.faced.face_index[triangle]


def _signed(p: PlacedSymbol, points):
    """Signed distance (negative inside) from world points ((n, 3) float: (n,)
    float; (3,) float: a float) to a placed build123d part."""
    import igl

    local = (np.atleast_2d(points) - p.matrix[:3, 3]) @ p.matrix[:3, :3]
    s, _, _, _ = igl.signed_distance(
        local, np.asarray(p.faced.mesh.vertices, float), np.asarray(p.faced.mesh.faces, np.int64)
    )
    return s if np.ndim(points) == 2 else float(s[0])
