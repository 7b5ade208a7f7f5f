"""A crowd doing a stadium wave in build123d: the twin of ``scad/crowd.scad``.

::

    M_figure<i> = T(-row(i) * spacing, column(i) * spacing, 0)
    column(i)   = i % COLUMNS, row(i) = i // COLUMNS            (row by row)
    arms(i)     = WAVE_SWING * sin(clamp(phase - column(i) * WAVE_STEP, 0, 180))
    figure i    = humanoid(left_shoulder = -arms(i), right_shoulder = -arms(i))

The lecture's array of one symbol, the humanoid of
:mod:`armature.models.humanoid`, each instance in its own pose: ``count``
figures, :data:`COLUMNS` to a row, facing +X; as the wave (``phase``,
degrees) passes a column, its figures swing both arms forward and up and
down again. Every node name is prefixed ``figure<i>_``; the figures share
the humanoid's six shapes (its symbols), built once.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from armature.hierarchy import frames
from armature.hierarchy.frames import Joint
from armature.hierarchy.tree import Node, instance_array
from armature.models import Model
from armature.models import humanoid as _humanoid

NAME = "crowd"

COLUMNS = 40
"""Figures to a row."""
WAVE_STEP = 20.0
"""Phase (degrees) from one column to the next."""
WAVE_SWING = 170.0
"""The arms' forward swing at the crest, degrees (180: straight up)."""


INSTANCES = {
    "count": "count",
    "name": ["figure", {"formula": "i"}],
    "place": [["*", -1, ["floor", ["/", "i", COLUMNS]], "spacing"], ["*", ["mod", "i", COLUMNS], "spacing"], 0],
}
"""The layout as formulas for the browser page (:mod:`armature.view.description`): ``count`` figures,
``figure<i>`` at ``(-row(i) * spacing, column(i) * spacing, 0)``, as :func:`crowd` places them."""


def joint_formula(joint: Joint) -> list | float:
    """A figure's joint as a formula of ``phase`` and the instance's index ``i`` for the browser page
    (:mod:`armature.view.description`): both shoulders ``-wave_swing(phase, i % COLUMNS)``
    (:func:`wave_swing`, :func:`figure_pose`), every other joint 0."""
    if joint.parameter not in ("left_shoulder", "right_shoulder"):
        return 0.0
    reached = ["-", "phase", ["*", ["mod", "i", COLUMNS], WAVE_STEP]]
    return ["*", -WAVE_SWING, ["sin", ["min", ["max", reached, 0.0], 180.0]]]


def wave_swing(phase: float, column: int) -> float:
    """``wave_swing(phase, column)`` of the .scad file: the forward swing of a
    figure's arms, degrees: 0 until the wave reaches the column, then
    ``WAVE_SWING * sin()`` over 180 degrees of phase, then 0 again.

    Args:
        phase: how far the wave has run, degrees.
        column: the figure's column, 0 first.
    """
    return WAVE_SWING * math.sin(math.radians(min(max(phase - column * WAVE_STEP, 0.0), 180.0)))


def figure_pose(phase: float, column: int) -> dict[str, float]:
    """The humanoid pose of a figure in ``column``: every joint 0 but both
    shoulders, swung forward (negative) by :func:`wave_swing`."""
    pose = dict.fromkeys(_HUMANOID_JOINTS, 0.0)
    pose["left_shoulder"] = pose["right_shoulder"] = -wave_swing(phase, column)
    return pose


_HUMANOID_JOINTS = (
    "torso_turn",
    "head_nod",
    "head_turn",
    "left_shoulder",
    "left_shoulder_raise",
    "left_elbow",
    "right_shoulder",
    "right_shoulder_raise",
    "right_elbow",
    "left_hip",
    "left_hip_raise",
    "left_knee",
    "right_hip",
    "right_hip_raise",
    "right_knee",
)


def freecad_joint(joint: Joint, node_name: str) -> str | float:
    """A figure's joint in the FreeCAD document (:mod:`armature.freecad.plan`): both shoulders swing with the
    ``Pose`` sheet's ``phase`` as :func:`wave_swing` says for the figure's column; every other joint is 0."""
    index = int(node_name.split("_", 1)[0].removeprefix("figure"))
    if joint.parameter in ("left_shoulder", "right_shoulder"):
        clamp = f"max(0; min(180; Pose.phase - {index % COLUMNS * WAVE_STEP!r}))"
        return f"-{WAVE_SWING!r} * sin({clamp} * 1 deg)"
    return 0.0


def build(pose: Mapping[str, float]) -> Node:
    """The posed crowd: ``crowd(count, spacing, phase)``.

    Args:
        pose: ``count``, ``spacing`` (mm) and ``phase`` (degrees)
            (:func:`armature.hierarchy.poses.resolve` gives a checked one).

    Returns:
        The root node, ``crowd``.
    """
    return crowd(int(pose["count"]), pose["spacing"], pose["phase"])


def crowd(count: int, spacing: float, phase: float) -> Node:
    """Node ``crowd``, the scene's frame, and ``count`` figures on a grid.

    Node ``figure<i>`` (symbol ``figure``, no geometry) is the i-th instance
    transform, ``-row * spacing`` along X and ``column * spacing`` along Y;
    the humanoid hangs from it in its column's pose.

    Args:
        count: number of figures (at least 1).
        spacing: distance between neighbouring figures, mm.
        phase: how far the wave has run, degrees.

    Returns:
        The root node, ``crowd``.

    Raises:
        ValueError: ``count`` below 1.
    """
    return instance_array(
        "crowd",
        "figure",
        count,
        lambda i: frames.translate((-(i // COLUMNS) * spacing, (i % COLUMNS) * spacing, 0)),
        lambda i, prefix: _humanoid.humanoid(figure_pose(phase, i % COLUMNS), prefix=prefix),
    )


MODEL = Model(NAME, build, freecad_joint=freecad_joint, instances=INSTANCES, joint_formula=joint_formula)
"""What the kit reads of this model (:class:`armature.models.Model`)."""
