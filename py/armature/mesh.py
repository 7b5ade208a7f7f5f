"""Meshes: tessellating build123d shapes, reading OpenSCAD's, writing safely.

Mesh arrays follow trimesh: vertices ``(n, 3) float`` in millimetres, faces
``(m, 3) int``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

TESSELLATION_TOLERANCE = 0.01
"""Linear deflection (mm) of every build123d tessellation the kit makes."""

ANGULAR_TOLERANCE = 0.2
"""Angular deflection (radians) of every build123d tessellation."""


def tessellate(shape, tolerance: float = TESSELLATION_TOLERANCE,
               angular_tolerance: float = ANGULAR_TOLERANCE) -> trimesh.Trimesh:
    """A build123d shape as a trimesh, vertices merged across faces.

    Every vertex lies on the exact surface; every facet within ``tolerance``
    of it (OCCT's BRepMesh, as build123d's ``export_stl`` uses).
    """
    verts, tris = shape.tessellate(tolerance, angular_tolerance)
    v = np.array([(p.X, p.Y, p.Z) for p in verts], dtype=float).reshape(-1, 3)
    f = np.array(tris, dtype=np.int64).reshape(-1, 3)
    return trimesh.Trimesh(v, f, process=True)


def read(path: Path | str) -> trimesh.Trimesh:
    """One mesh from an STL or 3MF file, all objects concatenated, vertices merged."""
    loaded = trimesh.load(str(path), force="mesh", process=True)
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise ValueError(f"{path}: no triangles")
    return loaded
