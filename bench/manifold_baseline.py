"""The benches' baseline: placed meshes unioned by manifold3d alone and written as a binary STL.

No kit code: what an export is measured against (bench/crowd.py, bench/hotel.py
run it in their job processes, after reading the meshes and matrices).
"""

from __future__ import annotations

import struct
from collections.abc import Iterable

import numpy as np


def union_to_stl(placed: Iterable[tuple[np.ndarray, np.ndarray, np.ndarray]], path: str) -> None:
    """Union every placed mesh with one ``Manifold.batch_boolean`` and write the binary STL.

    Args:
        placed: ``(vertices (n, 3) float, faces (m, 3) int, matrix (4, 4) float)`` for each piece.
        path: the STL to write.
    """
    import manifold3d

    solids = []
    for vertices, faces, m in placed:
        v = vertices @ m[:3, :3].T + m[:3, 3]
        solids.append(manifold3d.Manifold(manifold3d.Mesh(v.astype(np.float32), faces.astype(np.uint32))))
    mesh = manifold3d.Manifold.batch_boolean(solids, manifold3d.OpType.Add).to_mesh()
    v = np.asarray(mesh.vert_properties, dtype=np.float32)[:, :3][np.asarray(mesh.tri_verts)]
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1), 1e-30)[:, None]
    facets = np.zeros(len(v), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    facets["n"], facets["v"] = n, v
    with open(path, "wb") as f:
        f.write(b" " * 80 + struct.pack("<I", len(facets)))
        f.write(facets.tobytes())
