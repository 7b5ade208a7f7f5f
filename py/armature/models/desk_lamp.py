"""A desk lamp, the example of docs/new-model.md: the twin of ``scad/desk_lamp.scad``.

::

    M_base      = R_z(swivel)
    M_lower_arm = M_base      * T(0, 0, POST_HEIGHT) * R_y(shoulder)
    M_upper_arm = M_lower_arm * T(0, 0, ARM_LENGTH)  * R_y(elbow)
    M_shade     = M_upper_arm * T(0, 0, ARM_LENGTH)  * R_y(SHADE_TILT)
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cache

from armature.hierarchy import colors, frames
from armature.hierarchy.tree import Node
from armature.models import Model
from armature.solids.shapes import cylinder, hub, slab, union

NAME = "desk_lamp"

BASE_RADIUS = 40
BASE_HEIGHT = 8
POST_RADIUS = 6
POST_HEIGHT = 30
HINGE = (7, 14)
ARM_HUB = (6, 18)
ARM_SECTION = 8
ARM_LENGTH = 110
SHADE_TILT = 120
SHADE_NECK = (5, 14)
SHADE_CONE = (8, 30, 34)
DENSITY = 1240

Y = (0, 1, 0)
Z = (0, 0, 1)


def build(pose: Mapping[str, float]) -> Node:
    """The posed lamp: ``base(swivel) lower_arm(shoulder) upper_arm(elbow) shade()``."""
    return base(pose["swivel"], lower_arm(pose["shoulder"], upper_arm(pose["elbow"], shade())))


def base(swivel: float, *children: Node) -> Node:
    """Node ``base``: turned by ``swivel`` about Z."""
    return Node("base", (frames.turn("swivel", swivel, Z),), _base_shape, list(children), colors.of(NAME, "base"))


def lower_arm(shoulder: float, *children: Node) -> Node:
    """Node ``lower_arm``, symbol ``arm``: on the post's hinge, turned by ``shoulder`` about Y."""
    chain = (frames.translate((0, 0, POST_HEIGHT)), frames.turn("shoulder", shoulder, Y))
    return Node("lower_arm", chain, _arm_shape, list(children), colors.of(NAME, "arm"), "arm")


def upper_arm(elbow: float, *children: Node) -> Node:
    """Node ``upper_arm``, symbol ``arm``: at the lower arm's end, turned by ``elbow`` about Y."""
    chain = (frames.translate((0, 0, ARM_LENGTH)), frames.turn("elbow", elbow, Y))
    return Node("upper_arm", chain, _arm_shape, list(children), colors.of(NAME, "arm"), "arm")


def shade(*children: Node) -> Node:
    """Node ``shade``: fixed at the upper arm's end, tilted to look down."""
    chain = (frames.translate((0, 0, ARM_LENGTH)), frames.rotate((0, SHADE_TILT, 0)))
    return Node("shade", chain, _shade_shape, list(children), colors.of(NAME, "shade"))


@cache
def _base_shape():
    return union(
        cylinder(BASE_HEIGHT, BASE_RADIUS),
        cylinder(POST_HEIGHT, POST_RADIUS),
        frames.translate((0, 0, POST_HEIGHT)) * hub(*HINGE),
    )


@cache
def _arm_shape():
    return union(hub(*ARM_HUB), slab((ARM_SECTION, ARM_SECTION, ARM_LENGTH)))


@cache
def _shade_shape():
    return union(
        hub(*HINGE),
        cylinder(SHADE_NECK[1], SHADE_NECK[0]),
        frames.translate((0, 0, SHADE_NECK[1] - 1)) * cylinder(SHADE_CONE[2], r1=SHADE_CONE[0], r2=SHADE_CONE[1]),
    )


MODEL = Model(NAME, build, density=DENSITY)
