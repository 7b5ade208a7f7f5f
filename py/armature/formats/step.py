"""STEP: a posed model as an assembly of exact solids, nested as its tree (millimetres).

The file is build123d's labelled assembly of the tree
(:func:`armature.hierarchy.tree.to_assembly`), written by OCCT: one product per
node, named as the node and placed by its local matrix, holding its exact solid
(``<symbol>_shape``, coloured as the node) and the child nodes. A symbol's
instances refer to one solid. The root is the top product: FreeCAD folds a
one-child wrapper into its child under the wrapper's name. What a FreeCAD user
must set to read it by part: docs/freecad.md.

A scene's instances posed alike share their compound symbol too
(:func:`shared_instances`): each is a product of its own, but only the first of
each instance pose holds its child parts; the others hold further uses of them.
"""

from __future__ import annotations

from datetime import datetime
from pathlib import Path

from armature import atomic
from armature.hierarchy import layout
from armature.hierarchy.tree import Node, to_assembly, world_matrices_recursive
from armature.meshes import canonical

STEP_TIMESTAMP = datetime(2000, 1, 1).isoformat()
"""The header's time stamp: a fixed one (not a date of any run), so the same pose gives the same bytes."""

WRITE_PCURVES = False
"""Whether each edge's 2D curve on each of its faces is written too (OCCT's
``write.surfacecurve.mode``). Off: a reader makes them from the 3D edges and the
surfaces, and the polyhedral ellipsoids' thousands of edges would make the file
far larger and slower to read (docs/freecad.md)."""


def shared_instances(root: Node) -> dict[str, str]:
    """The instances of a scene that hold another's compound symbol in the STEP.

    Returns:
        Instance name -> the first instance of its instance pose
        (:func:`armature.hierarchy.layout.instance_poses`), for every instance
        but the first of each pose; empty for a model that is no scene of instances.
    """
    groups = layout.instance_poses(root, world_matrices_recursive(root))
    if groups is None:
        return {}
    return {other: g.instances[0] for g in groups for other in g.instances[1:]}


def write_step(root: Node, path: Path | str) -> Path:
    """Write the tree as a STEP assembly, atomically; the same tree gives the same bytes.

    Args:
        root: the posed model's tree.
        path: the ``.step`` file to write.

    Returns:
        ``path``.

    Raises:
        RuntimeError: OCCT's writer failed.
    """
    from io import BytesIO

    from build123d import export_step

    path = Path(path)
    top = to_assembly(root, shared=shared_instances(root)).children[0]
    top.parent = None  # the root part alone: OCCT writes a part that has a parent as nothing
    written = BytesIO()
    export_step(top, written, write_pcurves=WRITE_PCURVES, timestamp=STEP_TIMESTAMP)  # raises where OCCT fails
    with atomic.target(path) as tmp:  # canonical as written: one file, one rename
        tmp.write_bytes(canonical.step_bytes(written.getvalue()))
    return path
