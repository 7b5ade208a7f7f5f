"""Export a posed model from both implementations, as STL, 3MF and STEP.

For a model and a pose, ``<model>-<pose>-<implementation>.<ext>``:

Every mesh is made of the model's symbols, as the lecture draws a scene: each
symbol meshed once (cached, :mod:`armature.exports.symbols`), each node's mesh that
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
  OCCT at the exports' own deflection (:data:`EXPORT_DEFLECTION`), placed by
  the Python tree's world matrix, unioned (OCCT's fuse of the solids to
  within the deflection and :data:`EXPORT_SEAM`, tests/test_export.py).
- ``-build123d.3mf``: one named, coloured object per part (the part names of
  the .scad file).
- ``-build123d.step``: the exact solids as an assembly nested as the tree
  (:mod:`armature.formats.step`); only with ``formats`` naming ``step``.
- ``<model>-<pose>.glb``: the tree as a still binary glTF (:mod:`armature.formats.gltf`,
  as ``armature gltf`` writes it); only with ``formats`` naming ``glb``.

``formats`` picks the extensions (default STL and 3MF); OpenSCAD writes no
STEP. The pose is checked before anything runs, and every file is written to
a temporary beside it and renamed into place, so a refused pose or a failed
run leaves ``exports/`` as it was. Every mesh file is in canonical form
(:mod:`armature.meshes.canonical`): the same pose gives the same bytes.

The meshes are made on plain arrays by :mod:`armature.meshes.posed`: a scene of
instances apart is unioned once per instance pose and its STL streamed
instance by instance (the stadium's 1000 figures in 10 s and 90 MB); a 3MF
of more than :data:`MESH_PARTS` parts holds each symbol once and its parts
as components (:mod:`armature.formats.threemf`). With every symbol mesh cached, an
export imports neither build123d nor trimesh.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from armature import atomic, models, paths
from armature.errors import InvalidValue
from armature.hierarchy import poses
from armature.meshes import canonical

if TYPE_CHECKING:
    import numpy as np

    from armature.hierarchy.tree import Node
    from armature.meshes.posed import Mesh

IMPLEMENTATIONS = ("openscad", "build123d")
FORMATS = ("stl", "3mf", "step", "glb")
"""Every format the kit exports."""
EXPORT_DEFLECTION = (0.1, 0.25)
"""(linear mm, angular radians) of OCCT's mesh of build123d's exports by
default: the exports' own tessellation, coarser than the comparison's
(:data:`armature.meshes.faceting.TESSELLATION_TOLERANCE`, 0.02 mm and 0.1 rad, which
the comparison keeps). Every facet is within 0.1 mm of the exact surface; a
humanoid is 20,744 triangles, 1.56 times OpenSCAD's 13,324 (0.02 mm: 69,342),
a robot arm 0.82 times, a car 0.99 times: within twice OpenSCAD's
(tests/test_export.py), so the stadium's build123d STL is 1.04 GB, not 3.47.
Where two parts cut each other at a grazing angle the union's seam moves
further than the facets: the build123d STL was measured up to 0.126 mm from
OCCT's fused solid (the humanoid's shoulders, standing), against 0.05 mm
elsewhere (:data:`EXPORT_SEAM`)."""

EXPORT_SEAM = 0.05
"""How much further than the deflection (mm) the union's seams may stray from
OCCT's fused solid at :data:`EXPORT_DEFLECTION`: measured 0.126 - 0.1 + the
fused solid's own 0.02 mesh, over every shipped pose; tests/test_export.py
holds the exported STL to the sum."""

COARSE_ANGULAR = 0.25
"""The angular deflection (radians) of the exports' own tessellation, which a
``--deflection`` at least :data:`EXPORT_DEFLECTION`'s takes with it (a finer
one takes the comparison's 0.1)."""


def deflection(linear: float | None) -> tuple[float, float]:
    """(linear mm, angular radians) for ``--deflection linear``: the default
    (:data:`EXPORT_DEFLECTION`) for ``None``; one at least as coarse takes
    :data:`COARSE_ANGULAR` with it, a finer one the comparison's angle (so
    ``--deflection 0.02`` is the comparison's own mesh)."""
    from armature.meshes.faceting import ANGULAR_TOLERANCE

    if linear is None:
        return EXPORT_DEFLECTION
    return linear, COARSE_ANGULAR if linear >= EXPORT_DEFLECTION[0] else ANGULAR_TOLERANCE


DEFAULT_FORMATS = ("stl", "3mf")
"""What ``armature export`` and ``make export`` write unless told otherwise."""
MAKES = {"openscad": ("stl", "3mf"), "build123d": ("stl", "3mf", "step", "glb")}
"""The formats each implementation writes (the glTF is the kit's tree with
build123d's meshes, :mod:`armature.formats.gltf`)."""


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
            raise InvalidValue(f"--format {text!r}: unknown format {f!r} (formats: {', '.join(FORMATS)})")
    return tuple(f for f in FORMATS if f in asked)


def export_paths(
    model: str,
    pose: str,
    out_dir: Path | str | None = None,
    formats: tuple[str, ...] = DEFAULT_FORMATS,
    implementations: tuple[str, ...] = IMPLEMENTATIONS,
) -> list[Path]:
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
        raise InvalidValue("a pose file given with POSES=/--poses needs a model (MODEL=/argument) too")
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


def export_openscad(
    job: Plan, out_dir: Path, root: Node | None = None, formats: tuple[str, ...] = DEFAULT_FORMATS
) -> list[Path]:
    """OpenSCAD's STL of the whole posed model and 3MF of its parts, made of its symbols.

    Each node's mesh is OpenSCAD's own mesh of the node's symbol (its shape
    module rendered alone at the origin, once, cached:
    :func:`armature.exports.symbols.openscad_symbol`) placed by OpenSCAD's own world
    matrix of the node (its CSG tree, one evaluation): the STL is their
    union (manifold3d; a scene's by instance pose, :mod:`armature.meshes.posed`),
    the 3MF one object per node, named and coloured as the node of the
    Python tree of the same name (the comparison holds the names equal).
    tests/test_symbols.py holds the union equal to OpenSCAD's render of the
    whole model, for every model. ``root`` is the posed tree (built here
    when not given; no solid is built).
    """
    from armature.exports import symbols
    from armature.scad import csg

    root = root if root is not None else models.get(job.model).build(job.pose)
    world = {name: f.matrix for name, f in csg.node_frames(job.model, job.pose).items()}
    meshes = symbols.openscad_meshes(job.model, (n.symbol for n in root.walk() if n.drawn))
    return _write_meshes(job, out_dir, "openscad", formats, root, world, meshes.__getitem__)


MESH_PARTS = 200
"""The most parts a 3MF holds as one mesh object each (placed in the world):
every model, a traffic scene of 30 cars (150 parts), 20 figures of a crowd.
A larger scene's 3MF holds each symbol's mesh once and each part as a
components object that places it (:func:`armature.formats.threemf.write_components`):
100 figures' 3MF of meshes took 7 s to write and squeeze (1.3 million
triangles of XML), the stadium's would be 13.7 million; as components they
are 11 meshes and 1000 (10,000) small objects."""

MAX_EXPORT_PARTS = 2000
"""The most parts an export unions whole. A scene of instances whose boxes
are apart is unioned instance pose by instance pose (:mod:`armature.meshes.posed`)
at any size; the stadium's 10,000 parts unioned whole passed 8.7 GB of
memory, unfinished, so a larger model or scene whose instances meet is
refused."""


def _write_meshes(
    job: Plan,
    out_dir: Path,
    implementation: str,
    formats: tuple[str, ...],
    root: Node,
    world: dict[str, np.ndarray],
    symbol_mesh: Callable[[str], Mesh],
) -> list[Path]:
    """Write the STL (the union of the placed symbol meshes, streamed) and
    the 3MF (one named, coloured object per part) of one implementation,
    each through a temporary, in canonical form.

    Args:
        world: node name -> (4, 4) float, this implementation's world matrices.
        symbol_mesh: symbol -> :class:`armature.meshes.posed.Mesh` in its own frame.
    """
    from armature import progress
    from armature.atomic import target as atomic_target
    from armature.formats import threemf
    from armature.hierarchy import layout
    from armature.meshes import posed

    mesh = posed.cleaned(symbol_mesh)
    drawn = [n for n in root.walk() if n.drawn]
    lay = layout.layout(root, world, lambda s: mesh(s).bounds)
    if len(lay.groups) == 1 and len(lay.groups[0]) > MAX_EXPORT_PARTS:
        count = job.pose.get("count")
        raise poses.PoseError(
            job.poses_file,
            f"that makes {len(drawn)} parts unioned whole (its instances meet); "
            f"an export unions at most {MAX_EXPORT_PARTS} whole",
            job.pose_name,
            "count" if count is not None else None,
            int(count) if count is not None else None,
        )
    label = f"{job.model} {job.pose_name} ({implementation})"
    written: list[Path] = []
    if "stl" in formats:
        stl = out_dir / export_name(job.model, job.pose_name, implementation, "stl")
        with atomic_target(stl) as tmp:
            unions = posed.group_unions(lay, mesh, progress.reporter(f"{label}: instance poses unioned"))
            posed.write_stl(tmp, lay, unions, progress.reporter(f"{label}: instances written to the STL"))
        written.append(stl)
    if "3mf" in formats:
        three_mf = out_dir / export_name(job.model, job.pose_name, implementation, "3mf")
        with atomic_target(three_mf) as tmp:
            if len(drawn) <= MESH_PARTS:
                threemf.write(
                    tmp,
                    ((n.name, n.color, posed.place(mesh(n.symbol), world[n.name])) for n in drawn),
                    [n.symbol for n in drawn],
                )
            else:
                threemf.write_components(
                    tmp,
                    {(n.symbol, n.color): mesh(n.symbol) for n in drawn},
                    [(n.name, (n.symbol, n.color), world[n.name]) for n in drawn],
                )
        canonical.rewrite(three_mf, meshes=False)  # meshes and STL are canonical as written (armature.meshes.posed)
        written.append(three_mf)
    return written


def export_build123d(
    job: Plan,
    out_dir: Path,
    root: Node | None = None,
    formats: tuple[str, ...] = DEFAULT_FORMATS,
    deflection: tuple[float, float] = EXPORT_DEFLECTION,
    checkpoint: Callable[[], None] = atomic.check,
) -> list[Path]:
    """build123d's STL (the whole posed model), 3MF (one named, coloured object
    per part) and STEP (the exact solids, nested as the tree).

    The meshes are made as OpenSCAD's are: each symbol's solid meshed once
    by OCCT at ``deflection`` (:data:`EXPORT_DEFLECTION`;
    :func:`armature.exports.symbols.build123d_symbol`, cached; every vertex on the
    exact surface), placed by the Python tree's world matrix of each node;
    the STL is their union (manifold3d, a scene's by instance pose: OCCT's
    fuse of the solids to within the deflection, tests/test_export.py), the
    3MF one object per part (the part names of the .scad file), written by
    lib3mf. The STEP holds the exact solids. With every symbol's mesh
    cached, no solid is built and build123d is not imported for STL and 3MF.

    ``checkpoint`` is called before each symbol and before the STEP: it
    raises to stop the work there (default :func:`armature.atomic.check`: a
    signal; :func:`export` adds OpenSCAD's side having failed).
    """
    from armature.exports import symbols
    from armature.hierarchy.tree import world_matrices_recursive

    root = root if root is not None else models.get(job.model).build(job.pose)
    world = world_matrices_recursive(root)
    written: list[Path] = []
    mesh_formats = tuple(f for f in formats if f in ("stl", "3mf"))
    if mesh_formats:
        written += _write_meshes(
            job,
            out_dir,
            "build123d",
            mesh_formats,
            root,
            world,
            lambda s: _after(checkpoint, symbols.build123d_mesh, job.model, s, root, deflection),
        )
    if "step" in formats:
        from armature.formats.step import write_step

        checkpoint()
        written.append(write_step(root, out_dir / export_name(job.model, job.pose_name, "build123d", "step")))
    if "glb" in formats:
        from armature.formats import gltf

        written.append(gltf.write_pose(job.model, job.pose, out_dir / export_name(job.model, job.pose_name, "", "glb")))
    return written


def _after(checkpoint: Callable[[], None], work: Callable, *args):
    checkpoint()
    return work(*args)


def export(
    job: Plan,
    out_dir: Path | str | None = None,
    implementations: tuple[str, ...] = IMPLEMENTATIONS,
    formats: tuple[str, ...] = DEFAULT_FORMATS,
    deflection: tuple[float, float] = EXPORT_DEFLECTION,
) -> list[Path]:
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
    root = models.get(job.model).build(job.pose)  # built once (frames only), before the threads start
    written: list[Path] = []
    scad_formats = tuple(f for f in formats if f in MAKES["openscad"])
    with atomic.batch(out) as work, ThreadPoolExecutor(max_workers=1) as pool:
        scad_future = (
            pool.submit(export_openscad, job, work, root, scad_formats)
            if "openscad" in implementations and scad_formats
            else None
        )

        def checkpoint() -> None:
            """Stop build123d's side at its next symbol once told to or once OpenSCAD's failed."""
            atomic.check()
            if scad_future is not None and scad_future.done():
                failure = scad_future.exception()
                if failure is not None:
                    raise failure

        try:
            if "build123d" in implementations:
                written += export_build123d(job, work, root, formats, deflection, checkpoint)
        finally:
            if scad_future is not None:
                written = scad_future.result() + written
    return [out / p.name for p in written]
