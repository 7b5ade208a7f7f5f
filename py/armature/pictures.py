"""Pictures: a posed model rendered to PNG by OpenSCAD, under Xvfb where
there is no display. ``make pictures`` makes the README's."""

from __future__ import annotations

from pathlib import Path

from armature import models, openscad, poses

VIEWS = {
    "front": "500,0,90,0,0,90",
    "side": "0,-500,90,0,0,90",
    "iso": "400,-300,250,0,0,60",
}
"""Cameras as OpenSCAD's --camera=eye_x,eye_y,eye_z,centre_x,centre_y,centre_z;
--viewall then frames the model. The models face +X: "front" looks at their
front, "side" at their right side, "iso" from front right, above."""


def render(model: str, pose_name: str, out: Path | str, view: str = "iso",
           size: tuple[int, int] = (480, 480), poses_file: Path | str | None = None) -> Path:
    """Render ``model`` in ``pose_name`` to the PNG ``out``.

    Raises:
        PoseError: the pose is refused.
        KeyError: an unknown view.
        OpenSCADError: the render failed.
    """
    if view not in VIEWS:
        raise KeyError(f"unknown view {view!r} (views: {', '.join(VIEWS)})")
    pose = poses.resolve(model, pose_name, poses_file)
    out = Path(out)
    openscad.run(models.scad(model), out, pose, extra_args=(
        f"--camera={VIEWS[view]}", "--viewall", "--autocenter", f"--imgsize={size[0]},{size[1]}",
        "--colorscheme=Tomorrow"))
    return out
