"""What a comparison measures and reports: figures, parts, a pose.

A :class:`Figure` is one measured quantity held to its bound (a surface
distance, a symmetric difference, a placement); a :class:`PartReport` holds
one part's figures (or the whole model's), a :class:`Report` one model in one
pose. :mod:`armature.comparison.surfaces` and :mod:`armature.comparison.compare`
make them; :mod:`armature.comparison.report` writes them.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import trimesh

Point = tuple[float, float, float]
"""A point in the world, mm."""


def point(v: Iterable[float]) -> Point:
    """A (3,) float array or sequence as a :data:`Point` of plain floats."""
    x, y, z = (float(c) for c in v)
    return (x, y, z)


SURFACE_FIGURES = ("surface openscad->build123d", "surface build123d->openscad")
VOLUME_FIGURE = "symmetric difference mm3"
PLACEMENT_FIGURE = "placement mm"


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
    where: Point | None = None
    kind: str = ""
    other: Point | None = None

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
        return {
            "name": self.name,
            "value": self.value,
            "tolerance": self.tolerance,
            "ok": self.ok,
            "where": list(self.where) if self.where is not None else None,
            "kind": self.kind,
            "other": list(self.other) if self.other is not None else None,
        }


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
        return {
            "direction": self.direction,
            "kind": self.kind,
            "samples": self.samples,
            "largest": self.largest,
            "tolerance": list(self.tolerance),
            "ok": self.ok,
        }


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
    return sorted(((k, v[0], v[1], v[2]) for k, v in merged.items()), key=lambda r: -r[1])


def _span(lo: float, hi: float) -> str:
    return f"{lo:.4f}" if abs(hi - lo) < 5e-5 else f"{lo:.4f}-{hi:.4f}"


def figure_line(f: Figure, part: PartReport | None = None) -> str:
    """One failing figure's line: its name, value and tolerance, then for a placement where
    the vertex lies on each side, for a surface figure the face kind that held its worst
    sample and every face kind out of tolerance (:func:`failing_kinds`)."""
    head = f"{INDENT}{f.name:<30}{_mm(f.value):>11} > {_mm(f.tolerance):<9}"
    if f.name == PLACEMENT_FIGURE:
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


def failure_lines(part: PartReport) -> list[str]:
    """The lines under a failing part's row: one per failing figure (none for a part that passes)."""
    return [figure_line(f, part) for f in part.figures if not f.ok]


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
        return {
            "model": self.model,
            "pose": self.pose,
            "ok": self.ok,
            "failed": self.failed,
            "parts": [_part_dict(p) for p in self.parts],
            "whole": _part_dict(self.whole) if self.whole else None,
            "tolerance_per_face_kind": list(self.face_kinds()),
        }

    def face_kinds(self) -> list[dict]:
        """Over every part (not the whole): per face kind, the samples, the
        largest distance and the range of tolerances they were held to."""
        merged: dict[str, dict] = {}
        for p in self.parts:
            for r in p.kinds:
                m = merged.setdefault(
                    r.kind, {"kind": r.kind, "samples": 0, "largest": 0.0, "tolerance": [math.inf, 0.0], "ok": True}
                )
                m["samples"] += r.samples
                m["largest"] = max(m["largest"], r.largest)
                m["tolerance"] = [min(m["tolerance"][0], r.tolerance[0]), max(m["tolerance"][1], r.tolerance[1])]
                m["ok"] = m["ok"] and r.ok
        return sorted(merged.values(), key=lambda m: (m["tolerance"][1], m["kind"]))

    def table(self) -> str:
        """The report as text: one row per part (its worst surface distance
        and its symmetric difference), the whole model's figures, and the
        tolerance per face kind."""
        rows = [
            f"{self.model} {self.pose}: {'PASS' if self.ok else 'FAIL'}",
            f"{'part':<22}{'surface mm':>11}{'tolerance':>11}  {'held by':<27}{'sym diff mm3':>13}"
            f"{'bound':>10}  result",
        ]
        for p in self.parts:
            d, v = p.distance, p.figure(VOLUME_FIGURE)
            rows.append(
                f"{p.name:<22}{d.value:>11.5f}{d.tolerance:>11.5f}  {d.kind or '-':<27}{v.value:>13.3f}"
                f"{v.tolerance:>10.3f}  {'ok' if p.ok else 'MISMATCH: ' + ', '.join(p.failed_figures)}"
            )
            rows.extend(failure_lines(p))  # each failing figure: value > tolerance, and what held it
        if self.whole is not None:
            rows.append(f"{self.whole.name}:")
            for f in self.whole.figures:
                rows.append(
                    f"  {f.name:<30}{f.value:>11.5f}  <= {f.tolerance:<11.5f} {f.kind or '-':<27}"
                    f"{'ok' if f.ok else 'MISMATCH'}"
                )
            if not self.whole.ok and failing_kinds(self.whole):
                rows.append(
                    INDENT
                    + "out of tolerance: "
                    + ", ".join(f"{k} {d:.5f}" for k, d, _, _ in failing_kinds(self.whole))
                )
        rows.append("tolerance per face kind (parts):")
        for k in self.face_kinds():
            lo, hi = k["tolerance"]
            span = f"{lo:.4f}" if abs(hi - lo) < 5e-5 else f"{lo:.4f}-{hi:.4f}"
            rows.append(
                f"  {k['kind']:<28}{span:>15} mm  largest distance {k['largest']:.5f}  ({k['samples']} samples)"
            )
        return "\n".join(rows)


def _part_dict(p: PartReport) -> dict:
    return {
        "name": p.name,
        "ok": p.ok,
        "vertices": list(p.vertices),
        "samples": list(p.samples),
        "figures": [f.as_dict() for f in p.figures],
        "kinds": [k.as_dict() for k in p.kinds],
    }
