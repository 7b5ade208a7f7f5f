"""FreeCAD, parametric: the model posed inside FreeCAD by its own expressions.

``armature freecad MODEL`` writes ``<model>.FCStd``, the tree once more in
FreeCAD 0.20's own terms, made by ``freecadcmd`` running
:mod:`armature.freecad.build` on a plan this module computes:

- a spreadsheet ``Pose``, a FreeCAD configuration table: row 1 the header
  (``A1`` = ``pose``, then one column per parameter, headed with its name),
  row 2 the chosen pose (cells aliased by parameter name: every expression
  reads them), then one row per pose of ``poses/<model>.json`` in the file's
  order; the outermost ``App::Part``, labelled with the model's name, has the
  enumeration ``Pose`` that picks the row;
- a spreadsheet ``Joints``: each parameter's minimum, maximum, step, default,
  description and Customizer tab;
- one ``App::Part`` per node, labelled with the node's name, nested as the
  tree, its placement the node's ``M_local`` with the joint angles bound by
  expressions to the row-2 aliases. One FreeCAD placement is a translation
  then a rotation (``T * R``) whose angle alone may be bound, so a chain of
  factors is cut into frames (:func:`frames_of`): a frame takes fixed
  factors (multiplied into one placement) or a translation then one joint;
  the frames before the last are ``App::Part`` s labelled
  ``<node>__<joint>`` around the node's own;
- each symbol once, under a group ``Symbols``: FreeCAD's own OpenSCAD
  importer (``importCSG``) on OpenSCAD's CSG of the symbol's shape module
  (native ``Part::Cylinder``, ``Part::Box``, ``Part::Fuse`` ... features), or,
  where the CSG holds a non-uniform ``scale()`` (the humanoid's ellipsoids,
  which importCSG can only freeze into a non-parametric shape), the kit's
  exact build123d solid as a ``Part::Feature``; a node shows its symbol
  through an ``App::Link``.

A scene (the traffic, the crowd) changes its layout with ``count``: one
document holds one count (``<model>-count<N>.FCStd``), listing the poses of
that count; ``spacing`` is bound to the sheet like a joint. The crowd's arm
swing, a function of ``phase`` and the figure's column, is an expression of
its own (:func:`_crowd_driver`).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np

from armature import atomic, models, paths
from armature.errors import Refused
from armature.freecad.plan import document_name, layouts, plan
from armature.hierarchy import poses
from armature.hierarchy.tree import Node

FREECAD = "freecadcmd"
"""FreeCAD's command-line program (Debian's ``freecad`` package)."""

OPENSCAD_MOD = ("/usr/share/freecad/Mod/OpenSCAD", "/usr/lib/freecad/Mod/OpenSCAD")
"""Where Debian's FreeCAD keeps its OpenSCAD importer (``importCSG``)."""

TIMEOUT = float(os.environ.get("ARMATURE_FREECAD_TIMEOUT", "1800"))
"""Seconds a freecadcmd run may take (the stadium's document takes minutes)."""


class FreeCADError(Refused, OSError):
    """freecadcmd is missing, or its run failed (the message is one line; a refusal: exit 2)."""


def freecadcmd() -> str:
    """The path of ``freecadcmd``.

    Raises:
        FreeCADError: it is not installed (one line: what to install).
    """
    path = os.environ.get("ARMATURE_FREECADCMD") or shutil.which(FREECAD)
    if not path or not Path(path).exists():
        raise FreeCADError("freecadcmd is missing: install FreeCAD 0.20 (`make setup`, Debian's freecad package)")
    return path


# --- symbols ------------------------------------------------------------------------------------------------


def _csg_scales(text: str) -> bool:
    """True when a CSG text has a multmatrix that is not a rotation (a scale):
    importCSG makes such a shape a non-parametric copy."""
    from armature.scad import csg

    for lineno, line in enumerate(text.splitlines(), start=1):
        line = line.strip()
        if line.startswith("multmatrix("):
            m = csg.multmatrix(line[len("multmatrix(") : line.rindex(")")], lineno)
            r = m[:3, :3]
            if not np.allclose(r @ r.T, np.eye(3), atol=1e-5):
                return True
    return False


def symbol_files(model: str, work: Path, root: Node) -> dict[str, dict]:
    """Each drawn symbol's source for FreeCAD, cached in the kit's cache
    (``<cache>/fcstd/``, keyed as the symbol meshes are: :mod:`armature.exports.symbols`): OpenSCAD's
    CSG of its shape module (``use <<model>.scad>`` then ``_<symbol>_shape();``),
    or where that CSG scales (an ellipsoid), the build123d solid as BREP.

    Returns:
        symbol -> ``{"kind": "csg"|"brep", "path": str, "why": str}``.

    Raises:
        OpenSCADError: OpenSCAD failed.
    """
    from armature.exports import symbols
    from armature.scad import engines, openscad

    out: dict[str, dict] = {}
    drawn = {n.symbol: n for n in root.walk() if n.drawn}
    cache = engines.cache_dir() / "fcstd"
    cache.mkdir(parents=True, exist_ok=True)
    for symbol, node in sorted(drawn.items()):
        csg_path = cache / f"{symbols.openscad_key(model, symbol)}.csg"
        if not csg_path.is_file():
            module = symbols.shape_module(model, symbol)
            scad = work / f"{symbol}.scad"
            scad.write_text(f"use <{models.scad(model).resolve()}>\n{module}();\n", encoding="utf-8")
            openscad.run(scad, csg_path)  # atomic: a cached CSG is whole
        if _csg_scales(csg_path.read_text(encoding="utf-8")):
            brep = cache / f"{symbols.build123d_key(model, symbol)}.brep"
            if not brep.is_file():
                from OCP.BRepTools import BRepTools

                with atomic.target(brep) as tmp:
                    BRepTools.Write_s(node.solid.wrapped, str(tmp))
            out[symbol] = {"kind": "brep", "path": str(brep), "why": BREP_WHY}
        else:
            out[symbol] = {"kind": "csg", "path": str(csg_path), "why": CSG_WHY}
    return out


CSG_WHY = "importCSG of OpenSCAD's CSG of the shape module: native FreeCAD features"
BREP_WHY = (
    "its CSG scales a sphere (an ellipsoid), which importCSG freezes into a non-parametric B-spline "
    "shape: the kit's exact build123d solid (OpenSCAD's own facets) stands in, as a Part::Feature"
)


# --- running FreeCAD ----------------------------------------------------------------------------------------


def freecad_env(home: Path) -> dict[str, str]:
    """The environment of a freecadcmd run: its preferences below ``home``."""
    home.mkdir(parents=True, exist_ok=True)
    return {
        **os.environ,
        "HOME": str(home),
        "XDG_CONFIG_HOME": str(home / ".config"),
        "XDG_DATA_HOME": str(home / ".local"),
        "XDG_CACHE_HOME": str(home / ".cache"),
    }


ERROR_WORDS = ("Traceback", "Error", "Exception", "failed", "Failed")


def error_lines(log: str) -> list[str]:
    """The lines of a freecadcmd log that say something went wrong."""
    return [line for line in log.splitlines() if any(w in line for w in ERROR_WORDS)]


def run_freecad(script: str, job: dict, work: Path, timeout: float | None = None) -> tuple[dict, str]:
    """Run ``freecadcmd`` on one of this package's FreeCAD scripts with a job.

    Args:
        script: the module's file name in this package (``build.py``).
        job: the JSON job it reads (``ARMATURE_FCSTD_JOB``).
        work: a folder for the job, the result and FreeCAD's preferences.

    Returns:
        (the result JSON it wrote, its log).

    Raises:
        FreeCADError: missing, failed, timed out, or wrote no result.
    """
    exe = freecadcmd()
    work.mkdir(parents=True, exist_ok=True)
    job_file, result_file = work / "job.json", work / "result.json"
    job_file.write_text(json.dumps({**job, "openscad_mod": [p for p in OPENSCAD_MOD if Path(p).is_dir()]}))
    env = {**freecad_env(work / "home"), "ARMATURE_FCSTD_JOB": str(job_file), "ARMATURE_FCSTD_RESULT": str(result_file)}
    try:
        proc = subprocess.run(
            [exe, str(Path(__file__).with_name(script))],
            env=env,
            cwd=work,
            capture_output=True,
            text=True,
            errors="replace",
            stdin=subprocess.DEVNULL,
            check=False,
            timeout=timeout if timeout is not None else TIMEOUT,
        )
    except subprocess.TimeoutExpired:
        raise FreeCADError(f"freecadcmd {script} ran longer than {timeout or TIMEOUT:g} s and was stopped") from None
    log = proc.stdout + proc.stderr
    if proc.returncode != 0 or not result_file.exists():
        last = (error_lines(log) or log.strip().splitlines()[-1:] or [f"exit {proc.returncode}"])[-1]
        raise FreeCADError(f"freecadcmd {script} failed (exit {proc.returncode}): {last.strip()}")
    return json.loads(result_file.read_text()), log


def write(
    model: str,
    out: Path | str | None = None,
    poses_file: Path | str | None = None,
    counts: list[int] | None = None,
    edit: Callable[[dict], None] | None = None,
) -> list[Path]:
    """Write ``model``'s FCStd document(s) into ``out`` (default ``exports/``), atomically.

    Args:
        model: the model.
        out: the folder.
        poses_file: the poses; default ``poses/<model>.json``.
        counts: for a scene, only the documents of these counts.
        edit: called with each job (the plan as data, :meth:`Plan.as_dict`)
            before FreeCAD builds it: the tests' fault injection.

    Returns:
        The documents written: ``<model>.FCStd``, or a scene's
        ``<model>-count<N>.FCStd`` per count of its poses.

    Raises:
        FreeCADError: freecadcmd is missing or failed (nothing is replaced).
        PoseError: a pose is refused.
        OpenSCADError: OpenSCAD failed on a symbol.
    """
    return write_many([(model, counts)], out, poses_file, edit)[model]


def write_many(
    requests: list[tuple[str, list[int] | None]],
    out: Path | str | None = None,
    poses_file: Path | str | None = None,
    edit: Callable[[dict], None] | None = None,
) -> dict[str, list[Path]]:
    """:func:`write` for several models, every document built by ONE freecadcmd run.

    Args:
        requests: (model, counts or ``None``) each.

    Returns:
        model -> the documents written.
    """
    freecadcmd()  # missing: one line before any work
    folder = Path(out) if out is not None else paths.EXPORTS_DIR
    with tempfile.TemporaryDirectory(prefix="armature-fcstd-") as tmp:
        work = Path(tmp)
        jobs: list[dict] = []
        targets: dict[str, list[Path]] = {}
        for model, counts in requests:
            chosen = {c: n for c, n in layouts(model, poses_file).items() if counts is None or c in counts}
            files: dict[str, dict] | None = None
            targets[model] = []
            for count, names in chosen.items():
                target = folder / document_name(model, count)
                if files is None:  # a symbol is the same in every layout: made once
                    first = poses.resolve(model, names[0], poses_file)
                    files = symbol_files(model, work, models.get(model).build(first))
                job = plan(model, names, poses_file, files).as_dict()
                job["document"] = target.stem.replace("-", "_")
                if edit is not None:
                    edit(job)
                job["out"] = str(work / target.name)  # FreeCAD names the document after the file it saves
                jobs.append(job)
                targets[model].append(target)
        built, _ = run_freecad("build.py", {"documents": jobs}, work / "freecad")
        for job in jobs:
            made = built[job["out"]]
            add_view(Path(job["out"]), {made["symbols"][s["name"]]: s["color"] for s in job["symbols"]}, made["shown"])
        for made in targets.values():
            for target in made:
                with atomic.target(target) as doc_tmp:
                    shutil.copyfile(work / target.name, doc_tmp)
    return targets


def packed_colour(rgba: tuple[float, float, float, float] | list[float]) -> int:
    """FreeCAD's packed colour (``App::PropertyColor``): red, green, blue and
    transparency bytes, red first (0 transparency is opaque)."""
    r, g, b, a = (max(0, min(255, round(c * 255))) for c in rgba)
    return (r << 24) | (g << 16) | (b << 8) | (255 - a)


CAMERA = (
    "OrthographicCamera {\n  viewportMapping ADJUST_CAMERA\n  position 0 0 1\n  orientation 0 0 1  0\n"
    "  aspectRatio 1\n  focalDistance 5\n  height 4.1421356\n\n}\n"
)
"""The camera FreeCAD 0.20's GUI writes for a new document (its reader wants one)."""


def add_view(document: Path, colours: Mapping[str, tuple[float, float, float, float]], shown: list[str]) -> None:
    """Give a document the view data freecadcmd cannot write (it has no GUI):
    a ``GuiDocument.xml`` in the zip with each symbol's colour (its
    ``ShapeColor``; a link shows its object's) from the kit's colour table,
    the symbols hidden (their links show them where the nodes put them) and
    the parts and links shown (without it the GUI opened the nodes' parts hidden).

    Args:
        document: the FCStd, rewritten in place (before it is put in place).
        colours: symbol object Name -> (red, green, blue, alpha), 0..1.
        shown: the Names of the parts and links.
    """
    import zipfile
    from xml.sax.saxutils import quoteattr

    def visible(on: bool) -> str:
        return (
            f'                <Property name="Visibility" type="App::PropertyBool" status="1">\n'
            f'                    <Bool value="{"true" if on else "false"}"/>\n'
            f"                </Property>\n"
        )

    providers = "".join(
        f'        <ViewProvider name={quoteattr(name)} expanded="0">\n'
        f'            <Properties Count="2" TransientCount="0">\n'
        f'                <Property name="ShapeColor" type="App::PropertyColor" status="1">\n'
        f'                    <PropertyColor value="{packed_colour(rgba)}"/>\n'
        f"                </Property>\n{visible(False)}"
        f"            </Properties>\n"
        f"        </ViewProvider>\n"
        for name, rgba in colours.items()
    )
    providers += "".join(
        f'        <ViewProvider name={quoteattr(name)} expanded="0">\n'
        f'            <Properties Count="1" TransientCount="0">\n{visible(True)}'
        f"            </Properties>\n"
        f"        </ViewProvider>\n"
        for name in shown
    )
    xml = (
        "<?xml version='1.0' encoding='utf-8'?>\n<Document SchemaVersion=\"1\" HasExpansion=\"1\">\n    <Expand />\n"
        f'    <ViewProviderData Count="{len(colours) + len(shown)}">\n{providers}    </ViewProviderData>\n'
        f"    <Camera settings={quoteattr(CAMERA)}/>\n</Document>\n"
    )
    with zipfile.ZipFile(document, "a", compression=zipfile.ZIP_DEFLATED) as z:
        if "GuiDocument.xml" not in z.namelist():
            z.writestr("GuiDocument.xml", xml)


def probe(documents: list[dict], timeout: float | None = None) -> tuple[dict, str]:
    """Open FCStd documents in ONE freecadcmd run and read back what FreeCAD
    computes (:mod:`armature.freecad.probe`): objects, the ``Pose`` list, and
    per pose every part's global placement.

    Args:
        documents: ``[{"path": ..., "model": ..., "poses": [...] | None,
            "breps": folder | None, "set": {cell: content} | None}, ...]``.

    Returns:
        (path -> what FreeCAD reported, the run's log).

    Raises:
        FreeCADError: missing or failed.
    """
    for doc in documents:
        if doc.get("breps"):
            Path(doc["breps"]).mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="armature-fcstd-") as tmp:
        result, log = run_freecad("probe.py", {"documents": documents}, Path(tmp), timeout)
    for doc in result.values():
        for pose in doc["poses"].values():
            for kind in ("world", "links"):
                pose[kind] = {k: np.asarray(v, dtype=float) for k, v in pose[kind].items()}
    return result, log


def placement_errors(
    model: str,
    reported: dict,
    poses_file: Path | str | None = None,
    table: Mapping[str, Mapping[str, float]] | None = None,
) -> list[str]:
    """Where FreeCAD's global placements differ from the tree's world matrices.

    Args:
        model: the model.
        reported: one document of :func:`probe` (every pose recomputed).
        poses_file: the poses' file; default ``poses/<model>.json``.
        table: pose name -> its values, instead of the file's (a sheet edited in FreeCAD).

    Returns:
        One line per part and pose off by more than :data:`PLACEMENT_MM`
        (translation mm, or rotation entries), naming both; empty when all agree.
    """
    from armature.hierarchy.tree import world_matrices_recursive

    out = []
    for pose_name, seen in reported["poses"].items():
        pose = table[pose_name] if table is not None else poses.resolve(model, pose_name, poses_file)
        worlds = world_matrices_recursive(models.get(model).build(pose))
        for name, m in worlds.items():
            got = seen["world"].get(name)
            if got is None:
                out.append(f"{model} {pose_name}: no App::Part labelled {name}")
                continue
            off = float(np.abs(got - m).max())
            if off > PLACEMENT_MM:
                out.append(
                    f"{model} {pose_name}: part {name} is off by {off:.3g} (FreeCAD's global placement "
                    f"against the tree's world matrix)"
                )
    return out


PLACEMENT_MM = 1e-6
"""How far (mm, and in each rotation entry) FreeCAD's global placement of a
part may lie from the tree's world matrix."""
