"""A posed model's export meshes, made of its symbols, at any size.

An export is each drawn node's symbol mesh placed by the node's world matrix
(:mod:`armature.exports.symbols`), unioned. This module does that on plain arrays
(no trimesh, no build123d: a pose edit whose symbols are cached imports
neither), and for a scene of instances (the traffic, the crowd) it does it
the way the lecture draws a scene:

- the instances (the root's children: ``car3``, ``figure537``) are grouped
  by **instance pose**: the same symbols at the same matrices in the
  instance's own frame (:func:`armature.hierarchy.layout.instance_poses`, with this
  implementation's own matrices);
- each instance pose is unioned once, in the instance's frame (manifold3d);
- when no two instances' boxes meet, the scene's union is those unions,
  each placed by its instance's matrix, side by side: the STL is streamed
  instance by instance (:func:`write_stl`), never the whole scene in memory.
  Where two instances' boxes meet, the scene is unioned whole instead.

A mesh here is a :class:`Mesh`: ``vertices`` (n, 3) float and ``faces``
(m, 3) int, closed, outward facing.

The STL's canonical form (:mod:`armature.meshes.canonical`): facets sorted by their
bytes within each instance, instances in tree order; a model that is not a
scene of instances is one instance, so its STL is sorted whole, as
:func:`armature.meshes.canonical.stl_bytes` sorts it.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from armature.hierarchy.layout import Layout
from armature.meshes import canonical


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh as two arrays.

    Attributes:
        vertices: (n, 3) float, mm.
        faces: (m, 3) int, indices into ``vertices``, counter-clockwise seen
            from outside.
    """

    vertices: np.ndarray
    faces: np.ndarray

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) float: the least and the greatest corner."""
        return np.array([self.vertices.min(axis=0), self.vertices.max(axis=0)])


def place(mesh: Mesh, matrix: np.ndarray) -> Mesh:
    """``mesh`` moved by the (4, 4) ``matrix`` (a mirror turns the facets back out)."""
    vertices = np.asarray(mesh.vertices) @ matrix[:3, :3].T + matrix[:3, 3] + 0.0  # + 0.0: no -0
    faces = np.asarray(mesh.faces)
    return Mesh(vertices, faces[:, ::-1] if np.linalg.det(matrix[:3, :3]) < 0 else faces)


def clean(mesh: Mesh, digits: int = 6) -> Mesh:
    """The mesh in canonical form: vertices equal to ``digits`` decimals (mm)
    made one, zero-area facets and unused vertices dropped (OCCT meshes a
    sphere's poles with zero-area triangles whose corners are distinct nodes
    at one point), vertices in (x, y, z) order, each facet turned to start
    at its least vertex (its winding kept) and the facets sorted.

    The same surface gives the same arrays whatever order its facets came in
    (OpenSCAD's CGAL lists them differently each run), so an export made of
    clean symbol meshes is canonical as it is written.
    """
    keys = np.round(np.asarray(mesh.vertices, dtype=float), digits)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    faces = inverse.reshape(-1)[np.asarray(mesh.faces)]
    v = np.asarray(mesh.vertices, dtype=float)[first]
    a, b, c = (v[faces[:, i]] for i in range(3))
    area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    keep = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2]) & (area > 0)
    faces = faces[keep]
    used, faces = np.unique(faces.reshape(-1), return_inverse=True)
    faces = faces.reshape(-1, 3)
    roll = (np.argmin(faces, axis=1)[:, None] + np.arange(3)) % 3
    faces = np.take_along_axis(faces, roll, axis=1)
    faces = faces[np.lexsort((faces[:, 2], faces[:, 1], faces[:, 0]))]
    return Mesh(v[used] + 0.0, faces)


def cleaned(symbol_mesh: Callable[[str], Mesh]) -> Callable[[str], Mesh]:
    """``symbol_mesh`` with each symbol's mesh :func:`clean` ed once and kept."""
    kept: dict[str, Mesh] = {}

    def mesh(symbol: str) -> Mesh:
        if symbol not in kept:
            kept[symbol] = clean(symbol_mesh(symbol))
        return kept[symbol]

    return mesh


def solid(mesh) -> tuple[Any, object]:
    """A closed mesh (anything with ``vertices`` and ``faces``) as a manifold3d
    ``Manifold``: ``(manifold, status)``, the manifold ``None`` with the
    status saying why where the mesh is not a closed manifold (manifold3d 4
    raises where 3.5 returns a status: both come back as a status)."""
    import manifold3d

    try:
        m = manifold3d.Manifold(
            manifold3d.Mesh(np.asarray(mesh.vertices, np.float32), np.asarray(mesh.faces, np.uint32))
        )
        status = m.status()
    except Exception as error:
        return None, error
    return (m if status == manifold3d.Error.NoError else None), status


def solid64(mesh) -> tuple[Any, object]:
    """:func:`solid` with the vertices kept in float64 (manifold3d's ``Mesh64``)."""
    import manifold3d

    try:
        m = manifold3d.Manifold(
            manifold3d.Mesh64(
                np.ascontiguousarray(mesh.vertices, dtype=np.float64), np.ascontiguousarray(mesh.faces, dtype=np.uint64)
            )
        )
        status = m.status()
    except Exception as error:
        return None, error
    return (m if status == manifold3d.Error.NoError else None), status


def union(meshes: Sequence[Mesh], names: Sequence[str] | None = None, *, double: bool = False) -> Mesh:
    """The union of closed meshes as one solid (manifold3d, the library
    OpenSCAD's Manifold backend is built on).

    Args:
        meshes: closed, outward-facing meshes.
        names: each mesh's name, for the error.
        double: carry the vertices through the boolean in float64 (the
            comparison's unions); by default in float32, as the exports'
            files hold them. A float32 union can round two of its vertices
            to one point, so that a mesh merged by position is no longer
            closed (three faces on an edge): a whole compared as a surface
            needs the float64 one.

    Raises:
        ValueError: a mesh that is not a closed manifold (named by ``names``).
    """
    import manifold3d

    solids = []
    for i, m in enumerate(meshes):
        made, status = solid64(m) if double else solid(m)
        if made is None:
            raise ValueError(f"{names[i] if names else f'mesh {i}'}: not a closed manifold: {status}")
        solids.append(made)
    result = manifold3d.Manifold.batch_boolean(solids, manifold3d.OpType.Add)
    out = result.to_mesh64() if double else result.to_mesh()
    return Mesh(np.asarray(out.vert_properties, dtype=float)[:, :3], np.asarray(out.tri_verts, dtype=np.int64))


def group_unions(
    lay: Layout, symbol_mesh: Callable[[str], Mesh], progress: Callable[[int, int], None] | None = None
) -> list[Mesh]:
    """Each group's union, in the group's frame."""
    out = []
    for i, group in enumerate(lay.groups):
        out.append(union([place(symbol_mesh(d.symbol), d.matrix) for d in group], [d.name for d in group]))
        if progress:
            progress(i + 1, len(lay.groups))
    return out


def whole(lay: Layout, unions: Sequence[Mesh]) -> Mesh:
    """The layout's union as one mesh in memory (each instance's group union
    placed): what :func:`write_stl` streams, for a model small enough to hold."""
    vertices, faces, offset = [], [], 0
    for _, g, m in lay.instances:
        placed = place(unions[g], m)
        vertices.append(placed.vertices)
        faces.append(placed.faces + offset)
        offset += len(placed.vertices)
    return Mesh(np.vstack(vertices), np.vstack(faces))


def _records(mesh: Mesh) -> np.ndarray:
    """The mesh's binary STL facets in canonical form, sorted: (k,) ``V50``."""
    v32 = np.asarray(mesh.vertices, dtype=np.float64)[np.asarray(mesh.faces)].astype(np.float32)
    w = v32.astype(np.float64)
    cross = np.cross(w[:, 1] - w[:, 0], w[:, 2] - w[:, 0])
    facets = np.zeros(len(v32), dtype=canonical.FACET)
    facets["normal"] = cross / np.maximum(np.linalg.norm(cross, axis=1), 1e-300)[:, None]
    facets["v"] = v32
    return canonical.sorted_facets(facets)


def write_stl(
    path: Path | str, lay: Layout, unions: Sequence[Mesh], progress: Callable[[int, int], None] | None = None
) -> int:
    """Write the binary STL of the layout's union, instance by instance.

    Each instance's facets are its group's union placed by its matrix, sorted
    by their bytes (:mod:`armature.meshes.canonical`); one instance is in memory at
    a time.

    Returns:
        The number of facets written.
    """
    count = 0
    with open(path, "wb") as f:
        f.write(canonical.STL_HEADER + struct.pack("<I", 0))
        for i, (_, g, m) in enumerate(lay.instances):
            records = _records(place(unions[g], m))
            f.write(records.tobytes())
            count += len(records)
            if progress:
                progress(i + 1, len(lay.instances))
        f.seek(80)
        f.write(struct.pack("<I", count))
    return count
