"""Export a posed model from both implementations, as STL, 3MF and STEP.

For a model and a pose, ``<model>-<pose>-<implementation>.<ext>``:

Every mesh is made of the model's symbols, as the lecture draws a scene: each
symbol meshed once (cached, :mod:`armature.symbols`), each node's mesh that
symbol placed by the node's world matrix, so a pose edit costs one CSG
evaluation and one mesh union:

- ``-openscad.stl``: the whole posed model: OpenSCAD's own mesh of each
  symbol (its shape module rendered alone) placed by OpenSCAD's own world
  matrix of each node (its CSG tree), unioned by manifold3d, the library
  OpenSCAD's Manifold backend is built on (tests/test_symbols.py holds it
  equal to OpenSCAD's render of the whole model, every model).
- ``-openscad.3mf``: one named, coloured object per part, each its placed
  OpenSCAD symbol mesh, written by lib3mf with the names and colours of the
  build123d 3MF. OpenSCAD 2021.01's own 3MF is one object, "OpenSCAD
  Model": it cannot name parts.
- ``-build123d.stl``: the same from build123d: each symbol's solid meshed by
  OCCT at the kit's deflection, placed by the Python tree's world matrix,
  unioned (OCCT's fuse of the solids to within the deflection,
  tests/test_whole.py).
- ``-build123d.3mf``: one named, coloured object per part (the part names of
  the .scad file).
- ``-build123d.step``: the exact solids as an assembly nested as the tree
  (:mod:`armature.step`); only with ``formats`` naming ``step``.
- ``<model>-<pose>.glb``: the tree as a still binary glTF (:mod:`armature.gltf`,
  as ``armature gltf`` writes it); only with ``formats`` naming ``glb``.

``formats`` picks the extensions (default STL and 3MF); OpenSCAD writes no
STEP. The pose is checked before anything runs, and every file is written to
a temporary beside it and renamed into place, so a refused pose or a failed
run leaves ``exports/`` as it was. Every mesh file is then rewritten in
canonical form (:mod:`armature.canonical`): the same pose gives the same
bytes.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from armature import atomic, canonical, models, paths, poses

if TYPE_CHECKING:  # armature.tree imports build123d; `armature plan` must stay quick
    import trimesh

    from armature.tree import Node

IMPLEMENTATIONS = ("openscad", "build123d")
FORMATS = ("stl", "3mf", "step", "glb")
"""Every format the kit exports."""
EXPORT_DEFLECTION = (0.02, 0.1)
"""(linear mm, angular radians) of OCCT's mesh of build123d's exports by
default: the comparison's (:data:`armature.mesh.TESSELLATION_TOLERANCE`,
:data:`armature.mesh.ANGULAR_TOLERANCE`; a humanoid is 47,526 triangles,
OpenSCAD's 10,158). ``armature export --deflection MM`` sets the linear one
(the angular then :data:`COARSE_ANGULAR`): at 0.1 mm a humanoid is 12,798
triangles, its facets within 0.1 mm of the exact surface, but its whole STL
was measured up to 0.375 mm from OCCT's fused solid somewhere, more than the
deflection explains and not yet traced: not held by a test, so not the
default."""

COARSE_ANGULAR = 0.3
"""The angular deflection (radians) that goes with a ``--deflection`` coarser
than the comparison's."""


def deflection(linear: float | None) -> tuple[float, float]:
    """(linear mm, angular radians) for ``--deflection linear``: the default
    (:data:`EXPORT_DEFLECTION`) for ``None``; a coarser one takes
    :data:`COARSE_ANGULAR` with it, a finer one the default's angle."""
    if linear is None:
        return EXPORT_DEFLECTION
    return linear, COARSE_ANGULAR if linear > EXPORT_DEFLECTION[0] else EXPORT_DEFLECTION[1]

DEFAULT_FORMATS = ("stl", "3mf")
"""What ``armature export`` and ``make export`` write unless told otherwise."""
MAKES = {"openscad": ("stl", "3mf"), "build123d": ("stl", "3mf", "step", "glb")}
"""The formats each implementation writes (the glTF is the kit's tree with
build123d's meshes, :mod:`armature.gltf`)."""


def export_name(model: str, pose: str, implementation: str, ext: str) -> str:
    """The file name of one export: ``<model>-<pose>-<implementation>.<ext>``,
    but ``<model>-<pose>.glb`` for the glTF (one tree, as ``armature gltf``
    names it)."""
    if ext == "glb":
        return f"{model}-{pose}.glb"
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
    """OpenSCAD's STL of the whole posed model and 3MF of its parts, made of its symbols.

    Each node's mesh is OpenSCAD's own mesh of the node's symbol (its shape
    module rendered alone at the origin, once, cached:
    :func:`armature.symbols.openscad_symbol`) placed by OpenSCAD's own world
    matrix of the node (its CSG tree, one evaluation): the STL is their
    union (manifold3d), the 3MF one object per node, named and coloured as
    the node of the Python tree of the same name (the comparison holds the
    names equal). tests/test_symbols.py holds the union equal to OpenSCAD's
    render of the whole model, for every model. ``root`` is the posed tree
    (built here when not given).
    """
    from armature import symbols

    root = root if root is not None else models.get(job.model).build(job.pose)
    colors = {n.name: n.color for n in root.walk()}
    return _write_meshes(job, out_dir, "openscad", formats, symbols.placed_openscad(job.model, job.pose), colors)


def _write_meshes(job: Plan, out_dir: Path, implementation: str, formats: tuple[str, ...],
                  placed: list[tuple[str, trimesh.Trimesh]], colors: dict[str, str | None]) -> list[Path]:
    """Write the STL (the union of the placed meshes) and the 3MF (one named,
    coloured object per part) of one implementation, each through a
    temporary, in canonical form."""
    from armature.atomic import target as atomic_target
    from armature.compare import union_meshes
    from armature.mesh import clean, write_3mf

    written: list[Path] = []
    if "stl" in formats:
        stl = out_dir / export_name(job.model, job.pose_name, implementation, "stl")
        with atomic_target(stl) as tmp:
            union_meshes([m for _, m in placed]).export(tmp, file_type="stl")
        written.append(stl)
    if "3mf" in formats:
        three_mf = out_dir / export_name(job.model, job.pose_name, implementation, "3mf")
        with atomic_target(three_mf) as tmp:
            write_3mf(tmp, [(name, colors.get(name), clean(mesh)) for name, mesh in placed])
        written.append(three_mf)
    for t in written:
        canonical.rewrite(t)
    return written


def export_build123d(job: Plan, out_dir: Path, root: Node | None = None,
                     formats: tuple[str, ...] = DEFAULT_FORMATS,
                     deflection: tuple[float, float] = EXPORT_DEFLECTION) -> list[Path]:
    """build123d's STL (the whole posed model), 3MF (one named, coloured object
    per part) and STEP (the exact solids, nested as the tree).

    The meshes are made as OpenSCAD's are: each symbol's solid meshed once
    by OCCT at ``deflection`` (:data:`EXPORT_DEFLECTION`;
    :func:`armature.symbols.build123d_symbol`, cached; every vertex on the
    exact surface), placed by the Python tree's world matrix of each node;
    the STL is their union (manifold3d: OCCT's fuse of the solids to within
    the deflection, tests/test_export.py), the 3MF one object per part (the
    part names of the .scad file), written by lib3mf. The STEP holds the
    exact solids.
    """
    from armature import symbols
    from armature.step import write_step
    from armature.tree import world_matrices_recursive

    root = root if root is not None else models.get(job.model).build(job.pose)
    colors = {n.name: n.color for n in root.walk()}
    world = world_matrices_recursive(root)
    written: list[Path] = []
    mesh_formats = tuple(f for f in formats if f in ("stl", "3mf"))
    if mesh_formats:
        nodes = [n for n in root.walk() if n.shape is not None]
        meshes = {s: symbols.build123d_symbol(job.model, s, root, deflection)
                  for s in sorted({n.symbol for n in nodes})}
        placed = [(n.name, symbols.place(meshes[n.symbol], world[n.name])) for n in nodes]
        written += _write_meshes(job, out_dir, "build123d", mesh_formats, placed, colors)
    if "step" in formats:
        written.append(write_step(root, out_dir / export_name(job.model, job.pose_name, "build123d", "step")))
    if "glb" in formats:
        from armature import gltf

        written.append(gltf.write_pose(job.model, job.pose, out_dir / export_name(job.model, job.pose_name, "", "glb")))
    return written


MAX_EXPORT_PARTS = 2000
"""The most parts an export takes on. The stadium's 10,000 (1000 figures)
as one union of placed meshes passed 8.7 GB of memory after 2 min 15 s of
CPU, unfinished, when I stopped it: a scene that large needs an export that
unions each instance pose once and streams the file, which is not built
yet. 2000 parts are 200 figures, or 13 times the largest traffic scene."""


def check_size(job: Plan, root: Node) -> None:
    """Refuse, before anything is written, an export of more than
    :data:`MAX_EXPORT_PARTS` parts.

    Raises:
        PoseError: naming the file, the pose and the scene's values.
    """
    parts = sum(1 for n in root.walk() if n.shape is not None)
    if parts > MAX_EXPORT_PARTS:
        count = job.pose.get("count")
        raise poses.PoseError(job.poses_file, f"that makes {parts} parts; an export takes at most {MAX_EXPORT_PARTS} "
                              "(a larger scene's export is not built yet: use a smaller count; `armature compare` "
                              "takes it whole)", job.pose_name, "count" if count is not None else None,
                              int(count) if count is not None else None)


def export(job: Plan, out_dir: Path | str | None = None,
           implementations: tuple[str, ...] = IMPLEMENTATIONS,
           formats: tuple[str, ...] = DEFAULT_FORMATS,
           deflection: tuple[float, float] = EXPORT_DEFLECTION) -> list[Path]:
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
        deflection: (linear mm, angular radians) of build123d's meshes
            (:data:`EXPORT_DEFLECTION`).

    Returns:
        The files written, as :func:`export_paths` names them.
    """
    out = Path(out_dir) if out_dir is not None else paths.EXPORTS_DIR
    root = models.get(job.model).build(job.pose)  # built once, before the threads start
    check_size(job, root)
    written: list[Path] = []
    scad_formats = tuple(f for f in formats if f in MAKES["openscad"])
    with atomic.batch(out) as work, ThreadPoolExecutor(max_workers=1) as pool:
        scad_future = pool.submit(export_openscad, job, work, root, scad_formats) \
            if "openscad" in implementations and scad_formats else None
        try:
            if "build123d" in implementations:
                written += export_build123d(job, work, root, formats, deflection)
        finally:
            if scad_future is not None:
                written = scad_future.result() + written
    return [out / p.name for p in written]
