"""Canonical mesh files: the same mesh always gives the same bytes.

CGAL lists the same facets in another order from run to run, and 3MF writers
stamp random UUIDs, so each export is rewritten in a canonical form, its
geometry unchanged:

- binary STL: zero-area facets dropped, facets sorted by their bytes, ``-0``
  written as ``0``, a fixed header naming the kit;
- 3MF: in every mesh, vertices at one point made one, zero-area triangles
  dropped, triangles turned to start at their smallest vertex (winding kept)
  and sorted, vertices numbered in order of first use; every ``UUID``
  derived from the file's name and the element's place; zip entries in a
  fixed order with a fixed date;
- STEP: the assembly occurrences' identifiers (``NEXT_ASSEMBLY_USAGE_OCCURRENCE('8',
  ...)``, from a counter that runs on through a process) numbered 1, 2, ... in
  file order, each such entity on one line (the writer fixes the time stamp,
  :data:`armature.formats.step.STEP_TIMESTAMP`).
"""

from __future__ import annotations

import re
import struct
import uuid
import zipfile
from pathlib import Path

import numpy as np

from armature import archives, atomic

STL_HEADER = b"Armature canonical binary STL".ljust(80, b" ")
_NAMESPACE = uuid.UUID("6f1c7f0e-8d1a-4d8e-9d1e-41524d415455")
FACET = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
"""One binary STL facet: its normal, its three corners and the attribute word."""


def stl_bytes(data: bytes) -> bytes:
    """A binary STL's bytes in canonical form.

    Raises:
        ValueError: not a binary STL (the size does not match the count).
    """
    if len(data) < 84:
        raise ValueError("not a binary STL: shorter than its header")
    (count,) = struct.unpack("<I", data[80:84])
    if len(data) != 84 + 50 * count:
        raise ValueError(f"not a binary STL: {count} facets but {len(data)} bytes")
    facets = np.frombuffer(data, dtype=FACET, count=count, offset=84).copy()
    records = sorted_facets(facets)
    return STL_HEADER + struct.pack("<I", len(records)) + records.tobytes()


def sorted_facets(facets: np.ndarray) -> np.ndarray:
    """Binary STL facets in canonical form: (k,) :data:`FACET` in, (m,) ``V50``
    out: zero-area facets dropped (their corners as float32), ``-0`` made
    ``0``, the attribute word cleared, sorted by their bytes (numpy orders
    void records so). :func:`stl_bytes` and the kit's own STL writer
    (:func:`armature.meshes.posed.write_stl`) both call it."""
    v = facets["v"].astype(np.float64)
    area2 = np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)
    facets = facets[area2 > 0]
    for field in ("normal", "v"):
        facets[field][facets[field] == 0] = 0.0  # -0 -> 0
    facets["attr"] = 0
    return np.sort(facets.view("V50"))


_VERTEX = re.compile(rb'<vertex x="([^"]+)" y="([^"]+)" z="([^"]+)"\s*/>')
_TRIANGLE = re.compile(rb'<triangle v1="(\d+)" v2="(\d+)" v3="(\d+)"([^/]*)/>')
_MESH = re.compile(rb"(<vertices>)(.*?)(</vertices>\s*<triangles>)(.*?)(</triangles>)", re.S)
_UUID = re.compile(rb'(UUID=")[0-9a-fA-F-]{36}(")')


def _no_negative_zero(v: bytes) -> bytes:
    return v[1:] if v.startswith(b"-") and float(v) == 0 else v


def _canonical_mesh(match: re.Match) -> bytes:
    """One ``<mesh>``'s vertices and triangles in canonical order.

    Equal points become one vertex; zero-area triangles go; each triangle is
    rotated to start at its least corner (by x, then y, then z), the
    triangles sorted by their corners, and the vertices numbered in the order
    the sorted triangles first use them.
    """
    vertices = [tuple(_no_negative_zero(c) for c in v) for v in _VERTEX.findall(match.group(2))]
    triangles = _TRIANGLE.findall(match.group(4))
    if not vertices or not triangles:
        return match.group(1) + match.group(3) + match.group(5)
    keys = np.array([(float(x), float(y), float(z)) for x, y, z in vertices])
    # rank: each point's place in (x, y, z) order, equal points equal; first: a point's first vertex
    _, first, rank = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    rank = rank.reshape(-1)
    tri = first[rank][np.array([(int(a), int(b), int(c)) for a, b, c, _ in triangles], dtype=np.int64)]
    rest = [t[3] for t in triangles]
    r = rank[tri]
    p, q, w = (keys[tri[:, i]] for i in range(3))
    area = np.linalg.norm(np.cross(q - p, w - p), axis=1)
    keep = (r[:, 0] != r[:, 1]) & (r[:, 1] != r[:, 2]) & (r[:, 0] != r[:, 2]) & (area > 0)
    tri, r, kept = tri[keep], r[keep], np.flatnonzero(keep)
    shift = np.argmin(r, axis=1)[:, None]
    roll = (shift + np.arange(3)) % 3
    tri = np.take_along_axis(tri, roll, axis=1)
    r = np.take_along_axis(r, roll, axis=1)
    order = np.lexsort((r[:, 2], r[:, 1], r[:, 0]))  # stable: equal triangles keep their order
    tri, kept = tri[order], kept[order]
    used, at = np.unique(tri.reshape(-1), return_index=True)
    in_order = used[np.argsort(at)]
    number = np.empty(len(keys), dtype=np.int64)
    number[in_order] = np.arange(len(in_order))
    vx = b"".join(b'<vertex x="%s" y="%s" z="%s"/>' % vertices[i] for i in in_order.tolist())
    tx = b"".join(
        b'<triangle v1="%d" v2="%d" v3="%d"%s/>' % (a, b, c, rest[k])
        for (a, b, c), k in zip(number[tri].tolist(), kept.tolist())
    )
    return match.group(1) + vx + match.group(3) + tx + match.group(5)


def model_bytes(xml: bytes, seed: str, meshes: bool = True) -> bytes:
    """A 3MF model part's XML in canonical form (meshes sorted unless not
    ``meshes``, UUIDs fixed)."""
    if meshes:
        xml = _MESH.sub(_canonical_mesh, xml)
    counter = iter(range(1 << 30))
    return _UUID.sub(
        lambda m: m.group(1) + str(uuid.uuid5(_NAMESPACE, f"{seed}/{next(counter)}")).encode() + m.group(2), xml
    )


_OCCURRENCE = re.compile(rb"NEXT_ASSEMBLY_USAGE_OCCURRENCE\('[^']*'([^;]*);")


def step_bytes(data: bytes) -> bytes:
    """A STEP file's bytes with its occurrence identifiers numbered in file order.

    Each such entity is written on one line: the writer wraps it where the
    identifier's width puts the 80th column.
    """
    counter = iter(range(1, 1 << 30))
    return _OCCURRENCE.sub(
        lambda m: b"NEXT_ASSEMBLY_USAGE_OCCURRENCE('%d'%s;" % (next(counter), re.sub(rb"\r?\n\s*", b"", m.group(1))),
        data,
    )


def rewrite(path: Path | str, meshes: bool = True) -> Path:
    """Rewrite an exported ``.stl`` (binary), ``.3mf`` or ``.step`` in canonical form, atomically.

    Args:
        path: the file.
        meshes: for a 3MF, put every mesh in canonical order too; ``False``
            for the kit's own exports, whose meshes are written canonical
            (:func:`armature.meshes.posed.clean`): only the UUIDs and the zip's
            entries are then fixed.

    Returns:
        ``path``.

    Raises:
        ValueError: another suffix, or an STL that is not binary.
    """
    path = Path(path)
    if path.suffix == ".step":
        data = step_bytes(path.read_bytes())
        with atomic.target(path) as tmp:
            tmp.write_bytes(data)
        return path
    if path.suffix == ".stl":
        data = stl_bytes(path.read_bytes())
        with atomic.target(path) as tmp:
            tmp.write_bytes(data)
        return path
    if path.suffix != ".3mf":
        raise ValueError(f"{path}: only .stl, .3mf and .step are made canonical")
    entries = archives.read_all(path)
    with atomic.target(path) as tmp, zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as z:
        for name in sorted(entries):
            body = entries[name]
            if name.endswith(".model"):
                body = model_bytes(body, f"{path.name}/{name}", meshes)
            z.writestr(zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0)), body, compress_type=zipfile.ZIP_DEFLATED)
    return path
