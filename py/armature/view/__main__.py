"""``python -m armature.view MODEL [--pose P] [--poses FILE] [--port N] [--static DIR] [--no-browser]``."""

from __future__ import annotations

import argparse
import sys

from armature.view import launch


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m armature.view", description="the model posed live in a browser")
    p.add_argument("model")
    p.add_argument("--pose", default=None)
    p.add_argument("--poses", default=None)
    p.add_argument("--port", type=int, default=0)
    p.add_argument("--static", default=None, metavar="DIR")
    p.add_argument("--no-browser", action="store_true")
    a = p.parse_args(argv)
    return launch.run(a.model, a.pose, a.poses, a.port, a.static, not a.no_browser)


if __name__ == "__main__":
    sys.exit(main())
