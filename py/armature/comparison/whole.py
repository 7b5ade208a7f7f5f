"""The whole posed model as one mesh that remembers its parts and faces.

build123d's whole used to be OCCT's fuse of the placed solids, meshed: 4.5 s
a humanoid pose, 30 s for fifty cars. Here each symbol's faced mesh
(:class:`armature.meshes.mesh.FacedMesh`, meshed once per symbol) is placed by its
node's world matrix, and the placed meshes are unioned by manifold3d, which
carries each triangle's face id through the boolean. So every triangle of
the union still knows its part and its face, and the union's tolerance field
(:class:`armature.comparison.tolerance.SurfaceTolerance`) is made of the placed
symbols' fields:

- each face keeps its own bound (a plane the precision, a curved face its
  faceting bound), its area now what is left of it in the union;
- each symbol's curved-edge zones move with it;
- and a **seam** is added wherever the union puts two parts' faces side by
  side (the curve where a forearm enters a hand, a link sits on a plate):
  OCCT's fuse made these curves edges of the fused solid and zoned them;
  here they are the union's mesh edges between triangles of two parts, and
  each is zoned by the same rule (:func:`armature.comparison.tolerance.edge_tolerance`:
  the two faces' bounds, widened by the angle between them). Two planes
  meeting need no zone.

The triangles are OCCT's own (every vertex on the exact surface, every facet
within the kit's deflection of it); the union cuts them along the exact
meshes' intersections, so the mesh is the fused solid's to within that
deflection, which tests/test_whole.py measures against OCCT's fuse.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

from armature.comparison.tolerance import (
    EdgeZone,
    FaceTolerance,
    SurfaceTolerance,
    edge_factor,
    edge_reach,
    edge_spacing,
    edge_tolerance,
)
from armature.meshes.mesh import FacedMesh


@dataclass(frozen=True)
class PlacedSymbol:
    """One node's symbol, meshed in its own frame, and where the node puts it.

    Attributes:
        name: the node.
        faced: the symbol's :class:`~armature.meshes.mesh.FacedMesh`, symbol frame.
        tolerance: the symbol's :class:`~armature.comparison.tolerance.SurfaceTolerance`.
        matrix: (4, 4) float, the node's world matrix.
    """

    name: str
    faced: FacedMesh
    tolerance: SurfaceTolerance
    matrix: np.ndarray


@dataclass(frozen=True)
class FacedWhole:
    """The union of placed symbols.

    Attributes:
        faced: the union; ``face_index`` indexes ``tolerance.faces``, every
            part's faces numbered one after the other.
        tolerance: the union's tolerance field.
        part: (m,) int, for each triangle the index in ``names`` of its part.
        names: the parts, in the order they were given.
    """

    faced: FacedMesh
    tolerance: SurfaceTolerance
    part: np.ndarray
    names: tuple[str, ...]


def _moved(points: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    return np.asarray(points, dtype=float) @ matrix[:3, :3].T + matrix[:3, 3]


def union_faced(placed: list[PlacedSymbol]) -> FacedWhole:
    """The union of the placed symbols, each triangle labelled with its part and face.

    Args:
        placed: one :class:`PlacedSymbol` per node (at least one).

    Returns:
        The :class:`FacedWhole`.

    Raises:
        ValueError: nothing to union, or a symbol mesh that is not a closed
            manifold (the message names the node).
    """
    import manifold3d

    if not placed:
        raise ValueError("union_faced() of nothing")
    offsets = np.cumsum([0] + [len(p.tolerance.faces) for p in placed])
    solids = []
    for k, p in enumerate(placed):
        faces = np.asarray(p.faced.mesh.faces, dtype=np.uint64)
        if np.linalg.det(p.matrix[:3, :3]) < 0:  # a mirror turns the facets inside out
            faces = faces[:, ::-1]
        mesh = manifold3d.Mesh64(
            np.ascontiguousarray(_moved(p.faced.mesh.vertices, p.matrix)),
            np.ascontiguousarray(faces),
            face_id=np.ascontiguousarray(p.faced.face_index + offsets[k], dtype=np.uint64),
        )
        try:
            solid = manifold3d.Manifold(mesh)
            status = solid.status()
        except Exception as error:  # later manifold3d versions raise where 3.5 reports a status
            status = error
        if status != manifold3d.Error.NoError:
            raise ValueError(f"{p.name}: its symbol mesh is not a closed manifold ({status})")
        solids.append(solid)
    out = manifold3d.Manifold.batch_boolean(solids, manifold3d.OpType.Add).to_mesh64()
    mesh = trimesh.Trimesh(
        np.asarray(out.vert_properties)[:, :3], np.asarray(out.tri_verts, dtype=np.int64), process=False
    )
    face_index = np.asarray(out.face_id, dtype=np.int64)
    part = np.searchsorted(offsets, face_index, side="right") - 1

    bounds = [f for p in placed for f in p.tolerance.faces]
    areas = np.bincount(face_index, weights=mesh.area_faces, minlength=len(bounds))
    kept = tuple(
        FaceTolerance(int(offsets[k] + f.index), f.kind, f.bound, float(areas[offsets[k] + f.index]))
        for k, p in enumerate(placed)
        for f in p.tolerance.faces
    )
    zones = [
        EdgeZone(
            _moved(p.tolerance.zones.points, p.matrix).reshape(-1, 3),
            p.tolerance.zones.tolerance,
            p.tolerance.zones.reach,
        )
        for p in placed
    ]
    zones.append(seam_zones(mesh, face_index, part, np.array([f.bound for f in kept])))
    field = SurfaceTolerance(
        kept,
        EdgeZone(
            np.vstack([z.points for z in zones]),
            np.concatenate([z.tolerance for z in zones]),
            np.concatenate([z.reach for z in zones]),
        ),
    )
    return FacedWhole(FacedMesh(mesh, face_index), field, part, tuple(p.name for p in placed))


def seam_zones(mesh: trimesh.Trimesh, face_index: np.ndarray, part: np.ndarray, bound: np.ndarray) -> EdgeZone:
    """The zones along the seams of a union: its mesh edges between two parts' faces.

    Args:
        mesh: the union (vertices shared between triangles).
        face_index: (m,) int, each triangle's face.
        part: (m,) int, each triangle's part.
        bound: (f,) float, each face's bound (mm; 0 for a plane).

    Returns:
        The :class:`~armature.comparison.tolerance.EdgeZone` of every seam edge with a
        curved face on at least one side: points along the edge at the edge
        rule's spacing, each with the edge's tolerance and reach.
    """
    pairs = mesh.face_adjacency  # (e, 2) triangles sharing an edge
    seam = part[pairs[:, 0]] != part[pairs[:, 1]]
    b = bound[face_index[pairs[seam, 0]]] + bound[face_index[pairs[seam, 1]]]
    curved = b > 0
    if not np.any(curved):
        return EdgeZone(np.zeros((0, 3)), np.zeros(0), np.zeros(0))
    b = b[curved]
    ends = mesh.vertices[mesh.face_adjacency_edges[seam][curved]]  # (k, 2, 3)
    factor = edge_factor(np.sin(mesh.face_adjacency_angles[seam][curved]))
    spacing = edge_spacing(b)
    count = np.ceil(np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1) / spacing).astype(np.int64) + 1
    edge = np.repeat(np.arange(len(b)), count)
    step = np.arange(len(edge)) - np.repeat(np.cumsum(count) - count, count)
    t = (step / np.repeat(count - 1, count))[:, None]
    points = ends[edge, 0] + t * (ends[edge, 1] - ends[edge, 0])
    return EdgeZone(points, edge_tolerance(b, factor)[edge], edge_reach(b, factor, spacing)[edge])
