"""The browser page's speed: how long a slider move takes (the pose applied and one frame drawn), per model.

For each model, the kit's server and a page in Debian's chromium (headless, SwiftShader's software WebGL, as
the tests run it); in the page, ``MOVES`` poses between the model's first two presets are each applied
(``setPose`` of the page's ``window.armature``: every M_local computed, three.js's matrixWorld composed, the tree's tables updated)
and drawn (``renderer.render``), timed by ``performance.now()`` inside the page, so no Playwright round trip
is counted. A slider at 60 frames a second has 16.7 ms a move. Prints a table::

    .venv/bin/python bench/view.py [MODEL ...] [--moves 120]

SwiftShader draws on the CPU: on a machine with a GPU the drawing is far cheaper; the "pose" column (the
page's own kinematics, no drawing) is what the page itself costs.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from armature import models, paths  # noqa: E402
from armature.hierarchy import poses  # noqa: E402
from armature.view import server  # noqa: E402

from browser import open_page  # noqa: E402
from conftest import CHROMIUM_ARGS  # noqa: E402

TIMED = """([a, b, moves]) => {
  const v = armature.viewer;
  const between = (u) => Object.fromEntries(Object.keys(a).map((k) => [k, a[k] + (b[k] - a[k]) * u]));
  let pose = 0, draw = 0;
  for (let i = 0; i < moves; i++) {
    const t0 = performance.now();
    armature.setPose(between((i % 20) / 19));
    const t1 = performance.now();
    v.render();
    v.renderer.getContext().finish();
    draw += performance.now() - t1;
    pose += t1 - t0;
  }
  return { pose: pose / moves, draw: draw / moves, nodes: armature.nodes().length };
}"""


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("models", nargs="*", default=list(models.names()))
    p.add_argument("--moves", type=int, default=120)
    a = p.parse_args()
    args = [*CHROMIUM_ARGS, *(["--no-sandbox"] if os.geteuid() == 0 else [])]
    rows = []
    with sync_playwright() as pw, tempfile.TemporaryDirectory() as work:
        browser = pw.chromium.launch(
            executable_path=os.environ.get("ARMATURE_CHROMIUM", "/usr/bin/chromium"), args=args
        )
        for model in a.models:
            copy = Path(work) / f"{model}.json"
            copy.write_bytes(paths.pose_file(model).read_bytes())
            table = poses.resolve_all(model)
            first, second = list(table.values())[:2]
            start = time.perf_counter()
            srv = server.start(server.View(model, first, copy))
            made = time.perf_counter() - start
            start = time.perf_counter()
            page = open_page(browser, srv.url)
            loaded = time.perf_counter() - start
            layout = {k for k, v in first.items() if v != second.get(k) and k in ("count", "floors", "rooms_per_floor")}
            b = {k: (first[k] if k in layout else v) for k, v in second.items()}
            got = page.evaluate(TIMED, [first, b, a.moves])
            rows.append((model, got["nodes"], made, loaded, got["pose"], got["draw"]))
            page.close()
            srv.shutdown()
            srv.server_close()
        browser.close()
    print(f"{'model':<14}{'nodes':>7}{'server s':>10}{'page s':>8}{'pose ms':>9}{'draw ms':>9}{'moves/s':>9}")
    for model, nodes, made, loaded, pose, draw in rows:
        print(f"{model:<14}{nodes:>7}{made:>10.2f}{loaded:>8.2f}{pose:>9.2f}{draw:>9.2f}{1000 / (pose + draw):>9.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
