"""``armature simulate``'s run: its arguments checked, MuJoCo's model written, the motion tracked
(:mod:`armature.robots.simulate`, whose docstring says what a run reports) and its files written.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from armature import models, paths
from armature.errors import InvalidValue, MissingTool
from armature.hierarchy import animation as _animation
from armature.hierarchy import poses
from armature.kinematics import animations
from armature.robots import floor, video
from armature.robots import robot as robot_view
from armature.robots.simulate import Simulation, track
from armature.robots.tracking import Tracking, plot, write_csv


def resolve_motion(
    model: str, name: str, seconds: float, poses_file: Path | str | None = None
) -> tuple[_animation.Animation, bool]:
    """The animation ``name`` of ``model``, or its pose ``name`` held still for ``seconds``
    (:func:`armature.hierarchy.animation.still`; an animation of that name first).

    Returns:
        (the motion, whether it is a pose held still).

    Raises:
        AnimationError: neither an animation nor a pose of that name (the message lists both); a bad one.
    """
    path = Path(poses_file) if poses_file is not None else paths.pose_file(model)
    named = _animation.available(model, path)
    if name in named:
        return animations.resolve(model, name, path), False  # its targets solved
    if name in poses.available(model, path):
        return _animation.still(model, name, seconds, path), True
    raise _animation.AnimationError(
        path,
        f"no such animation or pose for {model} (animations: {', '.join(named) or 'none'}; "
        f"poses: {', '.join(poses.available(model, path))})",
        name,
    )


SIM_EXTRA = "armature[sim]"
"""The package extra that installs MuJoCo and matplotlib (``make setup`` installs it)."""


def require_sim(offscreen: bool = False) -> None:
    """Refuse, in one line, to simulate without MuJoCo and matplotlib; choose MuJoCo's OpenGL first.

    Args:
        offscreen: pictures or a video will be rendered: with no display and no ``MUJOCO_GL``, MuJoCo's
            offscreen EGL, which MuJoCo reads when it is first imported (here).

    Raises:
        MissingTool: either is not installed (the message says what to install).
    """
    if offscreen and not os.environ.get("MUJOCO_GL") and not os.environ.get("DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"
    try:
        import matplotlib  # noqa: F401
        import mujoco  # noqa: F401
    except ImportError as exc:
        raise MissingTool(
            f"armature simulate needs MuJoCo and matplotlib ({exc.name or 'one'} is not installed): "
            f"pip install '{SIM_EXTRA}' (make setup installs it)"
        ) from None


def run_command(
    model: str,
    name: str,
    out_dir: Path | str | None = None,
    poses_file: Path | str | None = None,
    fps: float = 24.0,
    settle: float = 1.0,
    render: bool = False,
    feedforward: bool = True,
    on_floor: bool = False,
    video_format: str | None = None,
    video_size: tuple[int, int] = (640, 480),
) -> Tracking:
    """``armature simulate``: write the MJCF, track the animation, write the CSV and the plot (and renders, and
    the video).

    Args:
        model: the model.
        name: an animation, or a pose held still ``settle`` seconds.
        out_dir: the folder (default ``exports/simulation``).
        poses_file: the pose file (default ``poses/<model>.json``).
        fps: rows per second, and the video's frame rate.
        settle: seconds the last pose is held (a still pose: how long it is held).
        render: a picture per keyframe.
        feedforward: the velocity and the inverse-dynamics torque on top of the servos.
        on_floor: the root free on a floor (:mod:`armature.robots.floor`).
        video_format: ``mp4``, ``webp``, ``gif``, or ``auto`` (:func:`armature.robots.video.best_format`);
            ``None``: no video.
        video_size: (width, height) pixels of the video.

    Raises:
        ValueError: a scene, a bad animation, fps, settle time or video, or MuJoCo refusing the model.
        KeyError: an unknown model.
    """
    from armature.robots import mjcf

    require_sim(offscreen=render or bool(video_format))
    models.scad(model)
    robot_view.refuse_scene(model, "simulation", "simulate the model it places")
    if not (math.isfinite(settle) and 0 <= settle <= _animation.MAX_DURATION):
        raise InvalidValue(f"--settle {settle!r}: seconds must be a number from 0 to {_animation.MAX_DURATION:g}")
    anim, still = resolve_motion(model, name, settle, poses_file)
    _animation.sample_times(anim.duration, fps)  # a bad fps refused before any work
    fmt = video.best_format() if video_format == "auto" else video_format
    if fmt is not None and fmt not in video.FORMATS:
        raise InvalidValue(f"--video-format {fmt!r}: the formats are auto, {', '.join(video.FORMATS)}")
    width, height = video_size
    if not (16 <= width <= 1280 and 16 <= height <= 960 and width % 2 == 0 and height % 2 == 0):
        raise InvalidValue(f"--video-size {width}x{height}: even widths 16 to 1280, even heights 16 to 960")
    out = Path(out_dir) if out_dir is not None else paths.EXPORTS_DIR / "simulation"
    sim = Simulation.load(model, floor.write(model, out) if on_floor else mjcf.write(model, out))
    recorder = video.Recorder(sim.mj, sim.data, sim.points) if fmt else None
    try:
        tracking = track(sim, anim, fps, 0.0 if still else settle, out if render else None, feedforward, recorder)
    finally:
        sim.close()
    stem = f"{model}-{name}" + ("-floor" if on_floor else "")
    write_csv(tracking, out / f"{stem}.csv")
    plot(tracking, out / f"{stem}.png")
    if recorder is not None and fmt is not None:
        tracking.renders.append(recorder.write(out / f"{stem}.{fmt}", fps, width, height, fmt))
    return tracking
