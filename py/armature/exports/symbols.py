"""Symbols meshed once, instances placed: the lecture's symbol/instance idea at scale.

A node's geometry depends on its symbol, not on the pose: ``node("left_upper_arm",
"upper_arm") _upper_arm_shape();`` draws the symbol ``upper_arm`` in the
node's frame. So each symbol is meshed once and cached:

- on the OpenSCAD side, OpenSCAD renders the symbol's shape module alone, at
  the origin (``use <<model>.scad>`` then ``_<symbol>_shape();``, with the
  lib's faceting), on the engine that renders meshes;
- on the build123d side, OCCT meshes the symbol's solid (the shape of a node
  of that symbol, in its own frame).

A posed model is then each node's symbol mesh times the node's world matrix
(on the OpenSCAD side OpenSCAD's own, read from its CSG tree:
:func:`armature.scad.csg.node_frames`), unioned as meshes with manifold3d, the
library OpenSCAD's Manifold backend is built on: a pose edit costs one CSG
evaluation and one mesh union.

Cached symbol meshes are entries of the kit's cache (:mod:`armature.cache`,
``<cache>/symbols/``, outside ``exports/``: sealed by their digest, a damaged one
made again), keyed by the content of every file the symbol comes
from (the model's .scad and what it includes and uses, recursively; the
Python package's model and shape modules on the build123d side), the
engine, and the faceting and tessellation settings: an edit of any of them
is a new key, so a cached mesh is never stale.
"""

from __future__ import annotations

import functools
import hashlib
import io
import re
import tempfile
from collections.abc import Callable, Mapping
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

import numpy as np

from armature import cache, models
from armature.errors import UnknownName
from armature.meshes import faceting
from armature.meshes.posed import Mesh
from armature.scad import engine_choice, openscad
from armature.scad.csg import Frame

if TYPE_CHECKING:  # trimesh takes 0.7 s to import: an export whose symbols are cached needs none
    import trimesh

_INCLUDE = re.compile(r"\b(?:include|use)\s*<([^>]+)>")
_COMMENTS = re.compile(r"/\*.*?\*/|//[^\n]*", re.S)
WORKERS = 2
"""Symbols render this many at a time (the CI machine has 2 cores)."""


Instance = Frame
"""One node placed: its name, the symbol it instances and its world matrix
(OpenSCAD's, from its CSG tree: :class:`armature.scad.csg.Frame`)."""


def scad_sources(scad: Path | str) -> list[Path]:
    """The .scad file and every file it includes or uses, recursively (as the
    wasm launcher copies them: relative to the including file), sorted.

    Raises:
        OSError: the file cannot be read.
    """
    found: dict[Path, None] = {}

    def visit(path: Path) -> None:
        path = path.resolve()
        if path in found:
            return
        found[path] = None
        text = _COMMENTS.sub(" ", path.read_text(encoding="utf-8"))
        for name in _INCLUDE.findall(text):
            child = path.parent / name.strip()
            if child.is_file():
                visit(child)

    visit(Path(scad))
    return sorted(found)


PACKAGE = Path(__file__).parents[1]
"""The kit's package folder (``py/armature``), whose modules the cache keys cover."""

TWIN_PACKAGES = ("models", "solids", "meshes", "hierarchy")
"""The packages a symbol's build123d mesh comes from: the build123d twin, which imports only these and the
kit's top-level modules (the import contract holds it, and tests/test_symbols.py checks the list)."""


def twin_sources() -> list[Path]:
    """The files a symbol's build123d mesh comes from: the kit's top-level modules and :data:`TWIN_PACKAGES`'."""
    return sorted([*PACKAGE.glob("*.py"), *(f for name in TWIN_PACKAGES for f in (PACKAGE / name).rglob("*.py"))])


def kit_sources() -> list[Path]:
    """Every module of the kit (what a kept comparison's result comes from)."""
    return sorted(PACKAGE.rglob("*.py"))


def _digest(files: list[Path], *extra: str) -> str:
    h = hashlib.sha256()
    for f in files:
        h.update(str(f.name).encode() + b"\0" + f.read_bytes() + b"\0")
    for e in extra:
        h.update(e.encode() + b"\0")
    return h.hexdigest()[:32]


def shape_module(model: str, symbol: str) -> str:
    """The name of the module that draws ``symbol`` in the model's .scad files
    (``_<symbol>_shape``, or ``<symbol>_shape`` for a public one).

    Raises:
        KeyError: no such module.
    """
    text = "\n".join(p.read_text(encoding="utf-8") for p in scad_sources(models.scad(model)))
    for name in (f"_{symbol}_shape", f"{symbol}_shape"):
        if re.search(rf"^\s*module\s+{name}\s*\(", text, re.M):
            return name
    raise UnknownName(f"{model}: no module _{symbol}_shape() draws the symbol {symbol!r}")


def openscad_key(
    model: str, symbol: str, scad: Path | str | None = None, overrides: Mapping[str, float] | None = None
) -> str:
    """The cache key of the OpenSCAD mesh of ``symbol``: the content of its
    files (``scad``, default the model's, and what it includes and uses), the
    engine that renders, the faceting, and any dimension ``overrides``."""
    choice = engine_choice.choose("mesh")
    extra = ";".join(f"{k}={float(v)!r}" for k, v in sorted((overrides or {}).items()))
    return _digest(
        scad_sources(scad or models.scad(model)),
        "openscad",
        symbol,
        choice.engine.version_text,
        choice.backend,
        f"{faceting.FN}/{faceting.FA}/{faceting.FS}",
        extra,
    )


def _encode_mesh(mesh: Mesh) -> bytes:
    out = io.BytesIO()
    np.savez(out, vertices=np.asarray(mesh.vertices, dtype=np.float64), faces=np.asarray(mesh.faces, dtype=np.int64))
    return out.getvalue()


def _decode_mesh(data: bytes) -> Mesh:
    """A mesh of its npz bytes, checked: (n, 3) float64 vertices, (m, 3) int64 faces indexing them.

    Raises:
        ValueError: bytes of anything else.
    """
    with np.load(io.BytesIO(data), allow_pickle=False) as arrays:
        vertices, faces = arrays["vertices"], arrays["faces"]
    if vertices.ndim != 2 or vertices.shape[1] != 3 or faces.ndim != 2 or faces.shape[1] != 3:
        raise ValueError("not a mesh")
    if (
        vertices.dtype != np.float64
        or faces.dtype != np.int64
        or (faces.size and not 0 <= faces.min() <= faces.max() < len(vertices))
    ):
        raise ValueError("not a mesh")
    return Mesh(vertices, faces)


MESHES: cache.Codec[Mesh] = cache.Codec("npz", _encode_mesh, _decode_mesh)
"""A symbol mesh in the kit's cache: numpy's npz of its vertices and faces."""


def _cached(key: str, label: str, make: Callable[[], Mesh]) -> Mesh:
    """The symbol mesh of ``key`` from the kit's cache, else ``make()``'s, kept (:func:`armature.cache.entry`)."""

    def made() -> Mesh:
        m = make()
        return Mesh(np.asarray(m.vertices, dtype=np.float64), np.asarray(m.faces, dtype=np.int64))

    return cache.entry("symbols", key, label, made, MESHES)


def _label(model: str, symbol: str, side: str) -> str:
    return f"symbol {symbol!r} of {model} ({side}'s mesh)"


def _trimesh(mesh: Mesh) -> trimesh.Trimesh:
    import trimesh

    return trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)


NO_PART = "__symbol__"
"""The ``part`` a symbol render sets: no node draws, only the shape module called."""


def openscad_symbol(
    model: str, symbol: str, overrides: Mapping[str, float] | None = None, key: str | None = None
) -> trimesh.Trimesh:
    """OpenSCAD's mesh of ``symbol`` at the origin, rendered once and cached.

    The render file ``include``s the model (its dimensions, the lib's
    faceting, and ``overrides`` of its constants, which a ``use`` would not
    see), sets ``part`` to a name no node has, so the model itself draws
    nothing, and calls the symbol's shape module.

    Args:
        model: the model.
        symbol: the symbol.
        overrides: constants of the .scad file the render takes instead
            (``{"GRIP_OPENING": 16.1}``: one side's dimension off, in the tests).
        key: its :func:`openscad_key`, when the caller has it already (the
            key reads every source file).

    Raises:
        KeyError: the model has no shape module for the symbol.
        OpenSCADError: the render failed.
    """
    return _trimesh(_openscad_arrays(model, symbol, overrides, key))


def _openscad_arrays(model: str, symbol: str, overrides: Mapping[str, float] | None, key: str | None) -> Mesh:
    return _cached(
        key or openscad_key(model, symbol, overrides=overrides),
        _label(model, symbol, "OpenSCAD"),
        lambda: _render_symbol(model, symbol, overrides),
    )


def _render_symbol(model: str, symbol: str, overrides: Mapping[str, float] | None) -> trimesh.Trimesh:
    from armature.meshes.mesh import read

    module = shape_module(model, symbol)
    with tempfile.TemporaryDirectory(prefix="armature-symbol-") as work:
        scad = Path(work) / f"{symbol}.scad"
        scad.write_text(
            f'include <{models.scad(model).resolve()}>\npart = "{NO_PART}";\n{module}();\n', encoding="utf-8"
        )
        out = Path(work) / f"{symbol}.stl"
        openscad.run(scad, out, dict(overrides or {}))
        return read(out)


def openscad_instances(model: str, pose: Mapping[str, float]) -> list[Instance]:
    """Every node of ``model`` that draws a symbol, with OpenSCAD's own world
    matrix of it (its CSG tree: one evaluation, no geometry).

    Nodes that only carry a frame (a scene's root, a car's frame) are left out:
    they have no shape module.
    """
    from armature.scad import csg

    frames = csg.node_frames(model, pose)
    drawn = {s for s in {f.symbol for f in frames.values()} if _has_shape(model, s)}
    return [f for f in frames.values() if f.symbol in drawn]


def _has_shape(model: str, symbol: str) -> bool:
    try:
        shape_module(model, symbol)
    except KeyError:
        return False
    return True


def place(mesh: trimesh.Trimesh, matrix: np.ndarray) -> trimesh.Trimesh:
    """``mesh`` moved by the (4, 4) ``matrix`` (a copy; a mirror turns the facets back out)."""
    import trimesh

    from armature.meshes import posed

    moved = posed.place(posed.Mesh(np.asarray(mesh.vertices), np.asarray(mesh.faces)), matrix)
    return trimesh.Trimesh(moved.vertices, moved.faces, process=False)


def openscad_mesh(model: str, symbol: str) -> Mesh:
    """:func:`openscad_symbol` as arrays (a cached one read without trimesh)."""
    return _openscad_arrays(model, symbol, None, None)


def openscad_meshes(model: str, names) -> dict[str, Mesh]:
    """:func:`openscad_mesh` of each symbol of ``names``, those not cached
    rendered :data:`WORKERS` at a time."""
    names = sorted(set(names))
    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        return dict(zip(names, pool.map(lambda s: openscad_mesh(model, s), names)))


def build123d_mesh(model: str, symbol: str, root=None, deflection: tuple[float, float] | None = None) -> Mesh:
    """:func:`build123d_symbol` as arrays (a cached one read without trimesh nor build123d)."""
    return _build123d_arrays(model, symbol, root, deflection, None)


def _build123d_arrays(model: str, symbol: str, root, deflection: tuple[float, float] | None, key: str | None) -> Mesh:
    return _cached(
        key or build123d_key(model, symbol, deflection),
        _label(model, symbol, "build123d"),
        lambda: _mesh_symbol(model, symbol, root, deflection),
    )


def instanced_openscad(model: str, pose: Mapping[str, float]) -> trimesh.Trimesh:
    """The posed model as OpenSCAD draws it, made of cached symbol meshes, as
    ``armature export`` makes its OpenSCAD STL: OpenSCAD's symbol meshes placed
    by OpenSCAD's matrices (its CSG tree), unioned by manifold3d instance pose
    by instance pose (:mod:`armature.meshes.posed`), held whole.

    Raises:
        OpenSCADError: an OpenSCAD run failed.
        ValueError: a symbol mesh that is not a closed manifold.
    """
    import trimesh

    from armature.hierarchy import layout
    from armature.meshes import posed
    from armature.scad import csg

    root = models.get(model).build(pose)
    world = {name: f.matrix for name, f in csg.node_frames(model, pose).items()}
    meshes = openscad_meshes(model, (n.symbol for n in root.walk() if n.drawn))
    mesh = posed.cleaned(meshes.__getitem__)
    lay = layout.layout(root, world, lambda s: mesh(s).bounds)
    out = posed.whole(lay, posed.group_unions(lay, mesh))
    return trimesh.Trimesh(out.vertices, out.faces, process=True)


def build123d_key(model: str, symbol: str, deflection: tuple[float, float] | None = None) -> str:
    """The cache key of the build123d mesh of ``symbol``: the content of the
    kit's top-level modules and the twin's packages (:func:`twin_sources`), build123d's version,
    the tessellation's (linear, angular) deflection (default the
    comparison's; no build123d import)."""
    from importlib.metadata import version

    linear, angular = deflection or (faceting.TESSELLATION_TOLERANCE, faceting.ANGULAR_TOLERANCE)
    return _digest(twin_sources(), "build123d", model, symbol, version("build123d"), f"{linear}/{angular}")


def build123d_symbol(
    model: str, symbol: str, root=None, deflection: tuple[float, float] | None = None, key: str | None = None
) -> trimesh.Trimesh:
    """build123d's mesh of ``symbol`` in its own frame (the solid of a node of
    that symbol, meshed by OCCT), meshed once and cached.

    Args:
        model: the model.
        symbol: the symbol.
        root: a built tree of the model to take the solid from; default the
            model in its default pose (a symbol's solid is the same in every pose).
        deflection: (linear mm, angular radians) of OCCT's mesh; default the
            comparison's (:data:`armature.meshes.faceting.TESSELLATION_TOLERANCE`,
            :data:`armature.meshes.faceting.ANGULAR_TOLERANCE`). Another deflection
            meshes a copy of the solid, so the comparison's fine mesh, which
            lives on the solid, is kept.
        key: its :func:`build123d_key`, when the caller has it already.

    Raises:
        KeyError: no node of the tree draws the symbol.
    """
    return _trimesh(_build123d_arrays(model, symbol, root, deflection, key))


def _mesh_symbol(model: str, symbol: str, root, deflection: tuple[float, float] | None) -> trimesh.Trimesh:
    from armature.hierarchy import joints
    from armature.meshes.mesh import tessellate

    if root is None:
        root = models.get(model).build({p.name: p.default for p in joints.parameters(model)})
    node = next((n for n in root.walk() if n.symbol == symbol and n.drawn), None)
    if node is None:
        raise UnknownName(f"{model}: no node draws the symbol {symbol!r}")
    if deflection is None or deflection == (faceting.TESSELLATION_TOLERANCE, faceting.ANGULAR_TOLERANCE):
        mesh = tessellate(node.shape)  # the comparison's mesh, which lives on the solid
    else:
        from build123d import Shape
        from OCP.BRepBuilderAPI import BRepBuilderAPI_Copy

        bare = Shape.cast(BRepBuilderAPI_Copy(node.shape.wrapped, True, False).Shape())  # geometry, no mesh
        mesh = tessellate(bare, *deflection)
    return mesh


def clear(root: Path | None = None) -> None:
    """Remove the cached symbol meshes and their locks (of the cache folder ``root``, default the kit's)."""
    cache.clear("symbols", root)


T = TypeVar("T")

_KEPT_VERSIONS = ("build123d", "cadquery-ocp", "trimesh", "libigl", "manifold3d", "numpy")
"""The packages a kept result depends on besides the kit's own code."""


@functools.cache
def kit_digest() -> str:
    """The digest of every module of the kit (:func:`kit_sources`) and of :data:`_KEPT_VERSIONS`' versions."""
    from importlib.metadata import PackageNotFoundError, version

    def installed(name: str) -> str:
        try:
            return f"{name}={version(name)}"
        except PackageNotFoundError:
            return f"{name}=-"

    return _digest(kit_sources(), *map(installed, _KEPT_VERSIONS))


def shape_digest(shape) -> str:
    """The digest of a build123d solid's exact geometry: its BREP without
    triangulation. The same solid built in two processes has the same digest;
    a solid OCCT has meshed since may have another (the mesh updates it), which
    only costs a cache miss."""
    from OCP.BRepTools import BRepTools
    from OCP.TopTools import TopTools_FormatVersion

    out = io.BytesIO()
    BRepTools.Write_s(shape.wrapped, out, False, False, TopTools_FormatVersion.TopTools_FormatVersion_CURRENT)
    return hashlib.sha256(out.getvalue()).hexdigest()[:32]


def kept(what: tuple[str, ...], make: Callable[[], T], label: str | None = None) -> T:
    """``make()``'s result for ``what``, made once and kept in the kit's cache
    (``<cache>/kept/``, pickled, sealed by its digest: :func:`armature.cache.entry`)
    for every process that asks the same: the build123d side of a symbol (its
    faced mesh and tolerance, its comparison against OpenSCAD's mesh), which
    each of the suite's workers and each command in a copy had made again.

    Args:
        what: the key's parts (what is made, of which symbol, from which
            geometry: :func:`shape_digest`, :func:`openscad_key`); the
            package's code and the versions of its numeric libraries are
            added, so an edit of either is a new key.
        make: makes it.
        label: what it is, for the line about a damaged entry (default ``what[0]``).
    """
    return cache.entry("kept", _digest([], kit_digest(), *what), label or what[0], make, cache.PICKLE)
