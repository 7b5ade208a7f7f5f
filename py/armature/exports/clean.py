"""Cleaning an exports folder: remove what the kit wrote there, and nothing else.

An exports folder may be any folder (``--out DIR``, ``make export OUT=DIR``),
so :func:`clean` removes no wildcard and walks no tree: only entries of the
folder itself whose name is one the kit makes:

- an export, ``<model>-<pose>-<implementation>.<ext>`` (``model`` one of the
  kit's, ``pose`` as :data:`armature.hierarchy.poses.SET_NAME`, ``implementation``
  one of :data:`IMPLEMENTATIONS`, ``ext`` one of :data:`EXTENSIONS`), a regular
  file (not a link);
- a glTF of a pose or an animation, ``<model>-<name>.glb``;
- a FreeCAD document, ``<model>.FCStd`` or a scene's ``<model>-count<N>.FCStd``;
- a temporary of :func:`armature.atomic.target` left by a killed run,
  ``.<stem>.<random>.tmp.<ext>``;
- a work folder of :func:`armature.atomic.batch` whose process is gone.

Everything else stays (``notes.txt``, ``sub/``, ``spaceship-wave-openscad.stl``,
``robot_arm-wave-openscad.stl.bak``). The names are listed here, not imported
from :mod:`armature.exports.export` (which loads numpy), so that ``make clean``
runs on the system's Python; tests/test_clean.py holds them to export's.
"""

from __future__ import annotations

import re
import shutil
from dataclasses import dataclass
from pathlib import Path

from armature import atomic, models
from armature.errors import Refused

IMPLEMENTATIONS: tuple[str, ...] = ("openscad", "build123d")
"""The implementations an export name may end in (``export.IMPLEMENTATIONS``)."""

EXTENSIONS: tuple[str, ...] = ("stl", "3mf", "step", "glb")
"""The extensions of the kit's exports (``export.FORMATS``)."""

_NAME = r"[A-Za-z0-9_]+"  # armature.hierarchy.poses.SET_NAME, without the anchors
_RANDOM = r"[A-Za-z0-9_]+"  # tempfile's random part (8 characters of [a-z0-9_])


@dataclass(frozen=True)
class Found:
    """One entry of the folder that the kit wrote.

    Attributes:
        path: the file or folder.
        kind: ``"export"``, ``"temporary"`` or ``"work folder"``.
    """

    path: Path
    kind: str


def _patterns() -> list[tuple[str, re.Pattern[str]]]:
    model = "|".join(re.escape(m) for m in models.names())
    stem = rf"(?:{model})-{_NAME}-(?:{'|'.join(IMPLEMENTATIONS)})"
    ext = "|".join(re.escape(e) for e in EXTENSIONS)
    fcstd = rf"(?:{model})(?:-count\d+)?"  # armature freecad: <model>.FCStd, a scene's <model>-count<N>.FCStd
    tree = rf"(?:{model})-{_NAME}"  # the glTF of a pose or an animation: one tree, no implementation
    return [
        ("export", re.compile(rf"{stem}\.(?:{ext})")),
        ("export", re.compile(rf"{tree}\.glb")),
        ("temporary", re.compile(rf"\.{stem}\.{_RANDOM}\.tmp\.(?:{ext})")),
        ("temporary", re.compile(rf"\.{tree}\.{_RANDOM}\.tmp\.glb")),
        ("export", re.compile(rf"{fcstd}\.FCStd")),
        ("temporary", re.compile(rf"\.{fcstd}\.{_RANDOM}\.tmp\.FCStd")),
    ]


def kind_of(name: str) -> str | None:
    """What the kit calls a file of this name, or None when the kit never writes it.

    ``kind_of("robot_arm-wave-openscad.stl") == "export"``;
    ``kind_of("spaceship-wave-openscad.stl") is None`` (not a model of the kit).
    Work folders are told by :func:`armature.atomic.stale_batches`, not by name alone.
    """
    for kind, pattern in _patterns():
        if pattern.fullmatch(name):
            return kind
    return None


def find(folder: Path | str) -> list[Found]:
    """The entries of ``folder`` (not below it) that :func:`clean` removes, sorted by name.

    Raises:
        Refused: ``folder`` exists and is not a folder.
    """
    folder = Path(folder)
    if not folder.exists():
        return []
    if not folder.is_dir():
        raise Refused(f"{folder}: not a folder; give the exports folder (OUT=DIR, --out DIR)")
    found: list[Found] = []
    for entry in folder.iterdir():
        kind = kind_of(entry.name)
        if kind is not None and entry.is_file() and not entry.is_symlink():
            found.append(Found(entry, kind))
    found += [Found(work, "work folder") for work in atomic.stale_batches(folder)]
    return sorted(found, key=lambda f: f.path.name)


def clean(folder: Path | str, dry_run: bool = False) -> list[Found]:
    """Remove the kit's exports, temporaries and stale work folders from ``folder``.

    Args:
        folder: the exports folder; a folder that does not exist holds nothing.
        dry_run: only say what would go.

    Returns:
        What was removed (or would be), as :func:`find` lists it.

    Raises:
        Refused: ``folder`` exists and is not a folder.
        OSError: an entry cannot be removed (the ones before it are gone).
    """
    found = find(folder)
    if not dry_run:
        for item in found:
            if item.kind == "work folder":
                shutil.rmtree(item.path)
            else:
                item.path.unlink()
    return found


def report(folder: Path | str, found: list[Found], dry_run: bool = False) -> list[str]:
    """What ``armature clean`` says: one line per entry :func:`clean` removed, then a count.

    ``folder`` is shown as given; the count is of the entries left that the kit did not write.
    """
    folder = Path(folder)
    if not folder.exists():
        return [f"armature clean: {folder} does not exist; nothing to remove"]
    verb = "would remove" if dry_run else "removed"
    lines = [
        f"{verb} {f.path}" + ("/ (work folder of a stopped export)" if f.kind == "work folder" else "") for f in found
    ]
    gone = {f.path.name for f in found}
    others = sum(1 for p in folder.iterdir() if p.name not in gone)
    what = (
        f"{verb} {len(found)} of the kit's exports and work files from {folder}"
        if found
        else f"nothing the kit wrote in {folder}"
    )
    lines.append(f"armature clean: {what}; {others} other {'entry' if others == 1 else 'entries'} left as they were")
    return lines
