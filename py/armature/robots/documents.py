"""A robot's files: the URDF's or the MJCF's XML and the meshes it refers to, written as one folder, all at once.

The writers (:mod:`armature.robots.urdf`, :mod:`armature.robots.mjcf`, :mod:`armature.robots.floor`) build
their XML from the robot view (:mod:`armature.robots.robot`) and hand it here with the shapes of its meshes;
numbers are written as the shortest text that reads back as the same float (:func:`number_text`).
"""

from __future__ import annotations

import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from armature.errors import Refused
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

    The folder is made beside its place and renamed into it when complete;
    an earlier one is replaced whole.

    Args:
        model: the model (the folder's name).
        out: the folder to write into.
        files: writes the format's own files into the (temporary) folder it is given.
        shapes: symbol -> the build123d shape of its mesh (the symbols whose meshes are written).

    Returns:
        ``<out>/<model>``.

    Raises:
        Refused: ``out`` cannot be written (the message names it).
    """
    from armature.exports import symbols
    from armature.meshes import canonical

    try:
        out.mkdir(parents=True, exist_ok=True)
        work = Path(tempfile.mkdtemp(prefix=f".{model}-", dir=out))
    except OSError as exc:
        raise Refused(f"cannot write to {out}: {exc.strerror or exc}; choose another folder (--out DIR)") from None
    final = out / model
    try:
        (work / "meshes").mkdir()
        for symbol in shapes:
            mesh = symbols.build123d_symbol(model, symbol).copy()  # OCCT's mesh of the solid, cached for the run
            mesh.apply_scale(MM)
            stl = work / "meshes" / f"{symbol}.stl"
            mesh.export(stl, file_type="stl")
            canonical.rewrite(stl)
        files(work)
        os.chmod(work, 0o777 & ~_umask())
        old = None
        if final.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{model}-old-", dir=out))
            os.replace(final, old / model)
        os.replace(work, final)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return final


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_document(model: str, xml: ET.Element, shapes: dict[str, Shape], out: Path, suffix: str) -> Path:
    """Write ``<out>/<model>/<model><suffix>`` (the URDF's or the MJCF's XML) and its meshes, all at once
    (:func:`write_folder`).

    Returns:
        The XML file.
    """

    def files(work: Path) -> None:
        ET.indent(xml)
        (work / f"{model}{suffix}").write_bytes(ET.tostring(xml, encoding="utf-8", xml_declaration=True) + b"\n")

    return write_folder(model, out, files, shapes) / f"{model}{suffix}"
