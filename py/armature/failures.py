"""What failed in a comparison, in words and numbers, for the terminal table.

A part's row in :meth:`armature.compare.Report.table` gives its worst
surface figure and its symmetric difference; a part that fails gets, under
its row, one line per failing figure with its value and its tolerance
(:func:`lines`): a placement's distance and where the vertex lies on each
side, a surface figure's distance and the kind of face whose tolerance held
its worst sample, with every face kind whose samples are out of tolerance
(:func:`failing_kinds`) and, for each, its largest distance and the
tolerances it was held to. A cone's radius off shows as the cone (and the
cap planes it spills over), a joint off as the millimetres it moves a vertex.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from armature.compare import Figure, PartReport

INDENT = "    "


def _mm(value: float) -> str:
    return "nan" if math.isnan(value) else f"{value:.5f}"


def _point(p) -> str:
    return "(" + ", ".join(f"{c:.2f}" for c in p) + ")"


def failing_kinds(part: PartReport, direction: str = "") -> list[tuple[str, float, float, float]]:
    """The face kinds whose samples are out of tolerance, either way (or one
    ``direction``: ``openscad->build123d`` or ``build123d->openscad``).

    Returns:
        (kind, largest distance mm, lowest tolerance mm, highest tolerance mm)
        per kind, both directions merged, the farthest first.
    """
    merged: dict[str, list[float]] = {}
    for row in part.kinds:
        if row.ok or (direction and row.direction != direction):
            continue
        m = merged.setdefault(row.kind, [0.0, math.inf, 0.0])
        m[0] = max(m[0], row.largest)
        m[1] = min(m[1], row.tolerance[0])
        m[2] = max(m[2], row.tolerance[1])
    return sorted(((k, *v) for k, v in merged.items()), key=lambda r: -r[1])


def _span(lo: float, hi: float) -> str:
    return f"{lo:.4f}" if abs(hi - lo) < 5e-5 else f"{lo:.4f}-{hi:.4f}"


def figure_line(f: Figure, part: PartReport | None = None) -> str:
    """One failing figure: its name, value and tolerance, and what it was held to."""
    head = f"{INDENT}{f.name:<30}{_mm(f.value):>11} > {_mm(f.tolerance):<9}"
    if f.name == "placement mm":
        if math.isnan(f.value):
            return f"{head}  {f.kind or 'no placement'}"
        where = f"  a vertex at {_point(f.where)} in build123d" if f.where is not None else ""
        other = f", {_point(f.other)} in OpenSCAD" if f.other is not None else ""
        return f"{head}{where}{other}"
    if f.name.startswith("surface"):
        text = f"{head}  worst sample on a {f.kind or '-'}"
        kinds = failing_kinds(part, f.name.split()[-1]) if part is not None else []
        if kinds:
            text += "; out of tolerance: " + ", ".join(f"{k} {d:.5f} > {_span(lo, hi)}" for k, d, lo, hi in kinds)
        return text
    return head.rstrip()


def lines(part: PartReport) -> list[str]:
    """The lines under a failing part's row: one per failing figure (none for a part that passes)."""
    return [figure_line(f, part) for f in part.figures if not f.ok]
