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
from pathlib import Path

from armature import archives
from armature.freecad.plan import SHEET, column
from armature.hierarchy import joints, poses

_ADDRESS = re.compile(r"^([A-Z]+)([0-9]+)$")
_NUMBER = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")


def _column_index(letters: str) -> int:
    i = 0
    for ch in letters:
        i = i * 26 + (ord(ch) - ord("A") + 1)
    return i - 1


CELL_LIMIT = 100_000
"""Cells one spreadsheet of a document may hold for :func:`cells` to read it (a Pose sheet holds a row of
a few dozen cells a pose)."""
TOKEN_LIMIT = 4 * 2**20
"""Bytes of ``Document.xml`` without a ``>``: the longest tag (or text) :func:`cells` lets the XML parser
hold (FreeCAD writes none longer than a property's value)."""


class _Found(Exception):
    """The sheet's cells, read: the parse stops there."""


class _SheetReader:
    """The cells of the object labelled ``sheet`` in a ``Document.xml`` read as a stream of events
    (``Document > ObjectData > Object > Properties > Property > Cells > Cell``), one object kept at a time."""

    def __init__(self, path: Path, sheet: str) -> None:
        self.path, self.sheet = path, sheet
        self.depth, self.in_data = 0, False
        self.object: int | None = None  # the depth of the object being read
        self.prop: str | None = None
        self.label: str | None = None
        self.cells: dict[str, str] | None = None

    def start(self, tag: str, attrs: dict[str, str]) -> None:
        self.depth += 1
        if tag == "ObjectData":
            self.in_data = True
        elif tag == "Object" and self.in_data and self.object is None:
            self.object, self.label, self.cells = self.depth, None, None
        elif self.object is not None:
            below = self.depth - self.object
            if below == 2 and tag == "Property":
                self.prop = attrs.get("name")
            elif below == 3 and tag == "String" and self.prop == "Label":
                self.label = attrs.get("value")
            elif below == 3 and tag == "Cells" and self.prop == "cells":
                self.cells = {}
            elif below == 4 and tag == "Cell" and self.prop == "cells" and self.cells is not None:
                if len(self.cells) >= CELL_LIMIT:
                    raise poses.PoseError(
                        self.path, f"a spreadsheet of it holds more than {CELL_LIMIT} cells, the most the kit reads"
                    )
                self.cells[attrs.get("address", "")] = attrs.get("content", "")

    def end(self, tag: str) -> None:
        if self.object is not None:
            below = self.depth - self.object
            if below == 2 and tag == "Property":
                self.prop = None
            elif below == 0:
                if self.label == self.sheet and self.cells is not None:
                    raise _Found(self.cells)
                self.object, self.cells = None, None
        if tag == "ObjectData":
            self.in_data = False
        self.depth -= 1

    def doctype(self, *_: object) -> None:
        raise poses.PoseError(self.path, "its Document.xml declares a DOCTYPE, which FreeCAD never writes")


def cells(path: Path | str, sheet: str = SHEET) -> dict[str, str]:
    """The cells of the spreadsheet labelled ``sheet`` in an FCStd: address -> content.

    ``Document.xml`` is inflated and parsed as a stream (:func:`armature.archives.member`): memory holds a
    chunk of it and the one object being read, whatever its size.

    Raises:
        ArchiveRefused: not a zip, no Document.xml, or past the kit's bounds for a zip.
        PoseError: malformed XML, a DOCTYPE, a tag past :data:`TOKEN_LIMIT`, a sheet past
            :data:`CELL_LIMIT`, or no such sheet.
    """
    from xml.parsers import expat

    path = Path(path)
    reader = _SheetReader(path, sheet)
    parser = expat.ParserCreate()
    parser.StartElementHandler = reader.start
    parser.EndElementHandler = reader.end
    parser.StartDoctypeDeclHandler = reader.doctype
    since = 0  # bytes since the last ">"
    try:
        with archives.member(path, "Document.xml") as stream:
            while chunk := stream.read(1 << 16):
                first = chunk.find(b">")
                run = since + (len(chunk) if first < 0 else first)  # the bytes up to this chunk's first ">"
                if run > TOKEN_LIMIT:
                    raise poses.PoseError(
                        path, f"its Document.xml runs {run} bytes without closing a tag, past the kit's bound"
                    )
                since = run if first < 0 else len(chunk) - chunk.rfind(b">") - 1
                parser.Parse(chunk, False)
            parser.Parse(b"", True)
    except _Found as found:
        return found.args[0]
    except expat.ExpatError as exc:
        raise poses.PoseError(path, f"its Document.xml is malformed: {exc}") from None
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
