"""A figure carrying a tray, in build123d: the twin of ``scad/tray.scad``.

::

    M_tray   = M_right_lower_arm * T(0, 0, -(LOWER_ARM_LENGTH + HAND_CENTER)) * R_y(wrist)
               * T(TRAY_REACH, 0, HAND_RADIUS - TRAY_SINK)
    M_object = M_tray * T(x, y, TRAY_THICKNESS - SINK)      (teapot, cup0, cup1, plate)

The figure is :mod:`armature.models.humanoid`'s, its node functions composed
here with the tray hanging from the right forearm (the humanoid's own
``humanoid()`` hangs nothing from a hand). Its nodes keep the humanoid's
names (the empty prefix): each of its joints is a Customizer parameter of
``scad/tray.scad`` of the same name, so the URDF's joints are the sliders.
The tray is level when ``wrist = right_elbow - right_shoulder`` (and the
right shoulder's raise is 0); the objects are children of the tray, placed
on its floor, so they go wherever it goes.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cache

from armature.hierarchy import colors, frames
from armature.hierarchy.tree import Node
from armature.models import Model
from armature.models import humanoid as h
from armature.solids.shapes import cylinder, teapot, tube, union

NAME = "tray"

DENSITY = 1240
"""kg/m^3 (PLA): the figure's and the tray's, as scad/tray.scad's DENSITY (the URDF's and the MJCF's masses)."""
TRAY_RADIUS = 24
TRAY_THICKNESS = 1.5
TRAY_RIM = (3, 1.5)
TRAY_REACH = 14
TRAY_SINK = 0.5
SINK = 0.5
TEAPOT_SIZE = 6
TEAPOT_AT = (7, -7)
CUP_RADIUS = 3.2
CUP_WALL = 0.6
CUP_HEIGHT = 5
CUP_BOTTOM = 0.8
CUPS_AT = ((-6, 11), (6, 12))
PLATE_RADIUS = 6
PLATE_HEIGHT = 0.8
PLATE_AT = (-10, -7)

TIPS = h.TIPS
"""The figure's hands and feet (:data:`armature.models.humanoid.TIPS`); the tray reaches with its origin,
the middle of its underside."""

Y = (0, 1, 0)


def build(pose: Mapping[str, float]) -> Node:
    """The posed scene: ``tray_scene()``, the figure with the tray in its right hand.

    Args:
        pose: every humanoid joint and ``wrist``, degrees
            (:func:`armature.hierarchy.poses.resolve` gives a checked one).

    Returns:
        The root node, ``torso``.
    """
    objects = [
        on_tray("teapot", TEAPOT_AT, _teapot_shape),
        *(on_tray(f"cup{i}", at, _cup_shape, "cup") for i, at in enumerate(CUPS_AT)),
        on_tray("plate", PLATE_AT, _plate_shape),
    ]
    return h.torso(
        pose["torso_turn"],
        h.head(pose["head_nod"], pose["head_turn"]),
        h.left_upper_arm(pose["left_shoulder"], pose["left_shoulder_raise"], h.left_lower_arm(pose["left_elbow"])),
        h.right_upper_arm(
            pose["right_shoulder"],
            pose["right_shoulder_raise"],
            h.right_lower_arm(pose["right_elbow"], tray(pose["wrist"], *objects)),
        ),
        h.left_upper_leg(pose["left_hip"], pose["left_hip_raise"], h.left_lower_leg(pose["left_knee"])),
        h.right_upper_leg(pose["right_hip"], pose["right_hip_raise"], h.right_lower_leg(pose["right_knee"])),
    )


def tray(wrist: float, *children: Node) -> Node:
    """Node ``tray``: at the hand of the right forearm, turned by ``wrist``
    about Y, its floor on the hand ball, its centre :data:`TRAY_REACH` ahead."""
    chain = (
        frames.translate((0, 0, -(h.LOWER_ARM_LENGTH + h.HAND_CENTER))),
        frames.turn("wrist", wrist, Y),
        frames.translate((TRAY_REACH, 0, h.HAND_RADIUS - TRAY_SINK)),
    )
    return Node("tray", chain, _tray_shape, list(children), colors.of(NAME, "tray"))


def on_tray(name: str, at: tuple[float, float], shape, symbol: str = "") -> Node:
    """A node fixed on the tray's floor at ``at`` (x, y), sunk :data:`SINK` into it, in its symbol's colour
    (``tray_colours()`` of scad/tray.scad)."""
    return Node(
        name,
        frames.translate((at[0], at[1], TRAY_THICKNESS - SINK)),
        shape,
        [],
        colors.of(NAME, symbol or name),
        symbol,
    )


@cache
def _tray_shape():
    return union(cylinder(TRAY_THICKNESS, TRAY_RADIUS), tube(TRAY_RIM[0], TRAY_RADIUS, TRAY_RADIUS - TRAY_RIM[1]))


@cache
def _teapot_shape():
    return teapot(TEAPOT_SIZE)


@cache
def _cup_shape():
    return union(tube(CUP_HEIGHT, CUP_RADIUS, CUP_RADIUS - CUP_WALL), cylinder(CUP_BOTTOM, CUP_RADIUS - CUP_WALL + 0.5))


@cache
def _plate_shape():
    return cylinder(PLATE_HEIGHT, PLATE_RADIUS)


MODEL = Model(NAME, build, density=DENSITY, tips=TIPS)
"""What the kit reads of this model (:class:`armature.models.Model`)."""
