"""Meshes: tessellating build123d shapes, reading OpenSCAD's, writing safely.

Mesh arrays follow trimesh: vertices ``(n, 3) float`` in millimetres, faces
``(m, 3) int``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

TESSELLATION_TOLERANCE = 0.02
"""Linear deflection (mm, absolute) asked of every build123d tessellation."""

ANGULAR_TOLERANCE = 0.1
"""Angular deflection (radians) of every build123d tessellation: about 63
segments a circle, as OpenSCAD's 60 at ``$fa = 6``."""


def face_triangulation(face) -> tuple[float, float]:
    """What OCCT's triangulation of one face says about it.

    Returns:
        (deflection, size): the deflection OCCT reports it achieved (how far
        its triangles may stray from the exact surface, mm) and the largest
        extent of its nodes (mm), which lie on the surface.

    Raises:
        ValueError: the face is not meshed (:func:`triangulate` first).
            build123d's ``bounding_box()`` drops a shape's triangulation, so
            the size is read from the nodes instead.
    """
    from OCP.BRep import BRep_Tool
    from OCP.TopLoc import TopLoc_Location

    poly = BRep_Tool.Triangulation_s(face.wrapped, TopLoc_Location())
    if poly is None:
        raise ValueError("the face has no triangulation: triangulate() the shape first")
    nodes = np.array([(p.X(), p.Y(), p.Z()) for p in (poly.Node(i) for i in range(1, poly.NbNodes() + 1))])
    return float(poly.Deflection()), float((nodes.max(axis=0) - nodes.min(axis=0)).max())


def triangulate(shape, tolerance: float = TESSELLATION_TOLERANCE,
                angular_tolerance: float = ANGULAR_TOLERANCE) -> None:
    """Mesh ``shape`` in place with an ABSOLUTE deflection of ``tolerance`` mm.

    build123d's ``tessellate``, ``export_stl`` and ``Mesher`` ask OCCT for a
    deflection relative to each shape's size (0.01 becomes 1 mm on a 100 mm
    part) and keep a finer triangulation that is already there; meshing first
    with an absolute deflection makes every one of them use it. The
    triangulation lives on the shared geometry, so instances of one symbol
    are meshed once.
    """
    from OCP.BRepMesh import BRepMesh_IncrementalMesh

    BRepMesh_IncrementalMesh(shape.wrapped, tolerance, False, angular_tolerance, True)


def tessellate(shape, tolerance: float = TESSELLATION_TOLERANCE,
               angular_tolerance: float = ANGULAR_TOLERANCE) -> trimesh.Trimesh:
    """A build123d shape as a trimesh, vertices merged across faces.

    Every vertex lies on the exact surface; every facet within ``tolerance``
    mm of it (:func:`triangulate`).
    """
    import tempfile

    from OCP.StlAPI import StlAPI_Writer

    triangulate(shape, tolerance, angular_tolerance)
    # OCCT writes its triangulation as binary STL in C++; numpy reads it back:
    # far faster than walking the nodes from Python.
    with tempfile.TemporaryDirectory(prefix="armature-mesh-") as work:
        path = f"{work}/shape.stl"
        writer = StlAPI_Writer()
        writer.ASCIIMode = False
        if not writer.Write(shape.wrapped, path):
            raise ValueError("OCCT could not write the shape's triangulation")
        mesh = trimesh.load(path, file_type="stl", process=False)
    return clean(mesh)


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
    """One mesh from an STL or 3MF file, all objects concatenated, vertices merged."""
    loaded = trimesh.load(str(path), force="mesh", process=True)
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise ValueError(f"{path}: no triangles")
    return loaded


def write_3mf(path, objects: list[tuple[str, str | None, trimesh.Trimesh]]) -> None:
    """Write a multi-object 3MF with lib3mf (the library build123d's Mesher uses).

    Args:
        path: the .3mf file to write (as it is: wrap it in
            :func:`armature.atomic.target`).
        objects: (name, colour name, mesh) per object; the name becomes the
            object's name, the colour its base material (build123d ``Color``
            names; ``None``: no material, and build123d is not imported).
            Meshes should be :func:`clean`: closed, no zero-area facets.

    Raises:
        ValueError: a mesh that lib3mf finds invalid.
    """
    import ctypes

    import lib3mf

    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    model.SetUnit(lib3mf.ModelUnit.MilliMeter)
    for name, color, mesh in objects:
        obj = model.AddMeshObject()
        obj.SetName(name)
        vertices = [lib3mf.Position((ctypes.c_float * 3)(*map(float, v))) for v in mesh.vertices]
        triangles = [lib3mf.Triangle((ctypes.c_uint * 3)(*map(int, f))) for f in mesh.faces]
        obj.SetGeometry(vertices, triangles)
        if color is not None:
            _set_color(wrapper, model, obj, color)
        if not obj.IsValid():
            raise ValueError(f"{path}: lib3mf finds the mesh of {name!r} invalid")
        model.AddBuildItem(obj, wrapper.GetIdentityTransform())
    model.QueryWriter("3mf").WriteToFile(str(path))


def _set_color(wrapper, model, obj, color: str) -> None:
    """Give a lib3mf mesh object a base material of a build123d colour name."""
    from build123d import Color

    group = model.AddBaseMaterialGroup()
    rgba = tuple(Color(color))
    index = group.AddMaterial(Name=color, DisplayColor=wrapper.FloatRGBAToColor(*rgba))
    obj.SetObjectLevelProperty(group.GetResourceID(), index)
