"""An animation's frames from both implementations, compared like poses.

Frame i is the pose ``<animation>_f<iiii>`` at ``i / fps`` seconds (the last at
the end), by :meth:`armature.hierarchy.animation.Animation.pose_at`. Every
frame's world matrices are compared, and the meshes of the first, the middle
and the last frame (:func:`armature.comparison.compare.compare_pose`). The
OpenSCAD side may play another animation (``openscad_animation``), to show a
fault fails.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from armature.hierarchy import animation as _animation
from armature.hierarchy.animation import Animation


@dataclass(frozen=True)
class Frame:
    """One frame of an animation.

    Attributes:
        index: its number, from 0.
        time: seconds.
        name: its pose name, ``<animation>_f<iiii>``.
        pose: the interpolated pose.
    """

    index: int
    time: float
    name: str
    pose: dict[str, float]


def frames(anim: Animation, fps: float) -> list[Frame]:
    """The frames of ``anim`` at ``fps``: every ``1/fps`` s from 0, and the end."""
    times = _animation.sample_times(anim.duration, fps)
    return [Frame(i, float(t), f"{anim.name}_f{i:04d}", anim.pose_at(float(t))) for i, t in enumerate(times)]


def chosen(all_frames: list[Frame]) -> list[Frame]:
    """The first, the middle and the last frame (each once)."""
    picks = sorted({0, len(all_frames) // 2, len(all_frames) - 1})
    return [all_frames[i] for i in picks]


def export_frames(anim: Animation, out_dir: Path | str, fps: float) -> list[Path]:
    """Every frame's files from both implementations (as :func:`armature.exports.export.export`).

    Returns:
        The files written, frame by frame.
    """
    from armature.exports import export

    written: list[Path] = []
    for frame in frames(anim, fps):
        job = export.Plan(anim.model, frame.name, frame.pose, anim.path)
        written += export.export(job, out_dir)
    return written


def matrix_errors(anim: Animation, fps: float, openscad_animation: Animation | None = None) -> list[float]:
    """Per frame, the largest difference between OpenSCAD's and the kit's world
    matrices (translations in mm, rotations unitless; their maximum).

    Raises:
        ValueError: the two trees have other nodes.
    """
    from armature import models
    from armature.hierarchy.tree import world_matrices_recursive
    from armature.scad import csg

    scad_anim = openscad_animation or anim
    build = models.get(anim.model).build
    errors = []
    for frame in frames(anim, fps):
        theirs = csg.node_frames(anim.model, scad_anim.pose_at(frame.time))
        ours = world_matrices_recursive(build(frame.pose))
        if list(theirs) != list(ours):
            raise ValueError(f"{anim.model} {frame.name}: OpenSCAD's nodes {list(theirs)} are not {list(ours)}")
        errors.append(max(float(np.abs(theirs[n].matrix - ours[n]).max()) for n in ours))
    return errors


def compare_frames(
    anim: Animation, fps: float, openscad_animation: Animation | None = None, which: list[int] | None = None
) -> list:
    """Mesh comparisons (:func:`armature.comparison.compare.compare_pose`) of the first,
    middle and last frame (or the frames ``which``), the whole against the
    union of OpenSCAD's parts.

    Returns:
        One :class:`armature.comparison.compare.Report` per frame.
    """
    from armature.comparison import compare

    scad_anim = openscad_animation or anim
    every = frames(anim, fps)
    picked = chosen(every) if which is None else [every[i] for i in which]
    return [
        compare.compare_pose(anim.model, scad_anim.pose_at(f.time), f.name, python_pose=f.pose, whole="parts")
        for f in picked
    ]
