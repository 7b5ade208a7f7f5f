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
  build123d's union of its placed symbols: :func:`armature.comparison.seams.compare_whole`),
  and its symmetric difference counted as often as the pose occurs;
- that every instance of a pose is placed as the Python tree places it,
  node by node, is each node's placement figure (:mod:`armature.comparison.compare`),
  which names the node: one joint of one figure among a thousand off on one
  side fails it.

Where two instances' boxes meet, :func:`compare_instances` says so and the
scene is compared as one union instead.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING

import numpy as np

from armature.comparison.figures import SURFACE_FIGURES, VOLUME_FIGURE, Figure, PartReport, point
from armature.comparison.surfaces import union_meshes
from armature.hierarchy.layout import InstancePose, boxes_apart, instance_boxes

if TYPE_CHECKING:
    import trimesh

    from armature.comparison.tolerance import SurfaceTolerance
    from armature.hierarchy.tree import Node
    from armature.meshes.mesh import FacedMesh


def compare_instances(
    poses_: list[InstancePose],
    root: Node,
    py_world: Mapping[str, np.ndarray],
    scad_world: Mapping[str, np.ndarray],
    scad_mesh: Callable[[str], trimesh.Trimesh],
    py_mesh: Callable[[str], tuple[FacedMesh, SurfaceTolerance]],
    spacing: float,
) -> PartReport | None:
    """The whole of a scene of instances, pose by pose (see the module).

    Args:
        poses_: :func:`armature.hierarchy.layout.instance_poses`.
        root: the scene's tree.
        py_world: node name -> (4, 4) float, the Python tree's world matrices.
        scad_world: node name -> (4, 4) float, OpenSCAD's (its CSG tree),
            instance nodes included.
        scad_mesh: node name -> OpenSCAD's symbol mesh of the node (its own frame).
        py_mesh: node name -> (FacedMesh, SurfaceTolerance) of the node's symbol.
        spacing: the sample spacing, mm.

    Returns:
        The :class:`armature.comparison.figures.PartReport` named ``"whole (by instance
        pose)"``, or ``None`` when two instances' boxes meet (compare the
        scene as one union then).
    """
    from armature.comparison.seams import compare_whole
    from armature.comparison.whole import PlacedSymbol, union_faced
    from armature.exports.symbols import place

    py_boxes = instance_boxes(root, py_world, lambda n: py_mesh(n.name)[0].mesh.bounds)
    scad_boxes = instance_boxes(root, scad_world, lambda n: scad_mesh(n.name).bounds)
    boxes = np.stack(
        [np.minimum(py_boxes[:, 0], scad_boxes[:, 0]), np.maximum(py_boxes[:, 1], scad_boxes[:, 1])], axis=1
    )
    if not boxes_apart(boxes):  # both implementations' boxes of an instance, against every other's
        return None

    reports = []
    for group in poses_:
        inst = group.instances[0]
        py_local, scad_local = np.linalg.inv(py_world[inst]), np.linalg.inv(scad_world[inst])
        placed = [PlacedSymbol(n, *py_mesh(n), py_local @ py_world[n]) for n in group.nodes]
        scad_parts = {n: (scad_mesh(n), scad_local @ scad_world[n]) for n in group.nodes}
        scad = union_meshes([place(m, matrix) for m, matrix in scad_parts.values()])
        faced = union_faced(placed)
        reports.append((group, compare_whole(f"{inst} pose", scad, faced, placed, scad_parts, spacing)))

    figures = []
    for name in SURFACE_FIGURES:
        group, report = max(reports, key=lambda gr: gr[1].figure(name).ratio)
        f = report.figure(name)
        m = py_world[group.instances[0]]
        where = None if f.where is None else point(m[:3, :3] @ f.where + m[:3, 3])
        figures.append(Figure(name, f.value, f.tolerance, where, f.kind))
    volume = sum(len(g.instances) * r.figure(VOLUME_FIGURE).value for g, r in reports)
    bound = sum(len(g.instances) * r.figure(VOLUME_FIGURE).tolerance for g, r in reports)
    figures.append(Figure(VOLUME_FIGURE, float(volume), float(bound)))
    counts = [len(g.instances) for g, _ in reports]
    vertices = (
        sum(c * r.vertices[0] for c, (_, r) in zip(counts, reports)),
        sum(c * r.vertices[1] for c, (_, r) in zip(counts, reports)),
    )
    samples = (sum(r.samples[0] for _, r in reports), sum(r.samples[1] for _, r in reports))
    kinds = [row for _, r in reports for row in r.kinds]
    return PartReport(
        f"whole (by instance pose: {len(reports)} of {sum(counts)} instances)", figures, vertices, samples, kinds
    )
