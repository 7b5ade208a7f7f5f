"""armature.meshes.mesh: build123d's triangulation face by face, and samples that cover a surface."""

import numpy as np
import pytest
import trimesh
from scipy.spatial import cKDTree

from armature import models
from armature.comparison.surfaces import point_distances
from armature.hierarchy import poses
from armature.hierarchy.tree import posed_parts
from armature.meshes.mesh import SAMPLE_SPACING, faces_of, surface_samples, tessellate, tessellate_faces

DISC_OF_1_MM2 = (1 / np.pi) ** 0.5  # radius of a disc of 1 mm2


@pytest.mark.parametrize("model", ["robot_arm", "car", "humanoid"])
def test_samples_leave_no_disc_of_1_mm2_without_a_sample(model):
    """Against 200,000 random points on each part's surface: none is farther
    from a sample than the radius of a 1 mm2 disc."""
    parts = posed_parts(models.get(model).build(poses.resolve(model, poses.available(model)[0])))
    for name, shape in parts.items():
        mesh = tessellate_faces(shape).mesh
        points, triangles = surface_samples(mesh)
        inside = np.isin(np.arange(len(mesh.faces)), triangles)  # a sample labelled with the triangle
        vertex_sampled = cKDTree(points).query(mesh.vertices)[0] == 0
        assert np.all(vertex_sampled), f"{name}: a vertex without a sample"
        assert np.all(inside | vertex_sampled[mesh.faces].all(axis=1)), f"{name}: a triangle without a sample"
        probe, _ = trimesh.sample.sample_surface(mesh, 200_000, seed=7)
        gap, _ = cKDTree(points).query(probe)
        assert gap.max() < DISC_OF_1_MM2, (name, gap.max())
        on_surface = point_distances(points[:: max(1, len(points) // 5000)], mesh)[0]
        assert on_surface.max() < 1e-5, name  # vertices merged to 1e-6 mm


def test_samples_of_a_long_thin_facet_are_not_wasted():
    """A 100 x 1 mm face: rows along its length, not a square lattice of its length."""
    box = trimesh.creation.box((100, 1, 16))
    points, _ = surface_samples(box)
    assert len(points) < 2 * box.area / SAMPLE_SPACING**2


def test_a_wider_spacing_is_a_sparser_cover():
    box = trimesh.creation.box((10, 10, 10))
    fine, coarse = surface_samples(box, 0.5)[0], surface_samples(box, 2.0)[0]
    assert len(coarse) < len(fine) / 8
    with pytest.raises(ValueError, match="positive"):
        surface_samples(box, 0)


@pytest.mark.parametrize("model", ["robot_arm", "humanoid"])
def test_faced_mesh_is_the_shapes_mesh_with_a_face_for_every_triangle(model):
    parts = posed_parts(models.get(model).build(poses.resolve(model, poses.available(model)[0])))
    for name, shape in parts.items():
        faced = tessellate_faces(shape)
        assert faced.mesh.is_watertight, name
        assert len(faced.face_index) == len(faced.mesh.faces)
        assert set(np.unique(faced.face_index)) == set(range(len(faces_of(shape)))), name
        plain = tessellate(shape)
        assert faced.mesh.volume == pytest.approx(plain.volume, rel=1e-6)
        assert faced.mesh.volume == pytest.approx(shape.volume, rel=2e-3), name
