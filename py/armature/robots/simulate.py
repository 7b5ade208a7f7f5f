"""Simulation: MuJoCo drives the MJCF's servos through an animation and is held to the kit's tree.

``armature simulate MODEL ANIMATION --out DIR`` writes the model's MJCF
(:mod:`armature.robots.mjcf`) to ``DIR/<model>/``, starts MuJoCo in the first
keyframe's pose (at rest) and, every step, sets each position actuator's
target to the animation's pose at that time (:meth:`armature.hierarchy.animation.Animation.pose_at`,
the kit's own interpolation, the one the glTF samples); after the last
keyframe it holds the last pose ``--settle`` seconds. It reports:

- at every keyframe's time, and once settled, each body's tracking error: the
  largest distance between where MuJoCo and the kit's tree
  (:func:`armature.hierarchy.tree.world_matrices_recursive` of that pose) put the
  body's origin and the eight corners of its part's bounding box, so a turn
  counts as much as a shift;
- ``DIR/<model>-<animation>.csv``: one row per frame (``--fps``, the glTF's
  frames, and every keyframe's time, then the settling), the time, the
  pose's source (the keyframe, ``between`` or ``settling``), each body's
  error in mm and the largest;
- ``DIR/<model>-<animation>.png``: the largest error and each body's over
  time (matplotlib), the keyframes marked;
- with ``--render``, ``DIR/<model>-<animation>-<i>-<pose>.png``: MuJoCo's own
  offscreen picture at each keyframe (``MUJOCO_GL=egl`` or ``osmesa``).

A scene is many robots, not one: it is refused in one line, as by the URDF.
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from armature import atomic, models, paths
from armature.errors import Failed, InvalidValue, MissingTool
from armature.hierarchy import animation as _animation
from armature.hierarchy.tree import world_matrices_recursive
from armature.kinematics import animations
from armature.robots import robot as robot_view

SETTLED_MM = 2.0
"""mm: the tracking error a settled body must be within (the docs, the tests)."""


@dataclass
class Simulation:
    """A loaded MJCF and what holding it to the kit's tree needs.

    Attributes:
        model: the model.
        mj: the ``mujoco.MjModel``.
        data: its ``mujoco.MjData``.
        view: the robot view it was written from.
        points: body name -> (n, 3) float, its origin and its part's bounding box corners, metres, body frame.
    """

    model: str
    mj: Any  # mujoco.MjModel (mujoco's bindings carry no type information mypy reads)
    data: Any  # mujoco.MjData
    view: robot_view.Robot
    points: dict[str, np.ndarray] = field(default_factory=dict)
    _renderer: Any = field(default=None, repr=False)
    _renderer_size: tuple[int, int] = (0, 0)

    def close(self) -> None:
        """Free the offscreen renderer, if one was made."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    @classmethod
    def load(cls, model: str, xml: Path | str) -> Simulation:
        """Load ``xml`` (an MJCF the kit wrote for ``model``).

        Raises:
            ValueError: MuJoCo refuses it (the message is MuJoCo's).
        """
        import mujoco

        try:
            mj = mujoco.MjModel.from_xml_path(str(xml))
        except Exception as exc:  # mujoco raises ValueError; say which file
            raise InvalidValue(f"{xml}: MuJoCo refuses it: {exc}") from None
        view = robot_view.view(model, "MJCF")
        points: dict[str, np.ndarray] = {}
        for link in view.links:
            if link.node is None:
                continue
            corners = [np.zeros(3)]
            if link.symbol is not None:
                bb = view.shapes[link.symbol].bounding_box()
                lo, hi = np.array(tuple(bb.min)), np.array(tuple(bb.max))
                corners += [np.where([i & 1, i & 2, i & 4], hi, lo) for i in range(8)]
            points[link.name] = np.array(corners) * robot_view.MM
        return cls(model, mj, mujoco.MjData(mj), view, points)

    def set_pose(self, pose: dict[str, float]) -> None:
        """Put every joint at ``pose`` (kit units) at rest, and every servo's target there."""
        import mujoco

        mujoco.mj_resetData(self.mj, self.data)
        for name, value in self.view.configuration(pose).items():
            self.data.qpos[self.mj.joint(name).qposadr[0]] = value
        self.target(pose)
        mujoco.mj_forward(self.mj, self.data)

    def target(self, pose: dict[str, float]) -> None:
        """Set every servo's target to ``pose`` (kit units), within its range."""
        q = self.view.configuration(pose)
        for p in self.view.sliders:
            actuator = self.mj.actuator(p.name)
            lo, hi = actuator.ctrlrange
            self.data.ctrl[actuator.id] = min(max(q[p.name], lo), hi)

    def step(self, seconds: float) -> None:
        """Advance ``seconds`` (whole steps, at least one)."""
        import mujoco

        for _ in range(max(1, round(seconds / self.mj.opt.timestep))):
            mujoco.mj_step(self.mj, self.data)

    def errors(self, pose: dict[str, float]) -> dict[str, float]:
        """Each body's tracking error against the kit's tree of ``pose``, metres (:mod:`armature.robots.simulate`)."""
        kit = world_matrices_recursive(models.get(self.model).build(pose))
        out: dict[str, float] = {}
        for name, pts in self.points.items():
            body = self.data.body(name)
            ours = pts @ body.xmat.reshape(3, 3).T + body.xpos
            world = kit[name]
            theirs = pts @ world[:3, :3].T + world[:3, 3] * robot_view.MM
            out[name] = float(np.linalg.norm(ours - theirs, axis=1).max())
        return out

    def joint_excess(self) -> dict[str, float]:
        """Each limited joint's distance past its range now (0 inside), radians or metres."""
        out: dict[str, float] = {}
        for i in range(self.mj.njnt):
            joint = self.mj.joint(i)
            if not self.mj.jnt_limited[i]:
                continue
            q = float(self.data.qpos[joint.qposadr[0]])
            lo, hi = self.mj.jnt_range[i]
            out[joint.name] = max(0.0, lo - q, q - hi)
        return out

    def finite(self) -> bool:
        """Whether every position and velocity is a number."""
        return bool(np.isfinite(self.data.qpos).all() and np.isfinite(self.data.qvel).all())

    def render(self, path: Path | str, width: int = 640, height: int = 480) -> Path:
        """MuJoCo's offscreen picture of the current state as a PNG (atomic), the model seen from the front left.

        The renderer (an OpenGL context) is made on the first call and kept for the next (:meth:`close`).

        Raises:
            ValueError: no OpenGL for offscreen rendering (set ``MUJOCO_GL=egl`` or ``osmesa``).
        """
        import mujoco
        from PIL import Image

        if self._renderer is None or self._renderer_size != (width, height):
            self.close()
            try:
                self._renderer = mujoco.Renderer(self.mj, height, width)
            except Exception as exc:
                raise MissingTool(
                    f"MuJoCo cannot render offscreen ({exc}); set MUJOCO_GL=egl or MUJOCO_GL=osmesa "
                    "(Debian: libegl1, libosmesa6)"
                ) from None
            self._renderer_size = (width, height)
        camera = mujoco.MjvCamera()
        corners = np.concatenate(
            [pts @ self.data.body(n).xmat.reshape(3, 3).T + self.data.body(n).xpos for n, pts in self.points.items()]
        )
        lo, hi = corners.min(axis=0), corners.max(axis=0)
        camera.lookat[:] = (lo + hi) / 2
        camera.distance = 1.25 * float(np.linalg.norm(hi - lo))
        camera.azimuth, camera.elevation = 215.0, -20.0
        self._renderer.update_scene(self.data, camera=camera)
        pixels = self._renderer.render()
        buffer = io.BytesIO()
        Image.fromarray(pixels).save(buffer, format="PNG", optimize=True)
        _write(Path(path), buffer.getvalue())
        return Path(path)


@dataclass(frozen=True)
class KeyframeError:
    """The tracking error at one keyframe (or once settled).

    Attributes:
        index: the keyframe, counted from 1 (``0``: once settled after the last).
        pose: its pose's name (a target's label, ``gripper@(150, -30, 60)``).
        time: seconds.
        errors: body name -> mm.
    """

    index: int
    pose: str
    time: float
    errors: dict[str, float]

    @property
    def largest(self) -> float:
        """The largest body's error, mm."""
        return max(self.errors.values())


@dataclass(frozen=True)
class Tracking:
    """What :func:`track` measured.

    Attributes:
        model: the model.
        animation: the animation's name.
        times: (n,) float seconds of the rows.
        sources: per row, the keyframe's pose at that time, ``between``, or ``settling`` (the last pose held).
        bodies: the bodies, in the MJCF's order.
        errors: (n, bodies) float, mm.
        keyframes: one per keyframe, then the settled one.
        renders: the pictures written.
    """

    model: str
    animation: str
    times: np.ndarray
    sources: list[str]
    bodies: list[str]
    errors: np.ndarray
    keyframes: list[KeyframeError]
    renders: list[Path]

    @property
    def settled(self) -> KeyframeError:
        """The error once the last pose has been held."""
        return self.keyframes[-1]


def track(
    sim: Simulation, anim: _animation.Animation, fps: float = 24.0, settle: float = 1.0, render_dir: Path | None = None
) -> Tracking:
    """Drive ``sim``'s servos through ``anim`` and measure every body against the kit's tree.

    Args:
        sim: the loaded MJCF of the animation's model.
        anim: the animation.
        fps: rows per second (the glTF's frames, and every keyframe's time).
        settle: seconds the last pose is held after the end.
        render_dir: where to render each keyframe (``None``: no pictures).

    Raises:
        ValueError: a bad ``fps`` or ``settle``; the simulation goes to NaN.
    """
    if not (math.isfinite(settle) and 0 <= settle <= _animation.MAX_DURATION):
        raise InvalidValue(f"--settle {settle!r}: seconds must be a number from 0 to {_animation.MAX_DURATION:g}")
    rows = anim.sample_times(fps)
    keys = {round(k.time, 9): (i, k) for i, k in enumerate(anim.keyframes, start=1)}
    dt = sim.mj.opt.timestep
    sim.set_pose(anim.pose_at(0.0))
    bodies = list(sim.points)
    errors = np.zeros((len(rows), len(bodies)))
    sources: list[str] = []
    keyframes: list[KeyframeError] = []
    renders: list[Path] = []
    t = 0.0
    for r, row in enumerate(rows):
        while t < row - dt / 2:
            sim.target(anim.pose_at(t + dt))
            sim.step(dt)
            t += dt
        if not sim.finite():
            raise Failed(f"{anim.model} {anim.name}: the simulation went to NaN at {t:g} s")
        pose = anim.pose_at(float(row))
        mm = {name: 1000 * e for name, e in sim.errors(pose).items()}
        errors[r] = [mm[name] for name in bodies]
        key = keys.get(round(float(row), 9))
        sources.append(key[1].label if key else "between")
        if key:
            keyframes.append(KeyframeError(key[0], key[1].label, float(row), mm))
            if render_dir is not None:
                named = key[1].pose if key[1].reach is None else key[1].reach.node  # a target's label is no file name
                renders.append(sim.render(render_dir / f"{anim.model}-{anim.name}-{key[0]}-{named}.png"))
    last = anim.pose_at(anim.duration)
    sim.target(last)
    extra = [anim.duration + (i + 1) / fps for i in range(math.floor(settle * fps + 1e-9))]
    if settle > 0 and (not extra or anim.duration + settle - extra[-1] > 1e-9):
        extra.append(anim.duration + settle)
    more = np.zeros((len(extra), len(bodies)))
    for r, row in enumerate(extra):
        sim.step(row - t)
        t = row
        if not sim.finite():
            raise Failed(f"{anim.model} {anim.name}: the simulation went to NaN while settling, at {t:g} s")
        mm = {name: 1000 * e for name, e in sim.errors(last).items()}
        more[r] = [mm[name] for name in bodies]
        sources.append("settling")
    if not extra:
        mm = {name: 1000 * e for name, e in sim.errors(last).items()}
    keyframes.append(KeyframeError(0, anim.keyframes[-1].pose, anim.duration + settle, mm))
    rows = np.concatenate([rows, np.array(extra)])
    errors = np.concatenate([errors, more])
    return Tracking(anim.model, anim.name, rows, sources, bodies, errors, keyframes, renders)


def _write(path: Path, data: bytes) -> Path:
    """``data`` into ``path``, atomically (:func:`armature.atomic.target`)."""
    with atomic.target(path) as tmp:
        tmp.write_bytes(data)
    return path


def write_csv(tracking: Tracking, path: Path) -> Path:
    """The tracking error over time as CSV (atomic): ``time_s, pose, largest_mm, <body>_mm...``."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["time_s", "pose", "largest_mm", *(f"{b}_mm" for b in tracking.bodies)])
    for t, source, row in zip(tracking.times, tracking.sources, tracking.errors):
        writer.writerow([f"{t:.6f}", source, f"{row.max():.6f}", *(f"{e:.6f}" for e in row)])
    _write(path, buffer.getvalue().encode("utf-8"))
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
        ax.set_title(f"armature simulate {tracking.model} {tracking.animation}: MuJoCo's bodies against the tree")
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
        fig.tight_layout()
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png")
    finally:
        plt.close(fig)
    _write(path, buffer.getvalue())
    return path


def run_command(
    model: str,
    name: str,
    out_dir: Path | str | None = None,
    poses_file: Path | str | None = None,
    fps: float = 24.0,
    settle: float = 1.0,
    render: bool = False,
) -> Tracking:
    """``armature simulate``: write the MJCF, track the animation, write the CSV and the plot (and renders).

    Raises:
        ValueError: a scene, a bad animation, fps or settle time, or MuJoCo refusing the model.
        KeyError: an unknown model.
    """
    from armature.robots import mjcf

    if render and not os.environ.get("MUJOCO_GL") and not os.environ.get("DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"  # no display: MuJoCo's offscreen EGL (read when mujoco is first imported)
    models.scad(model)
    robot_view.refuse_scene(model, "simulation", "simulate the model it places")
    anim = animations.resolve(model, name, poses_file)
    _animation.sample_times(anim.duration, fps)  # a bad fps refused before any work
    if not (math.isfinite(settle) and 0 <= settle <= _animation.MAX_DURATION):
        raise InvalidValue(f"--settle {settle!r}: seconds must be a number from 0 to {_animation.MAX_DURATION:g}")
    out = Path(out_dir) if out_dir is not None else paths.EXPORTS_DIR / "simulation"
    sim = Simulation.load(model, mjcf.write(model, out))
    try:
        tracking = track(sim, anim, fps, settle, out if render else None)
    finally:
        sim.close()
    write_csv(tracking, out / f"{model}-{name}.csv")
    plot(tracking, out / f"{model}-{name}.png")
    return tracking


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
    return "\n".join(lines)
