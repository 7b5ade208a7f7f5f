"""Export a posed model from both implementations, as STL, 3MF and STEP.

For a model and a pose, ``<model>-<pose>-<implementation>.<ext>``:

- ``-openscad.stl``: OpenSCAD's own export of the whole model (its CGAL
  union).
- ``-openscad.3mf``: one named, coloured object per part, each OpenSCAD's
  own mesh of that part rendered alone (``part = <name>``, the transform
  chain unchanged, as the comparison renders it), written by lib3mf with the
  names and colours of the build123d 3MF. OpenSCAD 2021.01's own 3MF is one
  object, "OpenSCAD Model": it cannot name parts.
- ``-build123d.stl``: the parts fused into one solid by build123d (OCCT),
  tessellated by OCCT at the kit's deflection.
- ``-build123d.3mf``: one named, coloured object per part (the part names of
  the .scad file).
- ``-build123d.step``: the exact solids as an assembly nested as the tree
  (:mod:`armature.step`); only with ``formats`` naming ``step``.

``formats`` picks the extensions (default STL and 3MF); OpenSCAD writes no
STEP. The pose is checked before anything runs, and every file is written to
a temporary beside it and renamed into place, so a refused pose or a failed
run leaves ``exports/`` as it was. Every mesh file is then rewritten in
canonical form (:mod:`armature.canonical`): the same pose gives the same
bytes.
"""

from __future__ import annotations

import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from armature import atomic, canonical, engines, models, openscad, paths, poses

if TYPE_CHECKING:  # armature.tree imports build123d; `armature plan` must stay quick
    from armature.tree import Node

OPENSCAD_WORKERS = 2
"""OpenSCAD runs at once during an export (the whole STL and the part renders)."""

IMPLEMENTATIONS = ("openscad", "build123d")
FORMATS = ("stl", "3mf", "step")
"""Every format the kit exports."""
DEFAULT_FORMATS = ("stl", "3mf")
"""What ``armature export`` and ``make export`` write unless told otherwise."""
MAKES = {"openscad": ("stl", "3mf"), "build123d": ("stl", "3mf", "step")}
"""The formats each implementation writes."""


def export_name(model: str, pose: str, implementation: str, ext: str) -> str:
    """The file name of one export: ``<model>-<pose>-<implementation>.<ext>``."""
    return f"{model}-{pose}-{implementation}.{ext}"


def parse_formats(text: str) -> tuple[str, ...]:
    """A comma list of formats (``"stl,3mf,step"``), checked, in the kit's order.

    Raises:
        ValueError: an empty list or an unknown format; the message names it.
    """
    asked = [f.strip().lower() for f in text.split(",")]
    for f in asked:
        if f not in FORMATS:
            raise ValueError(f"--format {text!r}: unknown format {f!r} (formats: {', '.join(FORMATS)})")
    return tuple(f for f in FORMATS if f in asked)


def export_paths(model: str, pose: str, out_dir: Path | str | None = None,
                 formats: tuple[str, ...] = DEFAULT_FORMATS,
                 implementations: tuple[str, ...] = IMPLEMENTATIONS) -> list[Path]:
    """The files :func:`export` writes for ``model`` in ``pose``."""
    out = Path(out_dir) if out_dir is not None else paths.EXPORTS_DIR
    return [out / export_name(model, pose, i, e) for i in implementations for e in formats if e in MAKES[i]]


@dataclass(frozen=True)
class Plan:
    """A checked export job: the model, the pose's name and its values."""

    model: str
    pose_name: str
    pose: poses.Pose
    poses_file: Path


def plan(pose_name: str, model: str | None = None, poses_file: Path | str | None = None) -> list[Plan]:
    """Check an export request before anything is written.

    Args:
        pose_name: the pose (parameter set) to export.
        model: one model; default every model whose pose file has the pose.
        poses_file: take the sets from this file instead of ``poses/<model>.json``
            (needs ``model``).

    Returns:
        One :class:`Plan` per model to export.

    Raises:
        PoseError: the pose is refused (unknown, or a bad value) in a model's
            file, or no model has it.
        KeyError: an unknown model.
        ValueError: ``poses_file`` without ``model``.
    """
    if poses_file is not None and model is None:
        raise ValueError("a pose file given with POSES=/--poses needs a model (MODEL=/argument) too")
    chosen = [model] if model is not None else list(models.names())
    for name in chosen:
        models.scad(name)  # KeyError for an unknown model
    jobs: list[Plan] = []
    for name in chosen:
        file = Path(poses_file) if poses_file is not None else paths.pose_file(name)
        if model is None and pose_name not in poses.read_sets(file):
            continue
        jobs.append(Plan(name, pose_name, poses.resolve(name, pose_name, file), file))
    if not jobs:
        offered = {m: poses.available(m) for m in chosen}
        listing = "; ".join(f"{m}: {', '.join(p)}" for m, p in offered.items())
        raise poses.PoseError(paths.POSES_DIR, f"no model has this pose ({listing})", pose_name)
    return jobs


def export_openscad(job: Plan, out_dir: Path, root: Node | None = None,
                    formats: tuple[str, ...] = DEFAULT_FORMATS) -> list[Path]:
    """OpenSCAD's STL of the whole posed model and 3MF of its parts.

    The STL is one run of the whole model (CGAL's union); the 3MF is one run
    per part (``part = <name>``), each part's mesh named and coloured as the
    node of the Python tree of the same name (the comparison holds the names
    equal). The runs share two workers. ``root`` is the posed tree (built
    here when not given).
    """
    from armature.atomic import target as atomic_target
    from armature.mesh import clean, read, write_3mf

    scad = models.scad(job.model)
    root = root if root is not None else models.get(job.model).build(job.pose)
    stl = out_dir / export_name(job.model, job.pose_name, "openscad", "stl")
    three_mf = out_dir / export_name(job.model, job.pose_name, "openscad", "3mf")
    parts = [(n.name, n.color) for n in root.walk() if n.shape is not None]
    written: list[Path] = []
    with tempfile.TemporaryDirectory(prefix="armature-parts-") as work, \
            ThreadPoolExecutor(max_workers=OPENSCAD_WORKERS) as pool:
        whole = pool.submit(openscad.run, scad, stl, job.pose) if "stl" in formats else None
        renders = {name: pool.submit(openscad.run, scad, Path(work) / f"{name}.stl", {**job.pose, "part": name})
                   for name, _ in parts} if "3mf" in formats else {}
        for fut in renders.values():
            fut.result()
        if renders:
            objects = [(name, color, clean(read(Path(work) / f"{name}.stl"))) for name, color in parts]
            with atomic_target(three_mf) as tmp:
                write_3mf(tmp, objects)
            written.append(three_mf)
        if whole is not None:
            whole.result()
            written.insert(0, stl)
    for t in written:
        canonical.rewrite(t)
    return written


def export_build123d(job: Plan, out_dir: Path, root: Node | None = None,
                     formats: tuple[str, ...] = DEFAULT_FORMATS) -> list[Path]:
    """build123d's STL (one fused solid), 3MF (one named, coloured object per
    part) and STEP (the exact solids, nested as the tree).

    The meshes come from OCCT's triangulation of the exact solids at the
    kit's absolute deflection (:func:`armature.mesh.tessellate`), cleaned of
    the zero-area facets OCCT leaves at a sphere's poles; the STL is written
    by trimesh, the 3MF by lib3mf (build123d's own ``export_stl`` and
    ``Mesher`` mesh with a deflection relative to the part's size, and the
    Mesher refuses some of the finer meshes).
    """
    from armature.atomic import target as atomic_target
    from armature.mesh import tessellate, write_3mf
    from armature.shapes import union
    from armature.step import write_step
    from armature.tree import posed_parts

    root = root if root is not None else models.get(job.model).build(job.pose)
    parts = posed_parts(root)
    colors = {n.name: n.color for n in root.walk()}
    stl, three_mf, step = (out_dir / export_name(job.model, job.pose_name, "build123d", e) for e in FORMATS)
    written: list[Path] = []
    if "stl" in formats:
        whole = tessellate(union(list(parts.values())))
        with atomic_target(stl) as tmp:
            whole.export(tmp, file_type="stl")
        canonical.rewrite(stl)
        written.append(stl)
    if "3mf" in formats:
        with atomic_target(three_mf) as tmp:
            write_3mf(tmp, [(name, colors[name], tessellate(shape)) for name, shape in parts.items()])
        canonical.rewrite(three_mf)
        written.append(three_mf)
    if "step" in formats:
        written.append(write_step(root, step))
    return written


def export(job: Plan, out_dir: Path | str | None = None,
           implementations: tuple[str, ...] = IMPLEMENTATIONS,
           formats: tuple[str, ...] = DEFAULT_FORMATS) -> list[Path]:
    """Write the files of one checked job; OpenSCAD runs while build123d works.

    All or nothing: the files are made in a work folder inside ``out_dir``
    and moved into place together when every one succeeded
    (:func:`armature.atomic.batch`).

    Args:
        job: the checked job (:func:`plan`).
        out_dir: the folder; default ``exports/``.
        implementations: ``"openscad"``, ``"build123d"`` or both.
        formats: some of :data:`FORMATS`; an implementation writes those it
            makes (:data:`MAKES`).

    Returns:
        The files written, as :func:`export_paths` names them.
    """
    out = Path(out_dir) if out_dir is not None else paths.EXPORTS_DIR
    root = models.get(job.model).build(job.pose)  # built once, before the threads start
    written: list[Path] = []
    scad_formats = tuple(f for f in formats if f in MAKES["openscad"])
    with atomic.batch(out) as work, ThreadPoolExecutor(max_workers=1) as pool:
        scad_future = pool.submit(export_openscad, job, work, root, scad_formats) \
            if "openscad" in implementations and scad_formats else None
        try:
            if "build123d" in implementations:
                written += export_build123d(job, work, root, formats)
        finally:
            if scad_future is not None:
                written = scad_future.result() + written
    return [out / p.name for p in written]
