"""The comparison: OpenSCAD's mesh against build123d's, part by part, then whole.

OpenSCAD facets every curved surface with its corners ON the exact surface;
build123d keeps the exact surface and OCCT meshes it within a deflection it
reports. A part is a symbol (its shape in its own frame) placed by its
node's world matrix, so a pose is compared as the lecture builds it:

- each **symbol** once (:mod:`armature.symbols`: OpenSCAD renders the
  shape module at the origin, cached by the content of its files; build123d
  meshes the node's solid), by the three figures below;
- each **node's placement**: OpenSCAD's own world matrix (its CSG tree,
  :mod:`armature.csg`) against the Python tree's, as the farthest any vertex
  of the symbol lies between the two placements (``placement mm``, held to
  :data:`PLACEMENT_TOLERANCE`);
- and the **whole** posed model, against OpenSCAD's own render of it or the
  union of its placed symbols, by the same three figures; build123d's whole
  is the union of its placed symbol meshes, each triangle keeping its part
  and face (:mod:`armature.whole`), so each point keeps its face's
  tolerance and the seams where parts cut each other are zoned as OCCT's
  fuse zoned them.

The three figures of a shape (:func:`compare_shape`):

- **surface openscad->build123d**: points spread over every triangle of
  OpenSCAD's mesh, at most :data:`armature.mesh.SAMPLE_SPACING` apart
  (corners included, :func:`armature.mesh.surface_samples`), each at its
  exact distance from build123d's mesh, held to the tolerance of the
  build123d face nearest it;
- **surface build123d->openscad**: the same, the other way, each point held
  to the tolerance of its own face;
- **symmetric difference mm3**: the volume in one solid and not in the
  other (manifold3d), held to the faces' gap volume.

A face's tolerance is its own (:mod:`armature.tolerance`): a plane the
files' precision (0.002 mm), a curved face its faceting bound plus OCCT's
deflection, and a band along each curved edge (a rim, or the curve where two
parts or primitives cut each other) the bound of that edge. A figure's value
is the distance at the point that exceeds its tolerance most (or comes
closest to it), reported with that tolerance, the face kind that set it and
the point. A hole, a slot or a pocket in one implementation puts samples on
its walls far from the other surface, and the other's samples over its
opening far from any surface: both surface figures see it.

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
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

import numpy as np
import trimesh

from armature import models, openscad, poses
from armature.mesh import SAMPLE_SPACING, FacedMesh, read, surface_samples, tessellate_faces
from armature.tolerance import SurfaceTolerance, surface_tolerance

WORKERS = 2
"""OpenSCAD renders run this many at a time (the CI machine has 2 cores)."""

WHOLE_SAMPLE_SPACING = 2.0
"""Sample spacing (mm) for the whole model, whose parts were each sampled at
:data:`armature.mesh.SAMPLE_SPACING` already: the whole adds the union (the
curves where parts cut each other), and every triangle of it is still
sampled at its corners and along its longest edge."""

SURFACE_FIGURES = ("surface openscad->build123d", "surface build123d->openscad")
VOLUME_FIGURE = "symmetric difference mm3"


@dataclass
class Figure:
    """One measured quantity and the bound it is held to.

    Attributes:
        name: what was measured.
        value: the measurement (mm, or mm3).
        tolerance: its bound.
        where: (3,) float, the world point of the worst sample, or ``None``.
        kind: the kind of face whose tolerance held the worst sample
            (``plane``, ``cylinder near curved edge``, ...), or ``""``.
        other: (3,) float, where the same point is on the other side, when
            the figure knows it (a placement: the vertex as OpenSCAD places
            it), else ``None``.
    """

    name: str
    value: float
    tolerance: float
    where: tuple[float, float, float] | None = None
    kind: str = ""
    other: tuple[float, float, float] | None = None

    @property
    def ok(self) -> bool:
        """Within tolerance (a NaN never is)."""
        return bool(self.value <= self.tolerance)

    @property
    def ratio(self) -> float:
        """value / tolerance (NaN counts as infinitely far)."""
        if math.isnan(self.value):
            return math.inf
        return self.value / self.tolerance if self.tolerance > 0 else math.inf

    def as_dict(self) -> dict:
        return {"name": self.name, "value": self.value, "tolerance": self.tolerance, "ok": self.ok,
                "where": list(self.where) if self.where is not None else None, "kind": self.kind,
                "other": list(self.other) if self.other is not None else None}


@dataclass
class KindRow:
    """The samples held to one kind of face, in one direction.

    Attributes:
        direction: ``openscad->build123d`` or ``build123d->openscad``.
        kind: the face kind (``plane``, ``plane near curved edge``, ...).
        samples: how many samples.
        largest: the largest distance among them, mm.
        tolerance: (lowest, highest) tolerance among them, mm.
        ok: every sample within its own tolerance.
    """

    direction: str
    kind: str
    samples: int
    largest: float
    tolerance: tuple[float, float]
    ok: bool

    def as_dict(self) -> dict:
        return {"direction": self.direction, "kind": self.kind, "samples": self.samples,
                "largest": self.largest, "tolerance": list(self.tolerance), "ok": self.ok}


@dataclass
class PartReport:
    """The comparison of one part (or of the whole model, name ``"whole (...)"``).

    Attributes:
        name: the part.
        figures: the surface figures, then the volume figure.
        vertices: (OpenSCAD, build123d) vertex counts.
        samples: (OpenSCAD, build123d) surface sample counts.
        kinds: the samples by face kind (:class:`KindRow`).
    """

    name: str
    figures: list[Figure] = field(default_factory=list)
    vertices: tuple[int, int] = (0, 0)
    samples: tuple[int, int] = (0, 0)
    kinds: list[KindRow] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """Every figure within its tolerance."""
        return all(f.ok for f in self.figures)

    @property
    def worst(self) -> Figure:
        """The figure nearest its tolerance, or farthest past it."""
        return max(self.figures, key=lambda f: f.ratio)

    @property
    def distance(self) -> Figure:
        """The surface figure nearest its tolerance (or farthest past it)."""
        return max((f for f in self.figures if f.name in SURFACE_FIGURES), key=lambda f: f.ratio)

    def figure(self, name: str) -> Figure:
        """The figure called ``name``.

        Raises:
            KeyError: there is none.
        """
        for f in self.figures:
            if f.name == name:
                return f
        raise KeyError(f"{self.name}: no figure {name!r}")

    @property
    def failed_figures(self) -> list[str]:
        """Names of the figures out of tolerance."""
        return [f.name for f in self.figures if not f.ok]


@dataclass
class Report:
    """The comparison of one model in one pose.

    Attributes:
        model: the model.
        pose: the pose's name.
        parts: one :class:`PartReport` per part.
        whole: the whole model's, or ``None``.
        meshes: part name (and ``"whole"``) -> (OpenSCAD mesh, build123d mesh),
            world coordinates; filled only when asked (``keep_meshes``).
    """

    model: str
    pose: str
    parts: list[PartReport]
    whole: PartReport | None
    meshes: dict[str, tuple[trimesh.Trimesh, trimesh.Trimesh]] = field(default_factory=dict, repr=False)

    @property
    def ok(self) -> bool:
        return all(p.ok for p in self.parts) and (self.whole is None or self.whole.ok)

    @property
    def failed(self) -> list[str]:
        """Names of the parts (and ``"whole"``) that are out of tolerance."""
        out = [p.name for p in self.parts if not p.ok]
        if self.whole is not None and not self.whole.ok:
            out.append("whole")  # the whole model, however it was compared
        return out

    def as_dict(self) -> dict:
        return {"model": self.model, "pose": self.pose, "ok": self.ok, "failed": self.failed,
                "parts": [_part_dict(p) for p in self.parts],
                "whole": _part_dict(self.whole) if self.whole else None,
                "tolerance_per_face_kind": [r for r in self.face_kinds()]}

    def face_kinds(self) -> list[dict]:
        """Over every part (not the whole): per face kind, the samples, the
        largest distance and the range of tolerances they were held to."""
        merged: dict[str, dict] = {}
        for p in self.parts:
            for r in p.kinds:
                m = merged.setdefault(r.kind, {"kind": r.kind, "samples": 0, "largest": 0.0,
                                               "tolerance": [math.inf, 0.0], "ok": True})
                m["samples"] += r.samples
                m["largest"] = max(m["largest"], r.largest)
                m["tolerance"] = [min(m["tolerance"][0], r.tolerance[0]), max(m["tolerance"][1], r.tolerance[1])]
                m["ok"] = m["ok"] and r.ok
        return sorted(merged.values(), key=lambda m: (m["tolerance"][1], m["kind"]))

    def table(self) -> str:
        """The report as text: one row per part (its worst surface distance
        and its symmetric difference), the whole model's figures, and the
        tolerance per face kind."""
        rows = [f"{self.model} {self.pose}: {'PASS' if self.ok else 'FAIL'}",
                f"{'part':<22}{'surface mm':>11}{'tolerance':>11}  {'held by':<27}{'sym diff mm3':>13}"
                f"{'bound':>10}  result"]
        from armature import failures

        for p in self.parts:
            d, v = p.distance, p.figure(VOLUME_FIGURE)
            rows.append(f"{p.name:<22}{d.value:>11.5f}{d.tolerance:>11.5f}  {d.kind or '-':<27}{v.value:>13.3f}"
                        f"{v.tolerance:>10.3f}  {'ok' if p.ok else 'MISMATCH: ' + ', '.join(p.failed_figures)}")
            rows.extend(failures.lines(p))  # each failing figure: value > tolerance, and what held it
        if self.whole is not None:
            rows.append(f"{self.whole.name}:")
            for f in self.whole.figures:
                rows.append(f"  {f.name:<30}{f.value:>11.5f}  <= {f.tolerance:<11.5f} {f.kind or '-':<27}"
                            f"{'ok' if f.ok else 'MISMATCH'}")
            if not self.whole.ok and failures.failing_kinds(self.whole):
                rows.append(failures.INDENT + "out of tolerance: " + ", ".join(
                    f"{k} {d:.5f}" for k, d, _, _ in failures.failing_kinds(self.whole)))
        rows.append("tolerance per face kind (parts):")
        for k in self.face_kinds():
            lo, hi = k["tolerance"]
            span = f"{lo:.4f}" if abs(hi - lo) < 5e-5 else f"{lo:.4f}-{hi:.4f}"
            rows.append(f"  {k['kind']:<28}{span:>15} mm  largest distance {k['largest']:.5f}  "
                        f"({k['samples']} samples)")
        return "\n".join(rows)


def _part_dict(p: PartReport) -> dict:
    return {"name": p.name, "ok": p.ok, "vertices": list(p.vertices), "samples": list(p.samples),
            "figures": [f.as_dict() for f in p.figures], "kinds": [k.as_dict() for k in p.kinds]}


def point_distances(points: np.ndarray, mesh: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray]:
    """Distance of each point to the surface of ``mesh``, and the nearest triangle.

    Args:
        points: (n, 3) float.
        mesh: the surface.

    Returns:
        ((n,) float distances mm, (n,) int triangle indices): exact
        point-to-triangle distances (libigl's AABB tree).
    """
    import igl

    if len(points) == 0:
        return np.zeros(0), np.zeros(0, dtype=np.int64)
    squared, triangle, _ = igl.point_mesh_squared_distance(np.asarray(points, dtype=float),
                                                            np.asarray(mesh.vertices, dtype=float),
                                                            np.asarray(mesh.faces, dtype=np.int64))
    return np.sqrt(np.asarray(squared, dtype=float)), np.asarray(triangle, dtype=np.int64)


def vertex_distances(points: np.ndarray, mesh: trimesh.Trimesh) -> np.ndarray:
    """Distance of each point to the surface of ``mesh``: (n, 3) float in, (n,) float mm out."""
    return point_distances(points, mesh)[0]


def union_meshes(meshes: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    """The union of closed meshes as one solid (manifold3d,
    :func:`armature.posed.union`), as a trimesh with its vertices merged.

    Raises:
        ValueError: a mesh that is not a closed manifold.
    """
    from armature import posed

    out = posed.union([posed.Mesh(np.asarray(m.vertices), np.asarray(m.faces)) for m in meshes])
    return trimesh.Trimesh(out.vertices, out.faces, process=True)


def symmetric_difference(a: trimesh.Trimesh, b: trimesh.Trimesh) -> float:
    """The volume (mm3) in one closed mesh and not in the other; NaN when
    either is not a closed, outward-facing solid (a mismatch by itself)."""
    from armature.posed import solid

    (sa, _), (sb, _) = solid(a), solid(b)
    if sa is None or sb is None:
        return math.nan
    va, vb = sa.volume(), sb.volume()
    if not (a.volume > 0 and b.volume > 0 and va > 0 and vb > 0):
        return math.nan  # inside out
    # vol(A - B) + vol(B - A) = vol(A) + vol(B) - 2 vol(A & B): one boolean, not two.
    return float(max(va + vb - 2 * (sa ^ sb).volume(), 0.0))


def _worst(name: str, distance: np.ndarray, tolerance: np.ndarray, points: np.ndarray,
           kinds: np.ndarray) -> Figure:
    if len(distance) == 0:
        return Figure(name, math.nan, 0.0)
    w = int(np.argmax(distance / tolerance))  # every tolerance is at least the precision
    return Figure(name, float(distance[w]), float(tolerance[w]), tuple(float(c) for c in points[w]), str(kinds[w]))


def _kind_rows(direction: str, distance: np.ndarray, tolerance: np.ndarray, kinds: np.ndarray) -> list[KindRow]:
    rows = []
    for kind in sorted(set(kinds.tolist())):
        sel = kinds == kind
        rows.append(KindRow(direction, kind, int(sel.sum()), float(distance[sel].max()),
                            (float(tolerance[sel].min()), float(tolerance[sel].max())),
                            bool(np.all(distance[sel] <= tolerance[sel]))))
    return rows


def compare_faced(name: str, scad_mesh: trimesh.Trimesh, faced: FacedMesh,
                  tolerance: SurfaceTolerance, spacing: float = SAMPLE_SPACING) -> PartReport:
    """Compare OpenSCAD's mesh of one shape against build123d's, both ways.

    Args:
        name: the part's name (or ``"whole"``).
        scad_mesh: OpenSCAD's mesh, world coordinates.
        faced: build123d's mesh of the shape, triangles labelled by face.
        tolerance: the shape's :class:`~armature.tolerance.SurfaceTolerance`.
        spacing: the sample spacing, mm (:func:`armature.mesh.surface_samples`).

    Returns:
        The :class:`PartReport`: both surface figures and the symmetric difference.
    """
    b123d = faced.mesh
    a_points, _ = surface_samples(scad_mesh, spacing)
    a_dist, nearest = point_distances(a_points, b123d)
    a_tol, a_kind = tolerance.at(a_points, faced.face_index[nearest])
    b_points, b_tri = surface_samples(b123d, spacing)
    b_dist, _ = point_distances(b_points, scad_mesh)
    b_tol, b_kind = tolerance.at(b_points, faced.face_index[b_tri])
    figures = [
        _worst(SURFACE_FIGURES[0], a_dist, a_tol, a_points, a_kind),
        _worst(SURFACE_FIGURES[1], b_dist, b_tol, b_points, b_kind),
        Figure(VOLUME_FIGURE, symmetric_difference(scad_mesh, b123d), tolerance.gap_volume),
    ]
    kinds = (_kind_rows("openscad->build123d", a_dist, a_tol, a_kind)
             + _kind_rows("build123d->openscad", b_dist, b_tol, b_kind))
    return PartReport(name, figures, (len(scad_mesh.vertices), len(b123d.vertices)),
                      (len(a_points), len(b_points)), kinds)


def compare_shape(name: str, scad_mesh: trimesh.Trimesh, shape, spacing: float = SAMPLE_SPACING) -> PartReport:
    """Compare OpenSCAD's mesh against a build123d shape (meshed here).

    Args:
        name: the part's name (or ``"whole"``).
        scad_mesh: OpenSCAD's mesh of it, world coordinates.
        shape: the exact build123d solid, placed in the world.
        spacing: the sample spacing, mm.
    """
    faced = tessellate_faces(shape)
    return compare_faced(name, scad_mesh, faced, surface_tolerance(shape, faced), spacing)


def compare(model: str, pose_name: str, *, poses_file: Path | str | None = None,
            **options) -> Report:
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


def compare_pose(model: str, pose: poses.Pose, label: str = "pose", *,
                 python_pose: Mapping[str, float] | None = None,
                 openscad_overrides: Mapping[str, float] | None = None,
                 whole: str | None = "auto", parts: list[str] | None = None,
                 keep_meshes: bool = False) -> Report:
    """Compare the two implementations of ``model`` in a checked pose.

    Args:
        model: the model.
        pose: every parameter -> value (:func:`armature.poses.resolve`, or
            :func:`armature.poses.validate` for one made in code).
        label: the pose's name in the report.
        python_pose: values that the build123d side alone takes instead of the
            pose's (fault injection in the tests: one side's joint off).
        openscad_overrides: constants that the OpenSCAD side alone takes
            (``{"LOWER_ARM_LENGTH": 100.5}``: one side's link off).
        whole: how to compare the whole posed model: ``"openscad"``, against
            OpenSCAD's own render of it; ``"parts"``, against the union of
            OpenSCAD's placed symbol meshes (manifold3d, fast; a scene of
            instances apart instance pose by instance pose,
            :mod:`armature.scene`); ``None``, not at all; ``"auto"`` (the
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
    from armature import csg, progress, scene, symbols
    from armature.tree import world_matrices_recursive
    from armature.whole import PlacedSymbol, union_faced

    if whole == "auto":
        from armature import joints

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
    frames = csg.node_frames(model, scad_params)    # OpenSCAD's own world matrices (its CSG tree)
    meshes: dict[str, tuple[trimesh.Trimesh, trimesh.Trimesh]] = {}

    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        whole_future = pool.submit(_render_whole, model, scad_params) if whole == "openscad" else None
        wanted = sorted({nodes[n].symbol for n in names})
        keys = {sym: symbols.openscad_key(model, sym, overrides=overrides) for sym in wanted}  # read the files once
        scad_symbols = dict(zip(wanted, pool.map(lambda sym: symbols.openscad_symbol(model, sym, overrides, keys[sym]),
                                                 wanted)))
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
                meshes[n] = (placed_scad(n) if frame is not None else scad_symbols[node.symbol],
                             symbols.place(faced.mesh, py_world[n]))
        whole_report = None
        groups = scene.instance_poses(root, py_world) if whole == "parts" else None
        if groups is not None and all(n in frames for g in groups for n in g.instances):
            whole_report = scene.compare_instances(
                groups, root, py_world, {n: f.matrix for n, f in frames.items()},
                lambda n: scad_symbols[nodes[n].symbol], lambda n: symbol_mesh(nodes[n].shape),
                WHOLE_SAMPLE_SPACING)
        if whole is not None and whole_report is None:
            py_whole = union_faced([PlacedSymbol(n, *symbol_mesh(nodes[n].shape), py_world[n]) for n in nodes])
            scad_whole = whole_future.result() if whole_future is not None else \
                union_meshes([placed_scad(n) for n in names if n in frames])
            whole_report = compare_faced(f"whole ({whole})", scad_whole, py_whole.faced, py_whole.tolerance,
                                         WHOLE_SAMPLE_SPACING)
            if keep_meshes:
                meshes["whole"] = (scad_whole, py_whole.faced.mesh)
    return Report(model, label, reports, whole_report, meshes)


PLACEMENT_FIGURE = "placement mm"
PLACEMENT_TOLERANCE = 2e-3
"""How far (mm) a part's OpenSCAD placement may move its symbol's vertices from
the Python one's, near the origin (measured: at most 0.00013 mm in the shipped
poses), plus :data:`PLACEMENT_RELATIVE` of the distance from the origin:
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
each symbol compared once a process, in its own frame."""

_SYMBOL_MESHES: dict[int, tuple] = {}
"""The build123d shape's id -> (shape, FacedMesh, SurfaceTolerance): each
symbol's solid meshed and bounded once a process."""


def symbol_mesh(shape) -> tuple[FacedMesh, SurfaceTolerance]:
    """A symbol's solid (its own frame) meshed face by face, and its tolerance
    field; made once a process and kept (the models build a symbol's solid
    once, so every pose's nodes share it)."""
    hit = _SYMBOL_MESHES.get(id(shape))
    if hit is None or hit[0] is not shape:
        faced = tessellate_faces(shape)
        hit = (shape, faced, surface_tolerance(shape, faced))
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
        hit = (shape, compare_faced(symbol, scad_mesh, faced, tolerance))
        _SYMBOLS[key] = hit
    return hit[1], faced


def _placed(name: str, symbol: PartReport, scad_mesh: trimesh.Trimesh, py_matrix: np.ndarray,
            frame, symbol_name: str) -> PartReport:
    """A part's report: its symbol's figures (their worst points carried into
    the world by the Python matrix) and the placement figure: the farthest
    any vertex of the symbol lies between OpenSCAD's placement and Python's."""
    def carried(f: Figure) -> Figure:
        where = None if f.where is None else tuple(float(c) for c in py_matrix[:3, :3] @ f.where + py_matrix[:3, 3])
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
        figures.append(Figure(PLACEMENT_FIGURE, float(d[w]), placement_tolerance(b), tuple(float(c) for c in b[w]),
                              "placement", tuple(float(c) for c in a[w])))
    return PartReport(name, figures, symbol.vertices, symbol.samples, symbol.kinds)


def _render_whole(model: str, params: Mapping[str, float | str]) -> trimesh.Trimesh:
    with tempfile.TemporaryDirectory(prefix="armature-compare-") as work:
        out = Path(work) / "all.stl"
        openscad.run(models.scad(model), out, {**params, "part": "all"})
        return read(out)
