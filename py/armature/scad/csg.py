"""OpenSCAD's own matrices, read back from its evaluated tree (``-o x.csg``).

With ``show_frames = true`` every ``node(name, symbol)`` of the lib writes
``text(text = "<name>@<symbol>")`` where its geometry would be; the CSG
export prints the evaluated tree, every translate/rotate/scale as
``multmatrix([[...]])`` (6 significant digits), in milliseconds. Composing the
multmatrix blocks around each marker gives OpenSCAD's world matrix of that
node, computed by OpenSCAD, not by the kit. The lib's ``node()`` tints the
marker as it tints the part (``color(c) text(...)``), so the innermost
``color([r, g, b, a])`` around a marker is OpenSCAD's colour of that node
(:attr:`Frame.color`).
"""

from __future__ import annotations

import re
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from armature import models
from armature.errors import InvalidValue
from armature.hierarchy.table import Row, rows_from_matrices
from armature.scad import openscad

_MULTMATRIX = re.compile(r"^multmatrix\((\[.*\])\)\s*\{$")
_MARKER = re.compile(r'^text\(text = "([A-Za-z0-9_]+)@([A-Za-z0-9_]+)"')
_COLOR = re.compile(r"^color\(\[([^\]]*)\]\)\s*\{$")


@dataclass(frozen=True)
class Frame:
    """One node's frame as OpenSCAD evaluated it.

    Attributes:
        name: the node's name.
        symbol: the symbol it instances.
        matrix: (4, 4) float world matrix.
        color: (red, green, blue, alpha), each 0..1 (6 significant digits),
            of the innermost ``color()`` around the node's marker; ``None``
            for a node OpenSCAD does not tint (a frame without geometry).
    """

    name: str
    symbol: str
    matrix: np.ndarray
    color: tuple[float, float, float, float] | None = None


def multmatrix(text: str, lineno: int) -> np.ndarray:
    """A multmatrix's ``[[a, b, c, d], ...]`` as (4, 4) float (numbers split
    out, not ``ast``: the stadium's tree has 26,000 of them)."""
    rows = text.strip()
    if not (rows.startswith("[[") and rows.endswith("]]")) or rows.count("[") != 5 or rows.count("]") != 5:
        raise ValueError(f"csg line {lineno}: multmatrix is not 4x4")
    try:
        values = np.array(rows.replace("[", " ").replace("]", " ").split(","), dtype=float)
    except ValueError:
        raise ValueError(f"csg line {lineno}: multmatrix has something that is not a number") from None
    if values.size != 16:
        raise ValueError(f"csg line {lineno}: multmatrix is not 4x4")
    return values.reshape(4, 4)


def _color(text: str, lineno: int) -> tuple[float, float, float, float]:
    """A ``color([r, g, b, a])``'s four numbers."""
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise ValueError(f"csg line {lineno}: color has something that is not a number") from None
    if len(values) != 4:
        raise ValueError(f"csg line {lineno}: color is not [r, g, b, a]")
    return values


def tints(text: str) -> list[tuple[float, float, float, float]]:
    """The outermost ``color([r, g, b, a])`` groups of a .csg text, in tree
    order: of a tree without markers (``show_frames = false``), one per
    tinted part (a colour inside a part, the car's lights, is not listed).

    Raises:
        ValueError: a malformed colour.
    """
    out: list[tuple[float, float, float, float]] = []
    depth_tinted = 0
    opened: list[bool] = []
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if line == "}":
            if opened and opened.pop():
                depth_tinted -= 1
        elif line.endswith("{"):
            c = _COLOR.match(line)
            if c and depth_tinted == 0:
                out.append(_color(c.group(1), lineno))
            opened.append(bool(c))
            depth_tinted += bool(c)
    return out


def parse_frames(text: str) -> list[Frame]:
    """The node markers of a .csg text and their world matrices, in tree order.

    Raises:
        ValueError: unbalanced braces or a malformed multmatrix.
    """
    stack = [np.eye(4)]
    tints: list[tuple[float, float, float, float] | None] = [None]
    frames: list[Frame] = []
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line == "}":
            if len(stack) == 1:
                raise ValueError(f"csg line {lineno}: unbalanced '}}'")
            stack.pop()
            tints.pop()
            continue
        if line.endswith("{"):
            m = _MULTMATRIX.match(line)
            local = multmatrix(m.group(1), lineno) if m else np.eye(4)
            stack.append(stack[-1] @ local)
            c = _COLOR.match(line) if not m else None
            tints.append(_color(c.group(1), lineno) if c else tints[-1])
            continue
        m = _MARKER.match(line)
        if m:
            frames.append(Frame(m.group(1), m.group(2), stack[-1].copy(), tints[-1]))
    if len(stack) != 1:
        raise ValueError("csg: unbalanced '{'")
    return frames


def evaluated_tree(model: str, params: Mapping[str, float | str], show_frames: bool = True) -> str:
    """The text of OpenSCAD's evaluated tree of ``model`` with ``params``."""
    with tempfile.TemporaryDirectory(prefix="armature-csg-") as work:
        out = Path(work) / f"{model}.csg"
        openscad.run(models.scad(model), out, {**params, "show_frames": show_frames})
        return out.read_text()


def node_frames(model: str, params: Mapping[str, float | str]) -> dict[str, Frame]:
    """OpenSCAD's world frame of every node of ``model`` in a pose.

    Args:
        model: the model.
        params: its checked pose (:func:`armature.hierarchy.poses.resolve`).

    Returns:
        Node name -> :class:`Frame`, in OpenSCAD's tree order.

    Raises:
        ValueError: a node name that appears twice.
    """
    out: dict[str, Frame] = {}
    for frame in parse_frames(evaluated_tree(model, params)):
        if frame.name in out:
            raise InvalidValue(f"{model}: node {frame.name!r} appears twice in OpenSCAD's tree")
        out[frame.name] = frame
    return out


def animated_trees(scad: Path | str, steps: int, params: Mapping[str, float | bool | str] | None = None) -> list[str]:
    """The evaluated tree of every frame of ``openscad --animate steps``.

    OpenSCAD sets ``$t = i / steps`` for frame i and writes
    ``<name>00000.csg``, ``<name>00001.csg``, ... (not the ``-o`` name), so
    this call does not go through :func:`armature.scad.openscad.run`, which writes
    one file; it uses the runner's own checks (its parameter literals, its
    time-out and cancelling, ``--hardwarnings``, and any ``ERROR:`` or
    ``WARNING:`` a failure) through ``openscad.checked_value`` and
    ``openscad.execute``.

    Args:
        scad: the .scad file (an animation file of ``scad/animations/``).
        steps: the number of frames, at least 1.
        params: parameters set by a parameter file (``show_frames``).

    Returns:
        The .csg text of each frame, frame 0 first.

    Raises:
        OpenSCADError: the run failed or warned, or a frame is missing.
        ValueError: ``steps`` below 1, or a parameter that is not a plain value.
    """
    import json

    scad = Path(scad).resolve()
    if steps < 1:
        raise InvalidValue(f"--animate {steps}: at least 1 frame")
    checked = {k: openscad.checked_value(k, v) for k, v in (params or {}).items()}
    with tempfile.TemporaryDirectory(prefix="armature-csg-") as work:
        set_file = Path(work) / "pose.json"
        set_file.write_text(json.dumps({"fileFormatVersion": "1", "parameterSets": {"armature": checked}}))
        out = Path(work) / "frame.csg"
        cmd = [
            openscad.find().path,
            "--hardwarnings",
            "-p",
            str(set_file),
            "-P",
            "armature",
            "-o",
            str(out),
            "--animate",
            str(steps),
            openscad.CAMERA,
            str(scad),
        ]
        openscad.execute(cmd, openscad.DEFAULT_TIMEOUT, scad)
        texts = []
        for i in range(steps):
            frame = Path(work) / f"frame{i:05d}.csg"
            if not frame.is_file():
                raise openscad.OpenSCADError(f"{scad}: OpenSCAD wrote no frame {i} ({frame.name})")
            texts.append(frame.read_text())
    return texts


def animated_frames(scad: Path | str, steps: int) -> list[dict[str, Frame]]:
    """OpenSCAD's world frame of every node in every frame of an animation file.

    Returns:
        For frame i (``$t = i / steps``), node name -> :class:`Frame`.

    Raises:
        ValueError: a node name that appears twice in a frame.
    """
    out = []
    for i, text in enumerate(animated_trees(scad, steps, {"show_frames": True})):
        frames: dict[str, Frame] = {}
        for frame in parse_frames(text):
            if frame.name in frames:
                raise InvalidValue(f"{scad} frame {i}: node {frame.name!r} appears twice in OpenSCAD's tree")
            frames[frame.name] = frame
        out.append(frames)
    return out


def table(model: str, pose: Mapping[str, float]) -> list[Row]:
    """The linear model table of ``model`` in ``pose`` from OpenSCAD's own evaluated tree."""
    frames = node_frames(model, pose)
    return rows_from_matrices({n: f.matrix for n, f in frames.items()}, {n: f.symbol for n, f in frames.items()})
