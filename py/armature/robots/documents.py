"""A robot's files: the URDF's or the MJCF's XML and the meshes it refers to, written as one folder, all at once.

The writers (:mod:`armature.robots.urdf`, :mod:`armature.robots.mjcf`, :mod:`armature.robots.floor`) build
their XML from the robot view (:mod:`armature.robots.robot`) and hand it here with the shapes of its meshes;
numbers are written as the shortest text that reads back as the same float (:func:`number_text`).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from armature import atomic
from armature.robots.inertia import MM

if TYPE_CHECKING:
    from build123d import Shape


def number_text(v: float) -> str:
    """A number as the shortest text that reads back as the same float (no -0, no 1e-17 noise): the URDF's and
    the MJCF's numbers."""
    v = float(v)
    if abs(v) < 1e-15:
        return "0"
    text = repr(v)
    return text[:-2] if text.endswith(".0") else text


def write_folder(model: str, out: Path, files: Callable[[Path], None], shapes: dict[str, Shape]) -> Path:
    """Write ``<out>/<model>/`` all at once: ``meshes/<symbol>.stl`` (metres) and what ``files`` writes.

    The meshes are the kit's build123d meshes of the symbols (:func:`armature.exports.symbols.build123d_symbol`:
    OCCT's tessellation of the exact solid at the comparison's tolerance, cached).

    The folder is made in a work folder beside its place and put in place
    when complete (:func:`armature.atomic.batch`); an earlier one is replaced whole.

    Args:
        model: the model (the folder's name).
        out: the folder to write into.
        files: writes the format's own files into the (temporary) folder it is given.
        shapes: symbol -> the build123d shape of its mesh (the symbols whose meshes are written).

    Returns:
        ``<out>/<model>``.

    Raises:
        Refused: ``out`` cannot be made (a file in its way; the message names it).
        WriteFailed: the system refused a write (a full disk: the file named by
            its place below ``<out>/<model>``); nothing is replaced.
    """
    from armature.exports import symbols
    from armature.meshes import canonical

    with atomic.batch(out) as work:
        (work / model / "meshes").mkdir(parents=True)
        for symbol in shapes:
            mesh = symbols.build123d_symbol(model, symbol).copy()  # OCCT's mesh of the solid, cached for the run
            mesh.apply_scale(MM)
            atomic.write(work / model / "meshes" / f"{symbol}.stl", canonical.stl_bytes(mesh.export(file_type="stl")))
        files(work / model)
    return out / model


def write_document(model: str, xml: ET.Element, shapes: dict[str, Shape], out: Path, suffix: str) -> Path:
    """Write ``<out>/<model>/<model><suffix>`` (the URDF's or the MJCF's XML) and its meshes, all at once
    (:func:`write_folder`).

    Returns:
        The XML file.
    """

    def files(work: Path) -> None:
        ET.indent(xml)
        atomic.write(work / f"{model}{suffix}", ET.tostring(xml, encoding="utf-8", xml_declaration=True) + b"\n")

    return write_folder(model, out, files, shapes) / f"{model}{suffix}"
