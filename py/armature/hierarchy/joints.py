"""Joints: the Customizer parameters of a model's .scad file.

The .scad entry file is the one place where a joint's name, default and range
are written: ``phi = 0; // [-90:1:90]`` under ``/* [Joints] */``. OpenSCAD's
Customizer shows it as a slider; this module reads the same lines, so the
Python side, the pose validation and ``armature joints`` can never disagree
with the GUI.

The rules are OpenSCAD's: parameters are the literal assignments at the top of
the file before the first module (the first ``{``); the comment line above one
is its description; a same-line ``// [min:step:max]`` (or ``// [min:max]``)
comment is its slider; ``/* [Tab] */`` starts a group and ``/* [Hidden] */``
hides what follows. Joints are the slider parameters of the ``Joints`` tab;
other visible tabs (``Scene``) hold the rest of a pose's parameters.
"""

from __future__ import annotations

import math
import re
from dataclasses import asdict, dataclass
from functools import cache
from pathlib import Path

from armature import paths
from armature.errors import InvalidValue, UnknownName

_TAB = re.compile(r"^\s*/\*\s*\[(?P<tab>[^\]]+)\]\s*\*/\s*$")
_ASSIGN = re.compile(r"^\s*(?P<name>[A-Za-z_][A-Za-z0-9_]*)\s*=\s*(?P<value>[^;]+?)\s*;\s*(?://\s*(?P<widget>.*))?$")
_SLIDER = re.compile(r"^\[\s*(?P<a>[-+0-9.eE]+)\s*:\s*(?P<b>[-+0-9.eE]+)\s*(?::\s*(?P<c>[-+0-9.eE]+)\s*)?\]")
_NUMBER = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")

JOINT_TAB = "Joints"
SCENE_TAB = "Scene"


@dataclass(frozen=True)
class Parameter:
    """One Customizer parameter of a model.

    Attributes:
        name: the variable name, the same in the .scad file, the Python model
            and the pose file.
        default: the value assigned in the .scad file.
        minimum: the slider's low end (``None`` when it has no slider).
        maximum: the slider's high end (``None`` when it has no slider).
        step: the slider's step (``None`` when it has none).
        description: the comment line above the assignment.
        tab: the Customizer tab it sits in.
    """

    name: str
    default: float
    minimum: float | None
    maximum: float | None
    step: float | None
    description: str
    tab: str

    @property
    def slider(self) -> tuple[float, float, float]:
        """``(minimum, maximum, step)`` of a parameter with a slider.

        Raises:
            ValueError: it has no slider.
        """
        if self.minimum is None or self.maximum is None or self.step is None:
            raise InvalidValue(f"{self.name} has no slider")
        return self.minimum, self.maximum, self.step

    @property
    def is_joint(self) -> bool:
        """True for the slider parameters of the ``Joints`` tab."""
        return self.tab == JOINT_TAB and self.minimum is not None

    def check(self, value: float) -> None:
        """Raise ``ValueError`` unless ``value`` is finite and within the slider range.

        The message reads on from the value: ``"is outside the range of phi, [-90, 90]"``.
        """
        if not math.isfinite(value):
            raise InvalidValue("is not a finite number")
        if self.minimum is not None and self.maximum is not None and not self.minimum <= value <= self.maximum:
            raise InvalidValue(f"is outside the range of {self.name}, [{self.minimum:g}, {self.maximum:g}]")

    def as_dict(self) -> dict:
        """The parameter as plain JSON-ready data."""
        return asdict(self)


@dataclass(frozen=True)
class _Assignment:
    lineno: int
    tab: str
    description: str
    name: str
    value: str
    widget: str

    @property
    def is_parameter(self) -> bool:
        """A pose parameter: a visible numeric literal."""
        return self.tab != "Hidden" and bool(_NUMBER.match(self.value))


def _assignments(text: str) -> list[_Assignment]:
    """The literal assignments before the first ``{``, as the Customizer sees them."""
    out: list[_Assignment] = []
    tab = "Parameters"
    last_comment = ""
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if "{" in line.split("//", 1)[0]:
            break
        m = _TAB.match(line)
        if m:
            tab, last_comment = m.group("tab").strip(), ""
            continue
        if line.startswith("//"):
            last_comment = line[2:].strip()
            continue
        m = _ASSIGN.match(line)
        if m:
            out.append(
                _Assignment(
                    lineno,
                    tab,
                    last_comment,
                    m.group("name"),
                    m.group("value").strip(),
                    (m.group("widget") or "").strip(),
                )
            )
        last_comment = ""
    return out


def parse_parameters(text: str, source: str = "<scad>") -> list[Parameter]:
    """Read the Customizer parameters from the text of a .scad file.

    Args:
        text: the file's text.
        source: a name for error messages.

    Returns:
        The visible numeric parameters in file order (``Hidden`` ones and
        non-numeric ones, like ``part = "all"``, are left out).

    Raises:
        ValueError: a slider whose range is malformed or whose default lies
            outside it.
    """
    params: list[Parameter] = []
    for a in _assignments(text):
        if not a.is_parameter:
            continue
        lo = hi = step = None
        s = _SLIDER.match(a.widget)
        if s:
            first, second, third = s.group("a"), s.group("b"), s.group("c")
            lo, hi = float(first), float(third if third is not None else second)
            step = float(second) if third is not None else 1.0
            if not lo < hi:
                raise InvalidValue(f"{source}:{a.lineno}: {a.name}: slider range [{a.widget}] is empty")
        p = Parameter(a.name, float(a.value), lo, hi, step, a.description, a.tab)
        if lo is not None and hi is not None and not lo <= p.default <= hi:
            raise InvalidValue(f"{source}:{a.lineno}: {a.name} = {a.value} lies outside its slider {a.widget}")
        params.append(p)
    return params


def parse_fixed(text: str) -> dict[str, str]:
    """The top-level assignments before the first ``{`` that are NOT pose
    parameters: the ``Hidden`` ones and the non-numeric ones.

    The OpenSCAD GUI writes every one of them into a preset it saves
    (``part``, ``show_frames``, the dimension constants), so the pose reader
    must know them.

    Returns:
        Name -> the assigned text, as written (``'"all"'``, ``'[26, 6, 44]'``).
    """
    return {a.name: a.value for a in _assignments(text) if not a.is_parameter}


_LITERAL = re.compile(r'^(?:[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|"[^"\\]*"|true|false)$')


def customizer_names(text: str) -> set[str]:
    """The names a Customizer parameter set can set in a .scad file.

    OpenSCAD 2025 applies a set's value only to a parameter its Customizer
    shows: a literal (number, string, boolean) assigned at the top of the
    file, before the first ``{``, outside ``/* [Hidden] */``. (2021.01 applied
    it to any such assignment, hidden ones too.) The runner passes the other
    values with ``-D`` (:func:`armature.scad.openscad.run`).
    """
    return {a.name for a in _assignments(text) if a.tab != "Hidden" and _LITERAL.match(a.value)}


@cache
def _parameters_of_file(path: Path, mtime: float) -> tuple[Parameter, ...]:
    return tuple(parse_parameters(path.read_text(encoding="utf-8"), str(path)))


@cache
def _fixed_of_file(path: Path, mtime: float) -> dict[str, str]:
    return parse_fixed(path.read_text(encoding="utf-8"))


def fixed(model: str) -> dict[str, str]:
    """The fixed (hidden or non-numeric) assignments of ``model``'s .scad file."""
    parameters(model)  # KeyError for an unknown model
    path = paths.scad_file(model)
    return dict(_fixed_of_file(path, path.stat().st_mtime))


def parameters(model: str) -> tuple[Parameter, ...]:
    """The visible Customizer parameters of ``model``, read from ``scad/<model>.scad``.

    Raises:
        KeyError: no such model.
    """
    path = paths.scad_file(model)
    if not path.is_file():
        raise UnknownName(f"unknown model {model!r}: no {path}")
    return _parameters_of_file(path, path.stat().st_mtime)


def joints(model: str) -> tuple[Parameter, ...]:
    """The joints of ``model`` (sliders of the ``Joints`` tab), in file order."""
    return tuple(p for p in parameters(model) if p.is_joint)


def is_scene(model: str) -> bool:
    """True for a model whose Customizer has a ``Scene`` tab (the traffic, the
    crowd): an array of instances of one compound symbol, many models in one."""
    return any(p.tab == SCENE_TAB for p in parameters(model))
