"""FreeCAD's two ways in: the parametric FCStd beside the STEP. Prints a table, never asserts.

    python bench/fcstd.py [--models robot_arm car ...] [--stadium] [--step-stadium]

Per model (every document of a scene: one per count, the crowd's stadium
its own row):

- ``FCStd write``: ``armature freecad`` (the plan, the symbols' CSG/BREP from
  the kit's cache as after any first run, and one freecadcmd building and
  saving the document);
- ``FCStd open``: ``App.openDocument`` in freecadcmd, then ``recompute`` (FreeCAD's own clock);
- ``pose``: choosing one pose of its Pose list and recomputing, on average;
- ``STEP write``: ``write_step`` of the document's first pose (build123d, OCCT);
- ``STEP open``: FreeCAD's STEP importer (``Import.insert``, "Enable STEP
  Compound merge" off, as docs/freecad-document.md and test_step ask), then ``recompute``.

The stadium's STEP (1000 figures) took 6 min 16 s and 9.4 GB to write and
was still being imported after 20 minutes (2026-12-16, tests/test_step.py):
it is run only with ``--step-stadium``; its FCStd only with ``--stadium``
(28 minutes to build, 12.8 s to open, 2026-12-17: App::Origin's unique
names are quadratic in the parts, docs/freecad-document.md).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

_OPEN = r"""
import json, os, sys, time
import FreeCAD as App
job = json.load(open(os.environ["BENCH_JOB"]))
out = {}
for path in job:
    t = time.time()
    if path.endswith(".FCStd"):
        doc = App.openDocument(path)
    else:
        import Import
        App.ParamGet("User parameter:BaseApp/Preferences/Mod/Import/hSTEP").SetBool("ReadShapeCompoundMode", False)
        doc = App.newDocument("step")
        Import.insert(path, doc.Name)
    doc.recompute()
    opened = time.time() - t
    root = doc.getObject("Model")
    poses = list(root.getEnumerationsOfProperty("Pose")) if root is not None and hasattr(root, "Pose") else []
    t = time.time()
    for p in poses:
        root.Pose = p
        doc.recompute()
    out[path] = {"open": opened, "pose": (time.time() - t) / len(poses) if poses else None,
                 "objects": len(doc.Objects)}
    App.closeDocument(doc.Name)
json.dump(out, open(os.environ["BENCH_OUT"], "w"))
sys.stdout.flush()
os._exit(0)
"""


def _open(paths: list[Path], work: Path) -> dict:
    from armature.freecad import fcstd

    script, job, out = work / "open.py", work / "open.json", work / "opened.json"
    script.write_text(_OPEN)
    job.write_text(json.dumps([str(p) for p in paths]))
    env = {**fcstd.freecad_env(work / "home"), "BENCH_JOB": str(job), "BENCH_OUT": str(out)}
    subprocess.run(
        [fcstd.freecadcmd(), str(script)], env=env, cwd=work, capture_output=True, check=True, stdin=subprocess.DEVNULL
    )
    return json.loads(out.read_text())


def main() -> None:
    from armature import models
    from armature.formats.step import write_step
    from armature.freecad import fcstd, plan
    from armature.hierarchy import joints, poses

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", nargs="*", default=list(models.names()))
    parser.add_argument(
        "--stadium",
        action="store_true",
        help="the crowd's 1000-figure document too (28 minutes to build: docs/freecad-document.md)",
    )
    parser.add_argument("--step-stadium", action="store_true", help="write and open the stadium's STEP too (hours)")
    args = parser.parse_args()
    import build123d  # noqa: F401  (its 2 to 4 s of import are no STEP's)

    rows = []
    with tempfile.TemporaryDirectory(prefix="bench-fcstd-") as tmp:
        work = Path(tmp)
        for model in args.models:
            first = next(iter(plan.layouts(model).values()))[0]  # warm: the symbols' CSG, BREP and solids made
            fcstd.write(model, work / "warm", counts=[min(plan.layouts(model))] if joints.is_scene(model) else None)
            write_step(models.get(model).build(poses.resolve(model, first)), work / "warm" / "warm.step")
            for count, names in plan.layouts(model).items():
                if count == 1000 and not args.stadium:
                    continue
                label = model if count is None else f"{model} count {count} ({', '.join(names)})"
                t = time.perf_counter()
                (doc,) = fcstd.write(model, work, counts=None if count is None else [count])
                fc_write = time.perf_counter() - t
                step = work / f"{doc.stem}.step"
                big = count == 1000 and not args.step_stadium
                st_write = None
                if not big:
                    t = time.perf_counter()
                    write_step(models.get(model).build(poses.resolve(model, names[0])), step)
                    st_write = time.perf_counter() - t
                opened = _open([doc] + ([] if big else [step]), work)
                rows.append(
                    (
                        label,
                        fc_write,
                        opened[str(doc)],
                        doc.stat().st_size,
                        st_write,
                        None if big else opened[str(step)],
                        None if big else step.stat().st_size,
                    )
                )
                print(f"... {label} done", file=sys.stderr, flush=True)
    print(
        f"{'document':<52}{'FCStd write':>12}{'open':>8}{'pose':>8}{'MB':>7}{'objects':>9}"
        f"{'STEP write':>12}{'open':>8}{'MB':>7}"
    )
    for label, fw, fo, fsize, sw, so, ssize in rows:

        def s(v: float | None) -> str:
            return "-" if v is None else f"{v:.2f}"

        print(
            f"{label:<52}{fw:>12.2f}{fo['open']:>8.2f}{s(fo['pose']):>8}{fsize / 1e6:>7.2f}{fo['objects']:>9}"
            f"{s(sw):>12}{s(so['open'] if so else None):>8}{'-' if ssize is None else f'{ssize / 1e6:.2f}':>7}"
        )


if __name__ == "__main__":
    main()
