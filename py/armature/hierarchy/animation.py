"""Animations: keyframed poses, read strictly, and the pose at any time.

An animation lives in the model's pose file, beside the poses it uses, under
the top-level key ``"animations"``::

    {"fileFormatVersion": "1",
     "parameterSets": {"rest": {...}, "pick": {...}, ...},
     "animations": {
         "pick_and_place": {"keyframes": [
             {"pose": "rest", "time": "0", "easing": "smooth"},
             {"pose": "pick", "time": "1", "easing": "smooth"}, ...]}}}

The OpenSCAD GUI rewrites the pose file when it saves a preset; it keeps this
key (the GUI round trip test holds it), writing every number as a string, as
it writes pose values: times are read as JSON numbers or as strings holding
only a number, like pose values.

A keyframe is a pose name of the same file, a time in seconds and an easing:
the easing of a keyframe shapes the motion from it to the next one (as CSS
keyframes do); the last keyframe's easing is checked but moves nothing.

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

Everything is checked before anything is written; each refusal is an
:class:`AnimationError` whose one line names the file, the animation, the
keyframe (counted from 1) and the value.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from armature import paths
from armature.errors import InvalidValue
from armature.hierarchy import joints as _joints
from armature.hierarchy import poses
from armature.hierarchy.poses import Pose

EASINGS = ("linear", "smooth")
"""The easings a keyframe may name."""

KEY = "animations"
"""The top-level key of the pose file that holds the animations."""

MAX_DURATION = 600.0
"""The longest animation the kit accepts, seconds."""

_KEYFRAME_KEYS = ("pose", "time", "easing")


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
    """One keyframe: a pose of the model's pose file at a time.

    Attributes:
        pose: the pose (parameter set) name.
        time: seconds from the start.
        easing: how the joints move from this keyframe to the next.
    """

    pose: str
    time: float
    easing: str

    def as_dict(self) -> dict[str, Any]:
        """``{"pose", "time", "easing"}``."""
        return {"pose": self.pose, "time": self.time, "easing": self.easing}


@dataclass(frozen=True)
class Animation:
    """A checked animation of a model.

    Attributes:
        model: the model.
        name: the animation's name.
        keyframes: at least two, times increasing from 0.
        poses: every keyframe's pose, checked and complete (name -> pose).
        path: the pose file it was read from.
    """

    model: str
    name: str
    keyframes: tuple[Keyframe, ...]
    poses: dict[str, poses.Pose]
    path: Path

    @property
    def duration(self) -> float:
        """Seconds: the last keyframe's time."""
        return self.keyframes[-1].time

    @property
    def parameters(self) -> tuple[str, ...]:
        """The model's parameters, in the .scad file's order."""
        return tuple(self.poses[self.keyframes[0].pose])

    def pose_at(self, t: float) -> Pose:
        """The pose at time ``t``, each parameter eased between its keyframes.

        Args:
            t: seconds; before 0 is the first pose, after the end the last.

        Returns:
            Every parameter of the model -> its value at ``t``.

        Raises:
            ValueError: ``t`` is not a finite number.
        """
        frames = self.keyframes
        i = self._segment(t)
        if i < 0:
            return dict(self.poses[frames[0 if t < 0 else -1].pose])
        start, end = frames[i], frames[i + 1]
        e = ease(start.easing, (t - start.time) / (end.time - start.time))
        a, b = self.poses[start.pose], self.poses[end.pose]
        return {name: blend(a[name], b[name], e) for name in a}

    def rate_at(self, t: float, order: int = 1) -> Pose:
        """The exact time derivative of :meth:`pose_at` at ``t``: each parameter's velocity or acceleration.

        Between two keyframes ``pose_at`` is ``a + (b - a) * ease(u)``, ``u = (t - t0) / T``, so its
        derivatives are ``(b - a) * ease_rate(u, order) / T**order`` (:func:`ease_rate`; :func:`blend`'s clamp
        only absorbs rounding there, so it has no rate of its own). At a keyframe's time the derivative is the
        segment's that starts there (``pose_at`` reads that segment at ``t``: at 0 the first); before 0 and from
        the end on the pose is still, and every rate is 0.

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
        rate = ease_rate(start.easing, (t - start.time) / span, order) / span**order
        a, b = self.poses[start.pose], self.poses[end.pose]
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
        """The parameters whose value differs between some two keyframes."""
        values = [self.poses[k.pose] for k in self.keyframes]
        return tuple(n for n in self.parameters if len({v[n] for v in values}) > 1)

    def as_dict(self) -> dict[str, Any]:
        """``{"name", "keyframes": [{"pose", "time", "easing"}]}``."""
        return {"name": self.name, "keyframes": [k.as_dict() for k in self.keyframes]}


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


def _pose_path(model: str, path: Path | str | None) -> Path:
    return Path(path) if path is not None else paths.pose_file(model)


def _table(path: Path) -> tuple[dict[str, Any], dict[str, Any]]:
    """(parameter sets, animations) of a pose file, their shapes checked."""
    doc = poses.read_document(path)
    table = doc.get(KEY, {})
    if not isinstance(table, dict):
        raise AnimationError(path, f'"{KEY}" is a JSON {poses.json_type(table)}, not an object of animations')
    if poses.duplicates(table):
        raise AnimationError(path, f'appears twice in "{KEY}"', poses.duplicates(table)[0][0])
    return doc["parameterSets"], table


def available(model: str, path: Path | str | None = None) -> list[str]:
    """The animation names in ``model``'s pose file (or ``path``), in file order."""
    return list(_table(_pose_path(model, path))[1])


def _check(model: str, name: str, body: Any, sets: dict[str, Any], path: Path) -> Animation:
    if not poses.SET_NAME.match(name):
        raise AnimationError(path, "an animation name may hold only letters, digits and _ (it names files)", name)
    if not isinstance(body, dict):
        raise AnimationError(path, f'is a JSON {poses.json_type(body)}, not an object with "keyframes"', name)
    if poses.duplicates(body):
        key, value = poses.duplicates(body)[0]
        raise AnimationError(path, "the key appears twice in the animation", name, key=key, value=value)
    for key, value in body.items():
        if key != "keyframes":
            raise AnimationError(path, "unknown key in an animation (it has: keyframes)", name, key=key, value=value)
    raw = body.get("keyframes")
    if raw is None:
        raise AnimationError(path, 'has no "keyframes"', name)
    if not isinstance(raw, list):
        raise AnimationError(path, f'"keyframes" is a JSON {poses.json_type(raw)}, not an array', name)
    if len(raw) < 2:
        raise AnimationError(
            path, f"has {len(raw)} keyframe{'' if len(raw) == 1 else 's'}; an animation needs at least 2", name
        )
    layout = [p.name for p in _joints.parameters(model) if p.tab != _joints.JOINT_TAB]
    frames: list[Keyframe] = []
    resolved: dict[str, poses.Pose] = {}
    for i, item in enumerate(raw, start=1):
        if not isinstance(item, dict):
            raise AnimationError(
                path, f"is a JSON {poses.json_type(item)}, not an object with pose, time and easing", name, i
            )
        if poses.duplicates(item):
            key, value = poses.duplicates(item)[0]
            raise AnimationError(path, "the key appears twice in the keyframe", name, i, key, value)
        for key, value in item.items():
            if key not in _KEYFRAME_KEYS:
                raise AnimationError(
                    path, f"unknown key in a keyframe (it has: {', '.join(_KEYFRAME_KEYS)})", name, i, key, value
                )
        for key in _KEYFRAME_KEYS:
            if key not in item:
                raise AnimationError(path, f'has no "{key}"', name, i)
        pose, raw_time, easing = item["pose"], item["time"], item["easing"]
        if not isinstance(pose, str):
            raise AnimationError(path, f"is a JSON {poses.json_type(pose)}, not a pose name", name, i, "pose", pose)
        if pose not in sets:
            raise AnimationError(
                path, f"no such pose for {model} (it has: {', '.join(sets) or 'none'})", name, i, "pose", pose
            )
        if pose not in resolved:
            try:
                resolved[pose] = poses.resolve(model, pose, path)
            except poses.PoseError as exc:
                reason = str(exc).removeprefix(f"{path}: ")
                raise AnimationError(path, reason, name, i) from None
        try:
            time = poses.parse_value(raw_time)
        except ValueError as exc:
            raise AnimationError(path, str(exc), name, i, "time", raw_time) from None
        if i == 1 and time != 0:
            raise AnimationError(path, "the first keyframe is at time 0", name, i, "time", raw_time)
        if frames and time <= frames[-1].time:
            raise AnimationError(
                path, f"times must increase (keyframe {i - 1} is at {frames[-1].time:g} s)", name, i, "time", raw_time
            )
        if time > MAX_DURATION:
            raise AnimationError(
                path, f"is past {MAX_DURATION:g} s, the longest animation the kit makes", name, i, "time", raw_time
            )
        if not isinstance(easing, str) or easing not in EASINGS:
            raise AnimationError(path, f"is not an easing (easings: {', '.join(EASINGS)})", name, i, "easing", easing)
        first = resolved[frames[0].pose] if frames else resolved[pose]
        for key in layout:
            if resolved[pose][key] != first[key]:
                raise AnimationError(
                    path,
                    f"pose {pose!r} has {key} = {resolved[pose][key]:g}, keyframe 1's "
                    f"{first[key]:g}: the scene's layout ({', '.join(layout)}) cannot change "
                    "during an animation",
                    name,
                    i,
                )
        frames.append(Keyframe(pose, time, easing))
    return Animation(model, name, tuple(frames), resolved, path)


def resolve(model: str, name: str, path: Path | str | None = None) -> Animation:
    """The animation ``name`` of ``model``, checked.

    Args:
        model: the model.
        name: the animation.
        path: the pose file; default ``poses/<model>.json``.

    Raises:
        AnimationError: the file, the animation, a keyframe or a value is refused.
        PoseError: the pose file itself is refused.
        KeyError: an unknown model.
    """
    path = _pose_path(model, path)
    _joints.parameters(model)  # KeyError for an unknown model
    sets, table = _table(path)
    if not poses.SET_NAME.match(name):
        raise AnimationError(path, "an animation name may hold only letters, digits and _ (it names files)", name)
    if name not in table:
        raise AnimationError(path, f"no such animation for {model} (it has: {', '.join(table) or 'none'})", name)
    return _check(model, name, table[name], sets, path)


def resolve_all(model: str, path: Path | str | None = None) -> dict[str, Animation]:
    """Every animation of ``model``'s pose file, each checked; the first refusal raises."""
    path = _pose_path(model, path)
    _joints.parameters(model)
    sets, table = _table(path)
    return {name: _check(model, name, body, sets, path) for name, body in table.items()}


def still(model: str, pose: str, seconds: float, path: Path | str | None = None) -> Animation:
    """The pose ``pose`` of ``model`` held still for ``seconds``: an animation of two keyframes, both the pose.

    Args:
        model: the model.
        pose: a pose of its pose file.
        seconds: how long it is held, more than 0 and at most :data:`MAX_DURATION`.
        path: the pose file; default ``poses/<model>.json``.

    Raises:
        AnimationError: a pose the file does not have or refuses, or a bad ``seconds``.
        KeyError: an unknown model.
    """
    path = _pose_path(model, path)
    if not (math.isfinite(seconds) and 0 < seconds <= MAX_DURATION):
        raise AnimationError(
            path,
            f"a pose is held for more than 0 and at most {MAX_DURATION:g} seconds (--settle)",
            pose,
            key="seconds",
            value=seconds,
        )
    sets, _ = _table(path)
    body = {
        "keyframes": [
            {"pose": pose, "time": 0, "easing": "linear"},
            {"pose": pose, "time": seconds, "easing": "linear"},
        ]
    }
    return _check(model, pose, body, sets, path)
