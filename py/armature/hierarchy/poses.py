"""Poses: OpenSCAD Customizer parameter-set files, read strictly.

A pose file is what the OpenSCAD GUI writes next to a model when you press
"save preset"::

    {"fileFormatVersion": "1",
     "parameterSets": {"wave": {"theta": "45", "phi": "-15", "psi": "40"}}}

The GUI writes every value as a JSON string; JSON numbers are read too. A
pose maps every parameter of the model, in the .scad file's order, to degrees
(or millimetres, for a slide); a parameter missing from the set takes its default.

Everything is checked before OpenSCAD sees it: OpenSCAD renders its defaults
for an unknown set name and does not clamp a value to its slider. Each refusal
is a :class:`PoseError` naming the file, the set, the key and the value.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

from armature import atomic, paths
from armature.errors import InvalidValue
from armature.hierarchy import joints as _joints

Pose = dict[str, float]
"""Joint name -> value, in the model's parameter order."""

SET_NAME = re.compile(r"^[A-Za-z0-9_]+$")
_NUMBER = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")


class PoseError(InvalidValue):
    """A pose file, set, key or value that the kit refuses.

    Attributes:
        path: the pose file.
        set_name: the parameter set, or ``None`` for a file-level fault.
        key: the key at fault, or ``None``.
        value: the offending value, or ``None``.
    """

    def __init__(
        self, path: Path | str, reason: str, set_name: str | None = None, key: str | None = None, value: Any = None
    ) -> None:
        self.path, self.set_name, self.key, self.value = Path(path), set_name, key, value
        where = str(path)
        if set_name is not None:
            where += f": set {set_name!r}"
        if key is not None:
            where += f": {key} = {show_value(value)}"
        super().__init__(f"{where}: {reason}")


def show_value(value: Any) -> str:
    """A value as a refusal shows it: JSON (a string quoted), cut to 60 characters."""
    if isinstance(value, _Constant):
        return str(value)
    text = json.dumps(value, ensure_ascii=True) if not isinstance(value, str) else repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


class _Object(dict):
    """A JSON object that remembers the keys it saw twice."""

    duplicates: list[tuple[str, Any]]


def duplicates(value: Any) -> list[tuple[str, Any]]:
    """The (key, value) pairs a JSON object read by :func:`read_document` saw twice ([] for anything else)."""
    return value.duplicates if isinstance(value, _Object) else []


def _object(pairs: list[tuple[str, Any]]) -> _Object:
    obj = _Object()
    obj.duplicates = []
    for key, value in pairs:
        if key in obj:
            obj.duplicates.append((key, value))
        obj[key] = value
    return obj


class _Constant(str):
    """A bare ``NaN``, ``Infinity`` or ``-Infinity``, which Python's JSON reader takes and JSON does
    not: a marker, so the refusal names its set and key."""


_JSON_TYPES = {
    bool: "boolean",
    list: "array",
    dict: "object",
    _Object: "object",
    str: "string",
    type(None): "null",
    int: "number",
    float: "number",
}


def json_type(value: Any) -> str:
    """The JSON name of a parsed value's type (``object``, ``array``, ``string``, ...)."""
    return _JSON_TYPES.get(type(value), type(value).__name__)


def read_sets(path: Path | str) -> dict[str, dict[str, Any]]:
    """Read a parameter-set file (JSON), checking its shape but not its values.

    Returns:
        Set name -> {key: raw value}, in file order.

    Raises:
        PoseError: unreadable, not UTF-8, a byte-order mark, malformed JSON,
            duplicate keys, or not the Customizer's shape.
    """
    return read_document(path)["parameterSets"]


def read_document(path: Path | str) -> dict[str, Any]:
    """The whole parameter-set file, its shape checked as :func:`read_sets` does.

    Other top-level keys (the kit's ``"animations"``) are returned as read:
    JSON objects as dicts that remember duplicate keys (``.duplicates``, a
    list of (key, value)), a bare ``NaN``/``Infinity`` as a marker string
    that :func:`parse_value` refuses by name.

    Raises:
        PoseError: as :func:`read_sets`.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise PoseError(path, f"cannot read: {exc.strerror or exc}") from None
    if data.startswith(b"\xef\xbb\xbf"):
        raise PoseError(path, "starts with a UTF-8 byte-order mark; save it as plain UTF-8")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise PoseError(path, f"is not UTF-8 (byte {exc.start})") from None
    if not text.strip():
        raise PoseError(path, "is empty")
    try:
        doc = json.loads(text, object_pairs_hook=_object, parse_constant=_Constant)
    except json.JSONDecodeError as exc:
        raise PoseError(path, f"malformed JSON at line {exc.lineno} column {exc.colno}: {exc.msg}") from None
    if not isinstance(doc, _Object):  # every JSON object is read as one
        raise PoseError(path, f"top level is a JSON {json_type(doc)}, not an object with parameterSets")
    if doc.duplicates:
        raise PoseError(path, f"the key {doc.duplicates[0][0]!r} appears twice at the top level")
    version = doc.get("fileFormatVersion", "1")
    if str(version) != "1":
        raise PoseError(path, f'fileFormatVersion {version!r} is not "1"')
    sets = doc.get("parameterSets")
    if sets is None:
        raise PoseError(path, 'has no "parameterSets"')
    if not isinstance(sets, _Object):
        raise PoseError(path, f'"parameterSets" is a JSON {json_type(sets)}, not an object')
    if sets.duplicates:
        raise PoseError(path, 'appears twice in "parameterSets"', sets.duplicates[0][0])
    for name, body in sets.items():
        if not isinstance(body, _Object):
            raise PoseError(path, f"is a JSON {json_type(body)}, not an object of parameters", name)
        if body.duplicates:
            key, value = body.duplicates[0]
            raise PoseError(path, "the key appears twice in the set", name, key, value)
    return doc


def parse_value(raw: Any) -> float:
    """One pose value as a float: a JSON number, or a string holding only a number.

    Raises:
        InvalidValue: booleans, lists, objects, null, empty or non-numeric
            strings (``"30deg"``), and non-finite values (``"nan"``, ``1e999``).
    """
    if isinstance(raw, _Constant):
        raise InvalidValue(f"is a bare {raw}, which JSON does not allow and no joint can take")
    if isinstance(raw, bool) or raw is None or isinstance(raw, (list, dict)):
        raise InvalidValue(f"is a JSON {json_type(raw)}, not a number")
    if isinstance(raw, str):
        if not _NUMBER.match(raw):
            raise InvalidValue("is not a number" if raw.strip() else "is empty")
        value = float(raw)
    elif isinstance(raw, (int, float)):
        value = float(raw)
    else:  # pragma: no cover - json gives nothing else
        raise InvalidValue(f"is a {type(raw).__name__}, not a number")
    if not math.isfinite(value):
        raise InvalidValue("is not a finite number")
    return value


def _literal_data(text: Any) -> Any:
    """An OpenSCAD literal (or the GUI's string of one) as comparable data."""
    if not isinstance(text, str):
        return text
    text = text.strip()
    if len(text) >= 2 and text[0] == text[-1] == '"':
        return text[1:-1]
    try:
        return json.loads(text)
    except ValueError:
        return text


def _same_literal(raw: Any, written: str) -> bool:
    a, b = _literal_data(raw), _literal_data(written)
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same_literal(x, json.dumps(y)) for x, y in zip(a, b))
    return a == b


def available(model: str, path: Path | str | None = None) -> list[str]:
    """The set names in ``model``'s pose file (or ``path``), in file order."""
    return list(read_sets(path or paths.pose_file(model)))


def validate(model: str, set_name: str, body: dict[str, Any], path: Path | str) -> Pose:
    """Check one parameter set against ``model``'s parameters; fill defaults.

    A set saved by the OpenSCAD GUI also holds the model's hidden and fixed
    assignments (``part``, ``show_frames``, the dimensions): they are accepted
    when they equal the .scad file's, and left out of the pose.

    Raises:
        PoseError: an unknown key, a fixed key with another value, a value
            that is not a number, or a value outside its slider range.
    """
    params = {p.name: p for p in _joints.parameters(model)}
    fixed = _joints.fixed(model)
    for key, raw in body.items():
        if key in fixed:
            if not _same_literal(raw, fixed[key]):
                raise PoseError(
                    path, f"is fixed in {model}.scad as {fixed[key]}; a pose may not change it", set_name, key, raw
                )
            continue
        if key not in params:
            raise PoseError(path, f"unknown parameter for {model} (it has: {', '.join(params)})", set_name, key, raw)
    pose: Pose = {}
    for name, param in params.items():
        if name not in body:
            pose[name] = param.default
            continue
        raw = body[name]
        try:
            value = parse_value(raw)
            param.check(value)
        except ValueError as exc:
            raise PoseError(path, str(exc), set_name, name, raw) from None
        pose[name] = value
    return pose


def resolve(model: str, set_name: str, path: Path | str | None = None) -> Pose:
    """The pose ``set_name`` of ``model``, checked and complete.

    Args:
        model: the model's name (``scad/<model>.scad``).
        set_name: the parameter set.
        path: the pose file; default ``poses/<model>.json``.

    Returns:
        Every parameter of the model -> its value.

    Raises:
        PoseError: the file, the set, a key or a value is refused.
    """
    path = Path(path) if path is not None else paths.pose_file(model)
    sets = read_sets(path)
    if not SET_NAME.match(set_name):
        raise PoseError(path, "a pose name may hold only letters, digits and _ (it names files)", set_name)
    if set_name not in sets:
        raise PoseError(path, f"no such pose for {model} (it has: {', '.join(sets) or 'none'})", set_name)
    return validate(model, set_name, sets[set_name], path)


def resolve_all(model: str, path: Path | str | None = None) -> dict[str, Pose]:
    """Every pose of ``model``'s pose file, each checked; the first refusal raises."""
    path = Path(path) if path is not None else paths.pose_file(model)
    return {name: resolve(model, name, path) for name in read_sets(path)}


def text_of(value: float) -> str:
    """A value as the OpenSCAD GUI writes it: ``"45"``, ``"-12.5"``."""
    return str(int(value)) if float(value).is_integer() else repr(float(value))


def merge(model: str, read_poses: dict[str, Pose], target: Path | str | None = None) -> Path:
    """Write ``read_poses`` into the model's pose file, atomically.

    A pose already in the file keeps its keys and their order, the GUI's
    strings for the values that did not change and the fixed keys the GUI
    writes (``part``, ``show_frames``); a new pose goes at the end. Other
    sets and the animations stay as they are. The merged file is checked as
    a whole (every pose, :func:`resolve_all`) before it
    replaces the old one.

    Returns:
        The pose file.

    Raises:
        PoseError: the merged file is refused (the old one is left as it was).
    """
    target = Path(target) if target is not None else paths.pose_file(model)
    doc: dict[str, Any] = (
        json.loads(target.read_text(encoding="utf-8"))
        if target.exists()
        else {"fileFormatVersion": "1", "parameterSets": {}}
    )
    sets = doc.setdefault("parameterSets", {})
    for name, pose in read_poses.items():
        old = sets.get(name, {})
        new = dict(old)
        for param, value in pose.items():
            try:
                same = param in old and float(parse_value(old[param])) == value
            except ValueError:
                same = False
            if not same:
                new[param] = text_of(value)
        sets[name] = new
    with atomic.target(target) as tmp:
        tmp.write_text(json.dumps(doc, indent=4) + "\n", encoding="utf-8")
        resolve_all(model, tmp)
    return target
