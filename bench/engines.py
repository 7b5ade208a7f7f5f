"""The OpenSCAD engines side by side: prints a table of wall-clock times, never asserts.

    python bench/engines.py [--models robot_arm humanoid] [--pose wave] [--repeat 1]

For each model and each engine found (``manifold``: OpenSCAD 2025.01.19's
Manifold backend, ``cgal``: 2021.01's CGAL): the OpenSCAD side of the export
(STL and 3MF, two runs in parallel, as ``armature export``) and the
comparison (every part alone, then the whole against OpenSCAD's own render),
the median of ``--repeat`` runs. build123d is imported first and timed apart.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))


def timed(fn, repeat: int) -> float:
    """Median wall-clock seconds of ``repeat`` calls of ``fn``."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", nargs="*", default=["robot_arm", "humanoid"])
    parser.add_argument("--pose", default="wave")
    parser.add_argument("--repeat", type=int, default=1)
    args = parser.parse_args()

    start = time.perf_counter()
    import build123d  # noqa: F401

    import_s = time.perf_counter() - start
    from armature.comparison import compare
    from armature.exports import export
    from armature.scad import engine_choice, engines

    found, _ = engines.survey()
    rows = []
    with tempfile.TemporaryDirectory(prefix="armature-bench-") as work:
        for model in args.models:
            (job,) = export.plan(args.pose, model)
            for backend in engines.BACKENDS:
                with engine_choice.using(backend):
                    try:
                        choice = engine_choice.choose()
                    except engines.OpenSCADError as exc:
                        rows.append((model, backend, "-", "-", "-", str(exc)[:40]))
                        continue
                    out = Path(work) / f"{model}-{backend}"
                    out.mkdir()
                    export_s = timed(lambda: export.export_openscad(job, out), args.repeat)
                    report = None

                    def comparison() -> None:
                        nonlocal report
                        report = compare.compare(model, args.pose)

                    compare_s = timed(comparison, args.repeat)
                    rows.append(
                        (
                            model,
                            backend,
                            f"OpenSCAD {choice.engine.version_text} ({choice.engine.kind})",
                            f"{export_s:.2f}",
                            f"{compare_s:.2f}",
                            "PASS" if report.ok else "FAIL",
                        )
                    )

    print(f"OpenSCAD engines, pose {args.pose}, median of {args.repeat} (build123d import {import_s:.2f} s, apart)")
    print(f"engines found: {', '.join(e.describe() for e in found)}")
    print(
        f"| {'model':<10} | {'engine':<8} | {'OpenSCAD':<28} | {'export s (STL+3MF)':>18} | {'compare s':>9} | result |"
    )
    print(f"|{'-' * 12}|{'-' * 10}|{'-' * 30}|{'-' * 20}|{'-' * 11}|--------|")
    for model, backend, what, export_s, compare_s, result in rows:
        print(f"| {model:<10} | {backend:<8} | {what:<28} | {export_s:>18} | {compare_s:>9} | {result:<6} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
