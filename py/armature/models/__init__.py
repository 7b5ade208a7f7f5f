"""The build123d twins of ``scad/<name>.scad``: one module per model, each ending in ``MODEL = Model(...)``.

Imports :mod:`armature.solids`, :mod:`armature.meshes`, :mod:`armature.hierarchy` and the core, never
OpenSCAD. :func:`names` imports no model (nor build123d); :func:`get` imports one.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

from armature import paths
from armature.errors import InvalidValue, UnknownName

if TYPE_CHECKING:
    from armature.hierarchy.frames import Joint
    from armature.hierarchy.tree import Node

PLA_DENSITY = 1240.0
"""kg/m^3: what a model's parts weigh by default (PLA), in its URDF and MJCF."""


@dataclass(frozen=True)
class Model:
    """What a model module provides, as ``MODEL = Model(...)`` (docs/new-model.md).

    Attributes:
        name: the model's name: the stem of ``scad/<name>.scad``, of the module and of ``poses/<name>.json``.
        build: a checked pose (every Customizer parameter -> its number,
            :func:`armature.hierarchy.poses.resolve`) -> the root :class:`~armature.hierarchy.tree.Node`
            of the posed tree.
        density: kg/m^3 of its parts, for the URDF's and the MJCF's masses; the ``.scad``'s ``DENSITY`` states
            the same.
        efforts: joint -> its effort limit in the URDF and the MJCF (N m, N for a slide); a joint not named
            takes its kind's default (:data:`armature.robots.robot.DEFAULT_EFFORT`).
        velocities: joint -> its velocity limit (rad/s, m/s); likewise.
        freecad_joint: for a joint driven by a formula of the parameters (not ``ratio * parameter``):
            ``(joint, node name) -> its FreeCAD expression``, a number for a constant, or ``None`` for a joint
            it does not drive (:mod:`armature.freecad.plan`).
        suite_size: a scene's Scene values for the test suite's whole-file checks, where its shipped size makes
            them slow (the hotel's rooms): ``{}`` for none.
        instances: a scene's layout as formulas for the browser page (:mod:`armature.view.description`):
            ``{"count", "name", "place"}``, each a formula of the parameters and the instance's index ``i``;
            ``None`` for a model that is no scene.
        joint_formula: for a joint driven by a formula of the parameters: ``joint -> its value as a formula``
            for the browser page (of the parameters and, in a scene, ``i``), or ``None`` for a joint it does
            not drive.
    """

    name: str
    build: Callable[[Mapping[str, float]], Node]
    density: float = PLA_DENSITY
    efforts: Mapping[str, float] = field(default_factory=dict)
    velocities: Mapping[str, float] = field(default_factory=dict)
    freecad_joint: Callable[[Joint, str], str | float | None] | None = None
    suite_size: Mapping[str, float] = field(default_factory=dict)
    instances: Mapping[str, Any] | None = None
    joint_formula: Callable[[Joint], Any] | None = None

    def __post_init__(self) -> None:
        if not self.density > 0:
            raise InvalidValue(f"{self.name}: density {self.density!r} must be a positive number of kg/m^3")


def names() -> tuple[str, ...]:
    """The model names, sorted: every ``scad/<name>.scad`` (no build123d import).

    A model is three files of one name: ``scad/<name>.scad``,
    ``py/armature/models/<name>.py`` and ``poses/<name>.json``.
    """
    return tuple(sorted(p.stem for p in paths.SCAD_DIR.glob("*.scad")))


def module(name: str) -> ModuleType:
    """The module ``armature.models.<name>`` (its dimensions and node functions).

    Raises:
        UnknownName: not a model of the kit.
    """
    _known(name)
    return importlib.import_module(f"armature.models.{name}")


def get(name: str) -> Model:
    """The :class:`Model` of ``name``: its module's ``MODEL``.

    Raises:
        UnknownName: not a model of the kit.
        InvalidValue: its module has no ``MODEL`` of that name.
    """
    made = getattr(module(name), "MODEL", None)
    if not isinstance(made, Model) or made.name != name:
        raise InvalidValue(
            f"py/armature/models/{name}.py: ends with no MODEL = Model(name={name!r}, build=build) "
            "(docs/new-model.md, the Python twin)"
        )
    return made


def scad(name: str) -> Path:
    """The .scad entry file of a model.

    Raises:
        UnknownName: not a model of the kit.
    """
    _known(name)
    return paths.scad_file(name)


def _known(name: str) -> None:
    if name not in names():
        raise UnknownName(f"unknown model {name!r} (models: {', '.join(names())})")
