"""The hotel of 200 rooms, instanced at depth: prints a table of seconds and peak memory, never asserts.

    python bench/hotel.py [--pose opening] [--repeat 1] [--extra]

At the hotel's shipped size (10 floors of 20 rooms, 1400 parts), each job in
a process of its own, its peak memory the largest sum of the resident sets
of that process and every process it started (OpenSCAD, freecadcmd),
sampled every 20 ms:

- ``openscad export``: ``armature export``'s OpenSCAD side (STL and 3MF):
  OpenSCAD's CSG tree, its cached symbol meshes placed by OpenSCAD's
  matrices and unioned room group by room group (one union per instance
  pose), the STL streamed room by room, the 3MF each symbol once;
- ``build123d export``: its build123d side (STL and 3MF) the same way,
  from the Python tree and build123d's cached symbol meshes;
- ``compare``: ``armature compare hotel <pose>`` (every symbol once, every
  node's placement, the whole by instance pose);
- ``baseline openscad``, ``baseline build123d``: manifold3d alone, no kit
  code in the timed part: the same symbol meshes (read from the kit's
  cache), placed by the same matrices (OpenSCAD's, the Python tree's: read
  before the clock starts), every one of the 1400 unioned by one
  ``Manifold.batch_boolean`` and written as a binary STL with numpy;
- with ``--extra``: ``build123d step`` (the STEP, its room groups shared)
  and ``freecad document`` (``armature freecad hotel``), for their time.

Each kit job is also printed as a ratio to the baseline of its own meshes
(the comparison to OpenSCAD's), seconds and peak memory. The symbol meshes
are made first, once, outside the table, as after any first export; the
times are the median of ``--repeat`` runs.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

KIT = ("openscad export", "build123d export", "compare")
BASELINES = ("baseline openscad", "baseline build123d")
EXTRA = ("build123d step", "freecad document")
BASELINE_OF = {
    "openscad export": "baseline openscad",
    "build123d export": "baseline build123d",
    "compare": "baseline openscad",
}
TARGET_RATIO = 1.5
TARGET_MB = 4096

_JOB = r"""
import json, os, sys, time
sys.path.insert(0, {py!r})
sys.path.insert(0, {bench!r})
job, pose_name, out = {args!r}
start = time.perf_counter()
from armature import export, models, poses
pose = poses.resolve("hotel", pose_name)
if job.endswith(" export"):
    (plan,) = export.plan(pose_name, "hotel")
    export.export(plan, out, implementations=(job.split()[0],))
elif job == "compare":
    from armature import compare
    assert compare.compare("hotel", pose_name).ok
elif job == "build123d step":
    from armature.formats.step import write_step
    write_step(models.get("hotel").build(pose), os.path.join(out, "hotel.step"))
elif job == "freecad document":
    from armature import fcstd
    fcstd.write("hotel", out)
else:  # a baseline: the meshes and matrices read first, then manifold3d alone
    from armature import csg, symbols
    root = models.get("hotel").build(pose)
    drawn = [n for n in root.walk() if n.drawn]
    if job == "baseline openscad":
        frames = csg.node_frames("hotel", pose)
        matrices = [frames[n.name].matrix for n in drawn]
        meshes = {{s: symbols.openscad_mesh("hotel", s) for s in {{n.symbol for n in drawn}}}}
    else:
        from armature.exports.export import EXPORT_DEFLECTION
        from armature.hierarchy.tree import world_matrices_recursive
        world = world_matrices_recursive(root)
        matrices = [world[n.name] for n in drawn]
        meshes = {{s: symbols.build123d_mesh("hotel", s, root, EXPORT_DEFLECTION) for s in {{n.symbol for n in drawn}}}}
    placed = [(meshes[n.symbol].vertices, meshes[n.symbol].faces, m) for n, m in zip(drawn, matrices)]
    start = time.perf_counter()            # no kit code from here on
    from manifold_baseline import union_to_stl
    union_to_stl(placed, os.path.join(out, "baseline.stl"))
print(json.dumps({{"seconds": time.perf_counter() - start}}))
"""


def run_job(job: str, pose: str, out: Path) -> dict:
    """One job in a process of its own: its seconds and the peak of its process tree's memory (MB)."""
    import psutil

    out.mkdir(parents=True, exist_ok=True)
    code = _JOB.format(py=str(ROOT / "py"), bench=str(ROOT / "bench"), args=(job, pose, str(out)))
    proc = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT
    )
    peak = 0
    parent = psutil.Process(proc.pid)
    while proc.poll() is None:
        rss = 0
        with contextlib.suppress(psutil.NoSuchProcess):  # a child that ended between the listing and the reading
            for p in [parent, *parent.children(recursive=True)]:
                with contextlib.suppress(psutil.NoSuchProcess):
                    rss += p.memory_info().rss
        peak = max(peak, rss)
        time.sleep(0.02)
    stdout, stderr = proc.communicate()
    for f in out.iterdir():
        f.unlink()
    if proc.returncode != 0:
        print(f"{job}: failed: {stderr.strip().splitlines()[-1:]}", file=sys.stderr)
        return {"seconds": math.nan, "peak_mb": math.nan}
    return {"seconds": json.loads(stdout.strip().splitlines()[-1])["seconds"], "peak_mb": peak / 2**20}


def main() -> int:
    from armature.hierarchy import poses

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pose", default="opening", help="a shipped pose (default: opening, its 10 instance poses)")
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--extra", action="store_true", help="the STEP and the FreeCAD document too")
    args = parser.parse_args()
    pose = poses.resolve("hotel", args.pose)
    rooms = int(pose["floors"] * pose["rooms_per_floor"])

    jobs = [*KIT, *BASELINES, *(EXTRA if args.extra else ())]
    table: dict[str, dict] = {}
    with tempfile.TemporaryDirectory(prefix="armature-bench-hotel-") as work:
        run_job("openscad export", args.pose, Path(work) / "warm")  # the symbol meshes, once
        run_job("build123d export", args.pose, Path(work) / "warm")
        for job in jobs:
            runs = [run_job(job, args.pose, Path(work) / "out") for _ in range(args.repeat)]
            table[job] = {k: statistics.median(r[k] for r in runs) for k in ("seconds", "peak_mb")}
            print(f"{job}: {table[job]}", file=sys.stderr, flush=True)

    print(f"hotel {args.pose}, {rooms} rooms ({rooms * 7} parts): seconds / peak memory of the process tree")
    print(f"| {'job':<20} | {'seconds':>8} | {'peak MB':>8} | {'x baseline s':>12} | {'x baseline MB':>13} |")
    print(f"|{'-' * 22}|{'-' * 10}|{'-' * 10}|{'-' * 14}|{'-' * 15}|")
    for job in jobs:
        r = table[job]
        base = table.get(BASELINE_OF.get(job, ""))
        ratio_s = f"{r['seconds'] / base['seconds']:.2f}x" if base else "-"
        ratio_mb = f"{r['peak_mb'] / base['peak_mb']:.2f}x" if base else "-"
        print(f"| {job:<20} | {r['seconds']:>8.2f} | {r['peak_mb']:>8.0f} | {ratio_s:>12} | {ratio_mb:>13} |")
    for job in ("openscad export", "build123d export"):
        r, base = table[job], table[BASELINE_OF[job]]
        ratio = r["seconds"] / base["seconds"]
        held = ratio <= TARGET_RATIO and r["peak_mb"] < TARGET_MB
        print(
            f"{job}: {ratio:.2f}x its baseline's seconds, {r['peak_mb']:.0f} MB "
            f"(target: within {TARGET_RATIO}x and under {TARGET_MB} MB): {'met' if held else 'NOT met'}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
