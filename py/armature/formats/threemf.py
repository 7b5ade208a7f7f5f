"""3MF files written by lib3mf (the library build123d's Mesher uses), without trimesh.

Two layouts, both named and coloured part by part:

- :func:`write`: one mesh object per part, its mesh placed in the world;
- :func:`write_components`: each symbol's mesh once, and each part a
  components object that places it by the part's world matrix (the 3MF's own
  instancing), for a scene of more parts than
  :data:`armature.exports.export.MESH_PARTS`.

A mesh is anything with ``vertices`` ((n, 3) float) and ``faces`` ((m, 3)
int): closed, no zero-area facets (:func:`armature.meshes.posed.clean`). Colours
are build123d ``Color`` names, read by :func:`armature.hierarchy.colors.rgba`.
"""

from __future__ import annotations

import ctypes
from collections.abc import Iterable, Mapping, Sequence
from typing import Protocol

import numpy as np


class MeshLike(Protocol):
    """Anything with (n, 3) float ``vertices`` and (m, 3) int ``faces`` (a trimesh, an :class:`armature.meshes.posed.Mesh`)."""

    @property
    def vertices(self) -> np.ndarray: ...

    @property
    def faces(self) -> np.ndarray: ...


def _model():
    import lib3mf

    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    model.SetUnit(lib3mf.ModelUnit.MilliMeter)
    return wrapper, model


def _mesh_object(
    wrapper, model, path, name: str, color: str | None, mesh: MeshLike, materials: dict, validate: bool = True
):
    obj = model.AddMeshObject()
    obj.SetName(name)
    _set_geometry(wrapper, obj, mesh)
    if color is not None:
        _set_color(wrapper, model, obj, color, materials)
    if validate and not obj.IsValid():
        raise ValueError(f"{path}: lib3mf finds the mesh of {name!r} invalid")
    return obj


def write(path, objects: Iterable[tuple[str, str | None, MeshLike]], kinds: Sequence[str] | None = None) -> None:
    """Write a 3MF of one mesh object per part.

    Args:
        path: the .3mf file to write (as it is: wrap it in
            :func:`armature.atomic.target`).
        objects: (name, colour name, mesh) per object; the name becomes the
            object's name, the colour its base material (``None``: no material).
        kinds: per object, the symbol its mesh is a rigid copy of: lib3mf's
            slow validity check runs once per symbol, as a rigid motion keeps
            a mesh valid. Default: every object its own.

    Raises:
        ValueError: a mesh that lib3mf finds invalid.
        OSError: the file cannot be written (a full disk: the error, never an abort).
    """
    wrapper, model = _model()
    materials: dict = {}
    checked: set = set()
    for i, (name, color, mesh) in enumerate(objects):
        kind = kinds[i] if kinds is not None else i
        obj = _mesh_object(wrapper, model, path, name, color, mesh, materials, kind not in checked)
        checked.add(kind)
        model.AddBuildItem(obj, wrapper.GetIdentityTransform())
    data = _bytes(model.QueryWriter("3mf"))
    with open(path, "wb") as f:
        f.write(data)


def _bytes(writer) -> bytes:
    """The 3MF a lib3mf writer makes, in memory.

    lib3mf's own ``WriteToFile`` aborts the process (SIGABRT, ``what(): Could
    not deflate data``) when the disk fills under it; its callback writer
    hands each chunk (and each seek of the zip's headers) to Python, which
    keeps them in memory; the file is then written by Python, whose write
    error is an ``OSError`` (one line, exit 1). The chunks are the bytes
    ``WriteToFile`` writes.
    """
    import io

    import lib3mf

    out = io.BytesIO()

    def chunk(data, size, _user) -> None:
        out.write(ctypes.string_at(data, size))

    def seek(position, _user) -> None:
        out.seek(position)

    writing, seeking = lib3mf.WriteCallback(chunk), lib3mf.SeekCallback(seek)  # alive until the writer returns
    writer.WriteToCallback(writing, seeking, None)
    return out.getvalue()


CORE = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02"
_CONTENT_TYPES = (
    '<?xml version="1.0" encoding="UTF-8"?>\n'
    '<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
    '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
    '<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>'
    "</Types>"
)
_RELS = (
    '<?xml version="1.0" encoding="UTF-8"?>\n'
    '<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
    '<Relationship Target="/3D/3dmodel.model" Id="rel0" '
    'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>'
)


def _xml_name(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace('"', "&quot;")


def write_components(
    path,
    meshes: Mapping[tuple[str, str | None], MeshLike],
    parts: Sequence[tuple[str, tuple[str, str | None], np.ndarray]],
) -> None:
    """Write a 3MF of each symbol's mesh once and each part a component of it.

    The 3MF core specification's model (one ``basematerials`` group, mesh
    objects, components objects, build items) is written here, not by lib3mf,
    whose ``AddComponentsObject`` slows with every resource already added
    (bench/shortcuts.py).

    Args:
        path: the .3mf file to write.
        meshes: (symbol, colour name) -> the symbol's mesh in its own frame;
            each becomes a mesh object named as the symbol, coloured.
        parts: (part name, its ``meshes`` key, (4, 4) float world matrix) per
            part, in tree order; each becomes a components object named as
            the part, placing its symbol's mesh by the matrix (a rigid
            motion: a mirror is not a 3MF transform).

    Raises:
        ValueError: a matrix that mirrors, or a mesh with no triangles.
    """
    import zipfile

    from armature.hierarchy.colors import rgba

    colours = sorted({c for _, c in meshes if c is not None})
    out = [
        f'<?xml version="1.0" encoding="UTF-8"?>\n<model unit="millimeter" xml:lang="en-US" xmlns="{CORE}">',
        "<resources>",
    ]
    if colours:
        out.append('<basematerials id="1">')
        for c in colours:
            r, g, b, a = (round(255 * v) for v in rgba(c))
            out.append(f'<base name="{_xml_name(c)}" displaycolor="#{r:02X}{g:02X}{b:02X}{a:02X}"/>')
        out.append("</basematerials>")
    ids: dict = {}
    for key, mesh in meshes.items():
        if len(mesh.faces) == 0:
            raise ValueError(f"{path}: the mesh of symbol {key[0]!r} has no triangles")
        ids[key] = len(ids) + 2
        prop = f' pid="1" pindex="{colours.index(key[1])}"' if key[1] is not None else ""
        v = np.asarray(mesh.vertices, dtype=np.float32).astype(float)
        vertices = "".join(f'<vertex x="{x:.9g}" y="{y:.9g}" z="{z:.9g}"/>' for x, y, z in v.tolist())
        triangles = "".join(
            f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in np.asarray(mesh.faces, dtype=np.int64).tolist()
        )
        out.append(
            f'<object id="{ids[key]}" name="{_xml_name(key[0])}" type="model"{prop}><mesh>'
            f"<vertices>{vertices}</vertices><triangles>{triangles}</triangles></mesh></object>"
        )
    first = len(ids) + 2
    items = []
    for i, (name, key, m) in enumerate(parts):
        if np.linalg.det(m[:3, :3]) < 0:
            raise ValueError(f"{path}: part {name!r} is placed by a mirror, which a 3MF component cannot be")
        fields = " ".join(f"{float(m[row, col]):.9g}" for col in range(4) for row in range(3))
        out.append(
            f'<object id="{first + i}" name="{_xml_name(name)}" type="model"><components>'
            f'<component objectid="{ids[key]}" transform="{fields}"/></components></object>'
        )
        items.append(f'<item objectid="{first + i}"/>')
    out += ["</resources>", "<build>", *items, "</build>", "</model>"]
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as z:
        z.writestr("[Content_Types].xml", _CONTENT_TYPES)
        z.writestr("_rels/.rels", _RELS)
        z.writestr("3D/3dmodel.model", "\n".join(out))


def _set_geometry(wrapper, obj, mesh: MeshLike) -> None:
    """``obj.SetGeometry`` with the arrays handed over whole.

    lib3mf's Python ``SetGeometry`` builds one ctypes object per vertex and per
    triangle (bench/shortcuts.py); its C call takes two packed arrays
    (``Position``: 3 float32, ``Triangle``: 3 uint32) that numpy's bytes fill.
    """
    import lib3mf

    v = np.ascontiguousarray(mesh.vertices, dtype=np.float32)
    f = np.ascontiguousarray(mesh.faces, dtype=np.uint32)
    vertices = (lib3mf.Position * len(v)).from_buffer_copy(v.tobytes())
    triangles = (lib3mf.Triangle * len(f)).from_buffer_copy(f.tobytes())
    wrapper.checkError(
        obj,
        wrapper.lib.lib3mf_meshobject_setgeometry(
            obj._handle, ctypes.c_uint64(len(v)), vertices, ctypes.c_uint64(len(f)), triangles
        ),
    )


def _set_color(wrapper, model, obj, color: str, materials: dict) -> None:
    """Give a lib3mf mesh object a base material of a build123d colour name
    (:func:`armature.hierarchy.colors.rgba`: no build123d import for the kit's own)."""
    from armature.hierarchy.colors import rgba

    if color not in materials:
        group = model.AddBaseMaterialGroup()
        materials[color] = (group, group.AddMaterial(Name=color, DisplayColor=wrapper.FloatRGBAToColor(*rgba(color))))
    group, index = materials[color]
    obj.SetObjectLevelProperty(group.GetResourceID(), index)
