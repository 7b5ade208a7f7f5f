"""Armature benchmarks: prints a table of wall-clock times, never asserts.

    python bench/bench.py [--models robot_arm humanoid] [--repeat 3] [--traffic 1 10 30]

For each model and pose: the OpenSCAD export (STL + 3MF, two runs in
parallel), the build123d export (build, fuse, STL + 3MF), the comparison
(every part alone in OpenSCAD, then the whole), and a warm
``make export POSE=... MODEL=...`` twice: with nothing to rebuild, and
after the exports were made older than their sources (a full re-export in a
fresh process, build123d import included). Times are the
median of ``--repeat`` runs; the first build123d import is reported apart.
Then the traffic scene for each ``--traffic`` count: OpenSCAD's render of
the whole scene as STL (one run on the engine in use, ``armature engines``;
bounded by ``--limit`` seconds) and build123d's STL and 3MF, once each.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

DEFAULT_POSES = {"robot_arm": "wave", "humanoid": "wave", "car": "cruise", "traffic": "single"}


def cpu_loop() -> float:
    """Seconds of 30 million additions in Python: this machine's speed at the moment (1.5 to 11 s here; the
    benches print it beside their tables)."""
    start = time.perf_counter()
    total = 0
    for i in range(30_000_000):
        total += i
    return time.perf_counter() - start


def timed(fn, repeat: int) -> float:
    """Median wall-clock seconds of ``repeat`` calls of ``fn``."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> int:
    from armature import models
    from armature.hierarchy import poses

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", nargs="*", default=list(models.names()))
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--traffic", nargs="*", type=int, default=[1, 10, 30])
    parser.add_argument("--limit", type=float, default=300, help="seconds an OpenSCAD traffic export may take")
    args = parser.parse_args()

    start = time.perf_counter()
    import build123d  # noqa: F401

    import_s = time.perf_counter() - start
    from armature.comparison import compare
    from armature.exports import export

    rows = []
    with tempfile.TemporaryDirectory(prefix="armature-bench-") as work:
        out = Path(work)
        for model in args.models:
            pose = DEFAULT_POSES.get(model) or poses.available(model)[0]
            (job,) = export.plan(pose, model)
            scad_s = timed(lambda: export.export_openscad(job, out), args.repeat)
            b123d_s = timed(lambda: export.export_build123d(job, out), args.repeat)
            cmp_s = timed(lambda: compare.compare(model, pose), args.repeat)
            make_args = ["make", "--no-print-directory", "export", f"POSE={pose}", f"MODEL={model}", f"OUT={out}/make"]

            def make():
                return subprocess.run(make_args, cwd=ROOT, check=True, capture_output=True)

            make()
            warm_s = timed(make, args.repeat)
            target = out / "make" / export.export_name(model, pose, "openscad", "stl")

            def rebuild() -> None:  # as after an edit of the pose file: make redoes the files
                stamp = target.stat().st_mtime - 3600
                for p in export.export_paths(model, pose, out / "make"):
                    os.utime(p, (stamp, stamp))
                make()

            rebuild_s = timed(rebuild, args.repeat)
            rows.append((model, pose, scad_s, b123d_s, cmp_s, warm_s, rebuild_s))

        traffic = traffic_rows(args.traffic, out, args.limit) if args.traffic else []

    print(f"import build123d: {import_s:.2f} s (once per process)")
    print(f"median of {args.repeat} runs, seconds")
    head = ("model", "pose", "openscad export", "build123d export", "compare", "make, warm", "make, rebuild")
    print(f"{head[0]:<12}{head[1]:<10}{head[2]:>17}{head[3]:>18}{head[4]:>10}{head[5]:>12}{head[6]:>15}")
    for model, pose, a, b, c, d, e in rows:
        print(f"{model:<12}{pose:<10}{a:>17.2f}{b:>18.2f}{c:>10.2f}{d:>12.2f}{e:>15.2f}")
    if traffic:
        print()
        print("traffic scene, one run each, seconds")
        print(f"{'cars':>5}{'parts':>7}{'openscad STL (whole render)':>28}{'build123d STL+3MF':>18}")
        for n, parts, a, b in traffic:
            print(f"{n:>5}{parts:>7}{a:>28}{b:>18.2f}")
    return 0


def traffic_rows(counts: list[int], out: Path, limit: float) -> list[tuple]:
    """Export the traffic scene with each count of cars from both implementations."""
    import json

    from armature.exports import export
    from armature.hierarchy import poses
    from armature.scad import openscad

    path = out / "traffic-bench.json"
    base = poses.resolve("traffic", "single")
    path.write_text(
        json.dumps(
            {
                "fileFormatVersion": "1",
                "parameterSets": {f"n{n}": {**{k: str(v) for k, v in base.items()}, "count": str(n)} for n in counts},
            }
        )
    )
    rows = []
    for n in counts:
        (job,) = export.plan(f"n{n}", "traffic", path)
        start = time.perf_counter()
        try:
            openscad.run(export.models.scad("traffic"), out / f"n{n}.stl", job.pose, timeout=limit)
            scad = f"{time.perf_counter() - start:.2f}"
        except openscad.OpenSCADError:
            scad = f"> {limit:g} (stopped)"
        start = time.perf_counter()
        export.export_build123d(job, out)
        rows.append((n, 5 * n, scad, time.perf_counter() - start))
    return rows


if __name__ == "__main__":
    sys.exit(main())
