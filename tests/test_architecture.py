"""The packages of py/armature and their layers (docs/architecture.md), held by import-linter.

``make lint`` runs ``lint-imports`` on the package; these tests hold that
every package has its place in the layers (the contract is exhaustive, and
no cycle may form among the modules of a package), that each folder shows
one concept, and that the contracts fail where they should: an upward
import, two packages of one layer that know each other, two exporters that
know each other, the build123d twin reading OpenSCAD and a cycle inside a
package are each refused by ``lint-imports``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import tomllib

from conftest import ROOT

PACKAGE = ROOT / "py" / "armature"
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")


def contracts() -> list[dict]:
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["importlinter"]["contracts"]


def layers() -> list[list[str]]:
    """The packages' layers contract, top to bottom: each layer's packages and top-level modules."""
    (contract,) = [c for c in contracts() if c["type"] == "layers"]
    return [[m.strip() for m in layer.replace(":", "|").split("|")] for layer in contract["layers"]]


def children() -> set[str]:
    """Every package and top-level module of ``armature``."""
    out = set()
    for path in PACKAGE.iterdir():
        if path.suffix == ".py" and path.stem != "__init__":
            out.add(path.stem)
        elif path.is_dir() and (path / "__init__.py").exists():
            out.add(path.name)
    return out


def packages() -> list[Path]:
    """Every package folder of ``py/armature``, the top one included."""
    return sorted(p.parent for p in PACKAGE.rglob("__init__.py") if "__pycache__" not in p.parts)


def test_every_package_has_one_place_in_the_layers():
    placed = [m for layer in layers() for m in layer]
    assert sorted(placed) == sorted(set(placed)), "a package is in two layers"
    assert set(placed) == children(), (
        f"not in a layer: {sorted(children() - set(placed))}; "
        f"in a layer but not a package or module: {sorted(set(placed) - children())}"
    )
    (contract,) = [c for c in contracts() if c["type"] == "layers"]
    assert contract["containers"] == ["armature"] and contract["exhaustive"], "a new package must be placed"
    assert all(":" not in layer for layer in contract["layers"]), (
        "every layer's packages are independent ('|'), so no cycle can hide inside a layer"
    )
    assert [c["ancestors"] for c in contracts() if c["type"] == "acyclic_siblings"] == [["armature"]], (
        "no cycle among the modules of any package"
    )


@pytest.mark.parametrize("folder", packages(), ids=lambda p: str(p.relative_to(PACKAGE.parent)))
def test_a_folder_shows_its_concept(folder):
    """At most 15 modules a folder, no three of them named with one prefix (``fcstd_*``), and a docstring
    in its ``__init__.py`` that says what it holds and what it may import."""
    import ast
    from collections import Counter

    mods = sorted(p.stem for p in folder.glob("*.py") if p.stem not in ("__init__", "__main__"))
    assert len(mods) <= 15, f"{folder}: {len(mods)} modules; split it by concept"
    prefixes = Counter(m.split("_")[0] for m in mods if "_" in m)
    prefixes.update(m for m in mods if any(o.startswith(m + "_") for o in mods))
    crowded = {p: n for p, n in prefixes.items() if n >= 3}
    assert not crowded, f"{folder}: modules sharing a prefix {crowded}: a package of their own?"
    doc = ast.get_docstring(ast.parse((folder / "__init__.py").read_text(encoding="utf-8")))
    assert doc and "import" in doc.lower(), f"{folder}/__init__.py: no docstring saying what it holds and may import"


def test_the_architecture_page_lists_the_layers_of_the_contract():
    """docs/architecture.md's table is the packages' layers contract, layer by layer, in its order."""
    import re

    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    table = text.split("## The layers", 1)[1].split("\n\n| layer |", 1)[1].split("\n\n", 1)[0]
    rows = [line.split("|")[2] for line in table.splitlines()[2:] if line.startswith("|")]
    shown = [sorted(re.findall(r"`([a-z_]+)/?`", row)) for row in rows]
    assert shown == [sorted(layer) for layer in layers()]


def lint_imports(root: Path) -> subprocess.CompletedProcess:
    """lint-imports on a copy of the package under ``root`` (``root/py/armature``), with the kit's contracts."""
    env = {**os.environ, "PYTHONPATH": str(root / "py")}
    return subprocess.run(
        [str(LINT_IMPORTS), "--no-cache", "--no-logo", "--config", str(root / "pyproject.toml")],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


@pytest.fixture
def copy(tmp_path) -> Path:
    shutil.copytree(PACKAGE, tmp_path / "py" / "armature", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    return tmp_path


def test_the_package_keeps_its_contracts(copy):
    result = lint_imports(copy)
    assert result.returncode == 0, result.stdout + result.stderr
    assert f"{len(contracts())} kept, 0 broken" in result.stdout


@pytest.mark.parametrize(
    "module, imports, contract",
    [
        ("hierarchy/frames", "cli.app", "Packages"),  # the bottom layer reaching the top
        ("hierarchy/tree", "comparison.compare", "Packages"),  # a lazy import inside a function counts too
        ("robots/urdf", "freecad.plan", "Packages"),  # two packages of one layer that know each other
        ("formats/gltf", "formats.step", "Exporters"),  # two formats that know each other
        ("models/humanoid", "scad.csg", "The build123d twin"),  # the twin reading OpenSCAD's matrices
        ("comparison/figures", "comparison.report", "No cycle"),  # report imports figures: a cycle
    ],
)
def test_an_import_across_the_contracts_fails_lint_imports(copy, module, imports, contract):
    path = copy / "py" / "armature" / f"{module}.py"
    text = path.read_text(encoding="utf-8")
    package, name = imports.rsplit(".", 1)
    path.write_text(
        text + f"\n\ndef _crossing():\n    from armature.{package} import {name}\n\n    return {name}\n",
        encoding="utf-8",
    )
    result = lint_imports(copy)
    assert result.returncode != 0, result.stdout
    importer = "armature." + module.replace("/", ".")
    if contract != "No cycle":  # (the cycle's report names the packages' dependencies, not the one import)
        assert f"{importer} -> armature.{imports}" in result.stdout, result.stdout
    broken = [line for line in result.stdout.splitlines() if line.endswith("BROKEN")]
    assert any(line.startswith(contract) for line in broken), broken  # (others may break too, through it)
