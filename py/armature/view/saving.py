"""Saving a parameter set from the browser page into the pose file, as the OpenSCAD GUI's "+" and "save preset" do.

:func:`save` checks the set exactly as a pose file's set is checked
(:func:`armature.hierarchy.poses.validate`: known parameters, numbers, each
within its slider) and its name as a pose name (:data:`armature.hierarchy.poses.SET_NAME`),
then merges it by set name into the file **as it is now**, not as the page
read it: a set another program wrote meanwhile (the OpenSCAD GUI saving the
same file) is kept. Where both changed the same set (the page saves over
``wave`` while the file's ``wave`` is no longer what the page read), or the
page's new name is in the file already, the save is refused in one line and
the file is left as it was. Every other set, its values as written (the
GUI's strings), the sets' order and the animations are kept; the file is
written as the kit's pose files are (JSON, four-space indent, a final
newline) to a temporary, checked whole as ``armature poses`` and
``armature animations`` check it, then renamed onto the pose file
(:func:`armature.atomic.target`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from armature import atomic
from armature.errors import Refused, write_failed
from armature.hierarchy import animation, joints, poses


class SaveRefused(Refused):
    """A save the file cannot take: a name already there, a set changed meanwhile, a set no longer there."""


def text(value: Any) -> Any:
    """A value as the GUI writes it in a preset: a number as its shortest text (``45``, ``-12.5``); other
    values as they came (the check refuses them by name)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return value
    v = float(value)
    if not math.isfinite(v):
        return value
    return str(int(v)) if v.is_integer() and abs(v) < 1e15 else repr(v)


def _plain(body: Any) -> Any:
    return json.loads(json.dumps(body)) if isinstance(body, dict) else body


def state(model: str, path: Path) -> dict[str, Any]:
    """The file's sets as the page lists them: ``{"sets": name -> checked pose, "raw": name -> the set as written}``.

    Raises:
        PoseError: a set of the file is refused.
    """
    return {"sets": poses.resolve_all(model, path), "raw": _plain(dict(poses.read_sets(path)))}


def save(
    model: str, path: Path | str, name: Any, values: Any, replace: bool, base: Mapping[str, Any] | None
) -> dict[str, Any]:
    """Write the set ``name`` of ``values`` into ``model``'s pose file ``path``, merged by set name.

    Args:
        model: the model.
        path: its pose file.
        name: the set's name (a new one, or one of the file's with ``replace``).
        values: parameter -> value (numbers, or strings holding numbers, as the GUI writes them).
        replace: write over the set ``name`` ("save"); else add it ("save as").
        base: for ``replace``, the set as the page read it: the save is refused unless the file's set
            is still that.

    Returns:
        :func:`state` of the file written.

    Raises:
        PoseError: a bad name or value, as a pose file's (the file is left as it was).
        SaveRefused: the name is in the file already, or the set changed or went since the page read it.
        Failed: the file could not be written.
    """
    path = Path(path)
    if not isinstance(name, str) or not poses.SET_NAME.match(name):
        raise poses.PoseError(path, "a pose name may hold only letters, digits and _ (it names files)", str(name))
    if not isinstance(values, dict):
        raise poses.PoseError(path, "the values are not an object of parameter -> value", name)
    doc = poses.read_document(path)
    sets = doc["parameterSets"]
    if replace:
        if name not in sets:
            raise SaveRefused(f"{path}: set {name!r}: is no longer in the file (another program removed it); save as")
        if base is None or _plain(sets[name]) != _plain(dict(base)):
            raise SaveRefused(
                f"{path}: set {name!r}: was changed in the file since the page read it (by another program); "
                "save as another name"
            )
        body = dict(sets[name])
        body.update({k: text(v) for k, v in values.items()})
    else:
        if name in sets:
            raise SaveRefused(f"{path}: set {name!r}: is in the file already; pick it and save, or choose another name")
        order = [p.name for p in joints.parameters(model)]
        body = {k: text(values[k]) for k in order if k in values}
        body.update({k: text(v) for k, v in values.items() if k not in body})
    poses.validate(model, name, body, path)
    merged = dict(sets)
    merged[name] = body
    new_doc = {k: (merged if k == "parameterSets" else v) for k, v in doc.items()}
    content = json.dumps(new_doc, indent=4) + "\n"
    try:
        with atomic.target(path) as tmp:
            tmp.write_text(content, encoding="utf-8")
            _check_whole(model, tmp, path)
    except OSError as exc:
        raise write_failed(path, exc) from None
    return state(model, path)


def _check_whole(model: str, tmp: Path, path: Path) -> None:
    """The file about to be written, checked as ``armature poses`` and ``armature animations`` check it."""
    try:
        poses.resolve_all(model, tmp)
        animation.resolve_all(model, tmp)
    except (poses.PoseError, animation.AnimationError) as exc:
        raise SaveRefused(str(exc).replace(str(tmp), str(path))) from None
