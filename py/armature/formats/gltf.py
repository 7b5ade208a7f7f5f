"""glTF 2.0: a posed or animated model as one binary ``.glb``, by the kit's own writer.

The layout follows the model's tree, the lecture's hierarchy:

- **The root** node, named ``"<model> (Y up, m)"`` (:func:`root_name`: a
  name no tree node can have, as node names hold only letters, digits and
  ``_``; the traffic scene's tree root is itself called ``traffic``), converts the kit's convention
  (Z up, millimetres) to glTF's (Y up, metres): ``rotation`` -90 degrees
  about X and ``scale`` 0.001 (:data:`ROOT_ROTATION`, :data:`ROOT_SCALE`).
  Nothing else in the file has a scale.
- **One node per tree node**, named as the node, in the tree's hierarchy
  (``base`` > ``lower_arm`` > ...). Its local transform is its ``M_local``,
  as ``translation`` (mm) and ``rotation`` (a unit quaternion x, y, z, w).
- **One mesh per symbol**: a part's geometry tessellated unposed, in its own
  frame (:func:`armature.meshes.mesh.tessellate`), used by every node that
  instances it: the car's four wheels share one mesh, as they share one
  shape. Each mesh's primitive has the part's colour as a material
  (``baseColorFactor``, :func:`armature.hierarchy.colors.rgba` of ``Node.color``,
  build123d's ``Color`` of the name).
- **One animation** (animated files only), named after the animation: for
  every node whose local transform changes, a ``rotation`` and/or a
  ``translation`` channel, sampled at the frame rate and at every keyframe's
  time (:meth:`Animation.sample_times`, from 0 to the duration) from the
  kit's interpolated poses (:meth:`Animation.pose_at`), ``LINEAR`` between
  samples (spherical for rotations; consecutive quaternions are kept on one
  side, so each step is the short way round).

The writer is json, struct and numpy; the file is written atomically.
"""

from __future__ import annotations

import json
import math
import struct
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from armature import atomic, models
from armature.errors import InvalidValue
from armature.hierarchy.animation import Animation, sample_times
from armature.hierarchy.tree import Node

ROOT_ROTATION = (-math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))
"""The root's rotation (x, y, z, w): -90 degrees about X, so the kit's +Z is glTF's +Y."""

ROOT_SCALE = (0.001, 0.001, 0.001)
"""The root's scale: millimetres to metres."""

_FLOAT, _UINT32 = 5126, 5125
_ARRAY_BUFFER, _ELEMENT_ARRAY_BUFFER = 34962, 34963


def root_name(model: str) -> str:
    """The root node's name: ``"<model> (Y up, m)"``."""
    return f"{model} (Y up, m)"


def root_matrix() -> np.ndarray:
    """The root node's matrix, (4, 4) float: kit (Z up, mm) to glTF (Y up, m)."""
    m = np.eye(4)
    m[:3, :3] = quaternion_matrix(ROOT_ROTATION) * ROOT_SCALE[0]
    return m


def matrix_quaternion(r: np.ndarray) -> np.ndarray:
    """The unit quaternion (x, y, z, w) of a rotation matrix, w >= 0.

    Args:
        r: (3, 3) float, orthonormal with determinant 1.

    Returns:
        (4,) float.
    """
    m = np.asarray(r, dtype=float)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s]
    unit = np.array(q) / np.linalg.norm(q)
    return -unit if unit[3] < 0 else unit


def quaternion_matrix(q) -> np.ndarray:
    """The rotation matrix of a quaternion (x, y, z, w), (3, 3) float."""
    x, y, z, w = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


class _Buffer:
    """The binary chunk: buffer views and accessors appended as they come."""

    def __init__(self) -> None:
        self.data = bytearray()
        self.views: list[dict[str, Any]] = []
        self.accessors: list[dict[str, Any]] = []

    def add(self, array: np.ndarray, kind: str, component: int, target: int | None = None, bounds: bool = False) -> int:
        """Append ``array`` (rows of ``kind``: SCALAR, VEC3, VEC4); returns its accessor index."""
        raw = np.ascontiguousarray(array, dtype=np.float32 if component == _FLOAT else np.uint32)
        while len(self.data) % 4:
            self.data.append(0)
        view: dict[str, Any] = {"buffer": 0, "byteOffset": len(self.data), "byteLength": raw.nbytes}
        if target is not None:
            view["target"] = target
        self.data += raw.tobytes()
        self.views.append(view)
        rows = raw.reshape(len(raw), -1)
        accessor: dict[str, Any] = {
            "bufferView": len(self.views) - 1,
            "componentType": component,
            "count": len(rows),
            "type": kind,
        }
        if bounds:
            accessor["min"] = [float(v) for v in rows.min(axis=0)]
            accessor["max"] = [float(v) for v in rows.max(axis=0)]
        self.accessors.append(accessor)
        return len(self.accessors) - 1


@dataclass
class _Layout:
    """The tree as glTF nodes: index 0 the root, then the tree depth first."""

    names: list[str]
    nodes: list[dict[str, Any]]


def _rgba(color: str) -> list[float]:
    from armature.hierarchy.colors import rgba

    return [round(float(c), 6) for c in rgba(color)]


def _trs(local: np.ndarray) -> tuple[list[float], list[float]]:
    return [float(v) for v in local[:3, 3]], [float(v) for v in matrix_quaternion(local[:3, :3])]


MeshOf = Callable[[Node], tuple[np.ndarray, np.ndarray]]
"""A drawn node -> its symbol's mesh in its own frame: ((n, 3) float vertices, (m, 3) int faces)."""


def _tessellated(node: Node) -> tuple[np.ndarray, np.ndarray]:
    from armature.meshes.mesh import tessellate

    mesh = tessellate(node.shape)
    return np.asarray(mesh.vertices), np.asarray(mesh.faces)


def _document(
    root: Node, model: str, buffer: _Buffer, mesh_of_node: MeshOf | None = None
) -> tuple[dict[str, Any], list[Node]]:
    """The glTF JSON of the tree (no animation), its meshes in ``buffer``: each symbol's made by
    ``mesh_of_node`` (default OCCT's tessellation of the node's solid), once."""

    tree = list(root.walk())
    index = {id(n): i + 1 for i, n in enumerate(tree)}
    materials: list[dict[str, Any]] = []
    material_of: dict[str, int] = {}
    meshes: list[dict[str, Any]] = []
    mesh_of: dict[tuple[int | str, str], int] = {}
    nodes: list[dict[str, Any]] = [
        {
            "name": root_name(model),
            "rotation": list(ROOT_ROTATION),
            "scale": list(ROOT_SCALE),
            "children": [index[id(root)]],
        }
    ]
    for node in tree:
        translation, rotation = _trs(node.local_matrix())
        entry: dict[str, Any] = {"name": node.name, "translation": translation, "rotation": rotation}
        if node.children:
            entry["children"] = [index[id(c)] for c in node.children]
        if node.drawn:
            key = (id(node.shape) if mesh_of_node is None else node.symbol, node.color)
            if key not in mesh_of:
                if node.color not in material_of:
                    material_of[node.color] = len(materials)
                    materials.append(
                        {
                            "name": node.color,
                            "pbrMetallicRoughness": {
                                "baseColorFactor": _rgba(node.color),
                                "metallicFactor": 0.0,
                                "roughnessFactor": 0.8,
                            },
                        }
                    )
                vertices, faces = (mesh_of_node or _tessellated)(node)
                position = buffer.add(np.asarray(vertices), "VEC3", _FLOAT, _ARRAY_BUFFER, bounds=True)
                indices = buffer.add(np.asarray(faces).reshape(-1), "SCALAR", _UINT32, _ELEMENT_ARRAY_BUFFER)
                mesh_of[key] = len(meshes)
                meshes.append(
                    {
                        "name": node.symbol,
                        "primitives": [
                            {
                                "attributes": {"POSITION": position},
                                "indices": indices,
                                "mode": 4,
                                "material": material_of[node.color],
                            }
                        ],
                    }
                )
            entry["mesh"] = mesh_of[key]
        nodes.append(entry)
    doc: dict[str, Any] = {
        "asset": {"version": "2.0", "generator": "Armature (py/armature/formats/gltf.py)"},
        "scene": 0,
        "scenes": [{"name": model, "nodes": [0]}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
    }
    return doc, tree


def _animation(anim: Animation, fps: float, tree: list[Node], buffer: _Buffer) -> dict[str, Any]:
    """The glTF animation of ``anim``: channels for the nodes that move."""
    build = models.get(anim.model).build
    times = anim.sample_times(fps)
    names = [n.name for n in tree]
    translations = np.zeros((len(times), len(tree), 3))
    rotations = np.zeros((len(times), len(tree), 4))
    for i, t in enumerate(times):
        posed = list(build(anim.pose_at(float(t))).walk())
        if [n.name for n in posed] != names:
            raise InvalidValue(f"{anim.model} {anim.name}: the tree's nodes change at t = {t:g} s")
        for j, node in enumerate(posed):
            local = node.local_matrix()
            translations[i, j] = local[:3, 3]
            rotations[i, j] = matrix_quaternion(local[:3, :3])
    for i in range(1, len(times)):  # the short way round: each quaternion on its predecessor's side
        flip = np.einsum("ij,ij->i", rotations[i], rotations[i - 1]) < 0
        rotations[i, flip] *= -1
    time_accessor = buffer.add(times, "SCALAR", _FLOAT, bounds=True)
    samplers: list[dict[str, Any]] = []
    channels: list[dict[str, Any]] = []
    for j in range(len(tree)):
        for path, series, kind in (("translation", translations[:, j], "VEC3"), ("rotation", rotations[:, j], "VEC4")):
            if np.ptp(series, axis=0).max() <= 1e-9:
                continue
            samplers.append(
                {"input": time_accessor, "output": buffer.add(series, kind, _FLOAT), "interpolation": "LINEAR"}
            )
            channels.append({"sampler": len(samplers) - 1, "target": {"node": j + 1, "path": path}})
    if not channels:
        raise InvalidValue(f"{anim.model} {anim.name}: nothing moves")
    return {"name": anim.name, "samplers": samplers, "channels": channels}


def _glb(doc: dict[str, Any], buffer: _Buffer) -> bytes:
    """The binary glTF: a 12-byte header, the JSON chunk, the BIN chunk."""
    data = bytes(buffer.data) + b"\0" * (-len(buffer.data) % 4)
    doc = {**doc, "buffers": [{"byteLength": len(data)}], "bufferViews": buffer.views, "accessors": buffer.accessors}
    text = json.dumps(doc, separators=(",", ":"), allow_nan=False).encode("utf-8")
    text += b" " * (-len(text) % 4)
    total = 12 + 8 + len(text) + 8 + len(data)
    return (
        struct.pack("<4sII", b"glTF", 2, total)
        + struct.pack("<I4s", len(text), b"JSON")
        + text
        + struct.pack("<I4s", len(data), b"BIN\0")
        + data
    )


def animation_bytes(anim: Animation, fps: float = 24.0) -> bytes:
    """The ``.glb`` of an animation: the tree at its first keyframe, and the animation.

    Raises:
        ValueError: a bad frame rate, or a tree whose nodes change.
    """
    sample_times(anim.duration, fps)  # refuse a bad fps before any tessellation
    buffer = _Buffer()
    root = models.get(anim.model).build(anim.pose_at(0.0))
    doc, tree = _document(root, anim.model, buffer)
    doc["animations"] = [_animation(anim, fps, tree, buffer)]
    return _glb(doc, buffer)


def pose_bytes(model: str, pose: Mapping[str, float], mesh_of_node: MeshOf | None = None) -> bytes:
    """The ``.glb`` of a still pose: the same hierarchy, no animation.

    Args:
        model: the model.
        pose: a complete pose.
        mesh_of_node: a drawn node -> its symbol's mesh (the kit's cache of
            symbol meshes, :func:`armature.exports.symbols.build123d_mesh`,
            gives the same triangles without building a solid); default OCCT's
            tessellation of the node's solid.
    """
    buffer = _Buffer()
    doc, _ = _document(models.get(model).build(pose), model, buffer, mesh_of_node)
    return _glb(doc, buffer)


def write_animation(anim: Animation, out: Path | str, fps: float = 24.0) -> Path:
    """Write the animated ``.glb`` of ``anim`` to ``out`` (atomically); returns ``out``."""
    out = Path(out)
    data = animation_bytes(anim, fps)
    with atomic.target(out) as tmp:
        tmp.write_bytes(data)
    return out


def write_pose(model: str, pose: dict[str, float], out: Path | str) -> Path:
    """Write the still ``.glb`` of ``model`` in ``pose`` to ``out`` (atomically); returns ``out``."""
    out = Path(out)
    data = pose_bytes(model, pose)
    with atomic.target(out) as tmp:
        tmp.write_bytes(data)
    return out
