"""The wasm engine served (armature.scad.wasm_server) beside one Node process a run: prints a table, never asserts.

    python bench/wasm_server.py [--models robot_arm humanoid tray hotel] [--repeat 3]

For each model, in a fresh process of the kit each time (as ``armature export``
starts), with an empty cache: OpenSCAD's mesh of every symbol (two at a time,
as the kit renders them), with ``ARMATURE_OPENSCAD_SERVE=0`` (a Node process a
run) and with the servers (the default). (OpenSCAD's CSG trees are not timed:
they are evaluated by the engine that exports CSG, 2021.01's where it is here,
not the wasm one.) Times are wall-clock seconds, the median of
``--repeat`` processes; the CPU loop (30 million additions in Python) is read
before and after, since this machine's speed moves from minute to minute.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from bench import cpu_loop

ROOT = Path(__file__).resolve().parents[1]

JOB = """
import json, sys, time
from armature import models
from armature.exports import symbols
from armature.hierarchy import poses
from armature.scad import engine_choice
model = sys.argv[1]
engine_choice.choose("mesh", note=False)
pose = next(iter(poses.resolve_all(model).values()))
names = sorted({f.symbol for f in symbols.openscad_instances(model, pose)})
start = time.perf_counter()
symbols.openscad_meshes(model, names)
print(json.dumps({"symbols": len(names), "seconds": time.perf_counter() - start}))
"""


def measure(model: str, served: bool, engines_cache: Path) -> dict:
    """One fresh process's times for ``model``, its cache empty but for the engine probes."""
    with tempfile.TemporaryDirectory(prefix="armature-bench-") as cache:
        if engines_cache.is_dir():
            shutil.copytree(engines_cache, Path(cache) / "engines")
        env = {**os.environ, "ARMATURE_CACHE": cache, "ARMATURE_OPENSCAD_SERVE": "1" if served else "0"}
        out = subprocess.run(
            [sys.executable, "-c", JOB, model], env=env, cwd=ROOT, capture_output=True, text=True, check=True
        )
        return json.loads(out.stdout.splitlines()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", nargs="*", default=["robot_arm", "humanoid", "tray", "hotel"])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    sys.path.insert(0, str(ROOT / "py"))
    from armature.scad import engine_choice, engines

    choice = engine_choice.choose("mesh", note=False)
    if choice.engine.kind != "wasm":
        print(f"the engine in use is {choice.describe()}: no wasm engine, nothing to serve (make setup installs it)")
        return 1
    engines_cache = engines.cache_dir() / "engines"
    before = cpu_loop()
    print(f"engine: {choice.describe()}; CPU loop {before:.2f} s before")
    header = ("model", "symbols", "a Node process a run (s)", "served (s)", "saved")
    rows = []
    for model in args.models:
        runs: dict[bool, list[dict]] = {False: [], True: []}
        for _ in range(args.repeat):
            for served in (False, True):
                runs[served].append(measure(model, served, engines_cache))
        alone, served_s = (statistics.median(r["seconds"] for r in runs[s]) for s in (False, True))
        rows.append(
            (
                model,
                str(runs[True][0]["symbols"]),
                f"{alone:.2f}",
                f"{served_s:.2f}",
                f"{100 * (1 - served_s / alone):.0f} %",
            )
        )
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
    for r in [header, *rows]:
        print("  ".join(str(c).ljust(w) for c, w in zip(r, widths)))
    print(f"CPU loop {cpu_loop():.2f} s after; seconds are the median of {args.repeat} processes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
