"""The page as a static folder (``armature view MODEL --static DIR``): works from any static file server.

The folder holds the same page as the server's, with no save (no token, no
``raw`` sets; the presets are listed, picked and animated):

- ``index.html``, ``model.json``, ``model.glb``;
- ``page/``: the page's own files;
- ``three/``: three.js's files the page loads (:data:`armature.view.assets.THREE_FILES`)
  and its licence, unless ``three`` points at a shared copy (the docs site
  has one for every model: :func:`write_site`).

Every URL in it is relative, so the folder works from any path of any
server (and from a file server with no kit behind it). Written all at
once (:func:`armature.atomic.batch`): a failed write leaves the folder as
it was.
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Mapping, Sequence
from pathlib import Path

from armature import atomic, paths
from armature.errors import write_failed
from armature.hierarchy import joints
from armature.view import assets


def _files(work: Path, model: str, pose: Mapping[str, float], poses_file: Path, three: str) -> None:
    data = assets.model_data(model, pose, poses_file, with_raw=False)
    (work / "index.html").write_text(
        assets.index(model, data["description"]["scene"], {"mode": "static"}, three), encoding="utf-8"
    )
    (work / "model.json").write_text(json.dumps(data), encoding="utf-8")
    (work / "model.glb").write_bytes(assets.model_glb(model, pose))
    (work / "page").mkdir()
    for name in assets.page_files():
        shutil.copyfile(assets.PAGE_DIR / name, work / "page" / name)


def copy_three(folder: Path) -> None:
    """three.js's files the page loads, into ``folder`` (its package's layout)."""
    source = assets.three_dir()
    for rel in assets.THREE_FILES:
        (folder / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source / rel, folder / rel)


def write(
    folder: Path | str, model: str, pose: Mapping[str, float], poses_file: Path | str | None = None, three: str = ""
) -> Path:
    """Write the static page of ``model`` into ``folder`` (made if missing; the page's files replaced).

    Args:
        folder: the folder.
        model: the model.
        pose: the pose it opens in (a checked, complete pose).
        poses_file: its pose file; default ``poses/<model>.json``.
        three: the URL of a shared three.js folder relative to the page (ending in ``/``); default
            none: the folder gets its own copy, ``three/``.

    Returns:
        ``folder``.

    Raises:
        Refused: three.js is not installed, or the model or its pose file is refused.
        Failed: the folder cannot be written.
    """
    folder = Path(folder)
    poses_file = Path(poses_file) if poses_file is not None else paths.pose_file(model)
    try:
        with atomic.batch(folder) as work:
            _files(work, model, pose, poses_file, three or "./three/")
            if not three:
                copy_three(work / "three")
            for name in ("page", "three"):
                if (work / name).exists() and (folder / name).exists():
                    shutil.rmtree(folder / name)
    except OSError as exc:
        raise write_failed(folder, exc) from None
    return folder


def defaults(model: str) -> dict[str, float]:
    """The model's design default values (the GUI's first preset), the pose a page opens in by default."""
    return {p.name: p.default for p in joints.parameters(model)}


def write_site(folder: Path | str, models: Sequence[str]) -> list[Path]:
    """One static page per model, ``folder/<model>/``, sharing one copy of three.js, ``folder/three/``
    (the docs site's live pages).

    Returns:
        The pages' folders.
    """
    folder = Path(folder)
    copy_three(folder / "three")
    return [write(folder / m, m, defaults(m), three="../three/") for m in models]
