"""Simulation: MuJoCo drives the MJCF's servos through an animation and is held to the kit's tree.

``armature simulate MODEL NAME --out DIR`` (:func:`armature.robots.runs.run_command`) writes the model's MJCF (:mod:`armature.robots.mjcf`; with
``--floor`` the model on a floor, :mod:`armature.robots.floor`) to ``DIR/<model>/``, starts MuJoCo in the
first keyframe's pose (at rest) and, every step, drives each servo along the animation
(:mod:`armature.robots.feedforward`: the kit's own interpolation,
:meth:`armature.hierarchy.animation.Animation.pose_at`, its exact velocity and the inverse-dynamics torque;
``--no-feedforward``: the position alone); after the last keyframe it holds the last pose ``--settle``
seconds. ``NAME`` may be a pose instead, held still ``--settle`` seconds. It reports
(:mod:`armature.robots.tracking`):

- at every keyframe's time, and once settled, each body's tracking error: the largest distance between
  where MuJoCo and the kit's tree (:func:`armature.hierarchy.tree.world_matrices_recursive` of that pose)
  put the body's origin and the eight corners of its part's bounding box, so a turn counts as much as a
  shift; on the floor, the root's travel, heading and tilt, and the wheels' and feet's slip
  (:class:`armature.robots.floor.FloorMeter`);
- ``DIR/<stem>.csv`` and ``DIR/<stem>.png`` (``<stem>``: ``<model>-<name>``, ``-floor`` on the floor): one
  row per frame (``--fps``, the glTF's frames, and every keyframe's time, then the settling), and the plot;
- with ``--render``, ``DIR/<model>-<name>-<i>-<pose>.png``: MuJoCo's own offscreen picture at each keyframe;
- with ``--video``, ``DIR/<stem>.mp4`` (or ``.webp``, ``.gif``: :mod:`armature.robots.video`).

A scene is many robots, not one: it is refused in one line, as by the URDF.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from armature import models
from armature.errors import Failed, InvalidValue, MissingTool
from armature.hierarchy import animation as _animation
from armature.hierarchy.tree import world_matrices_recursive
from armature.robots import floor, video
from armature.robots import robot as robot_view
from armature.robots.feedforward import Controller
from armature.robots.tracking import SETTLED_MM, KeyframeError, Tracking, format_report, write_bytes

__all__ = ["SETTLED_MM", "Simulation", "Tracking", "format_report", "track"]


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
            corners = [np.zeros((1, 3))]
            if link.symbol is not None:
                corners.append(robot_view.box_corners(view.shapes[link.symbol]))
            points[link.name] = np.concatenate(corners) * robot_view.MM
        return cls(model, mj, mujoco.MjData(mj), view, points)

    @property
    def joints(self) -> list[str]:
        """The MJCF's joints, in MuJoCo's order (a free root's among them, on the floor)."""
        return [self.mj.joint(i).name for i in range(self.mj.njnt)]

    @property
    def servos(self) -> list[str]:
        """The sliders that have a servo, in MuJoCo's order (on the floor, not those the free root replaced)."""
        return [self.mj.actuator(i).name for i in range(self.mj.nu)]

    @property
    def free_root(self) -> str | None:
        """The free joint of the root (:mod:`armature.robots.floor`), or ``None`` (the root held in place)."""
        import mujoco

        free = [i for i in range(self.mj.njnt) if self.mj.jnt_type[i] == mujoco.mjtJoint.mjJNT_FREE]
        return self.mj.joint(free[0]).name if free else None

    def set_pose(self, pose: dict[str, float]) -> None:
        """Put every joint at ``pose`` (kit units) at rest, and every servo's target there; a free root where the
        kit's tree puts the root node."""
        import mujoco

        mujoco.mj_resetData(self.mj, self.data)
        names = set(self.joints)
        for name, value in self.view.configuration(pose).items():
            if name in names:
                self.data.qpos[self.mj.joint(name).qposadr[0]] = value
        free = self.free_root
        if free is not None:
            from armature.robots.mjcf import quaternion

            root = next(link.name for link in self.view.links if link.node is not None)
            world = world_matrices_recursive(models.get(self.model).build(pose))[root]
            adr = self.mj.joint(free).qposadr[0]
            self.data.qpos[adr : adr + 3] = world[:3, 3] * robot_view.MM
            self.data.qpos[adr + 3 : adr + 7] = quaternion(world[:3, :3])
        self.target(pose)
        mujoco.mj_forward(self.mj, self.data)

    def target(self, pose: dict[str, float]) -> None:
        """Set every servo's target to ``pose`` (kit units), within its range."""
        q = self.view.configuration(pose)
        for name in self.servos:
            actuator = self.mj.actuator(name)
            lo, hi = actuator.ctrlrange
            self.data.ctrl[actuator.id] = min(max(q[name], lo), hi)

    def step(self, seconds: float) -> None:
        """Advance ``seconds`` (whole steps, at least one)."""
        import mujoco

        for _ in range(max(1, round(seconds / self.mj.opt.timestep))):
            mujoco.mj_step(self.mj, self.data)

    def errors(self, pose: dict[str, float], kit: dict[str, np.ndarray] | None = None) -> dict[str, float]:
        """Each body's tracking error against the kit's tree of ``pose``, metres (:mod:`armature.robots.simulate`).

        Args:
            pose: the pose (kit units).
            kit: its tree's world matrices, when the caller has them (default: built here).
        """
        if kit is None:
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
        self._renderer.update_scene(self.data, camera=video.camera(video.world_points(self.data, self.points)))
        pixels = self._renderer.render()
        buffer = io.BytesIO()
        Image.fromarray(pixels).save(buffer, format="PNG", optimize=True)
        write_bytes(Path(path), buffer.getvalue())
        return Path(path)


SAMPLE_STEPS = 4
"""Steps between two samples of the floor's meter (2 ms at :data:`armature.robots.mjcf.TIMESTEP`): the paths it
adds up are chords that short, of a car moving under 1 mm in that time."""


def _rows_on_grid(times: np.ndarray, fps: float) -> np.ndarray:
    """Which of ``times`` are frames at ``fps`` (not a keyframe's time between two frames)."""
    return np.abs(times * fps - np.round(times * fps)) < 1e-6


def track(
    sim: Simulation,
    anim: _animation.Animation,
    fps: float = 24.0,
    settle: float = 1.0,
    render_dir: Path | None = None,
    feedforward: bool = True,
    recorder: video.Recorder | None = None,
) -> Tracking:
    """Drive ``sim``'s servos through ``anim`` and measure every body against the kit's tree.

    Every step each servo is driven by :class:`armature.robots.feedforward.Controller` at the step's end
    time; on the floor (a free root) :class:`armature.robots.floor.FloorMeter` follows the root and the wheels.

    Args:
        sim: the loaded MJCF of the animation's model (its root fixed, or free on the floor).
        anim: the animation.
        fps: rows per second (the glTF's frames, and every keyframe's time).
        settle: seconds the last pose is held after the end.
        render_dir: where to render each keyframe (``None``: no pictures).
        feedforward: tell the servos the velocity and the torque (``False``: the position alone).
        recorder: keeps every frame's state for a video (``None``: none).

    Raises:
        ValueError: a bad ``fps`` or ``settle``; the simulation goes to NaN.
    """
    if not (math.isfinite(settle) and 0 <= settle <= _animation.MAX_DURATION):
        raise InvalidValue(f"--settle {settle!r}: seconds must be a number from 0 to {_animation.MAX_DURATION:g}")
    rows = anim.sample_times(fps)
    end = anim.duration + settle
    first, last = math.floor(anim.duration * fps + 1e-9) + 1, math.floor(end * fps + 1e-9)
    extra = [k / fps for k in range(first, last + 1)]  # the settling's frames, on the run's one grid from 0
    if settle > 0 and (not extra or end - extra[-1] > 1e-9):
        extra.append(end)
    times = np.concatenate([rows, np.array(extra)])
    on_grid = _rows_on_grid(times, fps)  # the video's frames: every 1/fps from 0, not a keyframe's between two
    keys = {round(k.time, 9): (i, k) for i, k in enumerate(anim.keyframes, start=1)}
    dt = sim.mj.opt.timestep
    sim.set_pose(anim.pose_at(0.0))
    build = models.get(sim.model).build
    meter = None
    if sim.free_root is not None:
        meter = floor.FloorMeter(sim.mj, sim.data, sim.view, sim.points, anim.pose_at(0.0))
    bodies = list(sim.points)
    errors = np.zeros((len(times), len(bodies)))
    sources: list[str] = []
    keyframes: list[KeyframeError] = []
    readings: list[floor.FloorReading] = []
    renders: list[Path] = []
    t, steps = 0.0, 0
    with feedforward_controller(sim, anim, feedforward) as controller:
        for r, row in enumerate(times):
            while t < row - dt / 2:
                controller.apply(t + dt)
                mujoco_step(sim)
                t += dt
                steps += 1
                if meter is not None and steps % SAMPLE_STEPS == 0:
                    meter.sample()
            if not sim.finite():
                raise Failed(f"{anim.model} {anim.name}: the simulation went to NaN at {t:g} s")
            pose = anim.pose_at(t)  # the plan at the simulation's own time (the row's, within half a step)
            kit = world_matrices_recursive(build(pose))
            reading = None
            if meter is not None:
                meter.sample()
                reading = meter.reading(pose, kit[meter.plan.root])
                readings.append(reading)
                kit = rerooted(kit, meter.plan.root, sim.data.body(meter.plan.root))
            mm = {name: 1000 * e for name, e in sim.errors(pose, kit).items()}
            errors[r] = [mm[name] for name in bodies]
            if recorder is not None and on_grid[r]:
                recorder.record()
            key = keys.get(round(float(row), 9)) if r < len(rows) else None
            sources.append(key[1].label if key else ("between" if r < len(rows) else "settling"))
            if key:
                keyframes.append(KeyframeError(key[0], key[1].label, float(row), mm, reading))
                if render_dir is not None:
                    named = (
                        key[1].pose if key[1].reach is None else key[1].reach.node
                    )  # a target's label is no file name
                    renders.append(sim.render(render_dir / f"{anim.model}-{anim.name}-{key[0]}-{named}.png"))
    keyframes.append(KeyframeError(0, anim.keyframes[-1].label, anim.duration + settle, mm, reading))
    return Tracking(anim.model, anim.name, times, sources, bodies, errors, keyframes, renders, feedforward, readings)


def rerooted(kit: dict[str, np.ndarray], root: str, body: Any) -> dict[str, np.ndarray]:
    """The kit's world matrices (mm) moved so that ``root`` is where MuJoCo's ``body`` is: on the floor the root
    is the floor's, and each body is held to the tree from there."""
    placed = np.eye(4)
    placed[:3, :3], placed[:3, 3] = body.xmat.reshape(3, 3), body.xpos / robot_view.MM
    move = placed @ np.linalg.inv(kit[root])
    return {name: move @ m for name, m in kit.items()}


def feedforward_controller(sim: Simulation, anim: _animation.Animation, feedforward: bool) -> Controller:
    """The servos' controller of ``sim`` through ``anim`` (:mod:`armature.robots.feedforward`)."""
    return Controller(sim.mj, sim.data, sim.view, anim, feedforward)


def mujoco_step(sim: Simulation) -> None:
    """One MuJoCo step of ``sim``."""
    import mujoco

    mujoco.mj_step(sim.mj, sim.data)
