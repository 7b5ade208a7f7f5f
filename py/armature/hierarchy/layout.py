"""A scene's layout: its instances, which of them are posed alike, and whether they stand apart.

A scene (the traffic, the crowd) is an array of instance nodes (``car3``,
``figure537``: a transform, no geometry), each holding the whole compound
symbol in its own pose. The export (:mod:`armature.meshes.posed`) and the
comparison (:mod:`armature.comparison.scene`) both work it so:

- :func:`instance_poses`: instances whose drawn nodes sit alike in the
  instance's own frame (the same symbols at the same matrices, to
  :data:`DIGITS` decimals) are one pose, unioned or compared once;
- :func:`instance_boxes`, :func:`boxes_apart`: only when no two instances'
  boxes overlap is the scene's union the instances' unions side by side;
- :func:`layout`: the groups to union and where each instance places its
  group's union, or the whole model as one group.

Frames and names only: nothing here builds a solid or reads a mesh.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from armature.hierarchy.tree import Node

DIGITS = 6
"""Matrices of two instances' nodes that agree to this many decimals (mm) are one pose."""


@dataclass(frozen=True)
class InstancePose:
    """Instances of a scene posed alike.

    Attributes:
        instances: the instance nodes' names, the first the one compared.
        nodes: the first instance's shaped nodes, in tree order.
    """

    instances: tuple[str, ...]
    nodes: tuple[str, ...]


def instance_poses(root: Node, world: Mapping[str, np.ndarray]) -> list[InstancePose] | None:
    """The root's instances grouped by pose.

    Args:
        root: the scene's tree (:class:`armature.hierarchy.tree.Node`).
        world: node name -> (4, 4) float, the Python tree's world matrices.

    Returns:
        One :class:`InstancePose` per pose, in tree order; ``None`` for a model
        that is not an array of instances (a root child with geometry of its
        own, or none with any below it).
    """
    groups: dict[tuple, list[tuple[str, tuple[str, ...]]]] = {}
    for inst in root.children:
        shaped = [n for n in inst.walk() if n.drawn]
        if inst.drawn or not shaped:
            return None
        to_local = np.linalg.inv(world[inst.name])
        key = tuple((n.symbol, tuple(np.round(to_local @ world[n.name], DIGITS).ravel().tolist())) for n in shaped)
        groups.setdefault(key, []).append((inst.name, tuple(n.name for n in shaped)))
    if not groups:
        return None
    return [InstancePose(tuple(name for name, _ in members), members[0][1]) for members in groups.values()]


_CORNERS = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)


def instance_boxes(root: Node, world: Mapping[str, np.ndarray], bounds: Callable[[Node], np.ndarray]) -> np.ndarray:
    """The box of each of the root's instances: (k, 2, 3) float, in tree order.

    Args:
        root: the scene's tree.
        world: node name -> (4, 4) float world matrix; a node it lacks is left out.
        bounds: a drawn node -> (2, 3) float, its mesh's box in its own frame.

    Returns:
        Per instance the least and greatest corner of its drawn nodes' boxes
        placed in the world (``(inf, -inf)`` for one with none placed).
    """
    out = np.empty((len(root.children), 2, 3))
    for i, inst in enumerate(root.children):
        corners = [
            (lo + _CORNERS * (hi - lo)) @ m[:3, :3].T + m[:3, 3]
            for n in inst.walk()
            if n.drawn and (m := world.get(n.name)) is not None
            for lo, hi in [bounds(n)]
        ]
        pts = np.vstack(corners) if corners else np.array([[np.inf] * 3, [-np.inf] * 3])
        out[i] = pts.min(axis=0), pts.max(axis=0)
    return out


def boxes_apart(boxes: np.ndarray) -> bool:
    """(k, 2, 3) float boxes: no two overlap (a sweep along X)."""
    order = np.argsort(boxes[:, 0, 0])
    b = boxes[order]
    for i in range(len(b)):
        j = i + 1
        while j < len(b) and b[j, 0, 0] <= b[i, 1, 0]:
            if np.all(b[j, 0] <= b[i, 1]) and np.all(b[i, 0] <= b[j, 1]):
                return False
            j += 1
    return True


@dataclass(frozen=True)
class Drawn:
    """One drawn node: its name, the symbol it instances and its world matrix ((4, 4) float)."""

    name: str
    symbol: str
    matrix: np.ndarray


@dataclass(frozen=True)
class Layout:
    """A posed model as unions to place: each group's drawn nodes in the
    group's frame, and each instance of a group with its world matrix.

    Attributes:
        groups: per instance pose, its first instance's drawn nodes with
            matrices in that instance's frame.
        instances: (instance name, group index, (4, 4) float world matrix),
            in tree order.
    """

    groups: list[list[Drawn]]
    instances: list[tuple[str, int, np.ndarray]]


def layout(root: Node, world: Mapping[str, np.ndarray], bounds: Callable[[str], np.ndarray]) -> Layout:
    """How to make the posed model's union: by instance pose when the model is
    a scene of instances whose boxes are apart, else one group, the whole model.

    Args:
        root: the model's tree (:class:`armature.hierarchy.tree.Node`; no solid is built).
        world: node name -> (4, 4) float, this implementation's world matrices.
        bounds: symbol -> (2, 3) float, its mesh's box in its own frame.
    """

    def drawn(node: Node) -> list[Drawn]:
        return [Drawn(n.name, n.symbol, world[n.name]) for n in node.walk() if n.drawn]

    whole = Layout([drawn(root)], [(root.name, 0, np.eye(4))])
    groups = instance_poses(root, world)
    if groups is None or len(root.children) < 2:
        return whole
    if not boxes_apart(instance_boxes(root, world, lambda n: bounds(n.symbol))):
        return whole
    index = {name: i for i, g in enumerate(groups) for name in g.instances}
    nodes = {c.name: c for c in root.children}
    out_groups = []
    for g in groups:
        to_local = np.linalg.inv(world[g.instances[0]])
        out_groups.append([Drawn(d.name, d.symbol, to_local @ d.matrix) for d in drawn(nodes[g.instances[0]])])
    return Layout(out_groups, [(c.name, index[c.name], world[c.name]) for c in root.children])
