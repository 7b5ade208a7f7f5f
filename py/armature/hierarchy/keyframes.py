"""Keyframes and the pose at any time: easing, the blend of joint values, a segment the solver poses.

An animation (:mod:`armature.hierarchy.animation` reads and checks it from
the pose file) is keyframes, each a pose of the model's pose file (or a
target, :mod:`armature.hierarchy.targets`) at a time in seconds, with an
easing: the easing of a keyframe shapes the motion from it to the next one
(as CSS keyframes do); the last keyframe's easing is checked but moves
nothing.

- ``linear``: each joint moves at a constant rate.
- ``smooth``: smoothstep, ``3u^2 - 2u^3`` of the segment's fraction ``u``:
  each joint starts and stops at rest (eased in and out).

The pose at time ``t`` (:meth:`Animation.pose_at`) interpolates in joint
space: each parameter is eased from its value at the keyframe before ``t`` to
its value at the keyframe after. Both easings map [0, 1] onto [0, 1], and the
result is clamped to its two keyframe values, so a joint between two
in-range values stays in range at every time (in floating point too).
:mod:`armature.scad.gui_animations` writes the same formula in OpenSCAD, and
:mod:`armature.formats.gltf` samples this module: one interpolation for every output.

A segment between two keyframes that name targets of one node is posed by
the solver instead (:attr:`Animation.between`, filled with each keyframe's
solved pose by :func:`armature.kinematics.animations.resolve`): the pose of
an animation that names a target and is not solved is refused.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from armature.errors import InvalidValue
from armature.hierarchy import joints as _joints
from armature.hierarchy import poses
from armature.hierarchy.poses import Pose
from armature.hierarchy.targets import Reach, Segment

EASINGS = ("linear", "smooth")
"""The easings a keyframe may name."""


class AnimationError(InvalidValue):
    """An animation the kit refuses.

    Attributes:
        path: the pose file.
        animation: the animation's name, or ``None`` for a file-level fault.
        keyframe: the keyframe, counted from 1, or ``None``.
    """

    def __init__(
        self,
        path: Path | str,
        reason: str,
        animation: str | None = None,
        keyframe: int | None = None,
        key: str | None = None,
        value: Any = None,
    ) -> None:
        self.path, self.animation, self.keyframe = Path(path), animation, keyframe
        where = str(path)
        if animation is not None:
            where += f": animation {animation!r}"
        if keyframe is not None:
            where += f": keyframe {keyframe}"
        if key is not None:
            where += f": {key} = {poses.show_value(value)}"
        super().__init__(f"{where}: {reason}")


def ease(easing: str, u: float) -> float:
    """The eased fraction of a segment.

    Args:
        easing: ``"linear"`` or ``"smooth"``.
        u: the fraction of the segment's time gone, in [0, 1].

    Returns:
        The fraction of the way each joint has moved, in [0, 1]: ``u``, or
        smoothstep ``u * u * (3 - 2 * u)``.

    Raises:
        ValueError: an unknown easing.
    """
    if easing == "linear":
        return u
    if easing == "smooth":
        return u * u * (3.0 - 2.0 * u)
    raise InvalidValue(f"unknown easing {easing!r} (easings: {', '.join(EASINGS)})")


def ease_rate(easing: str, u: float, order: int = 1) -> float:
    """A derivative of :func:`ease` with respect to the segment's fraction ``u``, exactly.

    Args:
        easing: ``"linear"`` or ``"smooth"``.
        u: the fraction of the segment's time gone, in [0, 1].
        order: 1 (the rate: ``1``, or ``6u(1 - u)``) or 2 (``0``, or ``6 - 12u``).

    Raises:
        ValueError: an unknown easing or order.
    """
    ease(easing, u)  # an unknown easing refused as ease refuses it
    if order not in (1, 2):
        raise InvalidValue(f"order {order!r}: the derivative of an easing is of order 1 or 2")
    if easing == "linear":
        return 1.0 if order == 1 else 0.0
    return 6.0 * u * (1.0 - u) if order == 1 else 6.0 - 12.0 * u


def blend(a: float, b: float, e: float) -> float:
    """``a + (b - a) * e``, held within [min(a, b), max(a, b)].

    Exactly ``a`` at ``e <= 0`` and ``b`` at ``e >= 1``; the clamp keeps a
    rounding error from carrying a joint past an end of its range. The
    OpenSCAD side (``armature_blend`` in ``scad/lib/animation.scad``) is the
    same expression.
    """
    if e <= 0:
        return a
    if e >= 1:
        return b
    return min(max(a + (b - a) * e, min(a, b)), max(a, b))


@dataclass(frozen=True)
class Keyframe:
    """One keyframe: a pose of the model's pose file, or a target, at a time.

    Attributes:
        pose: the pose (parameter set) name; for a keyframe with a target,
            the pose its solve starts from and whose other joints it keeps,
            or ``""`` for the keyframe before's.
        time: seconds from the start.
        easing: how the joints (or the target) move from this keyframe to the next.
        reach: the target, or ``None`` for a keyframe of joint values.
    """

    pose: str
    time: float
    easing: str
    reach: Reach | None = None

    @property
    def label(self) -> str:
        """The pose's name, or the target's (``gripper@(130, -30, 60)``)."""
        return self.pose if self.reach is None else self.reach.label

    def as_dict(self) -> dict[str, Any]:
        """``{"pose", "time", "easing"}``, and ``"reach"`` for a target (without ``"pose"`` where it has none)."""
        out: dict[str, Any] = {"pose": self.pose} if self.pose else {}
        out.update(time=self.time, easing=self.easing)
        return out if self.reach is None else {**out, "reach": self.reach.as_dict()}


@dataclass(frozen=True)
class Animation:
    """A checked animation of a model.

    Attributes:
        model: the model.
        name: the animation's name.
        keyframes: at least two, times increasing from 0.
        poses: every pose a keyframe names, checked and complete (name -> pose).
        path: the pose file it was read from.
        solved: each keyframe's pose, in order, once its targets are solved
            (:func:`armature.kinematics.animations.resolve`); empty before.
        between: segment index i (keyframe i to i + 1, from 0) -> the
            :class:`Segment` that poses it, where it is not a blend of its
            keyframes' joint values (a target on a straight line).
    """

    model: str
    name: str
    keyframes: tuple[Keyframe, ...]
    poses: dict[str, poses.Pose]
    path: Path
    solved: tuple[Pose, ...] = ()
    between: Mapping[int, Segment] = field(default_factory=dict)

    @property
    def names_targets(self) -> bool:
        """Whether a keyframe names a target."""
        return any(k.reach is not None for k in self.keyframes)

    def keyframe_pose(self, i: int) -> Pose:
        """The pose at keyframe ``i`` (from 0): its named pose, or its solved target.

        Raises:
            AnimationError: the keyframe names a target and the animation is
                not solved (:func:`armature.kinematics.animations.resolve` solves it).
        """
        if self.solved:
            return self.solved[i]
        key = self.keyframes[i]
        if key.reach is not None:
            raise AnimationError(
                self.path,
                "names a target, which only a solved animation can pose (armature.kinematics.animations.resolve)",
                self.name,
                i + 1,
            )
        return self.poses[key.pose]

    @property
    def duration(self) -> float:
        """Seconds: the last keyframe's time."""
        return self.keyframes[-1].time

    @property
    def parameters(self) -> tuple[str, ...]:
        """The model's parameters, in the .scad file's order."""
        return tuple(p.name for p in _joints.parameters(self.model))

    def pose_at(self, t: float) -> Pose:
        """The pose at time ``t``, each parameter eased between its keyframes (or solved on a segment's line).

        Args:
            t: seconds; before 0 is the first pose, after the end the last.

        Returns:
            Every parameter of the model -> its value at ``t``.

        Raises:
            ValueError: ``t`` is not a finite number.
            AnimationError: a keyframe names a target and the animation is not solved.
        """
        frames = self.keyframes
        i = self._segment(t)
        if i < 0:
            return dict(self.keyframe_pose(0 if t < 0 else len(frames) - 1))
        start, end = frames[i], frames[i + 1]
        e = ease(start.easing, (t - start.time) / (end.time - start.time))
        a, b = self.keyframe_pose(i), self.keyframe_pose(i + 1)
        segment = self.between.get(i)
        if segment is not None and 0 < e < 1:
            return segment.pose(e)
        return {name: blend(a[name], b[name], e) for name in a}

    def rate_at(self, t: float, order: int = 1) -> Pose:
        """The exact time derivative of :meth:`pose_at` at ``t``: each parameter's velocity or acceleration.

        Between two keyframes ``pose_at`` is ``a + (b - a) * ease(u)``, ``u = (t - t0) / T``, so its
        derivatives are ``(b - a) * ease_rate(u, order) / T**order`` (:func:`ease_rate`; :func:`blend`'s clamp
        only absorbs rounding there, so it has no rate of its own). On a segment the solver poses (a
        :class:`~armature.hierarchy.targets.Segment`) it is the chain rule on the segment's own derivatives
        in ``e``: ``q'(e) e'`` and ``q''(e) e'^2 + q'(e) e''``. At a keyframe's time the derivative is the
        segment's that starts there (``pose_at`` reads that segment at ``t``: at 0 the first); before 0 and
        from the end on the pose is still, and every rate is 0.

        Args:
            t: seconds.
            order: 1 (units per second: degrees or mm) or 2 (per second squared).

        Returns:
            Every parameter of the model -> its derivative at ``t``.

        Raises:
            ValueError: ``t`` is not a finite number, or an order other than 1 or 2.
        """
        if order not in (1, 2):
            raise InvalidValue(f"order {order!r}: a pose's rate is of order 1 or 2")
        frames = self.keyframes
        i = self._segment(t)
        if i < 0:
            return dict.fromkeys(self.parameters, 0.0)
        start, end = frames[i], frames[i + 1]
        span = end.time - start.time
        u = (t - start.time) / span
        segment = self.between.get(i)
        if segment is not None:
            e, de = ease(start.easing, u), ease_rate(start.easing, u, 1) / span
            d1 = segment.rate(e, 1)
            if order == 1:
                return {name: v * de for name, v in d1.items()}
            d2, dde = segment.rate(e, 2), ease_rate(start.easing, u, 2) / span**2
            return {name: d2[name] * de * de + d1[name] * dde for name in d1}
        rate = ease_rate(start.easing, u, order) / span**order
        a, b = self.keyframe_pose(i), self.keyframe_pose(i + 1)
        return {name: (b[name] - a[name]) * rate for name in a}

    def _segment(self, t: float) -> int:
        """The keyframe that starts the segment holding ``t`` (``-1``: before 0, or from the end on).

        Raises:
            ValueError: ``t`` is not a finite number.
        """
        if not math.isfinite(t):
            raise InvalidValue(f"time {t!r} is not a finite number")
        if t < 0 or t >= self.duration:
            return -1
        return bisect.bisect_right([k.time for k in self.keyframes], t) - 1

    def sample_times(self, fps: float) -> np.ndarray:
        """The times an output samples the animation at: every frame at ``fps``
        (:func:`sample_times`) and every keyframe's time, so each keyframe's
        pose is met exactly, not only approached between two frames.

        Returns:
            (n,) float seconds, increasing, from 0 to the duration.
        """
        frames = sample_times(self.duration, fps)
        keys = np.array([k.time for k in self.keyframes])
        extra = keys[np.min(np.abs(keys[:, None] - frames[None, :]), axis=1) > 1e-9]
        return np.sort(np.concatenate([frames, extra]))

    def moving(self) -> tuple[str, ...]:
        """The parameters whose value differs between some two keyframes or along a segment."""
        values = [self.keyframe_pose(i) for i in range(len(self.keyframes))]
        along = {n for segment in self.between.values() for n in segment.moving}
        return tuple(n for n in self.parameters if n in along or len({v[n] for v in values}) > 1)

    def as_dict(self) -> dict[str, Any]:
        """``{"name", "keyframes": [{"pose", "time", "easing"}]}``; a keyframe with a target has its
        ``"reach"``, and once solved its ``"values"`` (the solved pose)."""
        keys = [k.as_dict() for k in self.keyframes]
        for i, (k, out) in enumerate(zip(self.keyframes, keys)):
            if k.reach is not None and self.solved:
                out["values"] = dict(self.solved[i])
        return {"name": self.name, "keyframes": keys}


def sample_times(duration: float, fps: float) -> np.ndarray:
    """The times of the frames at ``fps``: 0, 1/fps, ..., and the end.

    Returns:
        (n,) float seconds, increasing, from 0 to ``duration`` (which is
        added when it falls between two frames).

    Raises:
        ValueError: ``fps`` not a positive finite number, or more than
            100000 frames.
    """
    if not (math.isfinite(fps) and fps > 0):
        raise InvalidValue(f"--fps {fps!r}: frames per second must be a positive number")
    count = math.floor(duration * fps + 1e-9)
    if count > 100000:
        raise InvalidValue(f"{duration:g} s at {fps:g} fps is {count} frames; at most 100000")
    times = np.arange(count + 1) / fps
    if duration - times[-1] > 1e-9:
        times = np.append(times, duration)
    else:
        times[-1] = min(times[-1], duration)
    return times
