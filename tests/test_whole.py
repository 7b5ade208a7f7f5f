"""armature.comparison.whole: the union of placed symbol meshes is OCCT's fuse, and keeps
each triangle's part, face and tolerance."""

import numpy as np
import pytest
import trimesh

from armature import models
from armature.comparison import compare, figures, seams, surfaces
from armature.comparison.tolerance import FILE_PRECISION
from armature.comparison.whole import PlacedSymbol, union_faced
from armature.exports import symbols
from armature.hierarchy import poses
from armature.hierarchy.tree import posed_parts, world_matrices_recursive
from armature.meshes.faceting import TESSELLATION_TOLERANCE
from armature.meshes.mesh import surface_samples, tessellate
from armature.solids.shapes import cube, union


def _whole(model: str, pose_name: str):
    root = models.get(model).build(poses.resolve(model, pose_name))
    world = world_matrices_recursive(root)
    placed = [
        PlacedSymbol(n.name, *compare.symbol_mesh(n.shape), world[n.name]) for n in root.walk() if n.shape is not None
    ]
    return root, placed, union_faced(placed)


@pytest.mark.parametrize("model, pose_name", [("robot_arm", "wave"), ("humanoid", "wave")])
def test_the_union_is_occts_fuse_to_within_the_deflection(model, pose_name):
    """Two meshes of one exact surface, each within OCCT's deflection of it:
    every point of one within twice that of the other, both ways (measured:
    0.017 mm); the volumes to 1e-4 (measured: 1e-5)."""
    root, _, whole = _whole(model, pose_name)
    fused = tessellate(union(list(posed_parts(root).values())))
    a, _ = surface_samples(whole.faced.mesh, 1.0)
    b, _ = surface_samples(fused, 1.0)
    assert surfaces.vertex_distances(a, fused).max() <= 2 * TESSELLATION_TOLERANCE
    assert surfaces.vertex_distances(b, whole.faced.mesh).max() <= 2 * TESSELLATION_TOLERANCE
    assert whole.faced.mesh.volume == pytest.approx(fused.volume, rel=1e-4)
    assert whole.faced.mesh.is_watertight


def test_every_triangle_keeps_its_part_and_its_face():
    """The centroid of every triangle of the union lies on the very face of the
    very part it is labelled with (placed), to 1e-5 mm (manifold3d moves a cut
    vertex by up to 2e-6)."""
    _, placed, whole = _whole("humanoid", "cheer")
    mesh, face_index = whole.faced.mesh, whole.faced.face_index
    centroids = mesh.triangles_center
    offset = np.cumsum([0] + [len(p.tolerance.faces) for p in placed])
    assert set(np.unique(whole.part)) == set(range(len(placed))), "every part shows in the union"
    for k, p in enumerate(placed):
        mine = whole.part == k
        own = symbols.place(p.faced.mesh, p.matrix)
        assert np.all((face_index[mine] >= offset[k]) & (face_index[mine] < offset[k + 1])), p.name
        for face in np.unique(face_index[mine]):
            tri = mine & (face_index == face)
            face_mesh = own.submesh([np.flatnonzero(p.faced.face_index == face - offset[k])], append=True)
            assert isinstance(face_mesh, trimesh.Trimesh)
            assert surfaces.vertex_distances(centroids[tri], face_mesh).max() < 1e-5, (p.name, face)
        assert whole.tolerance.faces[offset[k]].kind == p.tolerance.faces[0].kind


def test_a_seam_between_two_parts_is_held_by_the_parts_and_needs_it():
    """Where parts cut each other (the robot arm's links in their joints)
    OpenSCAD's whole passes held by the parts that meet there
    (armature.comparison.seams), and fails, on a plane beside a seam, held by
    its faces' own bounds alone: the parts' rule is what holds it, not a
    loose tolerance elsewhere."""
    model, pose_name = "robot_arm", "wave"
    _, placed, whole = _whole(model, pose_name)
    pose = poses.resolve(model, pose_name)
    scad = symbols.instanced_openscad(model, pose)
    scad_parts = compare.openscad_parts(model, pose, [p.name for p in placed])
    held = seams.compare_whole("whole", scad, whole, placed, scad_parts, compare.WHOLE_SAMPLE_SPACING)
    assert held.ok, held.figures
    assert any(row.kind.endswith(seams.SEAM) for row in held.kinds), held.kinds
    bare = surfaces.compare_faced("whole", scad, whole.faced, whole.tolerance, compare.WHOLE_SAMPLE_SPACING)
    assert not bare.ok
    worst = bare.figure(figures.SURFACE_FIGURES[0])
    assert worst.kind == "plane" and worst.tolerance == FILE_PRECISION, worst


def test_two_planes_meeting_need_no_seam():
    """Two boxes overlapping: their seams are plane against plane, held to
    the precision (no zone), and the union is the fused box."""
    a = PlacedSymbol("a", *compare.symbol_mesh(cube((10, 10, 10))), np.eye(4))
    moved = np.eye(4)
    moved[:3, 3] = (5, 5, 5)
    b = PlacedSymbol("b", *compare.symbol_mesh(cube((10, 10, 10))), moved)
    whole = union_faced([a, b])
    assert len(whole.tolerance.zones.points) == 0
    assert whole.faced.mesh.volume == pytest.approx(2 * 1000 - 125)
    assert {f.kind for f in whole.tolerance.faces} == {"plane"}


def test_a_mesh_that_is_not_closed_is_refused_by_name():
    faced, tol = compare.symbol_mesh(cube((10, 10, 10)))
    open_mesh = faced.mesh.copy()
    open_mesh.update_faces(np.arange(len(open_mesh.faces)) != 0)
    broken = type(faced)(open_mesh, faced.face_index[1:])
    with pytest.raises(ValueError, match="lid: its symbol mesh is not a closed manifold"):
        union_faced([PlacedSymbol("lid", broken, tol, np.eye(4))])
    with pytest.raises(ValueError, match="of nothing"):
        union_faced([])


@pytest.mark.parametrize("pose_name", ["wave", "wave_out"])
def test_the_union_of_openscads_parts_is_closed(pose_name):
    """manifold3d's union of OpenSCAD's placed symbols, as the comparison makes
    it, is one closed surface (in float32 two of its vertices fell on one point
    in these poses, and trimesh's merge left it open)."""
    root = models.get("humanoid").build(poses.resolve("humanoid", pose_name))
    parts = compare.openscad_parts(
        "humanoid", poses.resolve("humanoid", pose_name), [n.name for n in root.walk() if n.drawn]
    )
    union = surfaces.union_meshes([symbols.place(mesh, matrix) for mesh, matrix in parts.values()])
    assert union.is_watertight and union.is_winding_consistent
