"""The kit's shortcuts against what they replace: prints a table of wall-clock times, never asserts.

    python bench/shortcuts.py [--repeat 3] [--parts 1000 4000]

Each row is one place where the kit does not take a library's obvious way, the
reason its docstring gives in a line, timed both ways on the same input:

- ``polyhedron``: :func:`armature.solids.polyhedra.polyhedron` builds OCCT's
  topology directly; OCCT's ``BRepBuilderAPI_Sewing`` finds the shared edges
  by distance (the faces of the humanoid's chest ellipsoid, both checked valid);
- ``instance``: :func:`armature.hierarchy.tree.instance` against ``copy.copy``
  (which copies the whole solid first) of the humanoid's chest ellipsoid;
- ``3MF geometry``: :func:`armature.formats.threemf.write` hands lib3mf packed
  arrays; lib3mf's Python ``SetGeometry`` takes a ctypes object per vertex and
  per triangle (an icosphere of 81,920 triangles, one object, written);
- ``3MF validity``: :func:`armature.formats.threemf.write` runs lib3mf's
  ``IsValid`` once per symbol (``kinds``), not once per part (20 copies of the
  humanoid's chest);
- ``3MF components``: :func:`armature.formats.threemf.write_components` writes
  the XML; lib3mf's ``AddComponentsObject`` slows with every resource already
  added (11 symbol meshes placed by each count of ``--parts``; the stadium has 10,000).

Times are the median of ``--repeat`` runs (the components, once), this machine.
"""

from __future__ import annotations

import argparse
import copy
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

from bench import timed  # noqa: E402


def sewn(polygons) -> object:
    """The polygons as one solid, their shared edges found by OCCT's sewing."""
    from build123d import Solid
    from OCP.BRepBuilderAPI import (
        BRepBuilderAPI_MakeFace,
        BRepBuilderAPI_MakePolygon,
        BRepBuilderAPI_MakeSolid,
        BRepBuilderAPI_Sewing,
    )
    from OCP.gp import gp_Pnt
    from OCP.TopoDS import TopoDS

    sewing = BRepBuilderAPI_Sewing(1e-6)
    for poly in polygons:
        wire = BRepBuilderAPI_MakePolygon()
        for p in poly:
            wire.Add(gp_Pnt(*map(float, p)))
        wire.Close()
        sewing.Add(BRepBuilderAPI_MakeFace(wire.Wire(), True).Face())
    sewing.Perform()
    solid = Solid(BRepBuilderAPI_MakeSolid(TopoDS.Shell(sewing.SewedShape())).Solid())
    assert solid.is_valid and solid.volume > 0  # the check polyhedron() makes
    return solid


def polygons_of(solid) -> list[list[tuple[float, float, float]]]:
    """Each face's corners in order, counter-clockwise seen from outside: a polyhedron's polygons."""
    from OCP.BRep import BRep_Tool
    from OCP.BRepTools import BRepTools_WireExplorer
    from OCP.TopAbs import TopAbs_REVERSED

    out = []
    for face in solid.faces():
        walk = BRepTools_WireExplorer(face.outer_wire().wrapped, face.wrapped)
        corners = []
        while walk.More():
            p = BRep_Tool.Pnt_s(walk.CurrentVertex())
            corners.append((p.X(), p.Y(), p.Z()))
            walk.Next()
        out.append(corners[::-1] if face.wrapped.Orientation() == TopAbs_REVERSED else corners)
    return out


def lib3mf_geometry(path: str, mesh) -> None:
    """One mesh object written as lib3mf's own Python API takes it (``SetGeometry``)."""
    import lib3mf

    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    obj = model.AddMeshObject()
    obj.SetName("mesh")
    vertices = [lib3mf.Position(ctypes_floats(v)) for v in np.asarray(mesh.vertices, dtype=float).tolist()]
    triangles = [lib3mf.Triangle(ctypes_uints(f)) for f in np.asarray(mesh.faces, dtype=np.int64).tolist()]
    obj.SetGeometry(vertices, triangles)
    obj.IsValid()
    model.AddBuildItem(obj, wrapper.GetIdentityTransform())
    model.QueryWriter("3mf").WriteToFile(path)


def ctypes_floats(v):
    import ctypes

    return (ctypes.c_float * 3)(*v)


def ctypes_uints(f):
    import ctypes

    return (ctypes.c_uint32 * 3)(*f)


def lib3mf_components(path: str, meshes: dict, parts: list) -> None:
    """The components 3MF of :func:`armature.formats.threemf.write_components`, built by lib3mf."""
    import ctypes

    import lib3mf

    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    objects = {}
    for key, mesh in meshes.items():
        obj = model.AddMeshObject()
        obj.SetName(key[0])
        vertices = [lib3mf.Position(ctypes_floats(v)) for v in np.asarray(mesh.vertices, dtype=float).tolist()]
        triangles = [lib3mf.Triangle(ctypes_uints(f)) for f in np.asarray(mesh.faces, dtype=np.int64).tolist()]
        obj.SetGeometry(vertices, triangles)
        objects[key] = obj
    for name, key, m in parts:
        fields = ((ctypes.c_float * 3) * 4)(*[(ctypes.c_float * 3)(*m[:3, col]) for col in range(4)])
        components = model.AddComponentsObject()
        components.SetName(name)
        components.AddComponent(objects[key], lib3mf.Transform(fields))
        model.AddBuildItem(components, wrapper.GetIdentityTransform())
    model.QueryWriter("3mf").WriteToFile(path)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--parts", type=int, nargs="+", default=[1000, 4000], help="parts of a components 3MF")
    args = parser.parse_args()

    import trimesh

    from armature.formats import threemf
    from armature.hierarchy import tree
    from armature.meshes import mesh as meshes
    from armature.models import humanoid
    from armature.solids import polyhedra

    rows = []
    chest = polyhedra.ellipsoid(humanoid.CHEST_RADII)
    polygons = polygons_of(chest)
    direct = polyhedra.polyhedron(polygons)
    glued = sewn(polygons)
    assert len(direct.faces()) == len(glued.faces()) == len(polygons) and abs(direct.volume - glued.volume) < 1e-6
    rows.append(
        (
            f"polyhedron of an ellipsoid, {len(polygons)} faces",
            timed(lambda: polyhedra.polyhedron(polygons), args.repeat),
            timed(lambda: sewn(polygons), args.repeat),
            "BRepBuilderAPI_Sewing",
        )
    )
    rows.append(
        (
            f"instance of an ellipsoid, {len(chest.faces())} faces",
            timed(lambda: tree.instance(chest), args.repeat),
            timed(lambda: copy.copy(chest), args.repeat),
            "copy.copy",
        )
    )

    sphere = trimesh.creation.icosphere(subdivisions=6, radius=50.0)
    with tempfile.TemporaryDirectory(prefix="armature-bench-") as work:
        out = f"{work}/one.3mf"
        rows.append(
            (
                f"3MF of one mesh, {len(sphere.faces)} triangles",
                timed(lambda: threemf.write(out, [("mesh", None, sphere)]), args.repeat),
                timed(lambda: lib3mf_geometry(out, sphere), args.repeat),
                "lib3mf SetGeometry",
            )
        )

        part = meshes.tessellate(chest)
        copies = [(f"chest{i}", None, part) for i in range(20)]
        rows.append(
            (
                f"3MF of 20 copies of a part, {len(part.faces)} triangles",
                timed(lambda: threemf.write(out, copies, kinds=["chest"] * len(copies)), args.repeat),
                timed(lambda: threemf.write(out, copies), args.repeat),
                "lib3mf IsValid of every part",
            )
        )

        symbols = {(f"symbol{i}", None): trimesh.creation.icosphere(subdivisions=2, radius=5.0 + i) for i in range(11)}
        keys = list(symbols)
        for count in args.parts:
            parts = []
            for i in range(count):
                m = np.eye(4)
                m[:3, 3] = (i % 100 * 20.0, i // 100 * 20.0, 0.0)
                parts.append((f"part{i}", keys[i % len(keys)], m))
            rows.append(
                (
                    f"3MF of {count} components of 11 meshes",
                    timed(lambda: threemf.write_components(f"{work}/kit.3mf", symbols, parts), 1),
                    timed(lambda: lib3mf_components(f"{work}/lib3mf.3mf", symbols, parts), 1),
                    "lib3mf AddComponentsObject",
                )
            )

    print(f"{'what':<48}{'kit s':>9}{'other s':>10}{'other / kit':>13}  the other way")
    for what, kit, other, how in rows:
        ratio = f"{other / kit:.1f}" if kit > 0 else "-"
        print(f"{what:<48}{kit:>9.3g}{other:>10.3g}{ratio:>13}  {how}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
