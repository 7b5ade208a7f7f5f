"""The whole compared where its parts meet: a sample near a seam is held by the parts it lies on.

Two parts of one implementation each lie within their faces' bounds of the
other implementation's (the parts' own comparison holds that). Their unions
need not: where two parts' surfaces cross, the seam is a crease, and where
they cross at a small angle a narrow crevice. The crevice's bottom is where
the two faceted surfaces cross, and it moves by about the faceting over the
sine of half the crevice's opening, more where the surfaces nearly touch
(about the square root of the faceting times the radius), and more again
where a facet tilts the crossing. So a point of one union near a seam can
lie far from the other union's surface though it lies on both parts' surfaces
to within their bounds (docs/comparison.md, "Where parts meet", measures
one). No bound read off the angle covers every crossing.

What a union's surface must satisfy is what the parts say: a point ``p`` of
one union lies on one part ``i`` of it and outside (or on) every other. Let
``sd_j(p)`` be the signed distance (negative inside) from ``p`` to the other
implementation's part ``j`` and ``tau_j(p)`` part ``j``'s tolerance there
(build123d's part's own field, :mod:`armature.comparison.tolerance`). The
parts agree, so ``|sd_i(p)| <= tau_i(p)`` and, for every other part,
``sd_j(p) >= -tau_j(p)``. So (:func:`held_by_parts`):

- outside the other union, ``p``'s distance to it, ``min_j sd_j(p)``, is at
  most ``sd_i(p) <= tau_i(p)``;
- inside it, ``p``'s depth in the part it is deepest in, ``-min_j sd_j(p)``,
  is at most that part's ``tau_k(p)``;

and both are held to the largest ``tau_j(p)`` among the parts whose surface
lies within their own tolerance of ``p`` and the part it is nearest to or
deepest in: the tolerances of the parts that meet there, never an angle's
widening of them. A sample is held so where its distance to the other union
is past its own face's bound, and near a seam (:data:`SEAM_REACH`) where the
parts hold it more loosely; with one part alone near, the rule gives that
part's own bound, so a sample far from every seam keeps its face's. The
figures are the unions' surface distances but where parts meet. The whole's
power stays: a hole or a void in one
union only puts samples deep inside the other's parts, a part missing from
one union only leaves the other's samples on it far outside, or the parts it
covered exposed deep inside it, a part moved in one union only puts its
samples off every part of the other.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import trimesh

from armature.comparison.figures import SURFACE_FIGURES, VOLUME_FIGURE, Figure, PartReport
from armature.comparison.surfaces import kind_rows, point_distances, symmetric_difference, worst_figure
from armature.comparison.whole import FacedWhole, PlacedSymbol
from armature.meshes.mesh import surface_samples

SEAM = " at a seam"
"""Appended to the face kind of a sample held by the parts that meet there."""


@dataclass(frozen=True)
class Held:
    """Samples held by the parts: each sample's figure, tolerance and what set it.

    Attributes:
        value: (n,) float mm: the distance to the other union outside it,
            the depth in the part it is deepest in inside it.
        tolerance: (n,) float mm: the largest tolerance of the parts that
            meet there.
        kind: (n,) object: the kind of the face that set the tolerance, with
            :data:`SEAM` where two parts or more lie within it.
    """

    value: np.ndarray
    tolerance: np.ndarray
    kind: np.ndarray


def held_by_parts(
    points: np.ndarray,
    distance: np.ndarray,
    other_whole: trimesh.Trimesh,
    other_parts: Sequence[tuple[trimesh.Trimesh, np.ndarray]],
    placed: Sequence[PlacedSymbol],
) -> Held:
    """Samples of one union held by the other implementation's parts (see the module).

    Args:
        points: (n, 3) float, samples of one implementation's whole.
        distance: (n,) float mm, each one's distance to the other's whole.
        other_whole: the other implementation's whole (closed).
        other_parts: the other implementation's parts, one per entry of
            ``placed`` (the same nodes, in its order): (closed mesh in the
            part's own frame, (4, 4) float matrix that places it).
        placed: build123d's parts, whose tolerance fields hold them.

    Returns:
        The :class:`Held` samples.
    """
    import igl

    points = np.asarray(points, dtype=float)
    n, parts = len(points), len(placed)
    signed = np.full((parts, n), np.inf)  # sd_j(p); +inf where p is far outside j's box
    tol = np.zeros((parts, n))
    kinds = np.empty((parts, n), dtype=object)
    for j, (p, (mesh, matrix)) in enumerate(zip(placed, other_parts)):
        own = _local(points, p.matrix)
        margin = p.tolerance.largest + 0.01
        low, high = _world_box(mesh, matrix)
        near = np.flatnonzero(np.all((points >= low - margin) & (points <= high + margin), axis=1))
        if len(near) == 0:
            continue
        here = _local(points[near], matrix)
        s, triangle, _, _ = igl.signed_distance(
            here,
            np.asarray(mesh.vertices, dtype=float),
            np.asarray(mesh.faces, dtype=np.int64),
            sign_type=igl.SIGNED_DISTANCE_TYPE_PSEUDONORMAL,
        )
        signed[j, near] = s
        if mesh is not p.faced.mesh:  # OpenSCAD's part: the tolerance is read on build123d's
            _, triangle = point_distances(own[near], p.faced.mesh)
        tol[j, near], kinds[j, near] = p.tolerance.at(own[near], p.faced.face_index[triangle])
    inside = _inside(points, other_whole)
    k = np.argmin(signed, axis=0)  # the part p is deepest in, or nearest to
    cols = np.arange(n)
    deepest = -signed[k, cols]
    value = np.where(inside & (deepest > 0), np.minimum(distance, deepest), distance)
    meeting = np.abs(signed) <= tol
    meeting[k, cols] = np.isfinite(signed[k, cols])
    held = np.where(meeting, tol, -np.inf)
    setter = np.argmax(held, axis=0)
    tolerance = held[setter, cols]
    kind = kinds[setter, cols]
    seam = (np.abs(signed) <= tolerance[None, :]).sum(axis=0) >= 2
    kind = np.array([f"{c}{SEAM}" if s else c for c, s in zip(kind, seam)], dtype=object)
    far = ~np.isfinite(tolerance)  # no part near: nothing holds it but its own face (the caller's)
    tolerance[far] = 0.0
    return Held(value, tolerance, kind)


def _local(points: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """World points in the frame a rigid ``matrix`` places."""
    return (points - matrix[:3, 3]) @ matrix[:3, :3]


def _world_box(mesh: trimesh.Trimesh, matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) corners of the mesh placed by ``matrix``."""
    v = np.asarray(mesh.vertices, dtype=float) @ matrix[:3, :3].T + matrix[:3, 3]
    return v.min(axis=0), v.max(axis=0)


def _inside(points: np.ndarray, mesh: trimesh.Trimesh) -> np.ndarray:
    """Whether each point lies inside the closed ``mesh`` (its winding number)."""
    import igl

    if len(points) == 0:
        return np.zeros(0, dtype=bool)
    w = igl.fast_winding_number(
        np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces, dtype=np.int64), np.asarray(points, dtype=float)
    )
    return np.asarray(w) > 0.5


CHUNK = 1024
"""Samples held by the parts at a time, the farthest past their own bound first."""

SEAM_REACH = 1.0
"""mm: a sample this near a seam of build123d's union is held by the parts
even where its own face's bound holds it, so that the figure's worst is how
near a seam comes to its parts' bound (one farther from every seam has the
same bound by either rule; one past its own bound is held by the parts
wherever it lies)."""

SEAM_SPACING = 0.25
"""mm between the points that stand for a seam's edges (:func:`seam_points`)."""


def seam_points(whole: FacedWhole) -> np.ndarray:
    """Points along the seams of a union: its mesh edges between two parts' triangles.

    Args:
        whole: the union.

    Returns:
        (k, 3) float, at most :data:`SEAM_SPACING` apart along each seam edge.
    """
    mesh = whole.faced.mesh
    pairs = mesh.face_adjacency
    seam = whole.part[pairs[:, 0]] != whole.part[pairs[:, 1]]
    ends = mesh.vertices[mesh.face_adjacency_edges[seam]]  # (e, 2, 3)
    if len(ends) == 0:
        return np.zeros((0, 3))
    count = np.ceil(np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1) / SEAM_SPACING).astype(np.int64) + 1
    edge = np.repeat(np.arange(len(ends)), count)
    step = np.arange(len(edge)) - np.repeat(np.cumsum(count) - count, count)
    t = (step / np.repeat(count - 1, count))[:, None]
    return ends[edge, 0] + t * (ends[edge, 1] - ends[edge, 0])


@dataclass(frozen=True)
class Samples:
    """One surface figure's samples and what held each.

    Attributes:
        points: (n, 3) float, on one implementation's whole.
        distance: (n,) float mm, each one's distance to the other's whole.
        value: (n,) float mm, the figure at each: the distance, or where the
            parts hold it (:func:`held_by_parts`) their value.
        tolerance: (n,) float mm, what it is held to.
        kind: (n,) object, the kind of face that set the tolerance
            (:data:`SEAM` appended where two parts or more meet).
    """

    points: np.ndarray
    distance: np.ndarray
    value: np.ndarray
    tolerance: np.ndarray
    kind: np.ndarray


def _direction(
    points: np.ndarray,
    distance: np.ndarray,
    tolerance: np.ndarray,
    kind: np.ndarray,
    seams: np.ndarray,
    other_whole: trimesh.Trimesh,
    other_parts: Sequence[tuple[trimesh.Trimesh, np.ndarray]],
    placed: Sequence[PlacedSymbol],
) -> Samples:
    """One surface figure's samples, each held by its own face's bound at its
    distance to the other union or by the parts (:func:`held_by_parts`),
    whichever holds it more loosely.

    Every sample past its own bound is held by the parts; so is every one
    within :data:`SEAM_REACH` of a seam (``seams``, :func:`seam_points`),
    the farthest from its bound first, until none left can be the figure's
    worst (a sample's ratio to its bound can only fall).
    """
    from scipy.spatial import cKDTree

    value, tolerance, kind = distance.copy(), tolerance.copy(), kind.copy()
    ratio = distance / tolerance
    near = np.zeros(len(points), dtype=bool)
    if len(seams) and len(points):
        gap, _ = cKDTree(seams).query(points, distance_upper_bound=SEAM_REACH)
        near = np.isfinite(gap)
    candidate = near | (ratio > 1.0)
    worst = float(ratio[~candidate].max(initial=0.0))  # kept as they are
    order = np.flatnonzero(candidate)
    order = order[np.argsort(-ratio[order], kind="stable")]
    start = 0
    while start < len(order) and (ratio[order[start]] > 1.0 or ratio[order[start]] > worst):
        size = max(CHUNK, int(np.count_nonzero(ratio[order[start:]] > 1.0)))
        chunk = order[start : start + size]
        held = held_by_parts(points[chunk], distance[chunk], other_whole, other_parts, placed)
        looser = held.value / np.maximum(held.tolerance, 1e-12) < ratio[chunk]
        sel = chunk[looser]
        value[sel], tolerance[sel], kind[sel] = held.value[looser], held.tolerance[looser], held.kind[looser]
        worst = max(worst, float((value[chunk] / tolerance[chunk]).max()))
        start += size
    return Samples(points, distance, value, tolerance, kind)


def whole_samples(
    scad_whole: trimesh.Trimesh,
    whole: FacedWhole,
    placed: Sequence[PlacedSymbol],
    scad_parts: Mapping[str, tuple[trimesh.Trimesh, np.ndarray]],
    spacing: float,
) -> tuple[Samples, Samples]:
    """Both surface figures' samples of OpenSCAD's whole against build123d's union.

    Args:
        scad_whole: OpenSCAD's whole (its own render, or the union of its
            placed symbols), closed.
        whole: build123d's :class:`~armature.comparison.whole.FacedWhole` of ``placed``.
        placed: build123d's parts, in the union's order.
        scad_parts: OpenSCAD's parts by node name: (its symbol mesh,
            OpenSCAD's world matrix of the node); a node OpenSCAD's tree
            lacks (its placement fails) holds no sample.
        spacing: the sample spacing, mm.

    Returns:
        (openscad->build123d, build123d->openscad) :class:`Samples`.
    """
    b123d = whole.faced.mesh
    seams = seam_points(whole)
    a_points, _ = surface_samples(scad_whole, spacing)
    a_dist, nearest = point_distances(a_points, b123d)
    a_tol, a_kind = whole.tolerance.at(a_points, whole.faced.face_index[nearest])
    py_parts = [(p.faced.mesh, p.matrix) for p in placed]
    a = _direction(a_points, a_dist, a_tol, a_kind, seams, b123d, py_parts, placed)
    b_points, b_tri = surface_samples(b123d, spacing)
    b_dist, _ = point_distances(b_points, scad_whole)
    b_tol, b_kind = whole.tolerance.at(b_points, whole.faced.face_index[b_tri])
    paired = [p for p in placed if p.name in scad_parts]
    b = _direction(b_points, b_dist, b_tol, b_kind, seams, scad_whole, [scad_parts[p.name] for p in paired], paired)
    return a, b


def compare_whole(
    name: str,
    scad_whole: trimesh.Trimesh,
    whole: FacedWhole,
    placed: Sequence[PlacedSymbol],
    scad_parts: Mapping[str, tuple[trimesh.Trimesh, np.ndarray]],
    spacing: float,
) -> PartReport:
    """OpenSCAD's whole against build123d's union, both ways, seams held by the parts.

    Args:
        name: the report's name (``"whole (parts)"``).
        scad_whole, whole, placed, scad_parts, spacing: as :func:`whole_samples`.

    Returns:
        The :class:`~armature.comparison.figures.PartReport`: the surface
        figures (each sample held to its face's bound, or where parts meet to
        theirs: :func:`held_by_parts`) and the symmetric difference.
    """
    a, b = whole_samples(scad_whole, whole, placed, scad_parts, spacing)
    figures: list[Figure] = [
        worst_figure(SURFACE_FIGURES[0], a.value, a.tolerance, a.points, a.kind),
        worst_figure(SURFACE_FIGURES[1], b.value, b.tolerance, b.points, b.kind),
        Figure(VOLUME_FIGURE, symmetric_difference(scad_whole, whole.faced.mesh), whole.tolerance.gap_volume),
    ]
    kinds = kind_rows("openscad->build123d", a.value, a.tolerance, a.kind) + kind_rows(
        "build123d->openscad", b.value, b.tolerance, b.kind
    )
    vertices = (len(scad_whole.vertices), len(whole.faced.mesh.vertices))
    return PartReport(name, figures, vertices, (len(a.points), len(b.points)), kinds)
