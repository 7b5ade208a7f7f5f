"""Pictures: a posed model rendered to PNG by OpenSCAD, under Xvfb where
there is no display. ``make pictures`` makes the README's."""

from __future__ import annotations

from pathlib import Path

from armature import models, openscad, poses

VIEWS = {
    "front": "0,0,0,75,0,20,0",
    "side": "0,0,0,75,0,100,0",
    "iso": "0,0,0,60,0,35,0",
}
"""Camera rotations (OpenSCAD's --camera=tx,ty,tz,rx,ry,rz,dist), framed by --viewall."""

DEFAULT_VIEWS = {"humanoid": "front"}
"""The view ``armature pictures`` takes for a model (else ``iso``)."""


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
