"""The model tree: nodes, their matrices, and the lecture's two traversals.

A model is a tree of :class:`Node`. A node's world matrix is
``M_world = M_parent_world * M_local``, computed twice: by a recursive
depth-first traversal and by an explicit matrix stack, as the lecture does with
``glPushMatrix``/``glPopMatrix``. :func:`to_assembly` makes the labelled
build123d assembly.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, cast

import numpy as np

from armature.errors import InvalidValue, UnknownName
from armature.hierarchy.frames import Joint, Place, compose

if TYPE_CHECKING:  # the tree itself needs no build123d: its frames are numpy (armature.hierarchy.frames)
    from build123d import Compound, Location, Shape


@dataclass(eq=False)
class Node:
    """One part of an articulated model.

    Attributes:
        name: the part's name, as the .scad file's ``node(name)``.
        location: ``M_local``, the placement relative to the parent; given as a
            :class:`armature.hierarchy.frames.Place` or a chain of Places and
            :class:`armature.hierarchy.frames.Joint` s (parent side first),
            stored as their product.
        geometry: the part's geometry in its own frame: a build123d Shape, a
            function that makes it (called on first use of :attr:`shape`), or
            ``None`` for a frame without geometry.
        children: the nodes that hang from this one.
        color: a CSS colour name.
        symbol: the symbol the node instances (``node(name, symbol)``); default the name.
        chain: the factors of ``location``, parent side first.
    """

    name: str
    location: Place | Sequence[Place | Joint]
    geometry: Shape | Callable[[], Shape] | None = None
    children: list[Node] = field(default_factory=list)
    color: str = "gray"
    symbol: str = ""
    chain: tuple[Place | Joint, ...] = field(default=(), init=False)

    def __post_init__(self) -> None:
        if not self.symbol:
            self.symbol = self.name
        if isinstance(self.location, Place):
            self.chain = (self.location,)
        else:
            self.chain = tuple(self.location)
            self.location = compose(self.chain)

    @property
    def place(self) -> Place:
        """``M_local`` as one :class:`armature.hierarchy.frames.Place` (the chain's product)."""
        assert isinstance(self.location, Place), "a Node's chain is composed when it is made"
        return self.location

    @property
    def drawn(self) -> bool:
        """Whether the node has geometry (without building it)."""
        return self.geometry is not None

    @property
    def shape(self) -> Shape | None:
        """The part's geometry in its own frame (built on first use), or ``None``."""
        if callable(self.geometry) and not hasattr(self.geometry, "wrapped"):
            self.geometry = self.geometry()
        return cast("Shape | None", self.geometry)

    @property
    def solid(self) -> Shape:
        """:attr:`shape` of a drawn node.

        Raises:
            ValueError: a frame without geometry.
        """
        shape = self.shape
        if shape is None:
            raise ValueError(f"{self.name}: a frame without geometry has no solid")
        return shape

    @property
    def joints(self) -> tuple[Joint, ...]:
        """The joints in the node's chain, parent side first."""
        return tuple(f for f in self.chain if isinstance(f, Joint))

    def walk(self) -> Iterator[Node]:
        """Every node of the subtree, depth first, parents before children."""
        yield self
        for child in self.children:
            yield from child.walk()

    def find(self, name: str) -> Node:
        """The node called ``name`` in this subtree.

        Raises:
            UnknownName: there is none.
        """
        for node in self.walk():
            if node.name == name:
                return node
        raise UnknownName(f"no node {name!r} under {self.name!r}")

    def local_matrix(self) -> np.ndarray:
        """``M_local`` as a (4, 4) float array."""
        return self.place.matrix.copy()


def instance_array(
    name: str,
    symbol: str,
    count: int,
    place: Callable[[int], Place],
    body: Callable[[int, str], Node],
    instance_name: Callable[[int], str] | None = None,
) -> Node:
    """A scene: node ``name`` (its frame, no geometry) and ``count`` instance
    nodes (symbol ``symbol``, no geometry), the i-th placed by ``place(i)``,
    the compound symbol ``body(i, "<instance name>_")`` hanging from it (its
    nodes named with that prefix).

    Args:
        name: the scene's root node.
        symbol: the compound symbol every instance node instances.
        count: how many instances.
        place: instance index -> its placement in the scene's frame.
        body: (instance index, prefix) -> the compound symbol's root node,
            every node of it named with the prefix.
        instance_name: instance index -> the instance node's name; default
            ``<symbol><i>`` (``car3``, ``figure537``).

    Raises:
        InvalidValue: ``count`` below 1, or two instances of one name.
    """
    from armature.hierarchy.frames import translate

    if count < 1:
        raise InvalidValue(f"{name}: count {count} must be at least 1")
    named = instance_name or (lambda i: f"{symbol}{i}")
    instances = [Node(named(i), place(i), None, [body(i, f"{named(i)}_")], symbol=symbol) for i in range(count)]
    if len({n.name for n in instances}) != count:
        raise InvalidValue(f"{name}: two instances have one name")
    return Node(name, translate((0, 0, 0)), None, instances)


def world_matrices_recursive(root: Node, parent: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Node name -> (4, 4) float world matrix, by recursive depth-first traversal, in tree order."""
    world = (np.eye(4) if parent is None else parent) @ root.local_matrix()
    out = {root.name: world}
    for child in root.children:
        out.update(world_matrices_recursive(child, world))
    return out


def world_matrices_stack(root: Node) -> dict[str, np.ndarray]:
    """Node name -> (4, 4) float world matrix, by an explicit matrix stack, in tree order: the
    lecture's ``traverse(treenode*)`` (push, multiply, visit the child, pop, the sibling)."""
    out: dict[str, np.ndarray] = {}
    current = np.eye(4)
    stack: list[np.ndarray] = []
    # Work items: ("visit", node) or ("pop", None).
    todo: list[tuple[str, Node | None]] = [("visit", root)]
    while todo:
        _, node = todo.pop()
        if node is None:  # ("pop", None)
            current = stack.pop()
            continue
        stack.append(current)  # glPushMatrix
        current = current @ node.local_matrix()  # glMultMatrix
        out[node.name] = current
        todo.append(("pop", None))  # glPopMatrix once the subtree is done
        for child in reversed(node.children):
            todo.append(("visit", child))
    return out


def world_locations(root: Node) -> dict[str, Location]:
    """Node name -> world Location, composed by build123d itself (``Location * Location``)."""
    from build123d import Location

    out: dict[str, Location] = {}

    def visit(node: Node, parent: Location) -> None:
        world = parent * node.place.to_location()
        out[node.name] = world
        for child in node.children:
            visit(child, world)

    visit(root, Location())
    return out


def posed_parts(root: Node) -> dict[str, Shape]:
    """Every part's geometry placed in the world frame, by node name."""
    worlds = world_locations(root)
    return {n.name: n.solid.moved(worlds[n.name]) for n in root.walk() if n.drawn}


def instance(shape: Shape) -> Shape:
    """A new build123d shape of the same OCCT TShape at the same Location.

    What ``copy.copy`` promises, without the ``BRepBuilderAPI_Copy`` of the whole
    solid it makes and throws away (bench/shortcuts.py). The label and colour
    are the new shape's own; the geometry is shared, so OCCT writes it once.

    Returns:
        A shape of the same class; a build123d Part for a primitive object
        (``Cylinder``...), whose class takes dimensions, not a TopoDS shape.
    """
    from build123d import Part
    from build123d.objects_part import BasePartObject

    cls = Part if isinstance(shape, BasePartObject) else type(shape)
    return cls(shape.wrapped.Located(shape.wrapped.Location()))


def to_assembly(root: Node, label: str | None = None, shared: Mapping[str, str] | None = None) -> Compound:
    """A labelled build123d assembly of the tree.

    Args:
        root: the tree.
        label: the label of the top Compound; default the root's name.
        shared: node name -> the name of an earlier node (in tree order)
            whose children this node holds instead of its own: a reference to
            each of that node's child parts (the same OCCT shape, location and
            label), which a STEP writes as one more use of the same product.
            The node keeps its own name, location and geometry.

    Returns:
        A Compound whose one child is the root part. Each part is a Compound
        labelled with its name, at its local Location, holding its geometry
        (``<symbol>_shape``, an :func:`instance` of the node's shape) and its
        child parts.

    Raises:
        InvalidValue: a ``shared`` node whose source is not an earlier node
            of the tree, or holds another number of children.
    """

    from build123d import Color, Compound

    shared = dict(shared or {})
    nodes = {n.name: n for n in root.walk()}
    built: dict[str, Compound] = {}

    def reference(part: Compound) -> Compound:
        ref = Compound(part.wrapped)  # the same TShape at the same location; no children of its own
        ref.label = part.label
        return ref

    def build(node: Node) -> Compound:
        kids: list[Shape] = []
        if node.drawn:
            geometry = instance(node.solid)
            geometry.label = f"{node.symbol}_shape"
            geometry.color = Color(node.color)
            kids.append(geometry)
        source = shared.get(node.name)
        if source is None:
            kids.extend(build(child) for child in node.children)
        else:
            other = nodes.get(source)
            if other is None or any(c.name not in built for c in other.children):
                raise InvalidValue(f"{node.name}: shares the children of {source!r}, which is no earlier node")
            if len(other.children) != len(node.children):
                raise InvalidValue(f"{node.name}: shares the children of {source!r}, which has another number of them")
            kids.extend(reference(built[c.name]) for c in other.children)
        part = Compound(label=node.name, children=kids)
        part.location = node.place.to_location()
        built[node.name] = part
        return part

    return Compound(label=label or root.name, children=[build(root)])


TRAVERSALS = {"recursive": world_matrices_recursive, "stack": world_matrices_stack}


def describe(root: Node, traversal: str = "recursive") -> list[dict]:
    """The tree as data, as the lecture's ``treenode``.

    Args:
        root: the tree.
        traversal: the one of :data:`TRAVERSALS` that computes the world matrices.

    Returns:
        One dict per node, depth first: name, symbol, parent, first child, next
        sibling, children, and local and world matrix as (4, 4) nested lists.
    """
    worlds = TRAVERSALS[traversal](root)
    out: list[dict] = []

    def visit(node: Node, parent: Node | None, sibling: Node | None) -> None:
        out.append(
            {
                "name": node.name,
                "symbol": node.symbol,
                "parent": parent.name if parent else None,
                "child": node.children[0].name if node.children else None,
                "sibling": sibling.name if sibling else None,
                "children": [c.name for c in node.children],
                "local": np.round(node.local_matrix(), 9).tolist(),
                "world": np.round(worlds[node.name], 9).tolist(),
            }
        )
        for i, child in enumerate(node.children):
            visit(child, node, node.children[i + 1] if i + 1 < len(node.children) else None)

    visit(root, None, None)
    return out


def format_tree(root: Node, traversal: str = "recursive") -> str:
    """The tree as indented text: each node with its local and world matrix."""
    by_name = {d["name"]: d for d in describe(root, traversal)}
    lines: list[str] = []

    def rows(m: list[list[float]]) -> list[str]:
        def num(v: float, width: int, digits: int) -> str:
            return f"{(v if abs(v) >= 0.5 * 10**-digits else 0.0):{width}.{digits}f}"  # no -0

        return ["[" + " ".join(num(v, 9, 4) for v in r[:3]) + f" {num(r[3], 10, 3)}]" for r in m]

    def visit(node: Node, prefix: str, last: bool, is_root: bool) -> None:
        d = by_name[node.name]
        branch = "" if is_root else ("└── " if last else "├── ")
        facts = "root" if is_root else f"parent {d['parent']}"
        facts += f", children: {', '.join(d['children']) or '-'}, sibling: {d['sibling'] or '-'}"
        lines.append(f"{prefix}{branch}{node.name}  ({facts})")
        inner = prefix + ("" if is_root else ("    " if last else "│   "))
        bar = "│   " if node.children else "    "
        lines.append(f"{inner}{bar}{'M_local':<48}M_world")
        for a, b in zip(rows(d["local"]), rows(d["world"])):
            lines.append(f"{inner}{bar}{a:<48}{b}")
        for i, child in enumerate(node.children):
            visit(child, inner, i == len(node.children) - 1, False)

    visit(root, "", True, True)
    return "\n".join(lines)
