"""Targets: where a point of a node should be, as a keyframe and the command line name it, and the motion between two.

A keyframe of an animation may name a target instead of a pose
(:mod:`armature.hierarchy.animation`)::

    {"reach": {"node": "gripper", "to": [130, -30, 60]}, "time": "1", "easing": "smooth"}

and ``armature reach MODEL NODE X Y Z`` names one on the command line. This
module reads and checks the target itself (its keys, its numbers); whether the
node exists and what can reach it is the solver's (:mod:`armature.kinematics`),
which needs the model's tree. A ``reach`` holds:

- ``node`` (required): the node whose point should reach the target.
- ``to`` (required): the target, ``[x, y, z]`` in millimetres, world frame.
- ``point``: the point of the node that should reach it, ``[x, y, z]`` in the
  node's own frame; default the node's named tip where the model gives one
  (its module's ``TIPS``), else its origin.
- ``level``: ``true`` keeps the node's Z axis vertical (pointing up).
- ``facing``: ``[x, y, z]``, the direction the node's X axis points to.
- ``keep``: joint names that stay as they are.

Numbers are JSON numbers or strings holding only a number, booleans ``true``
or ``false`` or their strings (the OpenSCAD GUI rewrites a pose file with
every value a string): read as a pose value is
(:func:`armature.hierarchy.poses.parse_value`).

Between two keyframes that hold a target, the motion is a :class:`Segment`:
the solver's poses of the target moving on the straight line
(:attr:`armature.hierarchy.animation.Animation.between`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from armature.errors import InvalidValue
from armature.hierarchy import poses
from armature.hierarchy.poses import Pose

KEYS = ("node", "to", "point", "level", "facing", "keep")
"""The keys a ``reach`` may hold."""

Vector = tuple[float, float, float]


class TargetError(InvalidValue):
    """A target refused: its one line names the key and the value.

    Attributes:
        key: the key at fault (``to``, ``point``...), or ``None``.
        value: the value as given.
        reason: what is wrong with it, without the key.
    """

    def __init__(self, reason: str, key: str | None = None, value: Any = None) -> None:
        self.key, self.value, self.reason = key, value, reason
        where = f"{key} = {poses.show_value(value)}: " if key is not None else ""
        super().__init__(f"{where}{reason}")


@dataclass(frozen=True)
class Reach:
    """A checked target.

    Attributes:
        node: the node whose point should reach the target.
        to: the target, (x, y, z) mm in the world frame.
        point: the node's point that should reach it, in the node's frame;
            ``None`` for the node's named tip, else its origin.
        level: keep the node's Z axis vertical.
        facing: the unit direction the node's X axis points to, or ``None``.
        keep: joints that stay as they are.
    """

    node: str
    to: Vector
    point: Vector | None = None
    level: bool = False
    facing: Vector | None = None
    keep: tuple[str, ...] = ()

    def as_dict(self) -> dict[str, Any]:
        """The target as a keyframe writes it (only the keys it sets)."""
        out: dict[str, Any] = {"node": self.node, "to": list(self.to)}
        if self.point is not None:
            out["point"] = list(self.point)
        if self.level:
            out["level"] = True
        if self.facing is not None:
            out["facing"] = list(self.facing)
        if self.keep:
            out["keep"] = list(self.keep)
        return out

    @property
    def label(self) -> str:
        """``gripper@(130, -30, 60)``, and ``level``/``facing`` where asked."""
        text = f"{self.node}@({', '.join(f'{c:g}' for c in self.to)})"
        if self.level:
            text += " level"
        if self.facing is not None:
            text += f" facing ({', '.join(f'{c:.3g}' for c in self.facing)})"
        return text


def vector(raw: Any, key: str) -> Vector:
    """Three finite numbers: a JSON array of numbers (or of strings holding one).

    Raises:
        TargetError: not an array of three numbers.
    """
    if not isinstance(raw, list) or len(raw) != 3:
        raise TargetError("is not an array of three numbers [x, y, z]", key, raw)
    try:
        x, y, z = (poses.parse_value(c) for c in raw)
    except ValueError as exc:
        raise TargetError(f"a coordinate {exc}", key, raw) from None
    return (x, y, z)


def parse_vector(text: str, key: str) -> Vector:
    """``"x,y,z"`` (the command line's ``--point``, ``--facing``) as three finite numbers.

    Raises:
        TargetError: not three numbers separated by commas.
    """
    parts = text.split(",")
    if len(parts) != 3:
        raise TargetError("give three numbers x,y,z", key, text)
    try:
        x, y, z = (poses.parse_value(p.strip()) for p in parts)
    except ValueError as exc:
        raise TargetError(f"a coordinate {exc}", key, text) from None
    return (x, y, z)


def direction(v: Sequence[float], key: str = "facing") -> Vector:
    """``v`` scaled to unit length.

    Raises:
        TargetError: a zero vector, which points nowhere.
    """
    length = math.sqrt(sum(float(c) * float(c) for c in v))
    if not length > 1e-12:
        raise TargetError("is the zero vector, which points nowhere", key, list(v))
    x, y, z = (float(c) / length for c in v)
    return (x, y, z)


def _flag(raw: Any, key: str) -> bool:
    if raw in (True, "true"):
        return True
    if raw in (False, "false"):
        return False
    raise TargetError("is not true or false", key, raw)


def parse(raw: Any) -> Reach:
    """The ``reach`` of a keyframe, checked.

    Args:
        raw: the JSON value of the keyframe's ``reach`` key.

    Returns:
        The target; ``facing`` made a unit vector.

    Raises:
        TargetError: not an object, an unknown or missing key, a value of the
            wrong kind (the message names the key, ``reach.to``, and the value).
    """
    if not isinstance(raw, dict):
        raise TargetError(f"is a JSON {poses.json_type(raw)}, not an object with node and to", "reach", raw)
    if poses.duplicates(raw):
        key, value = poses.duplicates(raw)[0]
        raise TargetError("the key appears twice in the target", f"reach.{key}", value)
    for key, value in raw.items():
        if key not in KEYS:
            raise TargetError(f"unknown key in a target (it has: {', '.join(KEYS)})", f"reach.{key}", value)
    for key in ("node", "to"):
        if key not in raw:
            raise TargetError(f'has no "{key}"', "reach", raw)
    node = raw["node"]
    if not isinstance(node, str) or not node:
        raise TargetError("is not a node's name", "reach.node", node)
    keep = raw.get("keep", [])
    if not isinstance(keep, list) or not all(isinstance(j, str) and j for j in keep):
        raise TargetError("is not an array of joint names", "reach.keep", keep)
    point = raw.get("point")
    facing = raw.get("facing")
    return Reach(
        node,
        vector(raw["to"], "reach.to"),
        None if point is None else vector(point, "reach.point"),
        _flag(raw.get("level", False), "reach.level"),
        None if facing is None else direction(vector(facing, "reach.facing"), "reach.facing"),
        tuple(dict.fromkeys(keep)),
    )


class Segment(Protocol):
    """The motion between two keyframes that is not a blend of joint values:
    the poses that hold a target moving on a straight line
    (:class:`armature.kinematics.animations.Line` solves each)."""

    @property
    def moving(self) -> tuple[str, ...]:
        """The parameters that change along the segment."""
        ...

    def pose(self, e: float) -> Pose:
        """The pose at the eased fraction ``e`` of the segment, 0 < e < 1."""
        ...

    def rate(self, e: float, order: int) -> Pose:
        """The derivative of :meth:`pose` in ``e`` at ``e``, of order 1 or 2 (per unit of ``e``)."""
        ...
