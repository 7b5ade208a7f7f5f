"""The GUI screenshots of docs/colours.md (docs/pictures/gui-<model>.png), as they were taken.

``make gui MODEL=<model>`` under an Xvfb of its own: the OpenSCAD 2021.01 GUI
opens ``scad/<model>.scad`` (with a throw-away HOME, so no saved window
layout or preference of yours is used or touched), previews it as it does on
opening a file, and the screen is grabbed (ImageMagick's ``import``) once the
preview has settled::

    .venv/bin/python tools/gui_screenshot.py [MODEL ...] [--out docs/pictures] [--size 1000x700]

Each shot is written small: ``convert ... +dither -colors 64 PNG8:``. There
is no window manager under Xvfb, so the window is moved to 0,0 and sized to
the screen with xdotool, as tests/test_gui.py does. Needs xvfb, xdotool,
imagemagick and openscad (``make setup``).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODELS = sorted(p.stem for p in (ROOT / "scad").glob("*.scad"))


def _start_xvfb(size: tuple[int, int], log: Path) -> tuple[subprocess.Popen, str]:
    read, write = os.pipe()
    proc = subprocess.Popen(
        [
            "Xvfb",
            "-displayfd",
            str(write),
            "-screen",
            "0",
            f"{size[0]}x{size[1]}x24",
            "-dpi",
            "96",
            "-nolisten",
            "tcp",
            "-noreset",
        ],
        pass_fds=(write,),
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=open(log, "wb"),
        start_new_session=True,
    )
    os.close(write)
    number = b""
    while not number.endswith(b"\n"):
        ready, _, _ = select.select([read], [], [], 10)
        chunk = os.read(read, 16) if ready else b""
        if not chunk:
            raise SystemExit(f"Xvfb gave no display number; see {log}")
        number += chunk
    os.close(read)
    return proc, f":{int(number)}"


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGTERM)
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=5)


def shoot(model: str, out: Path, size: tuple[int, int], settle: float, scad: Path | None = None) -> Path:
    """Open ``model`` in the GUI (``make gui``; or the file ``scad``), wait
    ``settle`` seconds, grab the screen to ``out``."""
    with tempfile.TemporaryDirectory(prefix="armature-gui-") as work_dir:
        work = Path(work_dir)
        xvfb, display = _start_xvfb(size, work / "xvfb.log")
        env = {
            "PATH": os.environ.get("PATH", "/usr/bin:/bin"),
            "DISPLAY": display,
            "HOME": str(work),
            "XDG_CONFIG_HOME": str(work / ".config"),
            "XDG_RUNTIME_DIR": str(work),
            "LANG": "C.UTF-8",
            "LC_ALL": "C.UTF-8",
            "MODEL": model,
        }
        command = ["openscad", str(scad)] if scad else ["make", "-s", "gui", f"MODEL={model}"]
        gui = subprocess.Popen(
            command,
            cwd=scad.parent if scad else ROOT,
            env=env,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        try:
            x = {**os.environ, "DISPLAY": display}
            end = time.monotonic() + 30
            window = ""
            while not window:
                if time.monotonic() > end:
                    raise SystemExit(f"{model}: no OpenSCAD window after 30 s")
                time.sleep(0.5)
                window = subprocess.run(
                    ["xdotool", "search", "--onlyvisible", "--name", rf"^{model}\.scad"],
                    env=x,
                    capture_output=True,
                    text=True,
                    check=False,
                ).stdout.split("\n")[0]
            for _ in range(3):  # no window manager: the window takes its size when it is mapped
                subprocess.run(
                    ["xdotool", "windowmove", window, "0", "0", "windowsize", window, str(size[0]), str(size[1])],
                    env=x,
                    check=True,
                )
                time.sleep(1)
            time.sleep(settle)
            raw = work / "shot.png"
            subprocess.run(["import", "-display", display, "-window", "root", str(raw)], check=True)
            out.parent.mkdir(parents=True, exist_ok=True)
            subprocess.run(["convert", str(raw), "+dither", "-colors", "64", f"PNG8:{out}"], check=True)
        finally:
            _stop(gui)
            _stop(xvfb)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("models", nargs="*", default=MODELS, help=f"default: {' '.join(MODELS)}")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "pictures")
    parser.add_argument("--size", default="1000x700", help="screen and window, WxH")
    parser.add_argument("--settle", type=float, default=8.0, help="seconds the preview is given")
    parser.add_argument("--file", type=Path, help="open this .scad file instead (one shot, named by --out)")
    args = parser.parse_args(argv)
    for tool in ("Xvfb", "xdotool", "import", "convert", "openscad", "make"):
        if shutil.which(tool) is None:
            print(f"gui_screenshot: {tool} is missing (make setup installs it)", file=sys.stderr)
            return 2
    size = tuple(int(v) for v in args.size.split("x"))
    if args.file:
        print(shoot(args.file.stem, args.out, size, args.settle, args.file.resolve()))
        return 0
    for model in args.models:
        if model not in MODELS:
            print(f"gui_screenshot: unknown model {model!r} (models: {', '.join(MODELS)})", file=sys.stderr)
            return 2
        print(shoot(model, args.out / f"gui-{model}.png", size, args.settle))
    return 0


if __name__ == "__main__":
    sys.exit(main())
