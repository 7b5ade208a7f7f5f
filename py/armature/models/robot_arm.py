"""The robot arm of the lecture, in build123d: the twin of ``scad/robot_arm.scad``.

::

    M_base    = R_z(theta)
    M_lower   = M_base  * T(0, 0, SHOULDER_HEIGHT) * R_y(phi)
    M_upper   = M_lower * T(0, ELBOW_OFFSET, LOWER_ARM_LENGTH) * R_y(psi)
    M_gripper = M_upper * T(0, 0, UPPER_ARM_LENGTH + FLANGE_HEIGHT - GRIPPER_INSET) * rotate([90, -90, 0])

Each node function mirrors the OpenSCAD module of the same name: it takes
the joint angle and the nodes that hang from it (OpenSCAD's ``children()``)
and returns the node, its placement written as a chain of fixed Locations
and named joints (``frames.turn("phi", phi, Y)`` is ``rotate([0, phi, 0])``),
from which the URDF takes its joints. Joints, ranges and defaults come from the .scad file's
Customizer parameters (``armature joints robot_arm``); the dimensions below
must equal the .scad file's, which the comparison holds. The colours are the
.scad file's table, ``robot_arm_colours()`` (:func:`armature.hierarchy.colors.of`).
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cache

from armature.hierarchy import colors, frames
from armature.hierarchy.tree import Node
from armature.models import Model
from armature.solids.shapes import cube, cylinder, hub, slab, union

NAME = "robot_arm"

BASE_RADIUS = 45
BASE_PLATE_HEIGHT = 12
TURRET_SIZE = (50, 40, 16)
SHOULDER_HEIGHT = 56
SHOULDER_HUB_RADIUS = 12
SHOULDER_HUB_WIDTH = 23
CHEEK_SIZE = (26, 6, 44)
CHEEK_Y = 14
LOWER_ARM_LENGTH = 100
LOWER_ARM_SECTION = (16, 18)
ELBOW_HUB_RADIUS = 10
ELBOW_HUB_WIDTH = 20
ELBOW_OFFSET = 14.5
ELBOW_PIN_RADIUS = 4
UPPER_ARM_LENGTH = 80
UPPER_ARM_SECTION = (12, 10)
UPPER_HUB_RADIUS = 9
FLANGE_RADIUS = 8
FLANGE_HEIGHT = 6
PALM_SIZE = (10, 36, 14)
FINGER_SIZE = (28, 5, 10)
GRIP_OPENING = 16
GRIPPER_INSET = 1
DENSITY = 1240
"""kg/m^3 (PLA): the density of every part, as ``DENSITY`` in the .scad file; the URDF's and the MJCF's
masses and inertias are volume x DENSITY (:mod:`armature.robots.robot`)."""

TIPS = {"gripper": (PALM_SIZE[0] + FINGER_SIZE[0], 0.0, 0.0)}
"""The points ``armature reach`` puts on a target (:mod:`armature.kinematics`), in the node's frame: the
gripper's fingertips, midway between the two fingers' ends."""

Y = (0, 1, 0)
Z = (0, 0, 1)


def build(pose: Mapping[str, float]) -> Node:
    """The posed arm: ``base(theta) lower_arm(phi) upper_arm(psi) gripper()``.

    Args:
        pose: joint -> degrees, with ``theta``, ``phi`` and ``psi``
            (:func:`armature.hierarchy.poses.resolve` gives a checked one).

    Returns:
        The root node, ``base``.
    """
    return base(pose["theta"], lower_arm(pose["phi"], upper_arm(pose["psi"], gripper())))


def base(theta: float, *children: Node) -> Node:
    """Node ``base``: turned by ``theta`` about Z."""
    return Node("base", (frames.turn("theta", theta, Z),), _base_shape, list(children), colors.of(NAME, "base"))


def lower_arm(phi: float, *children: Node) -> Node:
    """Node ``lower_arm``: at the shoulder axis on the base, turned by ``phi`` about Y."""
    chain = (frames.translate((0, 0, SHOULDER_HEIGHT)), frames.turn("phi", phi, Y))
    return Node("lower_arm", chain, _lower_arm_shape, list(children), colors.of(NAME, "lower_arm"))


def upper_arm(psi: float, *children: Node) -> Node:
    """Node ``upper_arm``: at the elbow, beside the lower arm, turned by ``psi`` about Y."""
    chain = (frames.translate((0, ELBOW_OFFSET, LOWER_ARM_LENGTH)), frames.turn("psi", psi, Y))
    return Node("upper_arm", chain, _upper_arm_shape, list(children), colors.of(NAME, "upper_arm"))


def gripper(*children: Node) -> Node:
    """Node ``gripper``: fixed on the flange; its frame has X forward, Y across the jaws."""
    loc = frames.translate((0, 0, UPPER_ARM_LENGTH + FLANGE_HEIGHT - GRIPPER_INSET)) * frames.rotate((90, -90, 0))
    return Node("gripper", loc, _gripper_shape, list(children), colors.of(NAME, "gripper"))


@cache
def _base_shape():
    pieces = [
        cylinder(BASE_PLATE_HEIGHT, BASE_RADIUS),
        frames.translate((0, 0, BASE_PLATE_HEIGHT + TURRET_SIZE[2] / 2)) * cube(TURRET_SIZE, center=True),
    ]
    for side in (-1, 1):
        y = side * CHEEK_Y
        pieces.append(frames.translate((0, y, BASE_PLATE_HEIGHT + TURRET_SIZE[2] - 1)) * slab(CHEEK_SIZE))
        pieces.append(frames.translate((0, y, SHOULDER_HEIGHT)) * hub(CHEEK_SIZE[0] / 2, CHEEK_SIZE[1]))
    return union(pieces)


@cache
def _lower_arm_shape():
    pin_w = ELBOW_OFFSET + UPPER_ARM_SECTION[1]
    return union(
        hub(SHOULDER_HUB_RADIUS, SHOULDER_HUB_WIDTH),
        slab((LOWER_ARM_SECTION[0], LOWER_ARM_SECTION[1], LOWER_ARM_LENGTH)),
        frames.translate((0, 0, LOWER_ARM_LENGTH)) * hub(ELBOW_HUB_RADIUS, ELBOW_HUB_WIDTH),
        frames.translate((0, pin_w / 2, LOWER_ARM_LENGTH)) * hub(ELBOW_PIN_RADIUS, pin_w),
    )


@cache
def _upper_arm_shape():
    return union(
        hub(UPPER_HUB_RADIUS, UPPER_ARM_SECTION[1]),
        slab((UPPER_ARM_SECTION[0], UPPER_ARM_SECTION[1], UPPER_ARM_LENGTH)),
        frames.translate((0, 0, UPPER_ARM_LENGTH)) * cylinder(FLANGE_HEIGHT, FLANGE_RADIUS),
    )


@cache
def _gripper_shape():
    pieces = [frames.translate((0, -PALM_SIZE[1] / 2, -PALM_SIZE[2] / 2)) * cube(PALM_SIZE)]
    for side in (-1, 1):
        y = side * (GRIP_OPENING + FINGER_SIZE[1]) / 2 - FINGER_SIZE[1] / 2
        pieces.append(frames.translate((PALM_SIZE[0], y, -FINGER_SIZE[2] / 2)) * cube(FINGER_SIZE))
    return union(pieces)


MODEL = Model(NAME, build, density=DENSITY, tips=TIPS)
"""What the kit reads of this model (:class:`armature.models.Model`)."""
