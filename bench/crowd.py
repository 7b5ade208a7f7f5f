"""The crowd at every size: prints a table of wall-clock times and peak memory, never asserts.

    python bench/crowd.py [--counts 1 10 100 1000] [--limit 300] [--cgal-limit 600]

For each ``count`` of figures (the crowd's ``stadium`` pose, its other values
kept), each job runs in a process of its own, so that its peak memory (its
own, or its OpenSCAD child's, whichever is larger) is its alone:

- ``manifold whole``: OpenSCAD 2025's Manifold backend renders the whole
  scene to STL (``--limit`` seconds; a dash where it did not finish, or
  was not tried: it failed at a smaller count, or that count's time grown
  linearly passes the limit);
- ``cgal whole``: OpenSCAD 2021.01's CGAL renders it (``--cgal-limit``,
  likewise);
- ``kit openscad``: ``armature export``'s OpenSCAD side (STL and 3MF):
  OpenSCAD's CSG tree, its cached symbol meshes placed and unioned by
  instance pose, the STL streamed;
- ``kit build123d``: the build123d side (STL and 3MF) the same way;
- ``compare``: ``armature compare`` (every symbol, every node's matrix, the
  whole by instance pose);
- ``baseline``: manifold3d alone, no kit code in the timed part: the scene's
  OpenSCAD symbol meshes (read from the kit's cache) placed by OpenSCAD's
  matrices (read before the clock starts), unioned by one
  ``Manifold.batch_boolean``, and written as a binary STL with numpy: the
  same output as ``kit openscad``'s STL.

Every kit figure is also printed as a ratio to the baseline of its count, and
each column's growth exponent from the 100 to the 1000 count
(``log(t1000 / t100) / log(10)``: 1 is linear). Symbol meshes are made first
(once, outside the table), as after any first export.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

JOBS = ("manifold whole", "cgal whole", "kit openscad", "kit build123d", "compare", "baseline")

_JOB = r"""
import json, os, resource, sys, time
sys.path.insert(0, {py!r})
sys.path.insert(0, {bench!r})
job, poses_file, pose, out, limit = {args!r}
start = time.perf_counter()
ok = True
from armature import engine_choice, export, models, openscad, poses as _poses
if job in ("manifold whole", "cgal whole"):
    with engine_choice.using(job.split()[0]):
        try:
            openscad.run(models.scad("crowd"), os.path.join(out, "whole.stl"),
                         _poses.resolve("crowd", pose, poses_file), timeout=limit)
        except openscad.OpenSCADError as exc:
            ok = False
elif job.startswith("kit "):
    (plan,) = export.plan(pose, "crowd", poses_file)
    export.export(plan, out, implementations=(job.split()[1],))
elif job == "compare":
    from armature import compare
    ok = compare.compare("crowd", pose, poses_file=poses_file).ok
elif job == "baseline":
    from armature import symbols
    instances = symbols.openscad_instances("crowd", _poses.resolve("crowd", pose, poses_file))
    meshes = {{s: symbols.openscad_mesh("crowd", s) for s in {{i.symbol for i in instances}}}}
    placed = [(meshes[i.symbol].vertices, meshes[i.symbol].faces, i.matrix) for i in instances]
    start = time.perf_counter()            # no kit code from here on
    from manifold_baseline import union_to_stl
    union_to_stl(placed, os.path.join(out, "baseline.stl"))
seconds = time.perf_counter() - start
peak = max(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
print(json.dumps({{"seconds": seconds, "peak_mb": peak / 1024, "ok": ok}}))
"""


def run_job(job: str, poses_file: Path, pose: str, out: Path, limit: float) -> dict:
    """One job in a process of its own; its seconds, peak MB and whether it finished."""
    out.mkdir(parents=True, exist_ok=True)
    code = _JOB.format(
        py=str(ROOT / "py"), bench=str(ROOT / "bench"), args=(job, str(poses_file), pose, str(out), limit)
    )
    try:
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=limit + 120)
    except subprocess.TimeoutExpired:
        return {"seconds": math.nan, "peak_mb": math.nan, "ok": False}
    if done.returncode != 0:
        print(f"{job} {pose}: failed: {done.stderr.strip().splitlines()[-1:]}", file=sys.stderr)
        return {"seconds": math.nan, "peak_mb": math.nan, "ok": False}
    result = json.loads(done.stdout.strip().splitlines()[-1])
    for f in out.iterdir():  # the meshes are big; the next job needs the disk
        f.unlink()
    return result


def main() -> int:
    from armature.hierarchy import poses

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--counts", nargs="*", type=int, default=[1, 10, 100, 1000])
    parser.add_argument("--limit", type=float, default=300, help="seconds a Manifold whole render may take")
    parser.add_argument("--cgal-limit", type=float, default=600, help="seconds a CGAL whole render may take")
    parser.add_argument("--jobs", nargs="*", default=list(JOBS), choices=JOBS)
    args = parser.parse_args()

    base = poses.resolve("crowd", "stadium")
    table: dict[tuple[int, str], dict] = {}
    with tempfile.TemporaryDirectory(prefix="armature-bench-crowd-") as work:
        path = Path(work) / "crowd-bench.json"
        path.write_text(
            json.dumps(
                {
                    "fileFormatVersion": "1",
                    "parameterSets": {
                        f"n{n}": {**{k: str(v) for k, v in base.items()}, "count": str(n)} for n in args.counts
                    },
                }
            )
        )
        run_job("kit openscad", path, f"n{min(args.counts)}", Path(work) / "warm", 600)  # symbol meshes, once
        run_job("kit build123d", path, f"n{min(args.counts)}", Path(work) / "warm", 600)
        last: dict[str, tuple[int, float]] = {}  # a whole render's last finished count and seconds
        for n in args.counts:
            for job in args.jobs:
                limit = args.cgal_limit if job == "cgal whole" else args.limit
                if (
                    job.endswith("whole")
                    and (job not in last or last[job][1] * n / last[job][0] > limit)
                    and (job in last or n != min(args.counts))
                ):
                    # not finished at a smaller count, or linear growth from it passes the limit
                    table[n, job] = {"seconds": math.nan, "peak_mb": math.nan, "ok": False, "skipped": True}
                    continue
                table[n, job] = run_job(job, path, f"n{n}", Path(work) / "out", limit)
                if job.endswith("whole"):
                    if table[n, job]["ok"]:
                        last[job] = (n, table[n, job]["seconds"])
                    else:
                        last[job] = (n, math.inf)
                print(f"count {n}: {job}: {table[n, job]}", file=sys.stderr, flush=True)

    def cell(n: int, job: str) -> str:
        r = table.get((n, job))
        if r is None or not r["ok"] or math.isnan(r["seconds"]):
            return "-"
        return f"{r['seconds']:.2f} s / {r['peak_mb']:.0f} MB"

    print("crowd (stadium wave, 11 parts a figure): seconds / peak memory, one run each; '-' did not finish")
    width = 21
    print("| figures | " + " | ".join(f"{j:>{width}}" for j in args.jobs) + " |")
    print("|--------:|" + "|".join("-" * (width + 2) for _ in args.jobs) + "|")
    for n in args.counts:
        print(f"| {n:>7} | " + " | ".join(f"{cell(n, j):>{width}}" for j in args.jobs) + " |")

    if "baseline" in args.jobs:
        print()
        print("as a ratio to the manifold3d baseline of the same count")
        kit = [j for j in args.jobs if j != "baseline"]
        print("| figures | " + " | ".join(f"{j:>14}" for j in kit) + " |")
        print("|--------:|" + "|".join("-" * 16 for _ in kit) + "|")
        for n in args.counts:
            b = table[n, "baseline"]
            cells = []
            for j in kit:
                r = table[n, j]
                ok = r["ok"] and b["ok"] and not math.isnan(r["seconds"])
                cells.append(f"{r['seconds'] / b['seconds']:>13.2f}x" if ok else f"{'-':>14}")
            print(f"| {n:>7} | " + " | ".join(cells) + " |")

    done = [n for n in args.counts if table.get((n, "cgal whole"), {}).get("ok") and (n, "kit openscad") in table]
    if done:
        n = max(done)
        cgal, kit = table[n, "cgal whole"]["seconds"], table[n, "kit openscad"]["seconds"]
        print()
        print(
            f"CGAL at {n} figures, the largest count it finished: {cgal:.1f} s, "
            f"{cgal / kit:.0f} times the kit's OpenSCAD export ({kit:.2f} s)"
        )

    if 100 in args.counts and 1000 in args.counts:
        print()
        print("growth exponent from 100 to 1000 figures (1 = linear)")
        for j in args.jobs:
            a, b = table[100, j], table[1000, j]
            if a["ok"] and b["ok"] and not math.isnan(a["seconds"] + b["seconds"]):
                print(f"  {j:<15} {math.log(b['seconds'] / a['seconds']) / math.log(10):.2f}")
            else:
                print(f"  {j:<15} -")
    return 0


if __name__ == "__main__":
    sys.exit(main())
