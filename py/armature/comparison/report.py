"""A comparison report a person can read and CI can show: Markdown, JSON, pictures.

:func:`write` puts, in one folder,

- ``report.md``: per model and pose, the per-part table, the whole-model
  figures, pass or fail, a picture per part out of tolerance, and the engine
  and versions that made them (OpenSCAD, build123d, the kit);
- ``report.json``: the same as data (:meth:`armature.comparison.figures.Report.as_dict`
  per comparison, and per picture its file, the worst point, the offset and
  the turn; the versions);
- ``<model>-<pose>-<part>.png`` for every part out of tolerance, and for no
  other: :mod:`armature.comparison.mismatch` draws it.
"""

from __future__ import annotations

import json
import math
import os
import platform
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path

from armature import atomic
from armature.comparison.figures import Figure, PartReport, Report
from armature.comparison.mismatch import Where, caption, locate, picture, picture_name
from armature.errors import Refused
from armature.scad import openscad


def engine() -> dict[str, str]:
    """The programs and versions that made a comparison: name -> version.

    Raises:
        OpenSCADError: OpenSCAD is missing or too old.
    """
    scad = openscad.find()
    v = scad.version
    return {
        "OpenSCAD": f"{v[0]}.{v[1]:02d}" + "".join(f".{p}" for p in v[2:]) + f" ({scad.path})",
        "build123d": metadata.version("build123d"),
        "armature": metadata.version("armature"),
        "Python": platform.python_version(),
        "pictures": "OpenSCAD preview (OpenCSG) of the imported meshes",
    }


def _ratio(f: Figure) -> float:
    if math.isnan(f.value):
        return math.inf
    return f.value / f.tolerance if f.tolerance > 0 else (math.inf if f.value > 0 else 0.0)


def headline(part: PartReport) -> Figure:
    """The part's figure farthest out of (or nearest to) its tolerance: value / tolerance largest.

    Raises:
        ValueError: the part has no figures.
    """
    if not part.figures:
        raise ValueError(f"{part.name}: no figures")
    return max(part.figures, key=_ratio)


def _f(value: float) -> str:
    return "nan" if math.isnan(value) else f"{value:.5f}"


def markdown(
    reports: Sequence[Report], pictures: dict[tuple[str, str, str], tuple[str, Where]], versions: dict[str, str]
) -> str:
    """``report.md``: every comparison, its pictures, then the engine.

    Args:
        reports: the comparisons.
        pictures: (model, pose, part) -> (picture file name, :func:`locate`).
        versions: :func:`engine`.
    """
    out: list[str] = ["# Mesh comparison: OpenSCAD against build123d", ""]
    for r in reports:
        out += [f"## {r.model} {r.pose}: {'PASS' if r.ok else 'FAIL'}", ""]
        if not r.ok:
            out += [f"Out of tolerance: {', '.join(r.failed)}.", ""]
        out += [
            "| part | worst figure | value, mm | tolerance, mm | where, mm | result |",
            "|---|---|---:|---:|---|---|",
        ]
        for p in r.parts:
            d = headline(p)
            at = "(" + ", ".join(f"{c:.2f}" for c in d.where) + ")" if d.where is not None else ""
            out.append(
                f"| {p.name} | {d.name} | {_f(d.value)} | {_f(d.tolerance)} | {at} "
                f"| {'ok' if p.ok else '**MISMATCH**'} |"
            )
        out.append("")
        if r.whole is not None:
            out += [f"### {r.whole.name}", "", "| figure | value | tolerance | result |", "|---|---:|---:|---|"]
            out += [
                f"| {f.name} | {_f(f.value)} | {_f(f.tolerance)} | {'ok' if f.ok else '**MISMATCH**'} |"
                for f in r.whole.figures
            ]
            out.append("")
        for p in r.parts:
            if (r.model, r.pose, p.name) in pictures:
                name, where = pictures[(r.model, r.pose, p.name)]
                out += [f"![{r.model} {r.pose} {p.name}]({name})", "", caption(r, p.name, where), ""]
    out += ["## Engine", "", "| program | version |", "|---|---|"]
    out += [f"| {k} | {v} |" for k, v in versions.items()]
    return "\n".join(out) + "\n"


def summary_markdown(reports: Sequence[Report]) -> str:
    """One Markdown table row per comparison: the worst part and the whole (CI's job summary)."""
    rows = [
        "### Mesh comparisons: OpenSCAD against build123d",
        "",
        "| model | pose | parts | worst part | its figure | value | tolerance "
        "| whole: worst figure | value | tolerance | result |",
        "|---|---|---:|---|---|---:|---:|---|---:|---:|---|",
    ]
    for r in reports:
        whole = headline(r.whole) if r.whole is not None else None
        if r.parts:
            worst_part = max(r.parts, key=lambda p: _ratio(headline(p)))
            d = headline(worst_part)
            part = f"{worst_part.name} | {d.name} | {_f(d.value)} | {_f(d.tolerance)}"
        else:  # the whole alone (an export read back)
            part = "- | - | - | -"
        rows.append(
            f"| {r.model} | {r.pose} | {len(r.parts)} | {part} | "
            + (f"{whole.name} | {_f(whole.value)} | {_f(whole.tolerance)}" if whole else "- | - | -")
            + f" | {'PASS' if r.ok else '**FAIL**: ' + ', '.join(r.failed)} |"
        )
    return "\n".join(rows) + "\n"


def _where_dict(name: str, where: Where, part: str) -> dict:
    """A picture in report.json: its file, its part, where and how the part is off."""
    return {
        "file": name,
        "part": part,
        "figure": where.figure.name,
        "point": where.point.tolist(),
        "other": where.other.tolist(),
        "offset": where.vector.tolist(),
        "turn_axis": where.axis.tolist() if where.turned else None,
        "turn_degrees": where.angle if where.turned else 0.0,
    }


def _clean(value):
    """NaN and infinities as None: report.json stays strict JSON."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return value


def check_folder(folder: Path | str) -> Path:
    """Make sure ``folder`` can take a report (made if missing), before any work.

    Raises:
        OSError: it is a file, or cannot be made or written; one line naming it.
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise Refused(f"report folder {folder}: is a file, not a folder; give another")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise Refused(f"report folder {folder}: cannot be made: {exc.strerror or exc}") from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise Refused(f"report folder {folder}: not writable; give another or make it writable")
    return folder


def write(reports: Report | Sequence[Report], folder: Path | str) -> list[Path]:
    """Write ``report.md``, ``report.json`` and a picture per part out of tolerance.

    All or nothing (:func:`armature.atomic.batch`): the files appear together
    or not at all. Pictures of the same model and pose left in ``folder`` by
    an earlier run, that this run did not make, are removed: the folder
    shows this run only.

    Args:
        reports: one comparison, or several (every pose of a model); those
            with a part out of tolerance made with ``keep_meshes=True``.
        folder: where; made if missing.

    Returns:
        The paths written: report.md, report.json, then the pictures.

    Raises:
        ValueError: a mismatching comparison without its meshes.
        OSError: ``folder`` cannot be written.
        OpenSCADError: a picture's render failed.
    """
    reports = [reports] if isinstance(reports, Report) else list(reports)
    for r in reports:
        missing = [p.name for p in r.parts if not p.ok and p.name not in r.meshes]
        if missing:
            raise ValueError(
                f"{r.model} {r.pose}: no meshes of {', '.join(missing)} on the report; compare with keep_meshes=True"
            )
    folder = check_folder(folder)
    versions = engine()
    pictures: dict[tuple[str, str, str], tuple[str, Where]] = {}
    with atomic.batch(folder) as work:
        for r in reports:
            for p in r.parts:
                if not p.ok:
                    name, where = picture_name(r, p.name), locate(r, p.name)
                    picture(r, p.name, work / name, where)
                    pictures[(r.model, r.pose, p.name)] = (name, where)
        (work / "report.md").write_text(markdown(reports, pictures, versions), encoding="utf-8")
        data = {
            "ok": all(r.ok for r in reports),
            "engine": versions,
            "comparisons": [
                dict(
                    r.as_dict(),
                    pictures=[
                        _where_dict(*pictures[(r.model, r.pose, p.name)], p.name)
                        for p in r.parts
                        if (r.model, r.pose, p.name) in pictures
                    ],
                )
                for r in reports
            ],
        }
        (work / "report.json").write_text(json.dumps(_clean(data), indent=2, allow_nan=False) + "\n", encoding="utf-8")
    made = {name for name, _ in pictures.values()}
    for r in reports:
        for stale in folder.glob(f"{r.model}-{r.pose}-*.png"):
            if stale.name not in made:
                stale.unlink(missing_ok=True)
    return [folder / "report.md", folder / "report.json", *(folder / n for n, _ in pictures.values())]
