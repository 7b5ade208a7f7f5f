"""The code read as a newcomer reads it: no module leans on another's private names, and every file, test,
module or name a comment or docstring points at is there.

Each check is a function of a checkout's root, run on this one and on a copy broken on purpose (so each is
shown to fail, naming the file, the line and what is wrong).
"""

from __future__ import annotations

import ast
import functools
import io
import re
import shutil
import tokenize
from collections.abc import Iterator
from pathlib import Path

import pytest

from conftest import ROOT

SOURCES = ("py", "scad", "tests", "bench", "tools")
"""The folders whose comments and docstrings are read."""
WRITTEN = {"report.md", "report.json"}
"""Files the kit writes into a folder the user names: a name, not a file of the checkout."""
GENERATED = ("scad/animations", "reports")
"""Folders ``make test`` writes (git-ignored)."""


def private_uses(root: Path) -> list[str]:
    """Every use, in ``py/armature``, of another module's ``_private`` name: ``module._name`` or
    ``from armature.<package> import _name`` (``path:line: what``)."""
    out = []
    for path in sorted((root / "py" / "armature").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        aliases: set[str] = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("armature"):
                for a in node.names:
                    if a.name.startswith("_") and not a.name.startswith("__"):
                        out.append(f"{path.relative_to(root)}:{node.lineno}: from {node.module} import {a.name}")
                    aliases.add(a.asname or a.name)
            elif isinstance(node, ast.Import):
                aliases |= {a.asname or a.name.split(".")[0] for a in node.names if a.name.startswith("armature")}
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Attribute)
                and isinstance(node.value, ast.Name)
                and node.value.id in aliases
                and node.attr.startswith("_")
                and not node.attr.startswith("__")
            ):
                out.append(f"{path.relative_to(root)}:{node.lineno}: {node.value.id}.{node.attr}")
    return out


def _notes(path: Path) -> Iterator[tuple[int, str]]:
    """(line, text) of every comment and docstring of a Python file, every ``//`` comment of an OpenSCAD one."""
    src = path.read_text(encoding="utf-8")
    if path.suffix == ".scad":
        for i, line in enumerate(src.splitlines(), 1):
            if "//" in line:
                yield i, line[line.index("//") :]
        return
    for tok in tokenize.generate_tokens(io.StringIO(src).readline):
        if tok.type == tokenize.COMMENT:
            yield tok.start[0], tok.string
    stack: list[ast.AST] = [ast.parse(src)]
    while stack:
        node = stack.pop()
        inner = [*getattr(node, "body", []), *getattr(node, "orelse", []), *getattr(node, "finalbody", [])]
        stack += [n for n in inner if isinstance(n, ast.stmt)] + list(getattr(node, "handlers", []))
        body = getattr(node, "body", None)
        if not isinstance(body, list):
            continue
        for a, b in zip([None, *body], body):
            if (
                (a is None and isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)))
                or isinstance(a, (ast.Assign, ast.AnnAssign))
            ) and (isinstance(b, ast.Expr) and isinstance(b.value, ast.Constant) and isinstance(b.value.value, str)):
                yield b.lineno, b.value.value


@functools.cache
def _defined(path: Path) -> dict[str, set[str]]:
    """The top-level names of a module, and each class's names: ``{"": {...}, "Class": {...}}``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out: dict[str, set[str]] = {"": set()}

    def names(body) -> set[str]:
        found = set()
        for n in body:
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                found.add(n.name)
            elif isinstance(n, ast.Assign):
                found |= {t.id for t in n.targets if isinstance(t, ast.Name)}
            elif isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name):
                found.add(n.target.id)
            elif isinstance(n, (ast.Import, ast.ImportFrom)):
                found |= {(a.asname or a.name).split(".")[0] for a in n.names}
            elif isinstance(n, (ast.If, ast.Try)):
                found |= names(n.body) | names(getattr(n, "orelse", []))
        return found

    out[""] = names(tree.body)
    for n in tree.body:
        if isinstance(n, ast.ClassDef):
            out[n.name] = names(n.body)
    return out


def _resolves(root: Path, dotted: str) -> bool:
    """Whether a dotted ``armature.<package>.<module>[.<name>[.<attribute>]]`` names a module of the checkout,
    or a name defined in one."""
    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):
        base = root / "py" / Path(*parts[:i])
        module = base.with_suffix(".py") if base.with_suffix(".py").is_file() else base / "__init__.py"
        if module.is_file():
            rest = parts[i:]
            if not rest:
                return True
            defined = _defined(module)
            if rest[0] not in defined[""]:
                return (base / rest[0]).is_dir()  # a sub-package not imported by its parent
            return len(rest) == 1 or rest[0] not in defined or rest[1] in defined[rest[0]]
    return False


_PATH = re.compile(r"(?<![\w/.-])((?:py|scad|tests|docs|bench|tools|poses|wasm|\.github|\.ci)/[^\s`'\"(),;:]*)")
_BARE = re.compile(r"(?<![\w/.<-])([A-Za-z_][\w-]*\.(?:md|py|scad))\b(?!\s*>)")
_MODULE = re.compile(r"(?<![\w.])(armature(?:\.[A-Za-z_]\w*)+)")
_TEST = re.compile(r"(?<![\w./])(test_[a-z0-9_]+)\b")


def broken_references(root: Path, only: list[Path] | None = None) -> list[str]:
    """Every path, bare file name, test or ``armature.`` name that a comment or docstring of the checkout's
    code (or of the files ``only``) names and that is not there (``path:line: what``)."""
    files = only or sorted(p for d in SOURCES for p in (root / d).rglob("*") if p.suffix in (".py", ".scad"))
    files = [p for p in files if "__pycache__" not in p.parts]
    present = {p.name for d in (*SOURCES, "docs", "poses", "wasm") for p in (root / d).rglob("*")} | {
        p.name for p in root.iterdir()
    }
    tests: set[str] = set()
    for p in (root / "tests").glob("test_*.py"):
        tests |= {p.stem, *re.findall(r"^(?:async )?def (test_\w+)", p.read_text(encoding="utf-8"), re.M)}
    out = []
    for path in files:
        for line, text in _notes(path):
            where = f"{path.relative_to(root)}:{line}"
            paths = [m.rstrip(".]") for m in _PATH.findall(text) if not set("<${*") & set(m)]
            out += [f"{where}: no {m}" for m in paths if not (root / m).exists() and not m.startswith(GENERATED)]
            out += [f"{where}: no file {m}" for m in _BARE.findall(text) if m not in present | WRITTEN]
            out += [f"{where}: no test {m}" for m in _TEST.findall(text) if m not in tests]
            out += [f"{where}: no {m}" for m in _MODULE.findall(text) if not _resolves(root, m)]
    return out


def test_no_module_uses_another_modules_private_name():
    assert private_uses(ROOT) == [], "make the name public in one module (build123d's style), or keep it inside"


def test_every_file_test_and_name_a_comment_points_at_is_there():
    assert broken_references(ROOT) == []


@pytest.fixture
def copy(tmp_path) -> Path:
    for d in SOURCES:
        shutil.copytree(ROOT / d, tmp_path / d, ignore=shutil.ignore_patterns("__pycache__", "animations"))
    for d in ("docs", "poses", "wasm", ".github", ".ci"):
        shutil.copytree(ROOT / d, tmp_path / d)
    for f in ROOT.iterdir():
        if f.is_file():
            shutil.copy(f, tmp_path / f.name)
    return tmp_path


def test_a_private_name_used_across_modules_is_found(copy):
    path = copy / "py" / "armature" / "scad" / "csg.py"
    path.write_text(path.read_text(encoding="utf-8").replace("openscad.execute(", "openscad._execute(", 1))
    assert private_uses(copy) == [f"py/armature/scad/csg.py:{_line(path, 'openscad._execute(')}: openscad._execute"]


BROKEN = [
    ("# the facts are in reference.md", "no file reference.md"),
    ("# tests/test_robot.py holds it", "no tests/test_robot.py"),
    ("# test_robot holds it", "no test test_robot"),
    ("# the driver is armature.freecad.plan._crowd_driver", "no armature.freecad.plan._crowd_driver"),
    ("# see :mod:`armature.fcstd_plan`", "no armature.fcstd_plan"),
]


def test_a_comment_pointing_at_nothing_is_found(copy):
    path = copy / "py" / "armature" / "hierarchy" / "frames.py"
    path.write_text(path.read_text(encoding="utf-8") + "".join(f"\n{note}\n" for note, _ in BROKEN))
    where = "py/armature/hierarchy/frames.py"
    assert broken_references(copy, [path]) == [f"{where}:{_line(path, note)}: {found}" for note, found in BROKEN]


def _line(path: Path, text: str) -> int:
    return next(i for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1) if text in line)
