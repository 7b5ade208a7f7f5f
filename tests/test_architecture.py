"""The layers of py/armature (docs/architecture.md), held by import-linter.

``make lint`` runs ``lint-imports`` on the package; these tests hold that
every module has its place in the layers (so no module is left out of the
contract, and with each layer's modules independent of each other no import
cycle is possible), and that the contracts fail where they should: an upward
import, two exporters that know each other, and the build123d twin reading
OpenSCAD are each refused by ``lint-imports``, naming the import.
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
    """The layers contract, top to bottom: each layer's modules."""
    (contract,) = [c for c in contracts() if c["type"] == "layers"]
    return [[m.strip() for m in layer.replace(":", "|").split("|")] for layer in contract["layers"]]


def modules() -> set[str]:
    """Every module of the package (a subpackage as one: its own layer holds its modules)."""
    out = set()
    for path in PACKAGE.iterdir():
        if path.suffix == ".py" and path.stem != "__init__":
            out.add(f"armature.{path.stem}")
        elif path.is_dir() and (path / "__init__.py").exists():
            out.add(f"armature.{path.name}")
    return out


def test_every_module_has_one_place_in_the_layers():
    placed = [m for layer in layers() for m in layer]
    assert sorted(placed) == sorted(set(placed)), "a module is in two layers"
    assert set(placed) == modules(), (
        f"not in a layer: {sorted(modules() - set(placed))}; "
        f"in a layer but not a module: {sorted(set(placed) - modules())}"
    )
    (contract,) = [c for c in contracts() if c["type"] == "layers"]
    assert all(":" not in layer for layer in contract["layers"]), (
        "every layer's modules are independent ('|'), so no cycle can hide inside a layer"
    )


def test_the_architecture_page_lists_the_layers_of_the_contract():
    """docs/architecture.md's table is the layers contract, layer by layer, in its order."""
    import re

    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    table = text.split("## The layers", 1)[1].split("\n\n| layer |", 1)[1].split("\n\n", 1)[0]
    rows = [line.split("|")[2] for line in table.splitlines()[2:] if line.startswith("|")]
    shown = [sorted("armature." + m for m in re.findall(r"`([a-z_]+)`", row)) for row in rows]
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
        ("frames", "cli", "Layers"),  # the bottom layer reaching the top
        ("tree", "compare", "Layers"),  # a lazy import inside a function counts too
        ("gltf", "step", "Exporters"),  # two formats that know each other
        ("models/humanoid", "csg", "The build123d twin"),  # the twin reading OpenSCAD's matrices
    ],
)
def test_an_import_across_the_contracts_fails_lint_imports(copy, module, imports, contract):
    path = copy / "py" / "armature" / f"{module}.py"
    text = path.read_text(encoding="utf-8")
    path.write_text(
        text + f"\n\ndef _crossing():\n    from armature import {imports}\n\n    return {imports}\n", encoding="utf-8"
    )
    result = lint_imports(copy)
    assert result.returncode != 0, result.stdout
    importer = "armature." + module.replace("/", ".")
    assert f"{importer} -> armature.{imports}" in result.stdout, result.stdout
    broken = [line for line in result.stdout.splitlines() if line.endswith("BROKEN")]
    assert any(line.startswith(contract) for line in broken), broken  # (others may break too, through it)
