"""Poses back from FreeCAD: the ``Pose`` sheet of an FCStd, read without FreeCAD.

An FCStd is a zip; its ``Document.xml`` holds every spreadsheet cell as
``<Cell address="C5" content="-15" />``. :func:`read` takes the ``Pose``
sheet's rows (row 1 the header, ``pose`` then one parameter per column; row
2 the chosen pose, skipped; then one pose per row, column A its name) and
checks every value as a pose file's are (:mod:`armature.hierarchy.poses`): a column
that is no parameter of the model, a cell that is not a number or lies
outside its slider, an empty cell, a pose name twice: each refused with a
:class:`armature.hierarchy.poses.PoseError` naming the file, the pose and the cell
(``Pose.C5``). :func:`armature.hierarchy.poses.merge` writes them into the model's pose file,
atomically, keeping its animations, its other sets and the strings the
OpenSCAD GUI writes.
"""

from __future__ import annotations

import re
import zipfile
from pathlib import Path
from xml.etree import ElementTree

from armature.freecad.plan import SHEET, column
from armature.hierarchy import joints, poses

_ADDRESS = re.compile(r"^([A-Z]+)([0-9]+)$")
_NUMBER = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")


def _column_index(letters: str) -> int:
    i = 0
    for ch in letters:
        i = i * 26 + (ord(ch) - ord("A") + 1)
    return i - 1


def cells(path: Path | str, sheet: str = SHEET) -> dict[str, str]:
    """The cells of the spreadsheet labelled ``sheet`` in an FCStd: address -> content.

    Raises:
        PoseError: not a zip, no Document.xml, malformed XML, or no such sheet.
    """
    path = Path(path)
    try:
        with zipfile.ZipFile(path) as z:
            xml = z.read("Document.xml")
    except (OSError, zipfile.BadZipFile, KeyError) as exc:
        raise poses.PoseError(path, f"is not a FreeCAD document (FCStd) with a Document.xml: {exc}") from None
    try:
        doc = ElementTree.fromstring(xml)
    except ElementTree.ParseError as exc:
        raise poses.PoseError(path, f"its Document.xml is malformed: {exc}") from None
    for obj in doc.iter("Object"):
        props = obj.find("Properties")
        if props is None:
            continue
        label = props.find("./Property[@name='Label']/String")
        sheet_cells = props.find("./Property[@name='cells']/Cells")
        if label is not None and label.get("value") == sheet and sheet_cells is not None:
            return {c.get("address", ""): c.get("content", "") for c in sheet_cells.iter("Cell")}
    raise poses.PoseError(path, f"has no spreadsheet labelled {sheet!r} (write one with armature freecad)")


def read(model: str, path: Path | str) -> dict[str, poses.Pose]:
    """The poses of the ``Pose`` sheet of an FCStd, checked, in row order.

    Args:
        model: the model the document is of.
        path: the FCStd.

    Returns:
        Pose name -> every parameter -> value (a parameter without a column
        takes its default, as in a pose file).

    Raises:
        PoseError: refused (the message names the file, the pose and the cell).
    """
    path = Path(path)
    table = cells(path)
    params = {p.name: p for p in joints.parameters(model)}
    by_row: dict[int, dict[int, tuple[str, str]]] = {}
    for address, content in table.items():
        m = _ADDRESS.match(address)
        if m:
            by_row.setdefault(int(m.group(2)), {})[_column_index(m.group(1))] = (address, content)
    header = by_row.get(1, {})
    if header.get(0, ("", ""))[1] != "pose":
        raise poses.PoseError(path, f"{SHEET}.A1 is {header.get(0, ('', ''))[1]!r}, not 'pose': not a Pose sheet")
    columns: dict[int, str] = {}
    for col, (address, name) in sorted(header.items()):
        if col == 0:
            continue
        if name not in params:
            raise poses.PoseError(
                path, f"{SHEET}.{address}: the column {name!r} is no parameter of {model} (it has: {', '.join(params)})"
            )
        if name in columns.values():
            raise poses.PoseError(path, f"{SHEET}.{address}: the column {name!r} appears twice")
        columns[col] = name
    out: dict[str, poses.Pose] = {}
    for row in sorted(r for r in by_row if r >= 3):
        cells_of_row = by_row[row]
        name_cell = cells_of_row.get(0)
        if name_cell is None or not name_cell[1].strip():
            if any(c[1].strip() for c in cells_of_row.values()):
                raise poses.PoseError(path, f"{SHEET}.A{row}: a pose row without a name")
            continue
        name = name_cell[1].removeprefix("'")
        if not poses.SET_NAME.match(name):
            raise poses.PoseError(path, f"{SHEET}.A{row}: a pose name may hold only letters, digits and _", name)
        if name in out:
            raise poses.PoseError(path, f"{SHEET}.A{row}: the pose name appears twice", name)
        pose: poses.Pose = {}
        for col, param in columns.items():
            address, content = cells_of_row.get(col, (f"{column(col)}{row}", ""))
            key = f"{SHEET}.{address} ({param})"
            if not content.strip():
                raise poses.PoseError(path, "is empty", name, key, content)
            if not _NUMBER.match(content.strip()):
                raise poses.PoseError(path, "is not a number", name, key, content)
            value = float(content)
            try:
                params[param].check(value)
            except ValueError as exc:
                raise poses.PoseError(path, str(exc), name, key, content) from None
            pose[param] = value
        for col, (address, content) in cells_of_row.items():
            if col not in columns and col != 0 and content.strip():
                raise poses.PoseError(path, f"{SHEET}.{address}: a value in a column without a parameter", name)
        out[name] = {p: pose.get(p, params[p].default) for p in params}
    if not out:
        raise poses.PoseError(path, f"its {SHEET} sheet holds no pose (rows 3 and below)")
    return out
