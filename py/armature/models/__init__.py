"""The models: each module here is the build123d twin of ``scad/<name>.scad``.

A model module has ``build(pose) -> Node`` (the root of its tree) and
``NAME``; its joints are read from the .scad file (:mod:`armature.hierarchy.joints`).
Importing a model imports build123d; :func:`names` does not.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from types import ModuleType

from armature import paths
from armature.errors import UnknownName


def names() -> tuple[str, ...]:
    """The model names, sorted: every ``scad/<name>.scad`` (no build123d import).

    A model is three files of one name: ``scad/<name>.scad``,
    ``py/armature/models/<name>.py`` and ``poses/<name>.json``.
    """
    return tuple(sorted(p.stem for p in paths.SCAD_DIR.glob("*.scad")))


def get(name: str) -> ModuleType:
    """The model module ``armature.models.<name>``.

    Raises:
        KeyError: not a model of the kit.
    """
    _known(name)
    return importlib.import_module(f"armature.models.{name}")


def scad(name: str) -> Path:
    """The .scad entry file of a model.

    Raises:
        KeyError: not a model of the kit.
    """
    _known(name)
    return paths.scad_file(name)


def _known(name: str) -> None:
    if name not in names():
        raise UnknownName(f"unknown model {name!r} (models: {', '.join(names())})")
