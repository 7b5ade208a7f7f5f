"""The comparison: OpenSCAD's mesh against build123d's, part by part, then whole.

OpenSCAD facets every curved surface with its corners ON the exact surface;
build123d keeps the exact surface and OCCT tessellates it with its vertices
on it too. So, for each part (OpenSCAD renders the part alone with
``part = <name>``, the transform chain unchanged):

- every OpenSCAD vertex lies within the tessellation deflection of the
  build123d mesh (more only where faceted surfaces cut each other), and
- every build123d vertex lies within the faceting gap of the OpenSCAD mesh,

and the part's tolerance is the faceting bound of its largest curved surface
plus the deflection OCCT reports for its mesh, plus the precision of the
files (:func:`budget`). The largest of the two vertex distances is
the part's figure. Then the whole posed model: bounding boxes, both vertex
distances, the volumes, and the volume of the symmetric difference of the
two solids (manifold3d), each held to a bound derived from the same
tolerance.
"""

from __future__ import annotations

import math
import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Mapping

import numpy as np
import trimesh

from armature import faceting, models, openscad, poses
from armature.mesh import face_triangulation, read, tessellate

FILE_PRECISION = 2e-3
"""Allowance (mm) for float32 vertices and OpenSCAD's rounding."""

WORKERS = 2
"""OpenSCAD renders run this many at a time (the CI machine has 2 cores)."""


@dataclass
class Figure:
    """One measured quantity and the bound it is held to."""

    name: str
    value: float
    tolerance: float
    where: tuple[float, float, float] | None = None
    """The world point (mm) where the value was measured (the worst vertex), if one."""

    @property
    def ok(self) -> bool:
        """Within tolerance (a NaN never is)."""
        return bool(self.value <= self.tolerance)


@dataclass
class PartReport:
    """The comparison of one part (or of the whole model, name ``"whole"``)."""

    name: str
    figures: list[Figure] = field(default_factory=list)
    vertices: tuple[int, int] = (0, 0)

    @property
    def ok(self) -> bool:
        """Every figure within its tolerance."""
        return all(f.ok for f in self.figures)

    @property
    def distance(self) -> Figure:
        """The largest vertex distance between the two meshes, either way."""
        d = [f for f in self.figures if f.name.startswith("vertex")]
        worst = max(d, key=lambda f: f.value)
        return Figure("vertex distance", max(f.value for f in d), worst.tolerance)


@dataclass
class Report:
    """The comparison of one model in one pose."""

    model: str
    pose: str
    parts: list[PartReport]
    whole: PartReport | None
    meshes: dict[str, tuple[trimesh.Trimesh, trimesh.Trimesh]] = field(default_factory=dict, repr=False)
    """Part name -> (OpenSCAD's mesh, build123d's mesh), world coordinates;
    filled when :func:`compare_pose` is called with ``keep_meshes=True``."""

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
                "whole": _part_dict(self.whole) if self.whole else None}

    def table(self) -> str:
        """The report as a text table, one row per part, then the whole."""
        rows = [f"{self.model} {self.pose}: {'PASS' if self.ok else 'FAIL'}",
                f"{'part':<22}{'max vertex dist mm':>20}{'tolerance mm':>14}{'verts scad/b123d':>18}  result"]
        for p in self.parts:
            d = p.distance
            rows.append(f"{p.name:<22}{d.value:>20.5f}{d.tolerance:>14.5f}"
                        f"{p.vertices[0]:>9}/{p.vertices[1]:<8}  {'ok' if p.ok else 'MISMATCH'}")
        if self.whole is not None:
            rows.append(f"{self.whole.name}:")
            for f in self.whole.figures:
                rows.append(f"  {f.name:<32}{f.value:>14.5f}  <= {f.tolerance:<12.5f}{'ok' if f.ok else 'MISMATCH'}")
        return "\n".join(rows)


def _part_dict(p: PartReport) -> dict:
    return {"name": p.name, "ok": p.ok, "vertices": list(p.vertices),
            "figures": [dict(asdict(f), ok=f.ok, where=None if f.where is None else [float(c) for c in f.where])
                        for f in p.figures]}


@dataclass(frozen=True)
class Budget:
    """What faceting and tessellation may account for, for one shape.

    Attributes:
        tolerance: the largest distance (mm) the two meshes may lie apart:
            over the curved faces, the largest sum of the face's faceting
            bound and the deflection OCCT reports for its triangulation,
            plus the file precision.
        gap_volume: the volume (mm3) the two meshes may differ by: each
            curved face's area times that sum, plus every face's area times
            half the file precision.
    """

    tolerance: float
    gap_volume: float


def budget(shape) -> Budget:
    """The comparison :class:`Budget` of one build123d shape, once it is meshed.

    Faceting bounds (:mod:`armature.faceting`): cylinders by the sagitta of
    their radius; spheres, and other curved faces (cones, scaled spheres) by
    their size, by twice the sagitta; planes by nothing. The tessellation's
    part is what OCCT reports it achieved (:func:`armature.mesh.face_triangulation`),
    not what was asked: OCCT meshes B-spline faces (an ellipsoid is a scaled
    sphere, a B-spline in OCCT) well outside the asked deflection.

    Raises:
        ValueError: the shape is not meshed yet (:func:`armature.mesh.tessellate`).
    """
    from OCP.BRepAdaptor import BRepAdaptor_Surface
    from OCP.GeomAbs import GeomAbs_Cylinder, GeomAbs_Plane, GeomAbs_Sphere

    worst = 0.0
    gap = 0.0
    for face in shape.faces():
        area = face.area
        gap += area * FILE_PRECISION / 2
        surface = BRepAdaptor_Surface(face.wrapped)
        kind = surface.GetType()
        if kind == GeomAbs_Plane:
            continue
        deflection, size = face_triangulation(face)
        if kind == GeomAbs_Cylinder:
            bound = faceting.sagitta(surface.Cylinder().Radius())
        elif kind == GeomAbs_Sphere:
            bound = faceting.surface_bound(surface.Sphere().Radius())
        else:
            bound = faceting.surface_bound(size / 2)
        bound += deflection
        worst = max(worst, bound)
        gap += area * bound
    return Budget(worst + FILE_PRECISION, gap)


def vertex_distances(points: np.ndarray, mesh: trimesh.Trimesh) -> np.ndarray:
    """Distance of each point to the surface of ``mesh``.

    Args:
        points: (n, 3) float.
        mesh: the surface.

    Returns:
        (n,) float distances, mm: exact point-to-triangle distances (libigl's
        AABB tree).
    """
    import igl

    if len(points) == 0:
        return np.zeros(0)
    squared, _, _ = igl.point_mesh_squared_distance(np.asarray(points, dtype=float),
                                                     np.asarray(mesh.vertices, dtype=float),
                                                     np.asarray(mesh.faces, dtype=np.int64))
    return np.sqrt(np.asarray(squared, dtype=float))


def compare_meshes(name: str, scad_mesh: trimesh.Trimesh, b123d_mesh: trimesh.Trimesh,
                   tolerance: float) -> PartReport:
    """Both vertex distances of one part, held to ``tolerance``."""
    ab = vertex_distances(scad_mesh.vertices, b123d_mesh)
    ba = vertex_distances(b123d_mesh.vertices, scad_mesh)
    return PartReport(name, [
        Figure("vertex openscad->build123d", float(ab.max(initial=0.0)), tolerance, _argmax(scad_mesh, ab)),
        Figure("vertex build123d->openscad", float(ba.max(initial=0.0)), tolerance, _argmax(b123d_mesh, ba)),
    ], (len(scad_mesh.vertices), len(b123d_mesh.vertices)))


def _argmax(mesh: trimesh.Trimesh, distances: np.ndarray) -> tuple[float, float, float] | None:
    """The vertex of ``mesh`` farthest from the other mesh, or None for no vertices."""
    if len(distances) == 0:
        return None
    return tuple(float(c) for c in mesh.vertices[int(np.argmax(distances))])


def _solid(m: trimesh.Trimesh):
    import manifold3d

    return manifold3d.Manifold(manifold3d.Mesh(np.asarray(m.vertices, np.float32), np.asarray(m.faces, np.uint32)))


def union_meshes(meshes: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    """The union of closed meshes as one solid (manifold3d).

    Raises:
        ValueError: a mesh that is not a closed manifold.
    """
    import manifold3d

    solids = [_solid(m) for m in meshes]
    for m in solids:
        if m.status() != manifold3d.Error.NoError:
            raise ValueError(f"not a closed manifold: {m.status()}")
    out = manifold3d.Manifold.batch_boolean(solids, manifold3d.OpType.Add).to_mesh()
    return trimesh.Trimesh(np.asarray(out.vert_properties)[:, :3], np.asarray(out.tri_verts), process=True)


INTERSECTION_ALLOWANCE = 4.0
"""How much farther than a face's bound an OpenSCAD vertex where two parts
cut each other may lie from build123d's surface. Such a vertex sits on the
facets of both parts, inside both exact surfaces by up to their bounds; where
the surfaces cross at a shallow angle the way out of both is longer than
either bound (about ``bound / sin(angle / 2)``). Each part alone is held to
its strict tolerance; the whole's other figures are not widened."""


def compare_whole(scad_mesh: trimesh.Trimesh, b123d_mesh: trimesh.Trimesh, allowed: Budget) -> PartReport:
    """The whole posed model: bounding box, vertex distances, volume, symmetric difference.

    Distances are held to ``allowed.tolerance`` (OpenSCAD's vertices, where
    parts cut each other, to :data:`INTERSECTION_ALLOWANCE` times it), the
    volume difference and the symmetric difference to ``allowed.gap_volume``.
    """
    tolerance = allowed.tolerance
    import manifold3d

    report = compare_meshes("whole", scad_mesh, b123d_mesh, tolerance)
    report.figures[0].tolerance = tolerance * INTERSECTION_ALLOWANCE
    report.figures.insert(0, Figure("bounding box corner",
                                    float(np.abs(scad_mesh.bounds - b123d_mesh.bounds).max()), tolerance))
    report.figures.append(Figure("volume difference mm3", abs(scad_mesh.volume - b123d_mesh.volume),
                                 allowed.gap_volume))

    a, b = _solid(scad_mesh), _solid(b123d_mesh)
    if a.status() != manifold3d.Error.NoError or b.status() != manifold3d.Error.NoError:
        sym = math.nan  # fails the figure: a whole that is not a solid is a mismatch
    else:
        sym = (a - b).volume() + (b - a).volume()
    report.figures.append(Figure("symmetric difference mm3", sym, allowed.gap_volume))
    return report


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
                 whole: str | None = "openscad", parts: list[str] | None = None,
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
            OpenSCAD's own render of it (one full CGAL union, the slow part);
            ``"parts"``, against the union of OpenSCAD's part meshes
            (manifold3d, fast); ``None``, not at all.
        parts: only these parts; default every part (``whole="parts"`` needs
            them all).
        keep_meshes: keep each part's two meshes on the report
            (``Report.meshes``), for pictures of a mismatch
            (:mod:`armature.report`).

    Returns:
        The :class:`Report`.

    Raises:
        OpenSCADError: an OpenSCAD run failed.
    """
    from armature.tree import posed_parts
    from armature.shapes import union

    scad_params: dict[str, float | str] = dict(pose)
    scad_params.update(openscad_overrides or {})
    py_pose = dict(pose)
    py_pose.update(python_pose or {})
    solids = posed_parts(models.get(model).build(py_pose))
    names = list(solids) if parts is None else parts
    scad = models.scad(model)

    with tempfile.TemporaryDirectory(prefix="armature-compare-") as work:
        def render(part: str) -> trimesh.Trimesh:
            out = Path(work) / f"{part}.stl"
            openscad.run(scad, out, {**scad_params, "part": part})
            return read(out)

        if whole not in ("openscad", "parts", None):
            raise ValueError(f"whole={whole!r}: give 'openscad', 'parts' or None")
        if whole == "parts" and parts is not None:
            raise ValueError("whole='parts' needs every part")
        with ThreadPoolExecutor(max_workers=WORKERS) as pool:
            whole_future = pool.submit(render, "all") if whole == "openscad" else None
            futures = {n: pool.submit(render, n) for n in names}
            reports = []
            kept: dict[str, tuple[trimesh.Trimesh, trimesh.Trimesh]] = {}
            for n in names:
                b123d = tessellate(solids[n])  # meshes the part: budget() reads its deflection
                reports.append(compare_meshes(n, futures[n].result(), b123d, budget(solids[n]).tolerance))
                if keep_meshes:
                    kept[n] = (futures[n].result(), b123d)
            whole_report = None
            if whole is not None:
                fused = union(list(solids.values()))
                b123d = tessellate(fused)
                scad_whole = whole_future.result() if whole_future is not None else \
                    union_meshes([futures[n].result() for n in names])
                whole_report = compare_whole(scad_whole, b123d, budget(fused))
                whole_report.name = f"whole ({whole})"
    return Report(model, label, reports, whole_report, kept)
