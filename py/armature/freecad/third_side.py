"""FreeCAD as a third side of the comparison: ``armature compare MODEL POSE --with freecad``.

The model's FCStd (:mod:`armature.freecad.fcstd`) is opened by ``freecadcmd``, which
chooses each pose, recomputes, and reports where every ``App::Link`` shows
its symbol (its part's global placement: FreeCAD's nesting and
expressions, no kit code) and writes each symbol's solid once as BREP
(importCSG's native features, or the Part::Feature). Each part then passes
the comparison's own figures against OpenSCAD's, as
:func:`armature.comparison.compare.compare_pose` holds build123d's (the figures keep
their names; "build123d" in them is the exact side, FreeCAD's solid here):

- the symbol, once: OpenSCAD's mesh of its shape module against FreeCAD's
  solid (:func:`armature.comparison.surfaces.compare_shape`: both surface figures and
  the symmetric difference, each point held to its face's tolerance);
- the placement, per part and pose: the farthest any vertex of the symbol
  lies between OpenSCAD's world matrix (its CSG tree) and FreeCAD's global
  placement, held to :func:`armature.comparison.compare.placement_tolerance`.

A wrong cell or a frame left out moves a part, and its placement figure
fails naming it (tests/test_fcstd.py).
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from armature.comparison import surfaces
from armature.comparison.figures import (
    PLACEMENT_FIGURE,
    SURFACE_FIGURES,
    VOLUME_FIGURE,
    Figure,
    PartReport,
    Report,
    point,
)
from armature.errors import Failed
from armature.freecad import fcstd, plan
from armature.hierarchy import poses


def _failed(node: str, why: str):
    """A part that cannot be compared: every figure NaN (a mismatch), ``why`` on its placement."""
    failed = [Figure(n, math.nan, 0.0) for n in (*SURFACE_FIGURES, VOLUME_FIGURE)]
    return PartReport(node, [*failed, Figure(PLACEMENT_FIGURE, math.nan, 0.0, None, why)])


def load_brep(path: Path | str):
    """A BREP file (FreeCAD's ``exportBrep``) as a build123d Shape."""
    from build123d import Shape
    from OCP.BRep import BRep_Builder
    from OCP.BRepTools import BRepTools
    from OCP.TopoDS import TopoDS_Shape

    shape = TopoDS_Shape()
    if not BRepTools.Read_s(shape, str(path), BRep_Builder()):
        raise Failed(f"{path}: OCCT could not read the BREP FreeCAD wrote")
    return Shape.cast(shape)


_SYMBOLS: dict[tuple[str, str], object] = {}
"""(digest of OpenSCAD's symbol mesh, digest of FreeCAD's BREP) -> the symbol's PartReport,
compared once a process (the traffic's cars and the crowd's figures are the
car's and the humanoid's symbols: the same files, compared once)."""


def symbol_report(model: str, symbol: str, brep: Path | str):
    """OpenSCAD's mesh of ``symbol`` against FreeCAD's solid of it, in the symbol's frame."""
    import hashlib

    from armature.exports import symbols

    scad = symbols.openscad_symbol(model, symbol)
    drawn = hashlib.sha256(
        np.ascontiguousarray(scad.vertices, dtype=float).tobytes()
        + np.ascontiguousarray(scad.faces, dtype=np.int64).tobytes()
    )
    key = (drawn.hexdigest(), hashlib.sha256(Path(brep).read_bytes()).hexdigest())
    if key not in _SYMBOLS:
        _SYMBOLS[key] = surfaces.compare_shape(symbol, scad, load_brep(brep))
    return _SYMBOLS[key]


def _placement_figure(vertices: np.ndarray, scad: np.ndarray, freecad: np.ndarray):
    from armature.comparison import compare

    a = vertices @ scad[:3, :3].T + scad[:3, 3]
    b = vertices @ freecad[:3, :3].T + freecad[:3, 3]
    d = np.linalg.norm(a - b, axis=1)
    w = int(np.argmax(d))
    return Figure(PLACEMENT_FIGURE, float(d[w]), compare.placement_tolerance(b), point(b[w]), "placement", point(a[w]))


def pose_report(model: str, pose_name: str, reported: dict, pose: Mapping[str, float]):
    """The comparison of one pose: every node that draws, FreeCAD against OpenSCAD.

    Args:
        model: the model.
        pose_name: the pose (a row of the document's Pose sheet).
        reported: the document as :func:`armature.freecad.fcstd.probe` reported it
            (with ``breps``; the pose recomputed).
        pose: the pose's values, checked (for OpenSCAD's tree).

    Returns:
        An :class:`armature.comparison.figures.Report` (no whole).
    """
    from armature.exports import symbols
    from armature.scad import csg

    seen = reported["poses"][pose_name]
    frames = csg.node_frames(model, pose)
    linked = {o["label"]: o["linked"] for o in reported["objects"] if o["type"] == "App::Link"}
    breps = reported["breps"]
    parts = []
    by_symbol: dict[str, tuple[PartReport, np.ndarray]] = {}  # a symbol's figures and vertices, once a pose

    def of_symbol(symbol: str, brep: str) -> tuple[PartReport, np.ndarray]:
        if symbol not in by_symbol:
            vertices = np.asarray(symbols.openscad_symbol(model, symbol).vertices, dtype=float)
            by_symbol[symbol] = (symbol_report(model, symbol, brep), vertices)
        return by_symbol[symbol]

    for link, target in linked.items():
        node = link.removesuffix("_link")
        symbol = (target or "").removesuffix("_shape")
        figures: list = []
        frame = frames.get(node)
        if target not in breps or frame is None or frame.symbol != symbol:
            why = (
                "no such node in OpenSCAD's tree"
                if frame is None
                else f"FreeCAD shows {target!r} where OpenSCAD draws {frame.symbol!r}"
            )
            parts.append(_failed(node, why))
            continue
        sym, vertices = of_symbol(symbol, breps[target]["path"])
        world = seen["links"][link]
        for f in sym.figures:
            where = None if f.where is None else point(world[:3, :3] @ f.where + world[:3, 3])
            figures.append(Figure(f.name, f.value, f.tolerance, where, f.kind))
        figures.append(_placement_figure(vertices, frame.matrix, world))
        parts.append(PartReport(node, figures, sym.vertices, sym.samples, sym.kinds))
    drawn = {f.name for f in frames.values() if f"{f.symbol}_shape" in breps}
    for missing in sorted(drawn - {p.name for p in parts}):
        parts.append(_failed(missing, "FreeCAD shows nothing for this node"))
    return Report(model, f"{pose_name} (freecad)", parts, None)


def compare_freecad(model: str, pose_names: list[str], poses_file: Path | str | None = None) -> list:
    """``armature compare MODEL [POSE] --with freecad``: the FCStd written and
    opened by freecadcmd (one run for all the poses), every part compared.

    Raises:
        FreeCADError: freecadcmd is missing or failed.
        PoseError: a pose is refused.
    """
    table = {n: poses.resolve(model, n, poses_file) for n in pose_names}
    documents = plan.layouts(model, poses_file)
    counts = sorted(c for c, names in documents.items() if c is not None and set(names) & set(table))
    with tempfile.TemporaryDirectory(prefix="armature-fcstd-compare-") as tmp:
        work = Path(tmp)
        written = fcstd.write(model, work, poses_file, counts=counts or None)  # None: a model's one document
        specs = [{"path": str(p), "model": model, "breps": str(work / p.stem), "poses": None} for p in written]
        reported, _ = fcstd.probe(specs)
        reports = []
        for name in pose_names:
            doc = next(d for d in reported.values() if name in d["poses"])
            reports.append(pose_report(model, name, doc, table[name]))
    return reports
