"""What the browser page is made of: its own files, three.js's, and the model's data and geometry.

- The page's files are package data, ``py/armature/view/page/`` (:data:`PAGE_DIR`):
  ``index.html`` (a template: the model's name, three.js's folder and the
  page's config are filled in by :func:`index`), its stylesheet and its
  ES modules, loaded through the page's import map (no bundler).
- three.js is npm's ``three``, the version ``web/package-lock.json`` pins,
  which ``make setup`` installs into ``<virtualenv>/web`` (:func:`three_dir`);
  the page uses the files of :data:`THREE_FILES` only, served from there or
  copied into a static folder: never from a CDN, so the page works offline.
- ``model.json`` (:func:`model_data`): the joint description
  (:mod:`armature.view.description`), the pose file's sets and animations,
  and the model's named tips (the point a drag moves).
- ``model.glb`` (:func:`model_glb`): the kit's glTF (:mod:`armature.formats.gltf`),
  each symbol's mesh once, taken from the kit's cache of symbol meshes.
"""

from __future__ import annotations

import html
import json
import math
import os
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from armature import models, paths
from armature.errors import Refused
from armature.exports import symbols
from armature.formats import gltf
from armature.hierarchy.keyframes import Animation
from armature.hierarchy.tree import Node
from armature.kinematics import animations as solving
from armature.view import description, saving

PAGE_DIR = Path(__file__).resolve().parent / "page"
"""The page's own files (package data)."""

THREE_VERSION = "0.187.0"
"""npm's ``three``, as web/package.json pins it."""

THREE_FILES = (
    "LICENSE",
    "package.json",
    "build/three.module.js",
    "build/three.core.js",
    "examples/jsm/controls/OrbitControls.js",
    "examples/jsm/loaders/GLTFLoader.js",
    "examples/jsm/utils/BufferGeometryUtils.js",
    "examples/jsm/utils/SkeletonUtils.js",
)
"""The files of three.js the page loads (paths inside the package), and its licence."""

MEDIA = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".json": "application/json",
    ".glb": "model/gltf-binary",
    "": "text/plain; charset=utf-8",
}
"""The Content-Type of each kind of file the page is made of."""


def three_dir() -> Path:
    """three.js's package folder: ``$ARMATURE_THREE``, else ``<virtualenv>/web/node_modules/three``.

    Raises:
        Refused: it is not there, or not the version pinned (run ``make setup``).
    """
    folder = Path(os.environ.get("ARMATURE_THREE") or Path(sys.prefix) / "web" / "node_modules" / "three")
    try:
        version = json.loads((folder / "package.json").read_text(encoding="utf-8")).get("version")
    except (OSError, ValueError):
        raise Refused(f"three.js is not installed at {folder}: run `make setup` (npm ci of web/)") from None
    if version != THREE_VERSION:
        raise Refused(f"{folder} holds three.js {version}, not {THREE_VERSION} (web/package.json): run `make setup`")
    return folder


def page_files() -> list[str]:
    """The page's own files, relative to :data:`PAGE_DIR` (``index.html`` is served as ``/``)."""
    return sorted(p.name for p in PAGE_DIR.iterdir() if p.is_file() and p.name != "index.html")


def index(model: str, scene: bool, config: Mapping[str, Any], three: str) -> str:
    """The page's ``index.html`` for ``model``.

    Args:
        model: the model's name.
        scene: whether it is a scene (shown beside the name).
        config: the page's config (``{"mode": "server", "token": ...}`` or ``{"mode": "static"}``).
        three: the URL of three.js's folder relative to the page, ending in ``/`` (``three/``).
    """
    text = (PAGE_DIR / "index.html").read_text(encoding="utf-8")
    config_text = json.dumps(dict(config)).replace("</", "<\\/")
    for key, value in (
        ("{{model}}", html.escape(model)),
        ("{{kind}}", "a scene of instances" if scene else "a robot: one tree"),
        ("{{three}}", html.escape(three)),
        ("{{config}}", config_text),
    ):
        text = text.replace(key, value)
    return text


PAGE_RATE = 30
"""Samples a second of a segment the solver poses, baked into ``model.json``: the page plays such a segment
by blending linearly between two samples (it has no solver of its own)."""


def page_animation(anim: Animation) -> dict[str, Any]:
    """An animation as the page plays it: :meth:`~armature.hierarchy.keyframes.Animation.as_dict` (a target
    keyframe with its solved ``"values"``) and, where the solver poses a segment, ``"baked"``: the segment's
    index (a string) -> ``[{"time", "values"}]``, the kit's pose at each time ``k / PAGE_RATE`` inside it
    and at its two ends, so the page's pose at those times is the kit's.

    Args:
        anim: a solved animation (:func:`armature.kinematics.animations.resolve`).
    """
    out = anim.as_dict()
    baked: dict[str, list[dict[str, Any]]] = {}
    for i in sorted(anim.between):
        start, end = anim.keyframes[i].time, anim.keyframes[i + 1].time
        grid = range(math.ceil(start * PAGE_RATE), math.floor(end * PAGE_RATE) + 1)
        times = sorted({start, end, *(k / PAGE_RATE for k in grid)})
        ends = {start: anim.keyframe_pose(i), end: anim.keyframe_pose(i + 1)}
        baked[str(i)] = [{"time": t, "values": dict(ends[t]) if t in ends else anim.pose_at(t)} for t in times]
    if baked:
        out["baked"] = baked
    return out


def model_data(
    model: str,
    pose: Mapping[str, float],
    poses_file: Path,
    with_raw: bool,
    described: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """``model.json``: ``{"description", "pose", "sets", "animations", "file", "tips"}``, and ``"raw"``
    (the sets as written, which a save sends back as its base) with ``with_raw``; the sets and
    animations as the pose file holds them now, solved (:func:`page_animation`); ``tips`` the model's named tips, node -> (x, y, z) in
    its frame (:attr:`armature.models.Model.tips`: the point a reach moves, where a drag's target starts).

    Args:
        model: the model.
        pose: the pose the page opens in.
        poses_file: its pose file.
        with_raw: add ``"raw"`` (a page that saves).
        described: the model's description, when the caller has it; default made from ``pose``.

    Raises:
        PoseError, AnimationError: the pose file is refused.
        DescriptionError: the model cannot be described.
    """
    listed = saving.state(model, poses_file)
    out: dict[str, Any] = {
        "description": dict(described) if described is not None else description.describe(model, pose),
        "pose": dict(pose),
        "sets": listed["sets"],
        "animations": [page_animation(a) for a in solving.resolve_all(model, poses_file).values()],
        "file": shown_path(poses_file),
        "tips": {node: [float(c) for c in tip] for node, tip in models.get(model).tips.items()},
    }
    if with_raw:
        out["raw"] = listed["raw"]
    return out


def shown_path(path: Path) -> str:
    """``path`` relative to the checkout where it lies in it (``poses/robot_arm.json``), else as it is."""
    try:
        return str(Path(path).resolve().relative_to(paths.ROOT.resolve()))
    except ValueError:
        return str(path)


def model_glb(model: str, pose: Mapping[str, float]) -> bytes:
    """``model.glb``: the kit's glTF of ``model`` in ``pose``, each symbol's mesh the kit's cached build123d mesh."""

    def mesh(node: Node) -> tuple[np.ndarray, np.ndarray]:
        m = symbols.build123d_mesh(model, node.symbol)
        return np.asarray(m.vertices), np.asarray(m.faces)

    return gltf.pose_bytes(model, pose, mesh)
