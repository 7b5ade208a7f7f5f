"""The browser page's screenshots of docs/view.md and the README (docs/pictures/view-<model>.png), as they were taken.

Each shot is the page of ``armature view`` served by the kit's own server, in
Debian's chromium driven headless by Playwright (as tests/test_view_page.py
drives it), then written small with ImageMagick (``convert ... +dither
-colors 96 PNG8:``)::

    .venv/bin/python tools/view_screenshot.py [--out docs/pictures]

- ``view-humanoid.png``: the humanoid in its ``wave`` preset, the tree open on
  ``right_lower_arm`` (its M_local and M_world shown);
- ``view-robot_arm.png``: the robot arm in the middle of ``pick_and_place``
  on the timeline (framed again with "frame"), ``gripper`` selected;
- ``view-robot_arm-reach.png``: a shift-drag on the robot arm's gripper in
  progress (a real mouse, the button still down): the chain solved by the
  server, the target's marker and the residual.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from armature.hierarchy import animation, poses  # noqa: E402
from armature.view import server, static  # noqa: E402

from browser import drag, open_page, part_point, set_by_sliders  # noqa: E402
from conftest import CHROMIUM_ARGS  # noqa: E402

SIZE = {"width": 1280, "height": 720}


def shoot(browser, model: str, out: Path, setup, name: str = "") -> Path:
    with tempfile.TemporaryDirectory() as work:
        copy = Path(work) / f"{model}.json"
        copy.write_bytes((ROOT / "poses" / f"{model}.json").read_bytes())  # the page never writes the real one
        srv = server.start(server.View(model, static.defaults(model), copy))
        try:
            page = open_page(browser, srv.url, SIZE)
            setup(page)
            page.wait_for_timeout(400)
            raw = Path(work) / "shot.png"
            page.screenshot(path=str(raw))
            target = out / f"view-{model}{name}.png"
            subprocess.run(["convert", str(raw), "+dither", "-colors", "96", f"PNG8:{target}"], check=True)
        finally:
            srv.shutdown()
            srv.server_close()
    return target


def humanoid(page) -> None:
    page.select_option("#preset", "wave")
    assert page.evaluate("armature.pose()") == poses.resolve("humanoid", "wave")
    page.click('#tree .node[data-node="right_lower_arm"]')


def robot_arm(page) -> None:
    anim = animation.resolve("robot_arm", "pick_and_place")
    page.evaluate("(t) => armature.seek('pick_and_place', t)", anim.duration / 2)
    page.click("#frame")
    page.click('#tree .node[data-node="gripper"]')


def robot_arm_reach(page) -> None:
    set_by_sliders(page, {"theta": 20, "phi": 10, "psi": 60})
    drag(page, part_point(page, "gripper"), (-70, -40), shift=True, moves=6, release=False)
    page.wait_for_function("!armature.reaching().busy && armature.reaching().last.answer.reached")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=ROOT / "docs" / "pictures")
    a = p.parse_args()
    args = [*CHROMIUM_ARGS, *(["--no-sandbox"] if os.geteuid() == 0 else [])]
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path="/usr/bin/chromium", args=args)
        for model, setup, name in (
            ("humanoid", humanoid, ""),
            ("robot_arm", robot_arm, ""),
            ("robot_arm", robot_arm_reach, "-reach"),
        ):
            print(shoot(browser, model, a.out, setup, name))
        browser.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
