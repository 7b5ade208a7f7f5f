"""Armature animation benchmark: prints a table of wall-clock times, never asserts.

    python bench/animation.py [--models robot_arm humanoid] [--seconds 2] [--fps 24] [--repeat 3]

For each model's first animation, re-timed to ``--seconds`` (its keyframe
times scaled, so the motion is the same, faster or slower) at ``--fps``:

- ``glb cold``: ``armature animate MODEL ANIM --poses <re-timed file>`` in a
  fresh process, as a user runs it: Python and build123d imports, the
  model's first build (its cached shapes), tessellation, sampling, writing;
- ``glb warm``: :func:`armature.formats.gltf.animation_bytes` again in this process,
  the shapes already built (the median of ``--repeat``);
- ``scad frames``: OpenSCAD's evaluated tree of every frame of the model's
  OpenSCAD animation file (``--animate N`` to .csg, markers on);
- ``preview``: the GIF, every frame rendered to PNG by OpenSCAD
  (:func:`armature.scad.preview.write_gif` at ``--fps``);
- ``frame export``: with ``--frames``, the export of the first, middle and
  last frame from both implementations (STL and 3MF, OpenSCAD's whole CGAL
  union), the mean per frame, and that times the number of frames
  (``--frames`` writes every one).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))


def retimed(model: str, name: str, seconds: float, folder: Path) -> Path:
    """A copy of the model's pose file whose animation ``name`` lasts ``seconds``."""
    from armature import paths
    from armature.hierarchy import animation

    doc = json.loads(paths.pose_file(model).read_text())
    anim = animation.resolve(model, name)
    scale = seconds / anim.duration
    for k in doc["animations"][name]["keyframes"]:
        k["time"] = repr(float(k["time"]) * scale)
    path = folder / f"{model}.json"
    path.write_text(json.dumps(doc))
    return path


def main() -> int:
    from armature import models
    from armature.formats import gltf
    from armature.hierarchy import animation
    from armature.kinematics import animations
    from armature.scad import csg, gui_animations

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", nargs="*", default=list(models.names()))
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--fps", type=float, default=24.0)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--no-preview", action="store_true", help="skip the GIF")
    parser.add_argument("--frames", action="store_true", help="also time the frames' export (slow: CGAL unions)")
    args = parser.parse_args()
    from armature.comparison import animation_frames
    from armature.exports import export
    from armature.scad import preview

    rows = []
    with tempfile.TemporaryDirectory(prefix="armature-bench-") as work:
        work = Path(work)
        for model in args.models:
            name = animation.available(model)[0]
            pose_file = retimed(model, name, args.seconds, work)
            anim = animations.resolve(model, name, pose_file)
            start = time.perf_counter()
            subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "armature",
                    "animate",
                    model,
                    name,
                    "--poses",
                    str(pose_file),
                    "--fps",
                    str(args.fps),
                    "--out",
                    str(work / "out"),
                ],
                cwd=ROOT,
                check=True,
                capture_output=True,
            )
            cold = time.perf_counter() - start
            size = (work / "out" / f"{model}-{name}.glb").stat().st_size
            gltf.animation_bytes(anim, args.fps)
            warm = []
            for _ in range(args.repeat):
                start = time.perf_counter()
                gltf.animation_bytes(anim, args.fps)
                warm.append(time.perf_counter() - start)
            scad = gui_animations.write(anim, work / "scad" / gui_animations.file_name(model, name))
            steps = gui_animations.steps(anim, args.fps)
            start = time.perf_counter()
            csg.animated_frames(scad, steps)
            frames = time.perf_counter() - start
            gif = per_frame = None
            if not args.no_preview:
                start = time.perf_counter()
                preview.write_gif(anim, work / f"{model}.gif", args.fps, progress=False)
                gif = time.perf_counter() - start
            every = animation_frames.frames(anim, args.fps)
            if args.frames:
                start = time.perf_counter()
                for frame in animation_frames.chosen(every):
                    export.export(export.Plan(model, frame.name, frame.pose, pose_file), work / "frames")
                per_frame = (time.perf_counter() - start) / len(animation_frames.chosen(every))
            rows.append(
                (
                    model,
                    name,
                    len(anim.sample_times(args.fps)),
                    cold,
                    statistics.median(warm),
                    size,
                    steps,
                    frames,
                    gif,
                    per_frame,
                    len(every),
                )
            )
    print(f"animation re-timed to {args.seconds:g} s at {args.fps:g} fps")
    print(
        f"{'model':<11}{'animation':<16}{'samples':>8}{'glb cold s':>11}{'glb warm s':>11}{'glb KB':>8}"
        f"{'frames':>8}{'scad frames s':>14}{'preview s':>10}{'export s/frame':>15}{'all frames s':>13}"
    )

    def show(v, w):
        return f"{v:>{w}.2f}" if v is not None else f"{'-':>{w}}"

    for model, name, samples, cold, warm, size, steps, frames, gif, per_frame, count in rows:
        print(
            f"{model:<11}{name:<16}{samples:>8}{cold:>11.2f}{warm:>11.2f}{size / 1024:>8.0f}{steps:>8}{frames:>14.2f}"
            f"{show(gif, 10)}{show(per_frame, 15)}{show(per_frame * count if per_frame else None, 13)}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
