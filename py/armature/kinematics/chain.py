"""The chain of a node: the joints from the root of a model's tree to it, as plain numbers.

A node's world matrix is the product of the chains of the nodes from the root
down to it (:class:`armature.hierarchy.tree.Node`: fixed Places and Joints,
parent side first). :func:`of` takes that product apart once: the fixed
factors between two moving joints multiplied into one, each moving joint kept
as its axis and the Customizer parameter that drives it (``value = ratio *
parameter``). :meth:`Chain.measure` then multiplies the same factors at any
values of the parameters without building a tree, and differentiates them
analytically: a revolute joint at origin ``o`` about the world axis ``w``
moves a point ``p`` by ``w x (p - o)`` per radian and turns a direction ``u``
by ``w x u``; a prismatic one moves a point by ``w`` per millimetre.

The numbers are Python floats, not numpy arrays: a chain is 1 to 6 joints,
and at that size numpy's cost per call (about a microsecond) outweighs its
arithmetic (bench/reach.py measures a solve).

The moving joints are those driven by a slider of the Customizer's Joints
tab (:func:`armature.hierarchy.joints.joints`) that is not kept; every other
factor is frozen at the pose the chain is made from. A chain is checked once
against a tree built afresh at other values of its joints, so a placement
that follows a parameter other than through its joints is refused, not
solved wrong.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from armature import models
from armature.errors import Refused, UnknownName
from armature.hierarchy import joints
from armature.hierarchy.frames import Joint
from armature.hierarchy.poses import Pose
from armature.hierarchy.tree import Node, world_matrices_recursive

DEG = math.pi / 180.0

Vec = tuple[float, float, float]
Mat = tuple[float, float, float, float, float, float, float, float, float]
"""A 3 x 3 rotation, row by row."""


class NoJoint(Refused):
    """A node that no joint of the Customizer moves (or only kept ones)."""


class UnknownNode(UnknownName):
    """A node that is not in the model's tree."""


class UnknownJoint(UnknownName):
    """A joint to keep that is not one of the model's."""


@dataclass(frozen=True)
class Link:
    """One moving joint of a chain, and the fixed factors after it.

    Attributes:
        axis: the joint's unit axis, in the frame it acts in.
        parameter: the index of the parameter that drives it (:attr:`Chain.names`).
        scale: the joint's motion per unit of the parameter: its ratio, in
            radians per degree for a turn, millimetres for a slide.
        prismatic: a slide rather than a turn.
        rotation: the rotation of the fixed factors after the joint, up to the next joint or the node.
        offset: their translation, mm.
    """

    axis: Vec
    parameter: int
    scale: float
    prismatic: bool
    rotation: Mat
    offset: Vec


@dataclass(frozen=True)
class Chain:
    """The moving joints from the root to a node, and the fixed factors between them.

    Attributes:
        model: the model.
        node: the node the chain ends at.
        names: the parameters the chain moves (the solve's unknowns), in the model's order.
        lower: each parameter's slider minimum.
        upper: each parameter's slider maximum.
        rotation: the rotation of the fixed factors before the first joint.
        offset: their translation: the first joint's origin, mm.
        links: the moving joints, root side first.
    """

    model: str
    node: str
    names: tuple[str, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    rotation: Mat
    offset: Vec
    links: tuple[Link, ...]

    def values(self, pose: Mapping[str, float]) -> list[float]:
        """The chain's parameters in ``pose``."""
        return [float(pose[n]) for n in self.names]

    def pose(self, start: Mapping[str, float], q: Sequence[float]) -> Pose:
        """``start`` with the chain's parameters set to ``q``."""
        out = dict(start)
        out.update(zip(self.names, (float(v) for v in q)))
        return out

    def _walk(self, q: Sequence[float]) -> tuple[Mat, Vec, list[Vec], list[Vec]]:
        """(the node's rotation, its origin, each joint's origin, each joint's axis), in the world."""
        rotation, offset = self.rotation, self.offset
        origins: list[Vec] = []
        axes: list[Vec] = []
        for link in self.links:
            x, y, z = link.axis
            origins.append(offset)
            axes.append(_apply(rotation, link.axis))
            a = link.scale * q[link.parameter]
            if link.prismatic:
                w = axes[-1]
                offset = (offset[0] + a * w[0], offset[1] + a * w[1], offset[2] + a * w[2])
            else:  # Rodrigues: cos a I + sin a K + (1 - cos a) k k'
                s, c = math.sin(a), math.cos(a)
                t = 1.0 - c
                turn = (
                    *(c + x * x * t, x * y * t - z * s, x * z * t + y * s),
                    *(y * x * t + z * s, c + y * y * t, y * z * t - x * s),
                    *(z * x * t - y * s, z * y * t + x * s, c + z * z * t),
                )
                rotation = _product(rotation, turn)
            moved = _apply(rotation, link.offset)
            offset = (offset[0] + moved[0], offset[1] + moved[1], offset[2] + moved[2])
            rotation = _product(rotation, link.rotation)
        return rotation, offset, origins, axes

    def forward(self, q: Sequence[float]) -> np.ndarray:
        """(4, 4) float: the node's world matrix at the parameters ``q`` (degrees, mm)."""
        rotation, offset, _, _ = self._walk(q)
        out = np.eye(4)
        out[:3, :3] = np.array(rotation).reshape(3, 3)
        out[:3, 3] = offset
        return out

    def measure(
        self, q: Sequence[float], point: Vec, columns: Sequence[int] = ()
    ) -> tuple[Vec, list[Vec], list[list[float]]]:
        """Where a point and axes of the node are at ``q``, and how they move with the parameters.

        Args:
            q: the parameters (degrees, millimetres).
            point: a point in the node's frame, mm.
            columns: axes of the node's frame to follow (0 its X, 2 its Z).

        Returns:
            (the point in the world, each axis in the world, the Jacobian: 3
            rows for the point, then 3 for each axis, a column per parameter).
        """
        rotation, offset, origins, axes = self._walk(q)
        moved = _apply(rotation, point)
        p = (offset[0] + moved[0], offset[1] + moved[1], offset[2] + moved[2])
        directions = [(rotation[c], rotation[3 + c], rotation[6 + c]) for c in columns]
        jac = [[0.0] * len(self.names) for _ in range(3 + 3 * len(columns))]
        for link, o, w in zip(self.links, origins, axes):
            k, r = link.parameter, link.scale
            if link.prismatic:
                for i in range(3):
                    jac[i][k] += r * w[i]
                continue
            for i, v in enumerate(_cross(w, (p[0] - o[0], p[1] - o[1], p[2] - o[2]))):
                jac[i][k] += r * v
            for d, u in enumerate(directions):
                for i, v in enumerate(_cross(w, u)):
                    jac[3 + 3 * d + i][k] += r * v
        return p, directions, jac


def _apply(m: Sequence[float], v: Sequence[float]) -> Vec:
    x, y, z = v
    return (m[0] * x + m[1] * y + m[2] * z, m[3] * x + m[4] * y + m[5] * z, m[6] * x + m[7] * y + m[8] * z)


def _product(a: Sequence[float], b: Sequence[float]) -> Mat:
    a0, a1, a2, a3, a4, a5, a6, a7, a8 = a
    b0, b1, b2, b3, b4, b5, b6, b7, b8 = b
    return (
        *(a0 * b0 + a1 * b3 + a2 * b6, a0 * b1 + a1 * b4 + a2 * b7, a0 * b2 + a1 * b5 + a2 * b8),
        *(a3 * b0 + a4 * b3 + a5 * b6, a3 * b1 + a4 * b4 + a5 * b7, a3 * b2 + a4 * b5 + a5 * b8),
        *(a6 * b0 + a7 * b3 + a8 * b6, a6 * b1 + a7 * b4 + a8 * b7, a6 * b2 + a7 * b5 + a8 * b8),
    )


def _cross(a: Vec, b: Vec) -> Vec:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _split(m: np.ndarray) -> tuple[Mat, Vec]:
    r = tuple(float(v) for v in m[:3, :3].ravel())
    t = m[:3, 3]
    return r, (float(t[0]), float(t[1]), float(t[2]))  # type: ignore[return-value]


def path_to(root: Node, node: str) -> list[Node]:
    """The nodes from ``root`` down to ``node``, both included.

    Raises:
        UnknownNode: ``node`` is not in the tree.
    """

    def down(n: Node) -> list[Node] | None:
        if n.name == node:
            return [n]
        for child in n.children:
            found = down(child)
            if found is not None:
                return [n, *found]
        return None

    found = down(root)
    if found is None:
        names = [n.name for n in root.walk()]
        shown = ", ".join(names[:12]) + (", ..." if len(names) > 12 else "")
        raise UnknownNode(f"no node {node!r} in {root.name}'s tree (it has: {shown})")
    return found


def of(model: str, node: str, pose: Mapping[str, float], keep: Sequence[str] = ()) -> Chain:
    """The chain of ``node`` in ``model`` at ``pose``, its kept joints frozen.

    Chains are kept for the process by everything that makes them (the
    model, the node, the kept joints and the values of every parameter the
    chain does not move).

    Args:
        model: the model.
        node: the node the chain ends at.
        pose: a whole pose of the model; the factors the chain does not move
            are taken at it.
        keep: joints (Customizer parameters) that stay as they are.

    Raises:
        UnknownNode: no such node.
        UnknownJoint: a kept joint that is not one of the model's.
        NoJoint: no joint of the Customizer moves the node (or only kept ones).
        Refused: the node's placement follows a parameter other than through
            its joints (the chain does not reproduce the tree).
    """
    sliders = {p.name: p for p in joints.joints(model)}
    for name in keep:
        if name not in sliders:
            raise UnknownJoint(f"{model}: --keep {name!r} is not a joint (joints: {', '.join(sliders)})")
    order = [p.name for p in joints.parameters(model)]
    layout = tuple((p, float(pose[p])) for p in order if p not in sliders)
    driving = _driving(model, node, layout)
    free = tuple(p for p in order if p in driving and p not in keep)
    frozen = tuple((p, float(pose[p])) for p in order if p not in free)
    return _made(model, node, free, frozen)


@lru_cache(maxsize=256)
def _driving(model: str, node: str, layout: tuple[tuple[str, float], ...]) -> frozenset[str]:
    """The sliders that drive a joint on the way to ``node`` (the tree's shape follows only the layout)."""
    sliders = {p.name: p for p in joints.joints(model)}
    pose = {name: p.default for name, p in sliders.items()} | dict(layout)
    path = path_to(models.get(model).build(pose), node)
    return frozenset(f.parameter for n in path for f in n.joints if f.parameter in sliders)


@lru_cache(maxsize=256)
def _made(model: str, node: str, free: tuple[str, ...], frozen: tuple[tuple[str, float], ...]) -> Chain:
    if not free:
        raise NoJoint(
            f"{model}: no joint moves {node!r} (none of the Customizer's joints is above it, or all are kept)"
        )
    sliders = {p.name: p for p in joints.joints(model)}
    index = {p: i for i, p in enumerate(free)}
    pose = dict(frozen)
    pose.update({p: sliders[p].default for p in free})
    build = models.get(model).build
    moving: list[Joint] = []
    fixed: list[np.ndarray] = []
    current = np.eye(4)
    for n in path_to(build(pose), node):
        for factor in n.chain:
            if isinstance(factor, Joint) and factor.parameter in index:
                fixed.append(current)
                moving.append(factor)
                current = np.eye(4)
            else:
                current = current @ (factor.place.matrix if isinstance(factor, Joint) else factor.matrix)
    fixed.append(current)
    links = []
    for joint, after in zip(moving, fixed[1:]):
        rotation, offset = _split(after)
        slide = joint.kind == "prismatic"
        x, y, z = (float(c) for c in joint.axis)
        links.append(
            Link((x, y, z), index[joint.parameter], joint.ratio * (1.0 if slide else DEG), slide, rotation, offset)
        )
    rotation, offset = _split(fixed[0])
    chain = Chain(
        model,
        node,
        free,
        tuple(float(sliders[p].minimum) for p in free),  # type: ignore[arg-type]
        tuple(float(sliders[p].maximum) for p in free),  # type: ignore[arg-type]
        rotation,
        offset,
        tuple(links),
    )
    _check(chain, pose, build)
    return chain


def _check(chain: Chain, pose: Pose, build) -> None:
    """Refuse a chain that does not give the tree's world matrix of its node at two poses."""
    rng = np.random.default_rng(0)
    lower, upper = np.array(chain.lower), np.array(chain.upper)
    for q in (chain.values(pose), list(lower + rng.random(len(chain.names)) * (upper - lower))):
        ours = chain.forward(q)
        theirs = world_matrices_recursive(build(chain.pose(pose, q)))[chain.node]
        if not np.allclose(ours, theirs, atol=1e-9 * max(1.0, float(np.abs(theirs[:3, 3]).max()))):
            raise Refused(
                f"{chain.model}: the placement of {chain.node!r} follows a parameter other than through its "
                "joints; the solver cannot pose it"
            )


@lru_cache(maxsize=256)
def tip(model: str, node: str) -> tuple[float, float, float] | None:
    """The named tip of ``node`` (its model's ``tips``, :class:`armature.models.Model`: the point a hand or a
    gripper reaches with, in the node's frame), or ``None`` where the model names none."""
    tips = models.get(model).tips
    if node not in tips:
        return None
    x, y, z = (float(c) for c in tips[node])
    return (x, y, z)
