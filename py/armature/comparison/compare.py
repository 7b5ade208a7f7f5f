"""The comparison: OpenSCAD's mesh against build123d's, part by part, then whole.

OpenSCAD facets every curved surface with its corners ON the exact surface;
build123d keeps the exact surface and OCCT meshes it within a deflection it
reports. A part is a symbol (its shape in its own frame) placed by its
node's world matrix, so a pose is compared as the lecture builds it:

- each **symbol** once (:mod:`armature.exports.symbols`: OpenSCAD renders the
  shape module at the origin, cached by the content of its files; build123d
  meshes the node's solid), by the three figures below;
- each **node's placement**: OpenSCAD's own world matrix (its CSG tree,
  :mod:`armature.scad.csg`) against the Python tree's, as the farthest any vertex
  of the symbol lies between the two placements (``placement mm``, held to
  :data:`PLACEMENT_TOLERANCE`);
- and the **whole** posed model, against OpenSCAD's own render of it or the
  union of its placed symbols, by the same three figures; build123d's whole
  is the union of its placed symbol meshes, each triangle keeping its part
  and face (:mod:`armature.comparison.whole`), so each point keeps its face's
  tolerance, and where parts meet a point is held by the parts that meet
  there (:mod:`armature.comparison.seams`).

The three figures of a shape are :mod:`armature.comparison.surfaces`', of the whole
:mod:`armature.comparison.seams`'; the figures and reports themselves
:mod:`armature.comparison.figures`.

Each figure can fail alone, which the tests prove: a small body in one mesh
only fails one surface figure, an inside-out mesh only the volume one, a
joint off only the placement. A part's report holds its symbol's figures
(their worst points carried into the world) and its placement. That the
placed symbols are what OpenSCAD draws is held by tests/test_symbols.py
(the instanced mesh against OpenSCAD's whole render, every model). The
vertex distances, bounding box and volume difference of earlier versions are
gone: the surface samples include every vertex, and the volume difference
can never exceed the symmetric difference.
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import trimesh

from armature import models
from armature.comparison.figures import PLACEMENT_FIGURE, Figure, PartReport, Report, point
from armature.comparison.surfaces import compare_faced, union_meshes
from armature.comparison.tolerance import SurfaceTolerance, surface_tolerance
from armature.hierarchy import poses
from armature.meshes.mesh import FacedMesh, read, tessellate_faces
from armature.scad import openscad

WORKERS = 2
"""OpenSCAD renders run this many at a time (the CI machine has 2 cores)."""

WHOLE_SAMPLE_SPACING = 2.0
"""Sample spacing (mm) for the whole model, whose parts were each sampled at
:data:`armature.meshes.mesh.SAMPLE_SPACING` already: the whole adds the union (the
curves where parts cut each other), and every triangle of it is still
sampled at its corners and along its longest edge."""


def compare(model: str, pose_name: str, *, poses_file: Path | str | None = None, **options) -> Report:
    """Compare the two implementations of ``model`` in the named pose.

    Args:
        model: the model.
        pose_name: the pose (parameter set).
        poses_file: its file; default ``poses/<model>.json``.
        **options: as :func:`compare_pose`.

    Raises:
        PoseError: the pose is refused.
        OpenSCADError: an OpenSCAD run failed.
    """
    return compare_pose(model, poses.resolve(model, pose_name, poses_file), pose_name, **options)


def compare_pose(
    model: str,
    pose: poses.Pose,
    label: str = "pose",
    *,
    python_pose: Mapping[str, float] | None = None,
    openscad_overrides: Mapping[str, float] | None = None,
    whole: str | None = "auto",
    parts: list[str] | None = None,
    keep_meshes: bool = False,
) -> Report:
    """Compare the two implementations of ``model`` in a checked pose.

    Args:
        model: the model.
        pose: every parameter -> value (:func:`armature.hierarchy.poses.resolve`, or
            :func:`armature.hierarchy.poses.validate` for one made in code).
        label: the pose's name in the report.
        python_pose: values that the build123d side alone takes instead of the
            pose's (fault injection in the tests: one side's joint off).
        openscad_overrides: constants that the OpenSCAD side alone takes
            (``{"LOWER_ARM_LENGTH": 100.5}``: one side's link off).
        whole: how to compare the whole posed model: ``"openscad"``, against
            OpenSCAD's own render of it; ``"parts"``, against the union of
            OpenSCAD's placed symbol meshes (manifold3d, fast; a scene of
            instances apart instance pose by instance pose,
            :mod:`armature.comparison.scene`); ``None``, not at all; ``"auto"`` (the
            default, as ``armature compare``): ``"parts"`` for a scene (a
            whole render of 100 figures against 100 figures' fine meshes
            took 168 s and 10 GB), ``"openscad"`` for a model.
        parts: only these parts; default every part (``whole="parts"`` needs
            them all).
        keep_meshes: keep both meshes of every part (and the whole) on the
            report (``Report.meshes``), for pictures of a mismatch.

    Returns:
        The :class:`Report`.

    Raises:
        OpenSCADError: an OpenSCAD run failed.
    """
    from armature import progress
    from armature.comparison import scene, seams
    from armature.comparison.whole import PlacedSymbol, union_faced
    from armature.exports import symbols
    from armature.hierarchy import layout
    from armature.hierarchy.tree import world_matrices_recursive
    from armature.scad import csg

    if whole == "auto":
        from armature.hierarchy import joints

        whole = "parts" if joints.is_scene(model) else "openscad"
    if whole not in ("openscad", "parts", None):
        raise ValueError(f"whole={whole!r}: give 'auto', 'openscad', 'parts' or None")
    if whole == "parts" and parts is not None:
        raise ValueError("whole='parts' needs every part")
    overrides = dict(openscad_overrides or {})
    scad_params: dict[str, float | str] = {**pose, **overrides}
    py_pose = dict(pose)
    py_pose.update(python_pose or {})
    root = models.get(model).build(py_pose)
    nodes = {n.name: n for n in root.walk() if n.drawn}
    names = list(nodes) if parts is None else parts
    py_world = world_matrices_recursive(root)
    frames = csg.node_frames(model, scad_params)  # OpenSCAD's own world matrices (its CSG tree)
    meshes: dict[str, tuple[trimesh.Trimesh, trimesh.Trimesh]] = {}

    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        whole_future = pool.submit(_render_whole, model, scad_params) if whole == "openscad" else None
        wanted = sorted({nodes[n].symbol for n in names})
        keys = {sym: symbols.openscad_key(model, sym, overrides=overrides) for sym in wanted}  # read the files once
        scad_symbols = dict(
            zip(wanted, pool.map(lambda sym: symbols.openscad_symbol(model, sym, overrides, keys[sym]), wanted))
        )
        reports = []

        def placed_scad(n: str) -> trimesh.Trimesh:  # OpenSCAD's symbol mesh of n where OpenSCAD puts it
            return symbols.place(scad_symbols[nodes[n].symbol], frames[n].matrix)

        shown = progress.reporter(f"{model} {label}: parts compared")
        for i, n in enumerate(names, start=1):
            node = nodes[n]
            if shown:
                shown(i, len(names))
            symbol_report, faced = _symbol_report(keys[node.symbol], node.symbol, node.shape, scad_symbols[node.symbol])
            frame = frames.get(n)
            report = _placed(n, symbol_report, scad_symbols[node.symbol], py_world[n], frame, node.symbol)
            reports.append(report)
            if keep_meshes:
                meshes[n] = (
                    placed_scad(n) if frame is not None else scad_symbols[node.symbol],
                    symbols.place(faced.mesh, py_world[n]),
                )
        whole_report = None
        groups = layout.instance_poses(root, py_world) if whole == "parts" else None
        if groups is not None and all(n in frames for g in groups for n in g.instances):
            whole_report = scene.compare_instances(
                groups,
                root,
                py_world,
                {n: f.matrix for n, f in frames.items()},
                lambda n: scad_symbols[nodes[n].symbol],
                lambda n: symbol_mesh(nodes[n].shape),
                WHOLE_SAMPLE_SPACING,
            )
        if whole is not None and whole_report is None:
            placed = [PlacedSymbol(n, *symbol_mesh(nodes[n].shape), py_world[n]) for n in nodes]
            py_whole = union_faced(placed)
            scad_whole = (
                whole_future.result()
                if whole_future is not None
                else union_meshes([placed_scad(n) for n in names if n in frames])
            )
            scad_parts = {n: (scad_symbols[nodes[n].symbol], frames[n].matrix) for n in nodes if n in frames}
            whole_report = seams.compare_whole(
                f"whole ({whole})", scad_whole, py_whole, placed, scad_parts, WHOLE_SAMPLE_SPACING
            )
            if keep_meshes:
                meshes["whole"] = (scad_whole, py_whole.faced.mesh)
    return Report(model, label, reports, whole_report, meshes)


def openscad_parts(
    model: str, pose: Mapping[str, float], names: list[str]
) -> dict[str, tuple[trimesh.Trimesh, np.ndarray]]:
    """OpenSCAD's parts of a posed model, as the whole's comparison holds its seams by them.

    Args:
        model: the model.
        pose: its checked pose.
        names: the drawn nodes wanted.

    Returns:
        Node -> (OpenSCAD's mesh of its symbol, own frame, cached; (4, 4)
        float, OpenSCAD's world matrix of the node, from its CSG tree), for
        each of ``names`` that OpenSCAD's tree has.

    Raises:
        OpenSCADError: an OpenSCAD run failed.
    """
    from armature.exports import symbols
    from armature.scad import csg

    frames = csg.node_frames(model, pose)
    return {n: (symbols.openscad_symbol(model, frames[n].symbol), frames[n].matrix) for n in names if n in frames}


PLACEMENT_TOLERANCE = 2e-3
"""How far (mm) a part's OpenSCAD placement may move its symbol's vertices from
the Python one's, near the origin, plus :data:`PLACEMENT_RELATIVE` of the distance from the origin:
OpenSCAD's CSG tree prints its matrices to 6 significant digits, so a car
1000 mm out is placed only to about 0.005 mm."""

PLACEMENT_RELATIVE = 1e-5
"""The relative part of the placement tolerance: twice the 6 significant
digits' rounding (5e-6)."""


def placement_tolerance(points: np.ndarray) -> float:
    """The placement tolerance (mm) for a symbol placed at ``points`` ((n, 3) float, world)."""
    return PLACEMENT_TOLERANCE + PLACEMENT_RELATIVE * float(np.linalg.norm(points, axis=1).max(initial=0.0))


_SYMBOLS: dict[tuple, tuple] = {}
"""(OpenSCAD symbol key, the build123d shape's id) -> (shape, PartReport):
each symbol compared once a run in its own frame (:func:`armature.exports.symbols.kept`,
keyed by OpenSCAD's files and the solid's geometry), looked up once a process."""

_SYMBOL_MESHES: dict[int, tuple] = {}
"""The build123d shape's id -> (shape, FacedMesh, SurfaceTolerance, its
geometry's digest): each symbol's solid meshed and bounded once a run
(:func:`armature.exports.symbols.kept`), looked up once a process."""


def symbol_mesh(shape) -> tuple[FacedMesh, SurfaceTolerance]:
    """A symbol's solid (its own frame) meshed face by face, and its tolerance
    field; made once a run (:func:`armature.exports.symbols.kept`, keyed by the
    solid's geometry) and kept in the process (the models build a symbol's
    solid once, so every pose's nodes share it)."""
    hit = _SYMBOL_MESHES.get(id(shape))
    if hit is None or hit[0] is not shape:
        from armature.exports import symbols

        def make() -> tuple[FacedMesh, SurfaceTolerance]:
            faced = tessellate_faces(shape)
            return faced, surface_tolerance(shape, faced)

        digest = symbols.shape_digest(shape)  # before OCCT meshes it
        hit = (shape, *symbols.kept(("faced mesh", digest), make, f"the faced mesh of solid {digest[:12]}"), digest)
        _SYMBOL_MESHES[id(shape)] = hit
    return hit[1], hit[2]


def _symbol_report(scad_key: str, symbol: str, shape, scad_mesh: trimesh.Trimesh) -> tuple[PartReport, FacedMesh]:
    """One symbol's comparison in its own frame (OpenSCAD's mesh of its shape
    module, cache key ``scad_key``, against the build123d solid), made once
    and kept."""
    faced, tolerance = symbol_mesh(shape)
    key = (scad_key, id(shape))
    hit = _SYMBOLS.get(key)
    if hit is None or hit[0] is not shape:
        from armature.exports import symbols

        what = ("symbol report", symbol, scad_key, _SYMBOL_MESHES[id(shape)][3])
        label = f"the comparison of symbol {symbol!r}"
        hit = (shape, symbols.kept(what, lambda: compare_faced(symbol, scad_mesh, faced, tolerance), label))
        _SYMBOLS[key] = hit
    return hit[1], faced


def _placed(
    name: str, symbol: PartReport, scad_mesh: trimesh.Trimesh, py_matrix: np.ndarray, frame, symbol_name: str
) -> PartReport:
    """A part's report: its symbol's figures (their worst points carried into
    the world by the Python matrix) and the placement figure: the farthest
    any vertex of the symbol lies between OpenSCAD's placement and Python's."""

    def carried(f: Figure) -> Figure:
        where = None if f.where is None else point(py_matrix[:3, :3] @ f.where + py_matrix[:3, 3])
        return Figure(f.name, f.value, f.tolerance, where, f.kind)  # no other: nearest point of the other mesh

    figures = [carried(f) for f in symbol.figures]
    if frame is None or frame.symbol != symbol_name:
        why = "no such node in OpenSCAD's tree" if frame is None else f"OpenSCAD's node draws {frame.symbol!r}"
        figures.append(Figure(PLACEMENT_FIGURE, math.nan, PLACEMENT_TOLERANCE, None, why))
    else:
        v = np.asarray(scad_mesh.vertices, dtype=float)
        a = v @ frame.matrix[:3, :3].T + frame.matrix[:3, 3]
        b = v @ py_matrix[:3, :3].T + py_matrix[:3, 3]
        d = np.linalg.norm(a - b, axis=1)
        w = int(np.argmax(d))
        figures.append(
            Figure(PLACEMENT_FIGURE, float(d[w]), placement_tolerance(b), point(b[w]), "placement", point(a[w]))
        )
    return PartReport(name, figures, symbol.vertices, symbol.samples, symbol.kinds)


def _render_whole(model: str, params: Mapping[str, float | str]) -> trimesh.Trimesh:
    with tempfile.TemporaryDirectory(prefix="armature-compare-") as work:
        out = Path(work) / "all.stl"
        openscad.run(models.scad(model), out, {**params, "part": "all"})
        return read(out)
