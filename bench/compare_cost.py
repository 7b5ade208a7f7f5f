"""What one comparison costs, as a user runs it: ``armature compare MODEL POSE
--whole parts`` in a fresh process, for each model, timed. Prints a table;
never asserts.

    python bench/compare_cost.py [--checkout DIR] [--models robot_arm car] [--repeat 1]

``--checkout`` times another checkout's package (its ``py/``) on this
checkout's models and poses: how the issue-8 notes compare the comparison
with an earlier version (``git worktree add /tmp/old <rev>``).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
POSES = {"robot_arm": "wave", "car": "cruise", "humanoid": "wave", "traffic": "single"}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--checkout", type=Path, default=ROOT, help="whose py/ to time (default this one)")
    parser.add_argument("--models", nargs="*", default=list(POSES))
    parser.add_argument("--repeat", type=int, default=1)
    args = parser.parse_args()
    env = {**os.environ, "PYTHONPATH": str(args.checkout.resolve() / "py"), "ARMATURE_ROOT": str(ROOT)}
    print(
        f"armature compare MODEL POSE --whole parts, fresh process, median of {args.repeat}; package: {args.checkout}"
    )
    print(f"{'model':<12}{'pose':<10}{'seconds':>9}  result")
    for model in args.models:
        times, rc = [], 0
        for _ in range(args.repeat):
            start = time.perf_counter()
            rc = subprocess.run(
                [sys.executable, "-m", "armature", "compare", model, POSES[model], "--whole", "parts"],
                env=env,
                cwd=ROOT,
                capture_output=True,
                stdin=subprocess.DEVNULL,
            ).returncode
            times.append(time.perf_counter() - start)
        print(f"{model:<12}{POSES[model]:<10}{statistics.median(times):>9.2f}  {'PASS' if rc == 0 else f'exit {rc}'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
