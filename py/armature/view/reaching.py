"""A dragged part's chain solved for the browser page: the server's ``POST /api/reach``.

A shift-drag on a part in the page sends ``{"node", "to": [x, y, z], "pose"}``
(:func:`reach`): the node the pointer grabbed, where its point should be (mm,
world frame, Z up) and the page's pose to start from. The pose is checked
exactly as a save checks a set (:func:`armature.hierarchy.poses.validate`:
known parameters, numbers within their sliders), the target as a target
keyframe's (:func:`armature.hierarchy.targets.vector`), and the chain is solved
by the kit's solver (:func:`armature.kinematics.solver.solve`) from that pose,
the node's point its named tip where the model gives one, else its origin, as
``armature reach`` does by default. Starting from the page's pose keeps a drag
on one family of answers: each answer is near the one before.

An unreachable target is not an error of the request: the pointer went past
what the chain reaches, and the chain should stretch towards it. It is
answered (200) with ``reached: false``, the nearest point found, its
distance and the pose that reaches it, and the refusal's one line as
``message``; a request that is wrong (an unknown node or key, a node no joint
moves, a value that is not a number, a pose past a slider) raises, and the
server answers 400 with its one line.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from armature.hierarchy import poses, targets
from armature.kinematics import solver

MAX_BODY = 4 * 1024
"""Bytes: the largest request body of a reach (a whole pose of any model is well under 1 KiB)."""

KEYS = ("node", "to", "pose")
"""The keys a reach request holds (all required)."""


def reach(model: str, request: Mapping[str, Any]) -> dict[str, Any]:
    """Solve ``request``'s node of ``model`` for its target, from its pose.

    Args:
        model: the model the page shows.
        request: the body of ``POST /api/reach``: ``{"node": name, "to": [x, y, z], "pose": {parameter:
            value}}``; the pose's values are numbers or strings holding one, as a pose file's.

    Returns:
        ``{"reached", "node", "target", "point", "residual", "pose", "changed"}``: whether the point
        reaches the target (within :data:`armature.kinematics.solver.TOLERANCE`), the target (x, y, z) mm,
        the point where the answered pose puts the node's tip (the nearest point found where the target is
        out of reach), its distance from the target (mm), the whole answered pose (parameter -> value,
        rounded as a pose file holds it, every value within its slider) and the joints it changed; with
        ``reached: false`` also ``"message"``, the one line ``armature reach`` refuses it with.

    Raises:
        armature.hierarchy.targets.TargetError: a key missing or unknown, a node that is not a name, a
            target that is not three finite numbers, a pose that is not an object.
        armature.hierarchy.poses.PoseError: the pose refused as a save refuses a set (an unknown
            parameter, a value that is not a number or is past its slider).
        armature.kinematics.chain.UnknownNode: no such node.
        armature.kinematics.chain.NoJoint: no joint of the Customizer moves the node.
        armature.errors.Refused: the node's placement follows a parameter other than through its joints.
    """
    for key in request:
        if key not in KEYS:
            raise targets.TargetError(f"is not a key of a reach (it takes {', '.join(KEYS)})", key, request[key])
    for key in KEYS:
        if key not in request:
            raise targets.TargetError(f"a reach needs {', '.join(KEYS)}; {key!r} is missing")
    node, raw_pose = request["node"], request["pose"]
    if not isinstance(node, str) or not node:
        raise targets.TargetError("is not the name of a node", "node", node)
    to = targets.vector(request["to"], "to")
    if not isinstance(raw_pose, dict):
        raise targets.TargetError("is not an object of parameter -> value", "pose", raw_pose)
    start = poses.validate(model, "pose", raw_pose, Path(f"{model} reach"))
    try:
        found = solver.solve(model, node, to, start)
    except solver.Unreachable as exc:
        return {
            "reached": False,
            "node": node,
            "target": list(to),
            "point": list(exc.nearest),
            "residual": exc.distance,
            "pose": dict(exc.pose),
            "changed": [name for name, value in exc.pose.items() if value != start[name]],
            "message": str(exc),
        }
    return {
        "reached": True,
        "node": node,
        "target": list(found.target),
        "point": list(found.point),
        "residual": found.residual,
        "pose": dict(found.pose),
        "changed": list(found.changed),
    }
