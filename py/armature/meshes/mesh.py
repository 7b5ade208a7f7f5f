"""Meshes: tessellating build123d shapes, reading OpenSCAD's, writing safely.

Mesh arrays follow trimesh: vertices ``(n, 3) float`` in millimetres, faces
``(m, 3) int``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from armature import archives
from armature.meshes.faceting import ANGULAR_TOLERANCE, TESSELLATION_TOLERANCE


def face_triangulation(face) -> tuple[float, float]:
    """What OCCT's triangulation of one face says about it.

    Returns:
        (deflection, size): the deflection OCCT reports it achieved (how far
        its triangles may stray from the exact surface, mm) and the largest
        extent of its nodes (mm), which lie on the surface.

    Raises:
        ValueError: the face is not meshed (:func:`triangulate` first).
    """
    from OCP.BRep import BRep_Tool
    from OCP.TopLoc import TopLoc_Location

    poly = BRep_Tool.Triangulation_s(face.wrapped, TopLoc_Location())
    if poly is None:
        raise ValueError("the face has no triangulation: triangulate() the shape first")
    # The size from the nodes: build123d's bounding_box() would drop the triangulation.
    nodes = np.array([(p.X(), p.Y(), p.Z()) for p in (poly.Node(i) for i in range(1, poly.NbNodes() + 1))])
    return float(poly.Deflection()), float((nodes.max(axis=0) - nodes.min(axis=0)).max())


def triangulate(shape, tolerance: float = TESSELLATION_TOLERANCE, angular_tolerance: float = ANGULAR_TOLERANCE) -> None:
    """Mesh ``shape`` in place with an absolute deflection of ``tolerance`` mm.

    build123d's ``tessellate``, ``export_stl`` and ``Mesher`` ask OCCT for a
    deflection relative to the shape's size but keep a finer triangulation
    already there, so meshing first makes them use this one. Instances of one
    symbol share the triangulation.
    """
    from OCP.BRepMesh import BRepMesh_IncrementalMesh

    BRepMesh_IncrementalMesh(shape.wrapped, tolerance, False, angular_tolerance, True)


def tessellate(
    shape, tolerance: float = TESSELLATION_TOLERANCE, angular_tolerance: float = ANGULAR_TOLERANCE
) -> trimesh.Trimesh:
    """A build123d shape as a trimesh, vertices merged across faces.

    Every vertex lies on the exact surface; every facet within ``tolerance``
    mm of it (:func:`triangulate`).
    """
    import tempfile

    from OCP.StlAPI import StlAPI_Writer

    triangulate(shape, tolerance, angular_tolerance)
    # OCCT writes its triangulation as binary STL in C++: faster than walking the nodes from Python.
    with tempfile.TemporaryDirectory(prefix="armature-mesh-") as work:
        path = f"{work}/shape.stl"
        writer = StlAPI_Writer()
        writer.ASCIIMode = False
        if not writer.Write(shape.wrapped, path):
            raise ValueError("OCCT could not write the shape's triangulation")
        mesh = trimesh.load_mesh(path, file_type="stl", process=False)
    return clean(mesh)


@dataclass
class FacedMesh:
    """A build123d shape's triangulation that remembers which face each triangle meshes.

    Attributes:
        mesh: the triangles, vertices merged across faces (a closed mesh for
            a closed solid).
        face_index: (m,) int, for each triangle of ``mesh`` the index of its
            face in :func:`faces_of` order.
    """

    mesh: trimesh.Trimesh
    face_index: np.ndarray


def faces_of(shape) -> list:
    """The faces of a build123d shape, each once, in OCCT's indexed order.

    The one face order of the comparison: :func:`tessellate_faces` labels
    triangles with it and :mod:`armature.comparison.tolerance` bounds faces by it.
    """
    from build123d import Face
    from OCP.collections import IndexedMap_TopoDS_Shape_TopTools_ShapeMapHasher as TopTools_IndexedMapOfShape
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp
    from OCP.TopoDS import TopoDS

    face_map = TopTools_IndexedMapOfShape()
    TopExp.MapShapes_s(shape.wrapped, TopAbs_FACE, face_map)
    return [Face(TopoDS.Face(face_map.FindKey(i))) for i in range(1, face_map.Extent() + 1)]


def tessellate_faces(
    shape, tolerance: float = TESSELLATION_TOLERANCE, angular_tolerance: float = ANGULAR_TOLERANCE
) -> FacedMesh:
    """A build123d shape as a :class:`FacedMesh`: OCCT's triangulation, face by face.

    The same triangles as :func:`tessellate` (every vertex on the exact
    surface, every facet within ``tolerance`` mm of it), each labelled with
    the face it belongs to, so that a point's tolerance can be the one of
    its own face (:mod:`armature.comparison.tolerance`).
    """
    from OCP.BRep import BRep_Tool
    from OCP.TopAbs import TopAbs_REVERSED
    from OCP.TopLoc import TopLoc_Location

    triangulate(shape, tolerance, angular_tolerance)
    vertices, triangles, labels = [], [], []
    offset = 0
    for k, face in enumerate(faces_of(shape)):
        loc = TopLoc_Location()
        poly = BRep_Tool.Triangulation_s(face.wrapped, loc)
        if poly is None:
            raise ValueError(f"face {k} has no triangulation")
        trsf = loc.Transformation()
        nodes = [poly.Node(i).Transformed(trsf) for i in range(1, poly.NbNodes() + 1)]
        vertices.append(np.array([(p.X(), p.Y(), p.Z()) for p in nodes], dtype=float).reshape(-1, 3))
        tris = (
            np.array([poly.Triangle(i).Get() for i in range(1, poly.NbTriangles() + 1)], dtype=np.int64).reshape(-1, 3)
            - 1
        )
        if face.wrapped.Orientation() == TopAbs_REVERSED:
            tris = tris[:, ::-1]
        triangles.append(tris + offset)
        labels.append(np.full(len(tris), k, dtype=np.int64))
        offset += len(nodes)
    mesh = trimesh.Trimesh(np.vstack(vertices), np.vstack(triangles), process=False)
    face_index = np.concatenate(labels)
    mesh.merge_vertices(digits_vertex=6)
    keep = mesh.nondegenerate_faces()
    mesh.update_faces(keep)
    mesh.remove_unreferenced_vertices()
    return FacedMesh(mesh, face_index[keep])


SAMPLE_SPACING = 0.55
"""Spacing (mm) of the points :func:`surface_samples` spreads over a surface. No
point of a surface lies farther than about this from a sample (tests/test_mesh.py),
and it is below 0.564 mm, the radius of a 1 mm2 disc: every such disc holds one."""


def surface_samples(mesh: trimesh.Trimesh, spacing: float = SAMPLE_SPACING) -> tuple[np.ndarray, np.ndarray]:
    """Points spread over every triangle of ``mesh``, at most ``spacing`` apart.

    Deterministic, and even on long thin facets: rows parallel to each
    triangle's longest edge (that edge included), at most ``spacing`` apart,
    each of points at most ``spacing`` apart, and every vertex of the mesh
    once. No point of the surface is farther than about ``spacing`` from a
    sample.

    Args:
        mesh: the surface.
        spacing: mm, > 0.

    Returns:
        (points (n, 3) float, triangle (n,) int): each sample and the
        triangle of ``mesh`` it lies on.

    Raises:
        ValueError: a spacing that is not positive.
    """
    if not spacing > 0:
        raise ValueError(f"spacing {spacing}: must be positive")
    tri = np.asarray(mesh.triangles, dtype=float)  # (m, 3, 3)
    if len(tri) == 0:
        return np.zeros((0, 3)), np.zeros(0, dtype=np.int64)
    edges = np.stack([tri[:, 2] - tri[:, 1], tri[:, 0] - tri[:, 2], tri[:, 1] - tri[:, 0]], axis=1)
    longest = np.argmax(np.linalg.norm(edges, axis=2), axis=1)  # the edge opposite corner k
    m = np.arange(len(tri))
    apex = tri[m, longest]
    b = tri[m, (longest + 1) % 3]
    c = tri[m, (longest + 2) % 3]
    base = np.linalg.norm(c - b, axis=1)
    area2 = np.linalg.norm(np.cross(c - b, apex - b), axis=1)
    height = np.divide(area2, base, out=np.zeros_like(base), where=base > 0)
    rows = np.ceil(height / spacing).astype(np.int64) + 1  # v = 0, 1/(rows-1), ..., 1
    row_tri = np.repeat(m, rows)
    first = np.cumsum(rows) - rows
    k = np.arange(len(row_tri)) - np.repeat(first, rows)
    v = np.divide(k, np.repeat(rows - 1, rows), out=np.zeros(len(k)), where=np.repeat(rows, rows) > 1)
    counts = np.ceil((1 - v) * base[row_tri] / spacing).astype(np.int64) + 1
    pt_row = np.repeat(np.arange(len(row_tri)), counts)
    start = np.cumsum(counts) - counts
    j = np.arange(len(pt_row)) - np.repeat(start, counts)
    denom = np.repeat(counts - 1, counts)
    u = np.divide(j, denom, out=np.zeros(len(j)), where=denom > 0) * (1 - v[pt_row])
    t = row_tri[pt_row]
    vv = v[pt_row]
    # A triangle's corners are vertices its neighbours share: each vertex is
    # sampled once, below, not once per triangle around it (half the samples).
    first_row = k[pt_row] == 0
    last_row = (k[pt_row] == rows[t] - 1) & (rows[t] > 1)
    corner = (first_row & ((j == 0) | (j == counts[pt_row] - 1))) | last_row
    t, u, vv = t[~corner], u[~corner], vv[~corner]
    points = b[t] + u[:, None] * (c[t] - b[t]) + vv[:, None] * (apex[t] - b[t])
    faces = np.asarray(mesh.faces, dtype=np.int64)
    owner = np.full(len(mesh.vertices), -1, dtype=np.int64)
    owner[faces.reshape(-1)] = np.repeat(m, 3)  # a triangle each vertex is a corner of
    used = np.flatnonzero(owner >= 0)
    return np.vstack([np.asarray(mesh.vertices, dtype=float)[used], points]), np.concatenate([owner[used], t])


def clean(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """Merge coincident vertices (to 1e-6 mm) and drop zero-area facets.

    OCCT meshes a sphere's poles with zero-area triangles whose corners are
    distinct nodes at one point; without this the mesh is not watertight.
    """
    mesh.merge_vertices(digits_vertex=6)
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.remove_unreferenced_vertices()
    return mesh


def read(path: Path | str) -> trimesh.Trimesh:
    """One mesh from an STL or 3MF file, all objects concatenated, vertices merged.

    Raises:
        ArchiveRefused: a 3MF past the kit's bounds for a zip (:func:`armature.archives.check`).
        ValueError: the file holds no triangles.
    """
    if Path(path).suffix.lower() == ".3mf":
        archives.check(path)  # trimesh inflates no more than the declared sizes checked here
    loaded = trimesh.load(str(path), force="mesh", process=True)
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise ValueError(f"{path}: no triangles")
    return loaded
