"""Pictures: a posed model rendered to PNG by OpenSCAD, under Xvfb where
there is no display. ``make pictures`` makes the README's, and removes the
pictures of poses that no longer exist (:func:`prune`).

A picture is OpenSCAD's preview (``--preview``, OpenCSG: what the GUI's F5
shows), not its render (``--render``, CGAL's one colour for everything): the
parts carry the colours the lib's ``node()`` gives them from the model's
table (:mod:`armature.hierarchy.colors`), the colours of the exports. 2021.01's PNG is
the preview when neither is asked for; ``--preview`` says so, whatever a
newer OpenSCAD's default."""

from __future__ import annotations

from pathlib import Path

from armature import models, paths
from armature.errors import UnknownName
from armature.hierarchy import poses
from armature.scad import openscad

VIEWS = {
    "front": "500,0,90,0,0,90",
    "side": "0,-500,90,0,0,90",
    "iso": "400,-300,250,0,0,60",
}
"""Cameras as OpenSCAD's --camera=eye_x,eye_y,eye_z,centre_x,centre_y,centre_z;
--viewall then frames the model. The models face +X: "front" looks at their
front, "side" at their right side, "iso" from front right, above."""


def render(
    model: str,
    pose_name: str,
    out: Path | str,
    view: str = "iso",
    size: tuple[int, int] = (480, 480),
    poses_file: Path | str | None = None,
) -> Path:
    """Render ``model`` in ``pose_name`` to the PNG ``out``.

    Raises:
        PoseError: the pose is refused.
        KeyError: an unknown view.
        OpenSCADError: the render failed.
    """
    if view not in VIEWS:
        raise UnknownName(f"unknown view {view!r} (views: {', '.join(VIEWS)})")
    pose = poses.resolve(model, pose_name, poses_file)
    out = Path(out)
    openscad.run(
        models.scad(model),
        out,
        pose,
        extra_args=(
            "--preview",
            f"--camera={VIEWS[view]}",
            "--viewall",
            "--autocenter",
            f"--imgsize={size[0]},{size[1]}",
            "--colorscheme=Tomorrow",
        ),
    )
    return out


SYMBOLS_SCAD = paths.ROOT / "docs" / "symbols.scad"
"""The lecture's eight symbols side by side, drawn by scad/lib/armature.scad."""


def symbols(out: Path | str, size: tuple[int, int] = (720, 480)) -> Path:
    """Render :data:`SYMBOLS_SCAD` (cone, sphere, geosphere, teapot; box, tube,
    cylinder, torus) to the PNG ``out``, seen from front right, above.

    Raises:
        OpenSCADError: the render failed.
    """
    out = Path(out)
    openscad.run(
        SYMBOLS_SCAD,
        out,
        extra_args=(
            "--camera=60,-230,260,0,0,0",
            "--viewall",
            "--autocenter",
            f"--imgsize={size[0]},{size[1]}",
            "--colorscheme=Tomorrow",
        ),
    )
    return out


def picture_name(model: str, pose_name: str) -> str:
    """The file name of a pose's picture: ``<model>-<pose>.png``."""
    return f"{model}-{pose_name}.png"


def stale(out_dir: Path | str, model_names: tuple[str, ...] | list[str] | None = None) -> list[Path]:
    """The pictures in ``out_dir`` of poses that no longer exist.

    Only ``<model>-<pose>.png`` of the kit's models (or ``model_names``) is
    considered, where ``<pose>`` could be a pose name and the model's pose
    file has no such pose; every other file (a screenshot, a picture of
    another tool) is left alone.

    Returns:
        The stale files, sorted.
    """
    out = Path(out_dir)
    chosen = list(model_names) if model_names is not None else list(models.names())
    found: list[Path] = []
    for model in chosen:
        kept = set(poses.available(model))
        for path in out.glob(f"{model}-*.png"):
            pose_name = path.name[len(model) + 1 : -len(".png")]
            if poses.SET_NAME.match(pose_name) and pose_name not in kept:
                found.append(path)
    return sorted(found)


def prune(out_dir: Path | str, model_names: tuple[str, ...] | list[str] | None = None) -> list[Path]:
    """Remove :func:`stale` pictures; returns what was removed."""
    removed = stale(out_dir, model_names)
    for path in removed:
        path.unlink()
    return removed
