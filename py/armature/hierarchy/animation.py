"""Animations: keyframed poses read strictly from the pose file.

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

A keyframe is a pose name of the same file, a time in seconds and an easing
(:mod:`armature.hierarchy.keyframes`: what they mean, the pose at any time;
its names are this module's too). A keyframe may name a target instead of a
pose (``"reach"``, :mod:`armature.hierarchy.targets`). This module checks it
but cannot solve it (that needs the model's tree): every reader takes the
animation of :func:`armature.kinematics.animations.resolve`, its targets
solved, and the pose of one not solved is refused.

Everything is checked before anything is written; each refusal is an
:class:`AnimationError` whose one line names the file, the animation, the
keyframe (counted from 1) and the value.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from armature import paths
from armature.hierarchy import joints as _joints
from armature.hierarchy import poses, targets
from armature.hierarchy.keyframes import (
    EASINGS,
    Animation,
    AnimationError,
    Keyframe,
    blend,
    ease,
    ease_rate,
    sample_times,
)

__all__ = [
    "EASINGS",
    "KEY",
    "MAX_DURATION",
    "Animation",
    "AnimationError",
    "Keyframe",
    "available",
    "blend",
    "ease",
    "ease_rate",
    "resolve",
    "resolve_all",
    "sample_times",
    "still",
]

KEY = "animations"
"""The top-level key of the pose file that holds the animations."""

MAX_DURATION = 600.0
"""The longest animation the kit accepts, seconds."""

_KEYFRAME_KEYS = ("pose", "time", "easing", "reach")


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
        for key in ("time", "easing"):
            if key not in item:
                raise AnimationError(path, f'has no "{key}"', name, i)
        if "pose" not in item and "reach" not in item:
            raise AnimationError(path, 'has no "pose" (or "reach", a target)', name, i)
        pose, raw_time, easing = item.get("pose", ""), item["time"], item["easing"]
        reach = None
        if "reach" in item:
            try:
                reach = targets.parse(item["reach"])
            except targets.TargetError as exc:
                raise AnimationError(path, exc.reason, name, i, exc.key, exc.value) from None
        if not isinstance(pose, str) or (reach is None and not pose):
            raise AnimationError(path, f"is a JSON {poses.json_type(pose)}, not a pose name", name, i, "pose", pose)
        if pose and pose not in sets:
            raise AnimationError(
                path, f"no such pose for {model} (it has: {', '.join(sets) or 'none'})", name, i, "pose", pose
            )
        if pose and pose not in resolved:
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
        named = [k.pose for k in frames if k.pose] + ([pose] if pose else [])
        first = resolved[named[0]] if named else {}
        for key in layout if pose else ():
            if resolved[pose][key] != first[key]:
                raise AnimationError(
                    path,
                    f"pose {pose!r} has {key} = {resolved[pose][key]:g}, keyframe 1's "
                    f"{first[key]:g}: the scene's layout ({', '.join(layout)}) cannot change "
                    "during an animation",
                    name,
                    i,
                )
        frames.append(Keyframe(pose, time, easing, reach))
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
