"""FreeCAD's two ways in, at every size: the parametric FCStd beside the STEP. Prints a table, never asserts.

    python bench/fcstd.py [--big] [--models robot_arm car ...] [--repeat 3] [--no-step] [--step-big]

Rows, each a document of one count (a pose file of its own, ``count`` and
``floors`` x ``rooms_per_floor`` set, the other values as the shipped pose's):

- the crowd at 10 and 100 figures, with ``--big`` 1000 too (the ``stadium``
  pose: count 1000, phase 480);
- the hotel at 200 rooms (its shipped 10 x 20), with ``--big`` 600 (20 x 30:
  the largest its Customizer sliders allow; 800 would need 40 rooms a floor);
- with ``--models``, those models' shipped documents (one per count of a scene).

Columns:

- ``write``: ``armature freecad`` (the plan, the symbols' CSG and BREP from the
  kit's cache as after any first run, one freecadcmd building and saving the
  document, the view data), the least of ``--repeat`` runs (one for the stadium's 1000 figures);
- ``open``: ``App.openDocument`` in freecadcmd; ``pose``: choosing one row of
  ``Pose`` and recomputing (FreeCAD's own clock, the mean over the document's poses);
- ``objects``, ``MB`` (the FCStd), ``XML`` (its ``Document.xml`` inflated, MB);
- ``s/inst``: the time per instance (figure, room) beyond the first:
  ``(P(n) - P(1)) / (n - 1)``, where ``P`` is the part of the write that
  depends on the document, the kit's plan and view data and FreeCAD's own
  clocks of its nodes, their elements, the recompute and the save (the
  freecadcmd start and the symbols' import, the same for every size and the
  noisiest on a shared machine, left out; ``write`` holds them): flat from
  10 to 1000 is a linear build;
- ``off``: the farthest any node's global placement in FreeCAD (every node
  of every instance, every pose of the document) lies from the tree's world
  matrix (mm, or a rotation entry);
- ``STEP write``: ``write_step`` of the document's first pose; ``open``:
  FreeCAD's STEP importer (``Import.insert``, "Enable STEP Compound merge"
  off), stopped after ``--step-timeout`` seconds (``>N``); ``MB``. The big
  rows' STEP only with ``--step-big`` (the stadium's took 6 min 16 s and
  9.4 GB to write, docs/freecad.md).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

SIZES = {
    "crowd": {1: {"count": 1}, 10: {"count": 10}, 100: {"count": 100}, 1000: {"count": 1000}},
    "hotel": {
        1: {"floors": 1, "rooms_per_floor": 1},
        200: {"floors": 10, "rooms_per_floor": 20},
        600: {"floors": 20, "rooms_per_floor": 30},
    },
}
"""Model -> instances -> the pose values that make them (the rest: the shipped pose's)."""
SHIPPED = {"crowd": "stadium", "hotel": "opening"}
BIG = {"crowd": 1000, "hotel": 600}
UNIT = {"crowd": "figures", "hotel": "rooms"}

_STEP_OPEN = r"""
import json, os, sys, time
import FreeCAD as App
import Import
App.ParamGet("User parameter:BaseApp/Preferences/Mod/Import/hSTEP").SetBool("ReadShapeCompoundMode", False)
t = time.time()
doc = App.newDocument("step")
Import.insert(os.environ["BENCH_STEP"], doc.Name)
doc.recompute()
json.dump({"open": time.time() - t, "objects": len(doc.Objects)}, open(os.environ["BENCH_OUT"], "w"))
sys.stdout.flush()
os._exit(0)
"""


def _step_open(step: Path, work: Path, timeout: float) -> float | str:
    from armature.freecad import fcstd

    script, out = work / "step_open.py", work / "step_open.json"
    script.write_text(_STEP_OPEN)
    env = {**fcstd.freecad_env(work / "home"), "BENCH_STEP": str(step), "BENCH_OUT": str(out)}
    try:
        subprocess.run(
            [fcstd.freecadcmd(), str(script)],
            env=env,
            cwd=work,
            capture_output=True,
            check=True,
            stdin=subprocess.DEVNULL,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired:
        return f">{timeout:g}"
    return float(json.loads(out.read_text())["open"])


def _pose_file(work: Path, model: str, n: int) -> Path:
    """A pose file of one pose, ``n<instances>``: the document's layout alone is built."""
    from armature.hierarchy import poses

    values = {**poses.resolve(model, SHIPPED[model]), **SIZES[model][n]}
    path = work / f"{model}-{n}.json"
    sets = {f"n{n}": {k: str(v) for k, v in values.items()}}
    path.write_text(json.dumps({"fileFormatVersion": "1", "parameterSets": sets}, indent=1))
    return path


GROWING = ("plan", "nodes", "elements", "recompute", "save", "view")
"""The clocks of a write that depend on the document (``fcstd.write_many``'s ``seconds``)."""


def _write(
    model: str, work: Path, poses_file: Path | None, count: int | None, repeat: int
) -> tuple[Path, float, float]:
    """(the document, the least wall time of ``repeat`` writes, the least growing part of them)."""
    from armature.freecad import fcstd

    best, growing = float("inf"), float("inf")
    for _ in range(repeat):
        clocks: dict[Path, dict[str, float]] = {}
        t = time.perf_counter()
        (doc,) = fcstd.write_many([(model, None if count is None else [count])], work, poses_file, seconds=clocks)[
            model
        ]
        best = min(best, time.perf_counter() - t)
        growing = min(growing, sum(clocks[doc][k] for k in GROWING))  # each the least of its own runs
    return doc, best, growing


def _row(label, model, count, names, work, poses_file, args, big) -> dict:
    from armature import models
    from armature.formats.step import write_step
    from armature.freecad import fcstd
    from armature.hierarchy import poses

    doc, wrote, growing = _write(model, work, poses_file, count, 1 if (count or 0) >= 1000 else args.repeat)
    reported, _ = fcstd.probe([{"path": str(doc), "model": model, "poses": None}])
    seen = reported[str(doc)]
    offsets = fcstd.placement_offsets(model, seen, poses_file)
    with zipfile.ZipFile(doc) as z:
        xml = z.getinfo("Document.xml").file_size
    row = {
        "label": label,
        "write": wrote,
        "growing": growing,
        "open": seen["open_s"],
        "pose": sum(p["recompute_s"] for p in seen["poses"].values()) / len(seen["poses"]),
        "objects": len(seen["objects"]),
        "mb": doc.stat().st_size / 1e6,
        "xml": xml / 1e6,
        "off": max(offsets.values()),
        "nodes": len(offsets),
    }
    if args.step and (not big or args.step_big):
        step = work / f"{doc.stem}.step"
        t = time.perf_counter()
        write_step(models.get(model).build(poses.resolve(model, names[0], poses_file)), step)
        row["step_write"] = time.perf_counter() - t
        row["step_mb"] = step.stat().st_size / 1e6
        row["step_open"] = _step_open(step, work, args.step_timeout)
    return row


def main() -> None:
    from armature.freecad import fcstd, plan
    from armature.hierarchy import joints

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--big", action="store_true", help="the crowd's 1000 figures and the hotel's 600 rooms too")
    parser.add_argument("--models", nargs="*", default=[], help="these models' shipped documents too")
    parser.add_argument("--repeat", type=int, default=3, help="writes of a row (the stadium's: one); the least shown")
    parser.add_argument("--no-step", dest="step", action="store_false", help="no STEP columns")
    parser.add_argument("--step-big", action="store_true", help="the big rows' STEP too (minutes, gigabytes)")
    parser.add_argument("--step-timeout", type=float, default=600.0, help="seconds FreeCAD may read a STEP")
    args = parser.parse_args()
    import build123d  # noqa: F401  (its 2 to 4 s of import are no document's)

    rows: list[dict] = []
    per: dict[str, dict[int, float]] = {}
    with tempfile.TemporaryDirectory(prefix="bench-fcstd-") as tmp:
        work = Path(tmp)
        for model, sizes in SIZES.items():
            one = _pose_file(work, model, 1)
            fcstd.write(model, work / "warm", one)  # the symbols' CSG, BREP and solids made, as after a first run
            per[model] = {1: _write(model, work, one, 1, args.repeat)[2]}
            for n in sizes:
                if n == 1 or (n == BIG[model] and not args.big):
                    continue
                poses_file = _pose_file(work, model, n)
                row = _row(f"{model}, {n} {UNIT[model]}", model, n, [f"n{n}"], work, poses_file, args, n == BIG[model])
                row["per"] = (row["growing"] - per[model][1]) / (n - 1)
                rows.append(row)
                print(f"... {row['label']} done", file=sys.stderr, flush=True)
        for model in args.models:
            fcstd.write(model, work / "warm", counts=[min(plan.layouts(model))] if joints.is_scene(model) else None)
            for count, names in plan.layouts(model).items():
                label = model if count is None else f"{model} count {count} ({', '.join(names)})"
                rows.append(_row(label, model, count, names, work, None, args, count is not None and count >= 600))
                print(f"... {label} done", file=sys.stderr, flush=True)

    def s(v: float | str | None, fmt: str = ".2f") -> str:
        return "-" if v is None else v if isinstance(v, str) else f"{v:{fmt}}"

    print(
        f"{'document':<44}{'write':>8}{'open':>7}{'pose':>7}{'objects':>9}{'MB':>7}{'XML':>7}{'s/inst':>8}"
        f"{'off':>9}{'STEP write':>12}{'open':>8}{'MB':>7}"
    )
    for r in rows:
        print(
            f"{r['label']:<44}{r['write']:>8.2f}{r['open']:>7.2f}{r['pose']:>7.2f}{r['objects']:>9}{r['mb']:>7.2f}"
            f"{r['xml']:>7.1f}{s(r.get('per'), '.4f'):>8}{r['off']:>9.1e}{s(r.get('step_write')):>12}"
            f"{s(r.get('step_open')):>8}{s(r.get('step_mb')):>7}"
        )
    print("(off: over every node of every instance in every pose of the document; s/inst: beyond the first)")


if __name__ == "__main__":
    main()
