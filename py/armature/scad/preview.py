"""A preview people can look at: an animation as an animated GIF, rendered by OpenSCAD.

Each frame is OpenSCAD's coloured preview (``--preview``, under Xvfb where there
is no display) in the pose at the frame's time
(:meth:`armature.hierarchy.animation.Animation.pose_at`), one OpenSCAD run a
frame: headless ``--animate`` loses its off-screen context after a few frames.
Pillow assembles the GIF. The camera is fixed for the whole animation and holds
every node's path, so a car that drives off is seen to (``--viewall`` would
follow it).
"""

from __future__ import annotations

import math
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from armature import atomic, models
from armature.hierarchy.animation import Animation, sample_times
from armature.scad import openscad

DIRECTION = np.array([400.0, -300.0, 250.0]) / np.linalg.norm([400.0, -300.0, 250.0])
"""From the target to the eye: front right, above (the pictures' ``iso`` view)."""


def frame_times(anim: Animation, fps: float) -> np.ndarray:
    """The GIF's frames: every 1/fps from 0 to the end, the end included."""
    return sample_times(anim.duration, fps)


def camera(anim: Animation, times: np.ndarray) -> str:
    """OpenSCAD's ``--camera=eye,centre`` that holds every node at every time."""
    from armature.hierarchy.tree import world_matrices_recursive

    build = models.get(anim.model).build
    points = np.array(
        [m[:3, 3] for t in times for m in world_matrices_recursive(build(anim.pose_at(float(t)))).values()]
    )
    low, high = points.min(axis=0) - 60, points.max(axis=0) + 60  # the parts reach past their frames
    centre = (low + high) / 2
    distance = max(float(np.linalg.norm(high - low)) * 2.4, 300.0)  # OpenSCAD's 22.5 degree field of view
    eye = centre + DIRECTION * distance
    return ",".join(f"{v:.3f}" for v in (*eye, *centre))


def render_frames(
    anim: Animation, folder: Path, fps: float = 8.0, size: tuple[int, int] = (240, 240), progress: bool = True
) -> list[Path]:
    """Render every frame to ``folder/frame<i>.png``, two OpenSCAD runs at a time.

    Returns:
        The PNGs, in order.

    Raises:
        OpenSCADError: a frame failed to render.
    """
    times = frame_times(anim, fps)
    view = camera(anim, times)
    scad = models.scad(anim.model)
    paths = [folder / f"frame{i:04d}.png" for i in range(len(times))]
    args = (
        "--preview",
        f"--camera={view}",
        f"--imgsize={size[0]},{size[1]}",
        "--colorscheme=Tomorrow",
        "--projection=p",
    )
    done = 0

    def one(i: int) -> Path:
        openscad.run(scad, paths[i], anim.pose_at(float(times[i])), extra_args=args)
        return paths[i]

    with ThreadPoolExecutor(max_workers=2) as pool:
        for _ in pool.map(one, range(len(times))):
            done += 1
            if progress and sys.stderr.isatty():
                print(f"\r{anim.model} {anim.name}: frame {done}/{len(times)}", end="", file=sys.stderr, flush=True)
    if progress and sys.stderr.isatty():
        print(file=sys.stderr)
    return paths


def write_gif(
    anim: Animation, out: Path | str, fps: float = 8.0, size: tuple[int, int] = (240, 240), progress: bool = True
) -> Path:
    """Render ``anim`` frame by frame and write the looping GIF ``out`` (atomically).

    Raises:
        OpenSCADError: a frame failed to render.
    """
    from PIL import Image

    out = Path(out)
    with tempfile.TemporaryDirectory(prefix="armature-preview-") as work:
        frames = [Image.open(p).convert("RGB") for p in render_frames(anim, Path(work), fps, size, progress)]
        palette = frames[len(frames) // 2].quantize(colors=64, method=Image.Quantize.MEDIANCUT)
        images = [f.quantize(palette=palette, dither=Image.Dither.NONE) for f in frames]
        with atomic.target(out) as tmp:
            images[0].save(
                tmp,
                format="GIF",
                save_all=True,
                append_images=images[1:],
                duration=max(20, math.floor(1000 / fps / 10) * 10),
                loop=0,
                optimize=False,
            )
    return out
