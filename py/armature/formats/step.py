"""STEP: a posed model as an assembly of exact solids, nested as its tree.

The file is build123d's labelled assembly of the model tree
(:func:`armature.hierarchy.tree.to_assembly`), written by OCCT's STEP writer
(``export_step``): one product per node, named as the node (``base``,
``lower_arm``, ...), placed by the node's LOCAL matrix, holding the node's
exact solid (a product named ``<symbol>_shape``, coloured as the node) and
the child nodes. Instances stay instances: the humanoid's two upper arms, or
the car's four wheels, refer to one solid each (FreeCAD shows the second and
later ones as ``App::Link``). Millimetres.

The tree's root is the top product; the wrapper Compound that
``to_assembly`` puts around it is left out, since a one-child wrapper is
folded into its child by FreeCAD, which then takes the wrapper's name.

FreeCAD 0.20 (checked with Debian's 0.20.2): with the default preferences
its STEP importer merges an assembly into ONE shape named after the file
("Enable STEP Compound merge", ``Mod/Import/hSTEP/ReadShapeCompoundMode``,
on by default; ``freecadcmd`` even crashes in that merge). With that one
option off, every node comes in by name; see docs/freecad.md.

A scene's instances posed alike share their compound symbol, one level up
from the symbols (:func:`shared_instances`): the instances of one instance
pose (:func:`armature.hierarchy.layout.instance_poses`) are each a product of their
own, named and placed as the instance, but the first one's child parts are
written once and the others hold further uses of them (their
``NEXT_ASSEMBLY_USAGE_OCCURRENCE`` s refer to the same products). The
hotel's 200 rooms stand in eleven instance poses at most (ten in
``opening``): its STEP holds the room group ten times, not 200 (0.8 MB
against 5.4 MB, written in 2.3 s), and FreeCAD shows each other room as an
``App::Link`` to its pose's first room's group and reads the file in 5 s
instead of 198 s.
"""

from __future__ import annotations

from pathlib import Path

from armature import atomic
from armature.hierarchy import layout
from armature.hierarchy.tree import Node, to_assembly, world_matrices_recursive
from armature.meshes import canonical

STEP_TIMESTAMP = "2000-01-01T00:00:00"
"""The header's time stamp: fixed, so the same pose gives the same bytes."""

WRITE_PCURVES = False
"""Whether each edge's 2D curve on each of its faces is written too (OCCT's
``write.surfacecurve.mode``). Off: a reader makes them from the 3D edges and
the surfaces (planes, cylinders and cones here), and the humanoid's
polyhedral ellipsoids, two 2D curves on every one of their thousands of
edges, made its STEP 2.5 times larger (9.8 MB against 3.8 MB) and FreeCAD
read it in 3.1-3.7 s against 2.3-2.6 s (measured 2026-12-16), with the same
part volumes (the suite's FreeCAD test holds them on the file as written)."""


def shared_instances(root: Node) -> dict[str, str]:
    """The instances of a scene that hold another's compound symbol in the STEP.

    Returns:
        Instance name -> the first instance of its instance pose
        (:func:`armature.hierarchy.layout.instance_poses`: the same symbols at the
        same matrices in the instance's frame, to 1e-6 mm), for every
        instance but the first of each pose; empty for a model that is no
        scene of instances.
    """
    groups = layout.instance_poses(root, world_matrices_recursive(root))
    if groups is None:
        return {}
    return {other: g.instances[0] for g in groups for other in g.instances[1:]}


def write_step(root: Node, path: Path | str) -> Path:
    """Write the tree as a STEP assembly, atomically.

    Args:
        root: the posed model's tree.
        path: the ``.step`` file to write.

    The same tree gives the same bytes (:func:`armature.meshes.canonical.step_bytes`).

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
