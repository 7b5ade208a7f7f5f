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
- each symbol's curved-edge zones move with it.

The seams, where the union puts two parts' faces side by side, get no
zone of their own: a sample there is held by the parts that meet
(:mod:`armature.comparison.seams`), not by a bound widened by their angle.

The triangles are OCCT's own (every vertex on the exact surface, every facet
within the kit's deflection of it); the union cuts them along the exact
meshes' intersections, so the mesh is the fused solid's to within that
deflection away from the seams (where two meshes of one crevice differ as
two implementations' do), which tests/test_whole.py measures against OCCT's
fuse.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

from armature.comparison.tolerance import EdgeZone, FaceTolerance, SurfaceTolerance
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
    field = SurfaceTolerance(
        kept,
        EdgeZone(
            np.vstack([z.points for z in zones]),
            np.concatenate([z.tolerance for z in zones]),
            np.concatenate([z.reach for z in zones]),
        ),
    )
    return FacedWhole(FacedMesh(mesh, face_index), field, part, tuple(p.name for p in placed))
