"""The comparison: OpenSCAD's mesh against build123d's, part by part, then whole.

OpenSCAD facets every curved surface with its corners ON the exact surface;
build123d keeps the exact surface and OCCT tessellates it with its vertices
on it too. So, for each part (OpenSCAD renders the part alone with
``part = <name>``, the transform chain unchanged):

- every OpenSCAD vertex lies within the tessellation deflection of the
  build123d mesh (more only where faceted surfaces cut each other), and
- every build123d vertex lies within the faceting gap of the OpenSCAD mesh,

and the part's tolerance is the faceting bound of its largest curved surface
(:func:`budget`) plus the deflection plus the precision of the files. The largest of the two vertex distances is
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
from armature.mesh import TESSELLATION_TOLERANCE, read, tessellate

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

    @property
    def ok(self) -> bool:
        return all(p.ok for p in self.parts) and (self.whole is None or self.whole.ok)

    @property
    def failed(self) -> list[str]:
        """Names of the parts (and ``"whole"``) that are out of tolerance."""
        out = [p.name for p in self.parts if not p.ok]
        if self.whole is not None and not self.whole.ok:
            out.append("whole")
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
            rows.append("whole model:")
            for f in self.whole.figures:
                rows.append(f"  {f.name:<32}{f.value:>14.5f}  <= {f.tolerance:<12.5f}{'ok' if f.ok else 'MISMATCH'}")
        return "\n".join(rows)


def _part_dict(p: PartReport) -> dict:
    return {"name": p.name, "ok": p.ok, "vertices": list(p.vertices),
            "figures": [dict(asdict(f), ok=f.ok) for f in p.figures]}


@dataclass(frozen=True)
class Budget:
    """What faceting and tessellation may account for, for one shape.

    Attributes:
        tolerance: the largest distance (mm) between the two meshes: the
            faceting bound of the largest curved face, plus the tessellation
            deflection and the file precision.
        gap_volume: the volume (mm3) the two meshes may differ by: each
            curved face's area times its own faceting bound, plus every
            face's area times the file precision.
    """

    tolerance: float
    gap_volume: float


def budget(shape) -> Budget:
    """The comparison :class:`Budget` of one build123d shape.

    Cylinders are bound by the sagitta of their radius, spheres and other
    curved faces (scaled spheres) by twice the sagitta of their largest
    semi-axis, cones by the sagitta of their size; planes by nothing.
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
        if kind == GeomAbs_Cylinder:
            bound = faceting.sagitta(surface.Cylinder().Radius())
        elif kind == GeomAbs_Sphere:
            bound = faceting.surface_bound(surface.Sphere().Radius())
        else:  # cones, scaled spheres (ellipsoids) and the like: by their size
            bound = faceting.surface_bound(max(face.bounding_box().size) / 2)
        bound += TESSELLATION_TOLERANCE
        worst = max(worst, bound)
        gap += area * bound
    return Budget(worst + FILE_PRECISION, gap)


def vertex_distances(points: np.ndarray, mesh: trimesh.Trimesh) -> np.ndarray:
    """Distance of each point to the surface of ``mesh``.

    Args:
        points: (n, 3) float.
        mesh: the surface.

    Returns:
        (n,) float distances, mm.
    """
    if len(points) == 0:
        return np.zeros(0)
    _, dist, _ = trimesh.proximity.closest_point(mesh, points)
    return np.asarray(dist, dtype=float)


def compare_meshes(name: str, scad_mesh: trimesh.Trimesh, b123d_mesh: trimesh.Trimesh,
                   tolerance: float) -> PartReport:
    """Both vertex distances of one part, held to ``tolerance``."""
    ab = vertex_distances(scad_mesh.vertices, b123d_mesh)
    ba = vertex_distances(b123d_mesh.vertices, scad_mesh)
    return PartReport(name, [
        Figure("vertex openscad->build123d", float(ab.max(initial=0.0)), tolerance),
        Figure("vertex build123d->openscad", float(ba.max(initial=0.0)), tolerance),
    ], (len(scad_mesh.vertices), len(b123d_mesh.vertices)))


def compare_whole(scad_mesh: trimesh.Trimesh, b123d_mesh: trimesh.Trimesh, allowed: Budget) -> PartReport:
    """The whole posed model: bounding box, vertex distances, volume, symmetric difference.

    Distances are held to ``allowed.tolerance``, the volume difference and
    the symmetric difference to ``allowed.gap_volume``.
    """
    tolerance = allowed.tolerance
    import manifold3d

    report = compare_meshes("whole", scad_mesh, b123d_mesh, tolerance)
    report.figures.insert(0, Figure("bounding box corner",
                                    float(np.abs(scad_mesh.bounds - b123d_mesh.bounds).max()), tolerance))
    report.figures.append(Figure("volume difference mm3", abs(scad_mesh.volume - b123d_mesh.volume),
                                 allowed.gap_volume))

    def solid(m: trimesh.Trimesh):
        return manifold3d.Manifold(manifold3d.Mesh(np.asarray(m.vertices, np.float32),
                                                    np.asarray(m.faces, np.uint32)))

    a, b = solid(scad_mesh), solid(b123d_mesh)
    if a.status() != manifold3d.Error.NoError or b.status() != manifold3d.Error.NoError:
        sym = math.nan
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
                 whole: bool = True, parts: list[str] | None = None) -> Report:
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
        whole: also compare the whole posed model (one full OpenSCAD render).
        parts: only these parts; default every part.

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

        with ThreadPoolExecutor(max_workers=WORKERS) as pool:
            whole_future = pool.submit(render, "all") if whole else None
            futures = {n: pool.submit(render, n) for n in names}
            reports = []
            for n in names:
                tol = budget(solids[n]).tolerance
                reports.append(compare_meshes(n, futures[n].result(), tessellate(solids[n]), tol))
            whole_report = None
            if whole_future is not None:
                fused = union(list(solids.values()))
                whole_report = compare_whole(whole_future.result(), tessellate(fused), budget(fused))
    return Report(model, label, reports, whole_report)
