"""A scene's whole, compared instance by instance: symbols and instances one level up.

A scene (a model whose Customizer has a ``Scene`` tab: the traffic, the
crowd) is an array of instances of one compound symbol, a car or a figure:
each instance node (``car3``, ``figure537``; no geometry of its own) is a
transform, and the whole symbol hangs from it in its own pose. Comparing the
scene's whole as one union costs as much as the scene is big (a thousand
figures are 81 M build123d triangles). But the instances stand apart, and
many are posed alike. So (:func:`compare_instances`):

- every instance's bounding box (both implementations' placed meshes) is
  checked apart from every other's; the scene's volume is then the sum of
  its instances', and its symmetric difference the sum of theirs;
- instances whose shaped nodes sit alike in the instance's own frame (the
  same symbols at the same matrices, on the Python side, to 1e-6 mm) have
  one whole: each such **instance pose** is compared once, in the instance's
  frame (OpenSCAD's symbols placed by OpenSCAD's matrices, against
  build123d's union of its placed symbols: :func:`armature.compare.compare_faced`),
  and its symmetric difference counted as often as the pose occurs;
- that every instance of a pose is placed as the Python tree places it,
  node by node, is each node's placement figure (:mod:`armature.compare`),
  which names the node: one joint of one figure among a thousand off on one
  side fails it.

Where two instances' boxes meet, :func:`compare_instances` says so and the
scene is compared as one union instead.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Mapping

import numpy as np

if TYPE_CHECKING:
    import trimesh

DIGITS = 6
"""Matrices of two instances' nodes that agree to this many decimals (mm) are one pose."""


@dataclass(frozen=True)
class InstancePose:
    """Instances of a scene posed alike.

    Attributes:
        instances: the instance nodes' names, the first the one compared.
        nodes: the first instance's shaped nodes, in tree order.
    """

    instances: tuple[str, ...]
    nodes: tuple[str, ...]


def instance_poses(root, world: Mapping[str, np.ndarray]) -> list[InstancePose] | None:
    """The root's instances grouped by pose, or ``None`` for a model that is
    not an array of instances (a root child with geometry of its own, or none
    with any below it).

    Args:
        root: the scene's tree (:class:`armature.tree.Node`).
        world: node name -> (4, 4) float, the Python tree's world matrices.
    """
    groups: dict[tuple, list[tuple[str, tuple[str, ...]]]] = {}
    for inst in root.children:
        shaped = [n for n in inst.walk() if n.drawn]
        if inst.drawn or not shaped:
            return None
        to_local = np.linalg.inv(world[inst.name])
        key = tuple((n.symbol, tuple(np.round(to_local @ world[n.name], DIGITS).ravel().tolist())) for n in shaped)
        groups.setdefault(key, []).append((inst.name, tuple(n.name for n in shaped)))
    if not groups:
        return None
    return [InstancePose(tuple(name for name, _ in members), members[0][1]) for members in groups.values()]


_CORNERS = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)


def instance_boxes(root, world: Mapping[str, np.ndarray], bounds: Callable[[object], np.ndarray]) -> np.ndarray:
    """The box of each of the root's instances: (k, 2, 3) float, in tree order.

    Args:
        root: the scene's tree.
        world: node name -> (4, 4) float world matrix; a node it lacks is left out.
        bounds: a drawn node -> (2, 3) float, its mesh's box in its own frame.

    Returns:
        Per instance the least and greatest corner of its drawn nodes' boxes
        placed in the world (``(inf, -inf)`` for one with none placed).
    """
    out = np.empty((len(root.children), 2, 3))
    for i, inst in enumerate(root.children):
        pts = [(lo + _CORNERS * (hi - lo)) @ m[:3, :3].T + m[:3, 3]
               for n in inst.walk() if n.drawn and (m := world.get(n.name)) is not None
               for lo, hi in [bounds(n)]]
        pts = np.vstack(pts) if pts else np.array([[np.inf] * 3, [-np.inf] * 3])
        out[i] = pts.min(axis=0), pts.max(axis=0)
    return out


def boxes_apart(boxes: np.ndarray) -> bool:
    """(k, 2, 3) float boxes: no two overlap (a sweep along X)."""
    order = np.argsort(boxes[:, 0, 0])
    b = boxes[order]
    for i in range(len(b)):
        j = i + 1
        while j < len(b) and b[j, 0, 0] <= b[i, 1, 0]:
            if np.all(b[j, 0] <= b[i, 1]) and np.all(b[i, 0] <= b[j, 1]):
                return False
            j += 1
    return True


def compare_instances(poses_: list[InstancePose], root, py_world: Mapping[str, np.ndarray],
                      scad_world: Mapping[str, np.ndarray], scad_mesh: Callable[[str], trimesh.Trimesh],
                      py_mesh: Callable[[str], tuple], spacing: float):
    """The whole of a scene of instances, pose by pose (see the module).

    Args:
        poses_: :func:`instance_poses`.
        root: the scene's tree.
        py_world: node name -> (4, 4) float, the Python tree's world matrices.
        scad_world: node name -> (4, 4) float, OpenSCAD's (its CSG tree),
            instance nodes included.
        scad_mesh: node name -> OpenSCAD's symbol mesh of the node (its own frame).
        py_mesh: node name -> (FacedMesh, SurfaceTolerance) of the node's symbol.
        spacing: the sample spacing, mm.

    Returns:
        The :class:`armature.compare.PartReport` named ``"whole (by instance
        pose)"``, or ``None`` when two instances' boxes meet (compare the
        scene as one union then).
    """
    from armature.compare import SURFACE_FIGURES, VOLUME_FIGURE, Figure, PartReport, compare_faced, union_meshes
    from armature.symbols import place
    from armature.whole import PlacedSymbol, union_faced

    py_boxes = instance_boxes(root, py_world, lambda n: py_mesh(n.name)[0].mesh.bounds)
    scad_boxes = instance_boxes(root, scad_world, lambda n: scad_mesh(n.name).bounds)
    boxes = np.stack([np.minimum(py_boxes[:, 0], scad_boxes[:, 0]), np.maximum(py_boxes[:, 1], scad_boxes[:, 1])], axis=1)
    if not boxes_apart(boxes):   # both implementations' boxes of an instance, against every other's
        return None

    reports = []
    for group in poses_:
        inst = group.instances[0]
        py_local, scad_local = np.linalg.inv(py_world[inst]), np.linalg.inv(scad_world[inst])
        faced = union_faced([PlacedSymbol(n, *py_mesh(n), py_local @ py_world[n]) for n in group.nodes])
        scad = union_meshes([place(scad_mesh(n), scad_local @ scad_world[n]) for n in group.nodes])
        reports.append((group, compare_faced(f"{inst} pose", scad, faced.faced, faced.tolerance, spacing)))

    figures = []
    for name in SURFACE_FIGURES:
        group, report = max(reports, key=lambda gr: gr[1].figure(name).ratio)
        f = report.figure(name)
        m = py_world[group.instances[0]]
        where = None if f.where is None else tuple(float(c) for c in m[:3, :3] @ f.where + m[:3, 3])
        figures.append(Figure(name, f.value, f.tolerance, where, f.kind))
    volume = sum(len(g.instances) * r.figure(VOLUME_FIGURE).value for g, r in reports)
    bound = sum(len(g.instances) * r.figure(VOLUME_FIGURE).tolerance for g, r in reports)
    figures.append(Figure(VOLUME_FIGURE, float(volume), float(bound)))
    counts = [len(g.instances) for g, _ in reports]
    vertices = tuple(int(sum(c * r.vertices[k] for c, (_, r) in zip(counts, reports))) for k in (0, 1))
    samples = tuple(int(sum(r.samples[k] for _, r in reports)) for k in (0, 1))
    kinds = [row for _, r in reports for row in r.kinds]
    return PartReport(f"whole (by instance pose: {len(reports)} of {sum(counts)} instances)", figures,
                      vertices, samples, kinds)
