"""One shape against another: the three figures of a comparison.

The three figures of a shape (:func:`compare_faced`, :func:`compare_shape`):

- **surface openscad->build123d**: points spread over every triangle of
  OpenSCAD's mesh, at most :data:`armature.meshes.mesh.SAMPLE_SPACING` apart
  (corners included, :func:`armature.meshes.mesh.surface_samples`), each at its
  exact distance from build123d's mesh, held to the tolerance of the
  build123d face nearest it;
- **surface build123d->openscad**: the same, the other way, each point held
  to the tolerance of its own face;
- **symmetric difference mm3**: the volume in one solid and not in the
  other (manifold3d), held to the faces' gap volume.

A face's tolerance is its own (:mod:`armature.comparison.tolerance`): a plane the
files' precision (0.002 mm), a curved face its faceting bound plus OCCT's
deflection, and a band along each curved edge (a rim, or the curve where two
parts or primitives cut each other) the bound of that edge. A figure's value
is the distance at the point that exceeds its tolerance most (or comes
closest to it), reported with that tolerance, the face kind that set it and
the point. A hole, a slot or a pocket in one implementation puts samples on
its walls far from the other surface, and the other's samples over its
opening far from any surface: both surface figures see it.

Each is held point by point to the tolerance of its face
(:mod:`armature.comparison.tolerance`). The posed model's driver, part by part and
whole, is :mod:`armature.comparison.compare`.
"""

from __future__ import annotations

import math

import numpy as np
import trimesh

from armature.comparison.figures import SURFACE_FIGURES, VOLUME_FIGURE, Figure, KindRow, PartReport, point
from armature.comparison.tolerance import SurfaceTolerance, surface_tolerance
from armature.meshes.mesh import SAMPLE_SPACING, FacedMesh, surface_samples, tessellate_faces


def point_distances(points: np.ndarray, mesh: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray]:
    """Distance of each point to the surface of ``mesh``, and the nearest triangle.

    Args:
        points: (n, 3) float.
        mesh: the surface.

    Returns:
        ((n,) float distances mm, (n,) int triangle indices): exact
        point-to-triangle distances (libigl's AABB tree).
    """
    import igl

    if len(points) == 0:
        return np.zeros(0), np.zeros(0, dtype=np.int64)
    squared, triangle, _ = igl.point_mesh_squared_distance(
        np.asarray(points, dtype=float), np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces, dtype=np.int64)
    )
    return np.sqrt(np.asarray(squared, dtype=float)), np.asarray(triangle, dtype=np.int64)


def vertex_distances(points: np.ndarray, mesh: trimesh.Trimesh) -> np.ndarray:
    """Distance of each point to the surface of ``mesh``: (n, 3) float in, (n,) float mm out."""
    return point_distances(points, mesh)[0]


def union_meshes(meshes: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    """The union of closed meshes as one solid (manifold3d,
    :func:`armature.meshes.posed.union`, in float64: its vertices as manifold3d
    made them, so the union stays closed), as a trimesh.

    Raises:
        ValueError: a mesh that is not a closed manifold.
    """
    from armature.meshes import posed

    out = posed.union([posed.Mesh(np.asarray(m.vertices), np.asarray(m.faces)) for m in meshes], double=True)
    return trimesh.Trimesh(out.vertices, out.faces, process=False)


def symmetric_difference(a: trimesh.Trimesh, b: trimesh.Trimesh) -> float:
    """The volume (mm3) in one closed mesh and not in the other; NaN when
    either is not a closed, outward-facing solid (a mismatch by itself)."""
    from armature.meshes.posed import solid

    (sa, _), (sb, _) = solid(a), solid(b)
    if sa is None or sb is None:
        return math.nan
    va, vb = sa.volume(), sb.volume()
    if not (a.volume > 0 and b.volume > 0 and va > 0 and vb > 0):
        return math.nan  # inside out
    # vol(A - B) + vol(B - A) = vol(A) + vol(B) - 2 vol(A & B): one boolean, not two.
    return float(max(va + vb - 2 * (sa ^ sb).volume(), 0.0))


def worst_figure(
    name: str, distance: np.ndarray, tolerance: np.ndarray, points: np.ndarray, kinds: np.ndarray
) -> Figure:
    """The figure of a set of samples: the one farthest past its tolerance (or nearest it).

    Args:
        name: the figure's name.
        distance: (n,) float mm, each sample's distance.
        tolerance: (n,) float mm, each one's tolerance (every one at least the precision).
        points: (n, 3) float, the samples.
        kinds: (n,) object, the face kind that set each tolerance.

    Returns:
        The :class:`~armature.comparison.figures.Figure` (NaN when there is no sample).
    """
    if len(distance) == 0:
        return Figure(name, math.nan, 0.0)
    w = int(np.argmax(distance / tolerance))  # every tolerance is at least the precision
    return Figure(name, float(distance[w]), float(tolerance[w]), point(points[w]), str(kinds[w]))


def kind_rows(direction: str, distance: np.ndarray, tolerance: np.ndarray, kinds: np.ndarray) -> list[KindRow]:
    """The samples of one direction by face kind (:class:`~armature.comparison.figures.KindRow`),
    kinds sorted; arrays as :func:`worst_figure`'s."""
    rows = []
    for kind in sorted(set(kinds.tolist())):
        sel = kinds == kind
        rows.append(
            KindRow(
                direction,
                kind,
                int(sel.sum()),
                float(distance[sel].max()),
                (float(tolerance[sel].min()), float(tolerance[sel].max())),
                bool(np.all(distance[sel] <= tolerance[sel])),
            )
        )
    return rows


def compare_faced(
    name: str,
    scad_mesh: trimesh.Trimesh,
    faced: FacedMesh,
    tolerance: SurfaceTolerance,
    spacing: float = SAMPLE_SPACING,
) -> PartReport:
    """Compare OpenSCAD's mesh of one shape against build123d's, both ways.

    Args:
        name: the part's name (or ``"whole"``).
        scad_mesh: OpenSCAD's mesh, world coordinates.
        faced: build123d's mesh of the shape, triangles labelled by face.
        tolerance: the shape's :class:`~armature.comparison.tolerance.SurfaceTolerance`.
        spacing: the sample spacing, mm (:func:`armature.meshes.mesh.surface_samples`).

    Returns:
        The :class:`PartReport`: both surface figures and the symmetric difference.
    """
    b123d = faced.mesh
    a_points, _ = surface_samples(scad_mesh, spacing)
    a_dist, nearest = point_distances(a_points, b123d)
    a_tol, a_kind = tolerance.at(a_points, faced.face_index[nearest])
    b_points, b_tri = surface_samples(b123d, spacing)
    b_dist, _ = point_distances(b_points, scad_mesh)
    b_tol, b_kind = tolerance.at(b_points, faced.face_index[b_tri])
    figures = [
        worst_figure(SURFACE_FIGURES[0], a_dist, a_tol, a_points, a_kind),
        worst_figure(SURFACE_FIGURES[1], b_dist, b_tol, b_points, b_kind),
        Figure(VOLUME_FIGURE, symmetric_difference(scad_mesh, b123d), tolerance.gap_volume),
    ]
    kinds = kind_rows("openscad->build123d", a_dist, a_tol, a_kind) + kind_rows(
        "build123d->openscad", b_dist, b_tol, b_kind
    )
    return PartReport(
        name, figures, (len(scad_mesh.vertices), len(b123d.vertices)), (len(a_points), len(b_points)), kinds
    )


def compare_shape(name: str, scad_mesh: trimesh.Trimesh, shape, spacing: float = SAMPLE_SPACING) -> PartReport:
    """Compare OpenSCAD's mesh against a build123d shape (meshed here).

    Args:
        name: the part's name (or ``"whole"``).
        scad_mesh: OpenSCAD's mesh of it, world coordinates.
        shape: the exact build123d solid, placed in the world.
        spacing: the sample spacing, mm.
    """
    faced = tessellate_faces(shape)
    return compare_faced(name, scad_mesh, faced, surface_tolerance(shape, faced), spacing)
