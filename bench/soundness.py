"""How sound the comparison is: ``armature compare`` on random poses of every
model, where both implementations are right, so every failure is a false one.

    python bench/soundness.py [--seed S] [--poses N] [--tray N] [--humanoid N] [--models m ...]

Draws poses inside the sliders as the suite's random poses do
(:func:`armature.hierarchy.joints.random_pose`; the seed is printed, and
``--seed`` draws the same again), writes each model's to a pose file of its
own and runs ``armature compare MODEL --poses FILE --json`` on it (every
pose of the file, the whole as the command compares it: against OpenSCAD's
own render for a model, instance pose by instance pose for a scene). Prints
per model: the poses, the false failures (with the pose and what failed),
and the worst figure as a fraction of its bound, for the parts and for the
whole (how near a correct pose comes to failing), with where it was. Never
asserts; exits 1 when a pose failed.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import secrets
import subprocess
import sys
import tempfile
import time
import zlib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

from armature import models  # noqa: E402
from armature.hierarchy.joints import random_pose  # noqa: E402

WIDE = {"tray": 100, "humanoid": 100}
"""The models whose random poses are drawn most: where parts cross at every angle."""


def _worst(figures: list[dict]) -> tuple[float, dict | None]:
    best, where = 0.0, None
    for f in figures:
        value, bound = f["value"], f["tolerance"]
        ratio = math.inf if value is None or (isinstance(value, float) and math.isnan(value)) else value / bound
        if ratio >= best:
            best, where = ratio, f
    return best, where


def run_model(model: str, count: int, seed: int) -> dict:
    """``armature compare`` on ``count`` random poses of ``model``: the rows of the table."""
    rng = np.random.default_rng([seed, zlib.crc32(model.encode())])
    drawn = {f"r{i:03d}": random_pose(model, rng) for i in range(count)}
    with tempfile.TemporaryDirectory(prefix="armature-soundness-") as work:
        path = Path(work) / f"{model}.json"
        sets = {name: {k: repr(v) for k, v in pose.items()} for name, pose in drawn.items()}
        path.write_text(json.dumps({"fileFormatVersion": "1", "parameterSets": sets}, indent=1))
        start = time.perf_counter()
        done = subprocess.run(
            [sys.executable, "-m", "armature", "compare", model, "--poses", str(path), "--json"],
            cwd=ROOT,
            env={**os.environ, "PYTHONPATH": str(ROOT / "py"), "ARMATURE_ROOT": str(ROOT)},
            capture_output=True,
            text=True,
            stdin=subprocess.DEVNULL,
        )
        seconds = time.perf_counter() - start
    try:
        reports = json.loads(done.stdout)
    except json.JSONDecodeError:
        return {"model": model, "poses": count, "error": (done.stderr or done.stdout).strip().splitlines()[-1:]}
    failed = [(r["pose"], r["failed"]) for r in reports if not r["ok"]]
    part_worst, whole_worst = (0.0, ""), (0.0, "")
    for r in reports:
        for p in r["parts"]:
            ratio, f = _worst(p["figures"])
            if f is not None and ratio >= part_worst[0]:
                part_worst = (ratio, f"{r['pose']} {p['name']}: {f['name']} ({f['kind'] or '-'})")
        if r["whole"]:
            ratio, f = _worst(r["whole"]["figures"])
            if f is not None and ratio >= whole_worst[0]:
                whole_worst = (ratio, f"{r['pose']}: {f['name']} ({f['kind'] or '-'})")
    return {
        "model": model,
        "poses": len(reports),
        "failed": failed,
        "part": part_worst,
        "whole": whole_worst,
        "seconds": seconds,
        "drawn": drawn,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=None, help="the draw's seed (default: a fresh one, printed)")
    parser.add_argument("--poses", type=int, default=30, help="random poses of every model but the two below")
    parser.add_argument("--tray", type=int, default=WIDE["tray"])
    parser.add_argument("--humanoid", type=int, default=WIDE["humanoid"])
    parser.add_argument("--models", nargs="*", default=models.names())
    args = parser.parse_args()
    seed = args.seed if args.seed is not None else secrets.randbits(32)
    counts = {m: {"tray": args.tray, "humanoid": args.humanoid}.get(m, args.poses) for m in args.models}
    print(f"armature compare on random poses inside the sliders; seed {seed} (--seed {seed} draws them again)")
    print(f"{'model':<14}{'poses':>6}{'false failures':>16}{'worst part':>12}{'worst whole':>13}{'s':>8}  worst where")
    bad = False
    for model in args.models:
        row = run_model(model, counts[model], seed)
        if "error" in row:
            bad = True
            print(f"{model:<14}{row['poses']:>6}  armature compare did not report: {row['error']}")
            continue
        print(
            f"{model:<14}{row['poses']:>6}{len(row['failed']):>16}{row['part'][0]:>12.3f}{row['whole'][0]:>13.3f}"
            f"{row['seconds']:>8.0f}  part {row['part'][1]}; whole {row['whole'][1]}",
            flush=True,
        )
        for pose, what in row["failed"]:
            bad = True
            print(f"{'':<14}FAIL {pose}: {', '.join(what)}: {row['drawn'][pose]}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
