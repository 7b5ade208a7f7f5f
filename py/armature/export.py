"""Export a posed model from both implementations, as STL and 3MF.

For a model and a pose, four files, ``<model>-<pose>-<implementation>.<ext>``:

- ``-openscad.stl`` and ``-openscad.3mf``: OpenSCAD's own export of the whole
  model (2021.01's 3MF holds one object, "OpenSCAD Model"; the wasm engine's
  3MF is its STL's mesh, written so).
- ``-build123d.stl``: the parts fused into one solid by build123d (OCCT),
  tessellated by OCCT at the kit's deflection.
- ``-build123d.3mf``: one named, coloured object per part (the part names of
  the .scad file).

The pose is checked before anything runs, and every file is written to a
temporary beside it and renamed into place, so a refused pose or a failed run
leaves ``exports/`` as it was. Every file is then rewritten in canonical form
(:mod:`armature.canonical`): the same pose gives the same bytes.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from armature import atomic, canonical, engines, models, openscad, paths, poses

IMPLEMENTATIONS = ("openscad", "build123d")
FORMATS = ("stl", "3mf")


def export_name(model: str, pose: str, implementation: str, ext: str) -> str:
    """The file name of one export: ``<model>-<pose>-<implementation>.<ext>``."""
    return f"{model}-{pose}-{implementation}.{ext}"


def export_paths(model: str, pose: str, out_dir: Path | str | None = None) -> list[Path]:
    """The four files :func:`export` writes for ``model`` in ``pose``."""
    out = Path(out_dir) if out_dir is not None else paths.EXPORTS_DIR
    return [out / export_name(model, pose, i, e) for i in IMPLEMENTATIONS for e in FORMATS]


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


def export_openscad(job: Plan, out_dir: Path) -> list[Path]:
    """OpenSCAD's STL and 3MF of the whole posed model.

    Two runs in parallel; on an engine that cannot write 3MF (the wasm one),
    one run, the STL, whose mesh is then written as the 3MF
    (:func:`armature.openscad.stl_to_3mf`).
    """
    scad = models.scad(job.model)
    targets = [out_dir / export_name(job.model, job.pose_name, "openscad", e) for e in FORMATS]
    if not engines.choose("mesh").engine.three_mf:
        stl, three_mf = targets
        openscad.run(scad, stl, job.pose)
        with atomic.target(three_mf) as tmp:
            openscad.stl_to_3mf(stl, tmp)
    else:
        with ThreadPoolExecutor(max_workers=len(targets)) as pool:
            for fut in [pool.submit(openscad.run, scad, t, job.pose) for t in targets]:
                fut.result()
    for t in targets:
        canonical.rewrite(t)
    return targets


def export_build123d(job: Plan, out_dir: Path) -> list[Path]:
    """build123d's STL (one fused solid) and 3MF (one named, coloured object per part).

    Both come from OCCT's triangulation of the exact solids at the kit's
    absolute deflection (:func:`armature.mesh.tessellate`), cleaned of the
    zero-area facets OCCT leaves at a sphere's poles; the STL is written by
    trimesh, the 3MF by lib3mf (build123d's own ``export_stl`` and ``Mesher``
    mesh with a deflection relative to the part's size, and the Mesher
    refuses some of the finer meshes).
    """
    from armature.atomic import target as atomic_target
    from armature.mesh import tessellate, write_3mf
    from armature.shapes import union
    from armature.tree import posed_parts

    root = models.get(job.model).build(job.pose)
    parts = posed_parts(root)
    colors = {n.name: n.color for n in root.walk()}
    stl, three_mf = (out_dir / export_name(job.model, job.pose_name, "build123d", e) for e in FORMATS)
    whole = tessellate(union(list(parts.values())))
    with atomic_target(stl) as tmp:
        whole.export(tmp, file_type="stl")
    with atomic_target(three_mf) as tmp:
        write_3mf(tmp, [(name, colors[name], tessellate(shape)) for name, shape in parts.items()])
    canonical.rewrite(stl)
    canonical.rewrite(three_mf)
    return [stl, three_mf]


def export(job: Plan, out_dir: Path | str | None = None,
           implementations: tuple[str, ...] = IMPLEMENTATIONS) -> list[Path]:
    """Write the files of one checked job; OpenSCAD runs while build123d works.

    All or nothing: the files are made in a work folder inside ``out_dir``
    and moved into place together when every one succeeded
    (:func:`armature.atomic.batch`).

    Returns:
        The files written.
    """
    out = Path(out_dir) if out_dir is not None else paths.EXPORTS_DIR
    written: list[Path] = []
    with atomic.batch(out) as work, ThreadPoolExecutor(max_workers=1) as pool:
        scad_future = pool.submit(export_openscad, job, work) if "openscad" in implementations else None
        try:
            if "build123d" in implementations:
                written += export_build123d(job, work)
        finally:
            if scad_future is not None:
                written = scad_future.result() + written
    return [out / p.name for p in written]
