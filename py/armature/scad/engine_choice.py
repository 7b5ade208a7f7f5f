"""Which OpenSCAD engine renders what, and forcing a backend.

The engines themselves are found by :mod:`armature.scad.engines`. Which one
renders (:func:`choose`):

- meshes (STL, 3MF, OFF): an engine with the Manifold backend (far faster than
  CGAL: docs/engines.md), a native one before wasm; otherwise CGAL, and the
  process says so once on stderr, with how to get the fast one;
- the CSG tree (``-o x.csg``: no geometry is computed): the quickest to start,
  a native binary before Node;
- PNG: a native binary (OpenGL).

``ARMATURE_ENGINE=manifold|cgal``, or ``--engine`` on the commands that render
(:func:`select`), forces the backend: ``manifold`` needs an engine that has
it, ``cgal`` renders with a native binary's CGAL (the GUI's engine). PNGs stay
on the native binary either way.
"""

from __future__ import annotations

import contextlib
import os
import sys
import threading
from collections.abc import Iterator
from dataclasses import asdict, dataclass

from armature.scad.engines import BACKENDS, ENGINE_ENV, Engine, Missing, OpenSCADError, survey


@dataclass(frozen=True)
class Choice:
    """An engine and the backend it renders with."""

    engine: Engine
    backend: str

    def argv(self) -> list[str]:
        """The command up to the options: ``[node, launcher, "--hardwarnings", "--backend=manifold"]``,
        ``--hardwarnings`` right after the program on every engine (tests find the runs by it)."""
        backend = ["--backend=manifold"] if self.backend == "manifold" else []
        return [*self.engine.command, "--hardwarnings", *backend]

    def environment(self) -> dict[str, str] | None:
        """The environment of the run: this process's, plus the engine's."""
        return {**os.environ, **dict(self.engine.env)} if self.engine.env else None

    def describe(self) -> str:
        return f"{self.engine.describe()}, {self.backend.upper() if self.backend == 'cgal' else 'Manifold'}"


_selected: list[str] = []
_select_lock = threading.Lock()


def select(name: str | None) -> None:
    """Force a backend for every render of this process (``--engine``);
    ``None`` goes back to ``$ARMATURE_ENGINE`` or the fastest.

    Raises:
        OpenSCADError: a name that is not ``manifold`` or ``cgal``.
    """
    if name is not None and name not in BACKENDS:
        raise OpenSCADError(f"--engine {name!r}: give manifold or cgal")
    with _select_lock:
        _selected[:] = [name] if name else []


@contextlib.contextmanager
def using(name: str | None) -> Iterator[None]:
    """Render with ``name`` (``"manifold"``, ``"cgal"``, ``None``: the default) inside the block."""
    with _select_lock:
        before = list(_selected)
    select(name)
    try:
        yield
    finally:
        with _select_lock:
            _selected[:] = before


def forced() -> str | None:
    """The backend forced by :func:`select` or ``$ARMATURE_ENGINE``, or ``None``.

    Raises:
        OpenSCADError: ``ARMATURE_ENGINE`` holds another value.
    """
    with _select_lock:
        if _selected:
            return _selected[0]
    value = os.environ.get(ENGINE_ENV, "").strip()
    if value and value not in BACKENDS:
        raise OpenSCADError(f"{ENGINE_ENV}={value!r}: give manifold or cgal (or leave it unset: the fastest)")
    return value or None


_noted: set[str] = set()
_note_lock = threading.Lock()


def _note_once(choice: Choice, missing: list[Missing]) -> None:
    with _note_lock:
        if "cgal" in _noted:
            return
        _noted.add("cgal")
    why = "; ".join(m.reason for m in missing if m.kind == "wasm") or "no engine with the Manifold backend"
    print(
        f"armature: rendering meshes with {choice.describe()}, the slow engine ({why}); "
        "`make setup` installs the fast one (OpenSCAD 2025.01.19 with Manifold, under Node)",
        file=sys.stderr,
    )


def choose(output: str = "mesh", *, note: bool = True) -> Choice:
    """The engine and backend that render ``output``.

    Args:
        output: ``"mesh"`` (STL, 3MF, OFF), ``"csg"`` or ``"png"``.
        note: say once per process on stderr when meshes fall back to CGAL
            (no engine with Manifold here), and how to get the fast one.

    Raises:
        OpenSCADError: no engine can do it (the message says what to do), or
            a bad ``ARMATURE_ENGINE``.
    """
    want = forced()
    engines, missing = survey()
    if not engines:
        raise OpenSCADError("; ".join(m.reason for m in missing))
    if output == "png":
        gl = [e for e in engines if e.gl]
        if not gl:
            raise OpenSCADError(
                "rendering a PNG needs a native OpenSCAD with OpenGL (`make setup` installs "
                f"Debian's openscad); found only {', '.join(e.describe() for e in engines)}"
            )
        engine = gl[0]
        return Choice(engine, "manifold" if want == "manifold" and engine.manifold else "cgal")
    with_manifold = [e for e in engines if e.manifold]
    if want == "manifold":
        if not with_manifold:
            why = "; ".join(m.reason for m in missing if m.kind == "wasm")
            raise OpenSCADError(
                f"the manifold engine was asked for, but no OpenSCAD here has the Manifold backend "
                f"({', '.join(e.describe() for e in engines)} has CGAL only"
                f"{'; ' + why if why else ''})"
            )
        return Choice(with_manifold[0], "manifold")
    if want == "cgal":
        native = [e for e in engines if e.kind == "native"]
        return Choice((native or engines)[0], "cgal")
    if output == "csg":  # no geometry: the quickest to start
        return Choice(engines[0], "manifold" if engines[0].manifold else "cgal")
    if with_manifold:
        return Choice(with_manifold[0], "manifold")
    choice = Choice(engines[0], "cgal")
    if note:
        _note_once(choice, missing)
    return choice


def report() -> dict:
    """What :command:`armature engines` prints: the engines found, the ones
    missing and why, and which renders meshes, CSG and PNG.

    Raises:
        OpenSCADError: a bad ``ARMATURE_ENGINE``, or ``OPENSCAD`` names a
            missing binary.
    """
    engines, missing = survey()
    renders = {}
    for output in ("mesh", "csg", "png"):
        try:
            c = choose(output, note=False)
            renders[output] = {"engine": c.engine.as_dict(), "backend": c.backend, "describe": c.describe()}
        except OpenSCADError as exc:
            renders[output] = {"error": str(exc)}
    return {
        "forced": forced(),
        "engines": [e.as_dict() for e in engines],
        "missing": [asdict(m) for m in missing],
        "renders": renders,
    }


def format_report(data: dict) -> str:
    """:func:`report` as text."""
    rows = [f"{'engine':<8}{'version':<12}{'backends':<16}{'png':<5}{'3mf':<5}command"]
    for e in data["engines"]:
        rows.append(
            f"{e['kind']:<8}{e['version']:<12}{', '.join(e['backends']):<16}{'yes' if e['png'] else 'no':<5}"
            f"{'yes' if e['3mf'] else 'no':<5}{' '.join(e['command'])}"
        )
    for m in data["missing"]:
        rows.append(
            f"{m['kind']:<8}{'-':<12}{'-':<16}{'-':<5}{'-':<5}not found: {m['reason']} (`make setup` installs it)"
        )
    rows.append("")
    forced_by = f" (forced: {data['forced']})" if data["forced"] else ""
    for output, label in (("mesh", "meshes (STL, 3MF)"), ("csg", "CSG tree"), ("png", "pictures (PNG)")):
        r = data["renders"][output]
        rows.append(f"{label:<18} {r.get('describe') or 'none: ' + r['error']}{forced_by if output == 'mesh' else ''}")
    return "\n".join(rows)
