"""The humanoid of the lecture, in build123d: the twin of ``scad/humanoid.scad``.

Ten nodes, the torso the root; head, upper arms and upper legs hang from the
torso, each lower limb from its upper limb::

    M_t   = T(0, 0, HIP_HEIGHT) * R_z(torso_turn)
    M_h   = M_t   * T(0, 0, NECK_HEIGHT) * R_z(head_turn) * R_y(head_nod)
    M_lua = M_t   * T(0,  SHOULDER_OFFSET, SHOULDER_HEIGHT) * rotate([ left_shoulder_raise,  left_shoulder, 0])
    M_rua = M_t   * T(0, -SHOULDER_OFFSET, SHOULDER_HEIGHT) * rotate([-right_shoulder_raise, right_shoulder, 0])
    M_lla = M_lua * T(0, 0, -UPPER_ARM_LENGTH) * R_y(-left_elbow)      (likewise right)
    M_lul = M_t   * T(0,  HIP_OFFSET, 0) * rotate([ left_hip_raise,  left_hip, 0])
    M_rul = M_t   * T(0, -HIP_OFFSET, 0) * rotate([-right_hip_raise, right_hip, 0])
    M_lll = M_lul * T(0, 0, -UPPER_LEG_LENGTH) * R_y(left_knee)        (likewise right)

``rotate([a, b, 0])`` is OpenSCAD's extrinsic order, ``R_y(b) * R_x(a)``
(:func:`armature.hierarchy.frames.rotate`; never build123d's intrinsic ``Rot``): the
limb is raised sideways about X first, then swung about the torso's Y. Each
node's placement is written as a chain of a fixed Location and named joints
in that order (``frames.turn("left_shoulder", swing, Y)``,
``frames.turn("left_shoulder_raise", raise_, X)``: the product is
``rotate([raise, swing, 0])``; the right side's raise turns about -X); the
URDF takes its joints from the chain, a two-axis joint as two.

Sign conventions (the figure faces +X, its left is +Y, Z is up):

- ``torso_turn``: + turns the whole figure to its left (counter-clockwise
  seen from above).
- ``head_nod``: + tips the face down, - looks up. ``head_turn``: + looks to
  the figure's left. The head turns, then nods.
- ``left_shoulder``, ``right_shoulder``: - swings the arm forward and up
  (-180 is straight overhead), + back.
- ``left_shoulder_raise``, ``right_shoulder_raise``: + lifts the arm
  sideways, away from the body, on both sides (90: level with the shoulder;
  170: nearly overhead). At a raise of 90 the swing turns the arm about its
  own length, which sets the plane the elbow bends in.
- ``left_elbow``, ``right_elbow``: + bends the forearm forward; 0 is straight.
- ``left_hip``, ``right_hip``: - swings the leg forward (-90: thigh
  horizontal), + back. ``left_hip_raise``, ``right_hip_raise``: + spreads
  the leg sideways, on both sides.
- ``left_knee``, ``right_knee``: + bends the lower leg backwards; 0 is straight.

Each node function mirrors the OpenSCAD module of the same name: it takes
its joint angles and the nodes that hang from it (OpenSCAD's ``children()``)
and returns the node. The left and right limbs instance one symbol each
(``upper_arm``, ``lower_arm``, ``upper_leg``, ``lower_leg``), symmetric about
the limb's XZ plane. Joints, ranges and defaults come from the .scad file's
Customizer parameters (``armature joints humanoid``); the dimensions below
must equal the .scad file's, which the comparison holds. Standing (every
joint 0) the figure is 180 mm tall with its soles on z = 0. The colours are
the .scad file's table, ``humanoid_colours()`` (:func:`armature.hierarchy.colors.of`).
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cache
from typing import TYPE_CHECKING

from armature.hierarchy import colors, frames
from armature.hierarchy.tree import Node
from armature.models import Model
from armature.solids.shapes import cube, cylinder, ellipsoid, hub, sphere, union

if TYPE_CHECKING:
    from build123d import Shape

NAME = "humanoid"

HIP_HEIGHT = 94
HIP_OFFSET = 9
PELVIS_RADIUS = 7.5
PELVIS_WIDTH = 34
CHEST_CENTER = 28
CHEST_RADII = (12, 17, 28)
SHOULDER_HEIGHT = 51
SHOULDER_OFFSET = 20
COLLAR_RADIUS = 5
NECK_BASE = 48
NECK_HEIGHT = 66
NECK_RADIUS = 4.5
HEAD_CENTER = 8
HEAD_RADII = (10.5, 9, 12)
NOSE_POSITION = (10.5, 0, 7)
NOSE_RADIUS = 2
UPPER_ARM_LENGTH = 34
SHOULDER_BALL_RADIUS = 5.5
UPPER_ARM_RADII = (3.6, 4.6)
ELBOW_BALL_RADIUS = 4
LOWER_ARM_LENGTH = 27
LOWER_ARM_RADII = (2.8, 3.5)
HAND_RADIUS = 4
HAND_CENTER = 3
UPPER_LEG_LENGTH = 44
UPPER_LEG_RADII = (4.6, 6.5)
KNEE_BALL_RADIUS = 5
LOWER_LEG_LENGTH = 44
LOWER_LEG_RADII = (3.4, 4.6)
FOOT_SIZE = (22, 9, 6)
FOOT_HEEL = 6
DENSITY = 1240
"""kg/m^3 (PLA): the density of every part, as ``DENSITY`` in the .scad file; the URDF's and the MJCF's
masses and inertias are volume x DENSITY (:mod:`armature.robots.robot`)."""

_PALM = (0.0, 0.0, -(LOWER_ARM_LENGTH + HAND_CENTER))
_SOLE = (FOOT_SIZE[0] / 2 - FOOT_HEEL, 0.0, -(LOWER_LEG_LENGTH + FOOT_SIZE[2]))
TIPS = {"left_lower_arm": _PALM, "right_lower_arm": _PALM, "left_lower_leg": _SOLE, "right_lower_leg": _SOLE}
"""The points ``armature reach`` puts on a target (:mod:`armature.kinematics`), in the node's frame: each
hand's palm (the centre of its ball) on the forearm, each foot's sole (the middle of its underside) on the
lower leg."""

X = (1, 0, 0)
MINUS_X = (-1, 0, 0)
Y = (0, 1, 0)
MINUS_Y = (0, -1, 0)
Z = (0, 0, 1)


def build(pose: Mapping[str, float]) -> Node:
    """The posed figure: the torso with the head, two arms and two legs.

    The same tree, in the same order, as ``humanoid()`` in the .scad file.

    Args:
        pose: joint -> degrees, with every joint of the model
            (:func:`armature.hierarchy.poses.resolve` gives a checked one).

    Returns:
        The root node, ``torso``.
    """
    return humanoid(pose)


def humanoid(pose: Mapping[str, float], prefix: str = "") -> Node:
    """``humanoid(..., prefix)`` of the .scad file: the figure, every node and
    joint name prefixed (a scene's ``"figure0_"``; the joints keep the
    humanoid's names as their parameters).

    Args:
        pose: joint -> degrees, every joint of the humanoid.
        prefix: put before every node and joint name.

    Returns:
        The root node, ``<prefix>torso``.
    """
    return torso(
        pose["torso_turn"],
        head(pose["head_nod"], pose["head_turn"], prefix=prefix),
        left_upper_arm(
            pose["left_shoulder"],
            pose["left_shoulder_raise"],
            left_lower_arm(pose["left_elbow"], prefix=prefix),
            prefix=prefix,
        ),
        right_upper_arm(
            pose["right_shoulder"],
            pose["right_shoulder_raise"],
            right_lower_arm(pose["right_elbow"], prefix=prefix),
            prefix=prefix,
        ),
        left_upper_leg(
            pose["left_hip"], pose["left_hip_raise"], left_lower_leg(pose["left_knee"], prefix=prefix), prefix=prefix
        ),
        right_upper_leg(
            pose["right_hip"],
            pose["right_hip_raise"],
            right_lower_leg(pose["right_knee"], prefix=prefix),
            prefix=prefix,
        ),
        prefix=prefix,
    )


def torso(turn: float, *children: Node, prefix: str = "") -> Node:
    """Node ``torso``, the root (``M_t``): lifted to stand on z = 0, turned by ``turn`` about Z.

    Args:
        turn: turn about the vertical axis, degrees; positive turns left.
        *children: the nodes that hang from the torso.
        prefix: put before the node and joint names (a scene\'s ``"figure0_"``).
    """
    chain = (frames.translate((0, 0, HIP_HEIGHT)), frames.turn(f"{prefix}torso_turn", turn, Z, parameter="torso_turn"))
    return Node(f"{prefix}torso", chain, _torso_shape, list(children), colors.of(NAME, "torso"), "torso")


def head(nod: float, turn: float, *children: Node, prefix: str = "") -> Node:
    """Node ``head``: on the neck pivot, turned about Z, then nodded about Y.

    Args:
        nod: nod about Y, degrees; positive tips the face down.
        turn: turn about Z, degrees; positive looks to the figure's left.
        *children: the nodes that hang from the head.
        prefix: put before the node and joint names (a scene\'s ``"figure0_"``).
    """
    chain = (
        frames.translate((0, 0, NECK_HEIGHT)),
        frames.turn(f"{prefix}head_turn", turn, Z, parameter="head_turn"),
        frames.turn(f"{prefix}head_nod", nod, Y, parameter="head_nod"),
    )
    return Node(f"{prefix}head", chain, _head_shape, list(children), colors.of(NAME, "head"), "head")


def left_upper_arm(swing: float, raise_: float, *children: Node, prefix: str = "") -> Node:
    """Node ``left_upper_arm`` (symbol ``upper_arm``): on the left shoulder, ``rotate([raise, swing, 0])``.

    Args:
        swing: swing about Y, degrees; negative swings the arm forward.
        raise_: raise about X, degrees; positive lifts it away from the body.
        *children: the nodes that hang from it (the lower arm).
        prefix: put before the node and joint names (a scene\'s ``"figure0_"``).
    """
    chain = (
        frames.translate((0, SHOULDER_OFFSET, SHOULDER_HEIGHT)),  # rotate([raise, swing, 0])
        frames.turn(f"{prefix}left_shoulder", swing, Y, parameter="left_shoulder"),
        frames.turn(f"{prefix}left_shoulder_raise", raise_, X, parameter="left_shoulder_raise"),
    )
    return Node(
        f"{prefix}left_upper_arm", chain, _upper_arm_shape, list(children), colors.of(NAME, "upper_arm"), "upper_arm"
    )


def left_lower_arm(elbow: float, *children: Node, prefix: str = "") -> Node:
    """Node ``left_lower_arm`` (symbol ``lower_arm``): at the elbow, bent about Y.

    Args:
        elbow: elbow bend, degrees; positive bends the forearm forward.
        *children: the nodes that hang from it.
        prefix: put before the node and joint names (a scene\'s ``"figure0_"``).
    """
    chain = (
        frames.translate((0, 0, -UPPER_ARM_LENGTH)),
        frames.turn(f"{prefix}left_elbow", elbow, MINUS_Y, parameter="left_elbow"),
    )
    return Node(
        f"{prefix}left_lower_arm", chain, _lower_arm_shape, list(children), colors.of(NAME, "lower_arm"), "lower_arm"
    )


def right_upper_arm(swing: float, raise_: float, *children: Node, prefix: str = "") -> Node:
    """Node ``right_upper_arm`` (symbol ``upper_arm``): the mirror image, ``rotate([-raise, swing, 0])``.

    Args:
        swing: swing about Y, degrees; negative swings the arm forward.
        raise_: raise, degrees; positive lifts it away from the body (towards -Y).
        *children: the nodes that hang from it (the lower arm).
        prefix: put before the node and joint names (a scene\'s ``"figure0_"``).
    """
    chain = (
        frames.translate((0, -SHOULDER_OFFSET, SHOULDER_HEIGHT)),  # rotate([-raise, swing, 0])
        frames.turn(f"{prefix}right_shoulder", swing, Y, parameter="right_shoulder"),
        frames.turn(f"{prefix}right_shoulder_raise", raise_, MINUS_X, parameter="right_shoulder_raise"),
    )
    return Node(
        f"{prefix}right_upper_arm", chain, _upper_arm_shape, list(children), colors.of(NAME, "upper_arm"), "upper_arm"
    )


def right_lower_arm(elbow: float, *children: Node, prefix: str = "") -> Node:
    """Node ``right_lower_arm`` (symbol ``lower_arm``): at the elbow, bent about Y.

    Args:
        elbow: elbow bend, degrees; positive bends the forearm forward.
        *children: the nodes that hang from it.
        prefix: put before the node and joint names (a scene\'s ``"figure0_"``).
    """
    chain = (
        frames.translate((0, 0, -UPPER_ARM_LENGTH)),
        frames.turn(f"{prefix}right_elbow", elbow, MINUS_Y, parameter="right_elbow"),
    )
    return Node(
        f"{prefix}right_lower_arm", chain, _lower_arm_shape, list(children), colors.of(NAME, "lower_arm"), "lower_arm"
    )


def left_upper_leg(swing: float, raise_: float, *children: Node, prefix: str = "") -> Node:
    """Node ``left_upper_leg`` (symbol ``upper_leg``): on the left hip joint, ``rotate([raise, swing, 0])``.

    Args:
        swing: swing about Y, degrees; negative swings the leg forward.
        raise_: spread about X, degrees; positive moves the leg away from the body.
        *children: the nodes that hang from it (the lower leg).
        prefix: put before the node and joint names (a scene\'s ``"figure0_"``).
    """
    chain = (
        frames.translate((0, HIP_OFFSET, 0)),  # rotate([raise, swing, 0])
        frames.turn(f"{prefix}left_hip", swing, Y, parameter="left_hip"),
        frames.turn(f"{prefix}left_hip_raise", raise_, X, parameter="left_hip_raise"),
    )
    return Node(
        f"{prefix}left_upper_leg", chain, _upper_leg_shape, list(children), colors.of(NAME, "upper_leg"), "upper_leg"
    )


def left_lower_leg(knee: float, *children: Node, prefix: str = "") -> Node:
    """Node ``left_lower_leg`` (symbol ``lower_leg``): at the knee, bent about Y.

    Args:
        knee: knee bend, degrees; positive bends the lower leg backwards.
        *children: the nodes that hang from it.
        prefix: put before the node and joint names (a scene\'s ``"figure0_"``).
    """
    chain = (
        frames.translate((0, 0, -UPPER_LEG_LENGTH)),
        frames.turn(f"{prefix}left_knee", knee, Y, parameter="left_knee"),
    )
    return Node(
        f"{prefix}left_lower_leg", chain, _lower_leg_shape, list(children), colors.of(NAME, "lower_leg"), "lower_leg"
    )


def right_upper_leg(swing: float, raise_: float, *children: Node, prefix: str = "") -> Node:
    """Node ``right_upper_leg`` (symbol ``upper_leg``): the mirror image, ``rotate([-raise, swing, 0])``.

    Args:
        swing: swing about Y, degrees; negative swings the leg forward.
        raise_: spread, degrees; positive moves the leg away from the body (-Y).
        *children: the nodes that hang from it (the lower leg).
        prefix: put before the node and joint names (a scene\'s ``"figure0_"``).
    """
    chain = (
        frames.translate((0, -HIP_OFFSET, 0)),  # rotate([-raise, swing, 0])
        frames.turn(f"{prefix}right_hip", swing, Y, parameter="right_hip"),
        frames.turn(f"{prefix}right_hip_raise", raise_, MINUS_X, parameter="right_hip_raise"),
    )
    return Node(
        f"{prefix}right_upper_leg", chain, _upper_leg_shape, list(children), colors.of(NAME, "upper_leg"), "upper_leg"
    )


def right_lower_leg(knee: float, *children: Node, prefix: str = "") -> Node:
    """Node ``right_lower_leg`` (symbol ``lower_leg``): at the knee, bent about Y.

    Args:
        knee: knee bend, degrees; positive bends the lower leg backwards.
        *children: the nodes that hang from it.
        prefix: put before the node and joint names (a scene\'s ``"figure0_"``).
    """
    chain = (
        frames.translate((0, 0, -UPPER_LEG_LENGTH)),
        frames.turn(f"{prefix}right_knee", knee, Y, parameter="right_knee"),
    )
    return Node(
        f"{prefix}right_lower_leg", chain, _lower_leg_shape, list(children), colors.of(NAME, "lower_leg"), "lower_leg"
    )


def _limb(length: float, radii: tuple[float, float]) -> Shape:
    """``_limb(length, [r_low, r_high])`` of the .scad file: a cone from z = -length up to 0."""
    return frames.translate((0, 0, -length)) * cylinder(length, r1=radii[0], r2=radii[1])


@cache
def _torso_shape() -> Shape:
    """Pelvis cylinder, chest ellipsoid, collar bar and neck, in the torso's frame."""
    return union(
        hub(PELVIS_RADIUS, PELVIS_WIDTH),
        frames.translate((0, 0, CHEST_CENTER)) * ellipsoid(CHEST_RADII),
        frames.translate((0, 0, SHOULDER_HEIGHT)) * hub(COLLAR_RADIUS, 2 * SHOULDER_OFFSET),
        frames.translate((0, 0, NECK_BASE)) * cylinder(NECK_HEIGHT - NECK_BASE, NECK_RADIUS),
    )


@cache
def _head_shape() -> Shape:
    """Skull ellipsoid and nose, in the head's frame (origin on the neck pivot)."""
    return union(
        frames.translate((0, 0, HEAD_CENTER)) * ellipsoid(HEAD_RADII),
        frames.translate(NOSE_POSITION) * sphere(NOSE_RADIUS),
    )


@cache
def _upper_arm_shape() -> Shape:
    """The symbol ``upper_arm``: shoulder ball, tapered arm, elbow ball, hanging along -Z."""
    return union(
        sphere(SHOULDER_BALL_RADIUS),
        _limb(UPPER_ARM_LENGTH, UPPER_ARM_RADII),
        frames.translate((0, 0, -UPPER_ARM_LENGTH)) * sphere(ELBOW_BALL_RADIUS),
    )


@cache
def _lower_arm_shape() -> Shape:
    """The symbol ``lower_arm``: tapered forearm and a ball of a hand, hanging along -Z."""
    return union(
        _limb(LOWER_ARM_LENGTH, LOWER_ARM_RADII),
        frames.translate((0, 0, -(LOWER_ARM_LENGTH + HAND_CENTER))) * sphere(HAND_RADIUS),
    )


@cache
def _upper_leg_shape() -> Shape:
    """The symbol ``upper_leg``: tapered thigh and the knee ball, hanging along -Z."""
    return union(
        _limb(UPPER_LEG_LENGTH, UPPER_LEG_RADII),
        frames.translate((0, 0, -UPPER_LEG_LENGTH)) * sphere(KNEE_BALL_RADIUS),
    )


@cache
def _lower_leg_shape() -> Shape:
    """The symbol ``lower_leg``: tapered shin and a block of a foot, pointing forward (+X)."""
    return union(
        _limb(LOWER_LEG_LENGTH, LOWER_LEG_RADII),
        frames.translate((-FOOT_HEEL, -FOOT_SIZE[1] / 2, -(LOWER_LEG_LENGTH + FOOT_SIZE[2]))) * cube(FOOT_SIZE),
    )


MODEL = Model(NAME, build, density=DENSITY, tips=TIPS)
"""What the kit reads of this model (:class:`armature.models.Model`)."""
