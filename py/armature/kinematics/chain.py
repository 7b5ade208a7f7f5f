"""The chain of a node: the joints from the root of a model's tree to it, as plain arrays.

A node's world matrix is the product of the chains of the nodes from the root
down to it (:class:`armature.hierarchy.tree.Node`: fixed Places and Joints,
parent side first). :func:`of` takes that product apart once: the fixed
factors between two moving joints multiplied into one matrix, each moving
joint kept as its axis and the Customizer parameter that drives it (``value =
ratio * parameter``). :meth:`Chain.forward` then multiplies the same factors
at any values of the parameters, on numpy arrays, without building a tree;
:meth:`Chain.jacobian` differentiates it analytically: a revolute joint at
origin ``o`` about the world axis ``w`` moves a point ``p`` by ``w x (p - o)``
per radian and turns a direction ``u`` by ``w x u``; a prismatic one moves a
point by ``w`` per millimetre.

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
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from armature import models
from armature.errors import Refused, UnknownName
from armature.hierarchy import joints
from armature.hierarchy.frames import Joint
from armature.hierarchy.poses import Pose
from armature.hierarchy.tree import Node, world_matrices_recursive

DEG = math.pi / 180.0


class NoJoint(Refused):
    """A node that no joint of the Customizer moves (or only kept ones)."""


class UnknownNode(UnknownName):
    """A node that is not in the model's tree."""


class UnknownJoint(UnknownName):
    """A joint to keep that is not one of the model's."""


@dataclass(frozen=True, eq=False)
class Chain:
    """The moving joints from the root to a node, and the fixed factors between them.

    Attributes:
        model: the model.
        node: the node the chain ends at.
        names: the parameters the chain moves (the solve's unknowns), in the model's order.
        lower: (n,) float, each parameter's slider minimum.
        upper: (n,) float, each parameter's slider maximum.
        fixed: m + 1 (4, 4) float matrices: before the first joint, between two, after the last.
        axes: (m, 3) float, each joint's unit axis in the frame it acts in.
        prismatic: (m,) bool, a slide rather than a turn.
        drive: (m, n) float, how far joint j moves per unit of parameter k
            (its ratio, in radians for a turn), 0 where k does not drive j.
    """

    model: str
    node: str
    names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    fixed: tuple[np.ndarray, ...]
    axes: np.ndarray
    prismatic: np.ndarray
    drive: np.ndarray
    _k: np.ndarray = field(init=False, repr=False)
    _k2: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        k = _cross_matrices(self.axes)  # Rodrigues' K and K^2 of each axis, made once
        object.__setattr__(self, "_k", k)
        object.__setattr__(self, "_k2", k @ k)

    def values(self, pose: Mapping[str, float]) -> np.ndarray:
        """(n,) float: the chain's parameters in ``pose``."""
        return np.array([float(pose[n]) for n in self.names])

    def pose(self, start: Mapping[str, float], q: np.ndarray) -> Pose:
        """``start`` with the chain's parameters set to ``q``."""
        out = dict(start)
        out.update(zip(self.names, (float(v) for v in q)))
        return out

    def forward(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The node's world matrix at the parameters ``q``, and each joint's place.

        Args:
            q: (n,) float, the parameters (degrees, millimetres).

        Returns:
            (the node's (4, 4) world matrix, (m, 3) each joint's origin in the
            world, (m, 3) each joint's axis in the world).
        """
        motion = self.drive @ q  # each joint's value: radians or mm
        m = len(self.axes)
        origins, axes = np.empty((m, 3)), np.empty((m, 3))
        rotation, offset = self.fixed[0][:3, :3], self.fixed[0][:3, 3]
        for j in range(m):
            origins[j] = offset
            axes[j] = rotation @ self.axes[j]
            if self.prismatic[j]:
                offset = offset + motion[j] * axes[j]
            else:  # Rodrigues: I + sin(a) K + (1 - cos(a)) K^2
                rotation = rotation @ (
                    _EYE3 + math.sin(motion[j]) * self._k[j] + (1.0 - math.cos(motion[j])) * self._k2[j]
                )
            after = self.fixed[j + 1]
            offset = rotation @ after[:3, 3] + offset
            rotation = rotation @ after[:3, :3]
        world = np.eye(4)
        world[:3, :3], world[:3, 3] = rotation, offset
        return world, origins, axes

    def jacobian(
        self, point: np.ndarray, origins: np.ndarray, axes: np.ndarray, directions: Sequence[np.ndarray] = ()
    ) -> np.ndarray:
        """How a world point and world directions of the node move with the parameters.

        Args:
            point: (3,) float, the point in the world at the chain's pose.
            origins: (m, 3) float, the joints' origins (:meth:`forward`).
            axes: (m, 3) float, the joints' axes (:meth:`forward`).
            directions: (3,) float unit vectors fixed in the node (its Z or X axis, in the world).

        Returns:
            (3 + 3 * len(directions), n) float: d(point)/dq, then d(direction)/dq for each direction.
        """
        turns = ~self.prismatic[:, None]
        rows = [np.where(turns, _cross(axes, point - origins), axes)]
        rows += [np.where(turns, _cross(axes, u[None, :]), 0.0) for u in directions]
        return np.vstack([r.T @ self.drive for r in rows])


_EYE3 = np.eye(3)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row by row ``a x b`` of (m, 3) arrays (``b`` may be (1, 3)); numpy's ``cross`` costs ten times more."""
    return np.stack(
        (
            a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0],
        ),
        axis=1,
    )


def _cross_matrices(axes: np.ndarray) -> np.ndarray:
    """(m, 3, 3): each axis's cross-product matrix ``K`` (``K v = axis x v``)."""
    out = np.zeros((len(axes), 3, 3))
    out[:, 0, 1], out[:, 0, 2], out[:, 1, 2] = -axes[:, 2], axes[:, 1], -axes[:, 0]
    out[:, 1, 0], out[:, 2, 0], out[:, 2, 1] = axes[:, 2], -axes[:, 1], axes[:, 0]
    return out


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
    fixed, axes, prismatic, rows = [], [], [], []
    current = np.eye(4)
    for n in path_to(build(pose), node):
        for factor in n.chain:
            if isinstance(factor, Joint) and factor.parameter in index:
                fixed.append(current)
                axes.append(factor.axis)
                prismatic.append(factor.kind == "prismatic")
                row = np.zeros(len(free))
                row[index[factor.parameter]] = factor.ratio * (1.0 if factor.kind == "prismatic" else DEG)
                rows.append(row)
                current = np.eye(4)
            else:
                current = current @ (factor.place.matrix if isinstance(factor, Joint) else factor.matrix)
    fixed.append(current)
    chain = Chain(
        model,
        node,
        free,
        np.array([sliders[p].minimum for p in free], dtype=float),
        np.array([sliders[p].maximum for p in free], dtype=float),
        tuple(fixed),
        np.array(axes, dtype=float),
        np.array(prismatic, dtype=bool),
        np.array(rows, dtype=float),
    )
    _check(chain, pose, build)
    return chain


def _check(chain: Chain, pose: Pose, build) -> None:
    """Refuse a chain that does not give the tree's world matrix of its node at two poses."""
    rng = np.random.default_rng(0)
    for q in (chain.values(pose), chain.lower + rng.random(len(chain.names)) * (chain.upper - chain.lower)):
        ours = chain.forward(q)[0]
        theirs = world_matrices_recursive(build(chain.pose(pose, q)))[chain.node]
        if not np.allclose(ours, theirs, atol=1e-9 * max(1.0, float(np.abs(theirs[:3, 3]).max()))):
            raise Refused(
                f"{chain.model}: the placement of {chain.node!r} follows a parameter other than through its "
                "joints; the solver cannot pose it"
            )


@lru_cache(maxsize=256)
def tip(model: str, node: str) -> tuple[float, float, float] | None:
    """The named tip of ``node`` (its module's ``TIPS``: the point a hand or a gripper reaches with, in the
    node's frame), or ``None`` where the model names none."""
    tips: Mapping[str, Sequence[float]] = getattr(models.get(model), "TIPS", {})
    if node not in tips:
        return None
    x, y, z = (float(c) for c in tips[node])
    return (x, y, z)
