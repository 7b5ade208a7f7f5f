"""What a simulated run measured, and how it is shown: the table, the CSV, the plot.

:func:`armature.robots.simulate.track` returns a :class:`Tracking`: each body's distance from the kit's tree
at every row (each frame at the run's frame rate, each keyframe's time, then the settling), one
:class:`KeyframeError` per keyframe and once settled, and on the floor (:mod:`armature.robots.floor`) a
:class:`~armature.robots.floor.FloorReading` per row. This module writes them:

- :func:`format_report`: the keyframe table the command prints (and, on the floor, the floor's table);
- :func:`write_csv`: ``time_s, pose, largest_mm, <body>_mm...`` per row, and on the floor
  ``travel_mm, driven_mm, heading_deg, tilt_deg, height_mm, wheel_slip_pct, foot_slip_mm`` (each the worst wheel's or
  foot's);
- :func:`plot`: the largest error and each body's over time (matplotlib), the keyframes marked.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from armature import atomic
from armature.robots.floor import FloorReading

SETTLED_MM = 2.0
"""mm: the tracking error a settled body must be within (the docs, the tests)."""


@dataclass(frozen=True)
class KeyframeError:
    """The tracking error at one keyframe (or once settled).

    Attributes:
        index: the keyframe, counted from 1 (``0``: once settled after the last).
        pose: its pose.
        time: seconds.
        errors: body name -> mm.
        floor: on the floor, what the floor's meter read then (``None``: the root held in place).
    """

    index: int
    pose: str
    time: float
    errors: dict[str, float]
    floor: FloorReading | None = None

    @property
    def largest(self) -> float:
        """The largest body's error, mm."""
        return max(self.errors.values())


@dataclass(frozen=True)
class Tracking:
    """What :func:`armature.robots.simulate.track` measured.

    Attributes:
        model: the model.
        animation: the animation's name (or the pose's, held still).
        times: (n,) float seconds of the rows.
        sources: per row, the keyframe's pose at that time, ``between``, or ``settling`` (the last pose held).
        bodies: the bodies, in the MJCF's order.
        errors: (n, bodies) float, mm.
        keyframes: one per keyframe, then the settled one.
        renders: the pictures written (and the video, last, when one was asked for).
        feedforward: whether the servos were told the velocity and the torque (:mod:`armature.robots.feedforward`).
        floor: per row, the floor's reading (empty: the root held in place).
    """

    model: str
    animation: str
    times: np.ndarray
    sources: list[str]
    bodies: list[str]
    errors: np.ndarray
    keyframes: list[KeyframeError]
    renders: list[Path]
    feedforward: bool = True
    floor: list[FloorReading] = field(default_factory=list)

    @property
    def settled(self) -> KeyframeError:
        """The error once the last pose has been held."""
        return self.keyframes[-1]


def _worst(values: dict[str, float]) -> float:
    """The value of largest size (0 for none), its sign kept."""
    return max(values.values(), key=abs, default=0.0)


def _floor_values(reading: FloorReading) -> list[float]:
    return [
        reading.travel,
        reading.driven,
        reading.heading,
        reading.tilt,
        reading.height,
        _worst(reading.wheel_slip),
        _worst(reading.foot_slip),
    ]


def write_bytes(path: Path, data: bytes) -> Path:
    """``data`` into ``path``, atomically (:func:`armature.atomic.target`)."""
    with atomic.target(path) as tmp:
        tmp.write_bytes(data)
    return path


def write_csv(tracking: Tracking, path: Path) -> Path:
    """The tracking error over time as CSV (atomic): ``time_s, pose, largest_mm, <body>_mm...`` (and the floor's
    columns, :mod:`armature.robots.tracking`)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    floor = ["travel_mm", "driven_mm", "heading_deg", "tilt_deg", "height_mm", "wheel_slip_pct", "foot_slip_mm"]
    writer.writerow(
        [
            "time_s",
            "pose",
            "largest_mm",
            *(f"{b}_mm" for b in tracking.bodies),
            *floor[: len(floor) * bool(tracking.floor)],
        ]
    )
    for r, (t, source, row) in enumerate(zip(tracking.times, tracking.sources, tracking.errors)):
        extra = [f"{v:.6f}" for v in _floor_values(tracking.floor[r])] if tracking.floor else []
        writer.writerow([f"{t:.6f}", source, f"{row.max():.6f}", *(f"{e:.6f}" for e in row), *extra])
    write_bytes(path, buffer.getvalue().encode("utf-8"))
    return path


def plot(tracking: Tracking, path: Path) -> Path:
    """The tracking error over time as a PNG (matplotlib, atomic): each body, the largest, the keyframes."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.6), dpi=100)
    try:
        for j, body in enumerate(tracking.bodies):
            ax.plot(tracking.times, tracking.errors[:, j], linewidth=1, label=body)
        ax.plot(tracking.times, tracking.errors.max(axis=1), color="black", linewidth=2, label="largest")
        for k in tracking.keyframes[:-1]:
            ax.axvline(k.time, color="gray", linewidth=0.8, linestyle=":")
            ax.annotate(
                k.pose,
                (k.time, 1),
                xycoords=("data", "axes fraction"),
                rotation=90,
                va="top",
                ha="right",
                fontsize=8,
                color="dimgray",
            )
        ax.axhline(SETTLED_MM, color="crimson", linewidth=1, linestyle="--", label=f"{SETTLED_MM:g} mm")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("distance from the kit's tree (mm)")
        mode = "feed-forward" if tracking.feedforward else "servos alone"
        ax.set_title(f"{tracking.model} {tracking.animation} ({mode}): MuJoCo's bodies against the kit's tree")
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
        fig.tight_layout()
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png")
    finally:
        plt.close(fig)
    write_bytes(path, buffer.getvalue())
    return path


def format_report(tracking: Tracking) -> str:
    """The keyframe table: per keyframe its time, pose, the largest error and the body that has it."""
    lines = [
        f"{tracking.model} {tracking.animation}: each body's distance from the kit's tree (mm)",
        f"{'keyframe':>8}  {'time_s':>7}  {'pose':<14}{'largest':>9}  body",
    ]
    for k in tracking.keyframes:
        body = max(k.errors, key=lambda name: k.errors[name])
        label = str(k.index) if k.index else "settled"
        lines.append(f"{label:>8}  {k.time:7.3f}  {k.pose:<14}{k.largest:9.3f}  {body}")
    verdict = "under" if tracking.settled.largest < SETTLED_MM else "NOT under"
    lines.append(f"settled: {tracking.settled.largest:.3f} mm, {verdict} {SETTLED_MM:g} mm")
    if tracking.floor:
        lines += ["", *format_floor(tracking)]
    if not tracking.feedforward:
        lines.append("(servos alone: --no-feedforward)")
    return "\n".join(lines)


def format_floor(tracking: Tracking) -> list[str]:
    """The floor's table: per keyframe (and settled) the root's travel against the driving slider's change,
    its heading, tilt and height against the kit's tree, the worst wheel's slip and the worst foot's."""
    lines = [
        f"{tracking.model} {tracking.animation} on the floor: the root against the kit's tree",
        f"{'keyframe':>8}  {'time_s':>7}  {'pose':<14}{'travel_mm':>10}{'driven_mm':>10}{'travel_%':>9}"
        f"{'heading':>9}{'tilt':>7}{'height':>8}{'wheel_slip_%':>13}{'foot_slip_mm':>13}",
    ]
    for k in tracking.keyframes:
        f = k.floor
        assert f is not None, "a run on the floor reads the floor at every keyframe"
        label = str(k.index) if k.index else "settled"
        lines.append(
            f"{label:>8}  {k.time:7.3f}  {k.pose:<14}{f.travel:10.2f}{f.driven:10.2f}{f.travel_error:9.3f}"
            f"{f.heading:9.3f}{f.tilt:7.3f}{f.height:8.3f}{_worst(f.wheel_slip):13.3f}{_worst(f.foot_slip):13.4f}"
        )
    return lines
