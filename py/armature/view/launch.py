"""``armature view``: the page served (print its URL, open it where a browser exists) or written as a static folder."""

from __future__ import annotations

import os
import sys
import threading
import webbrowser
from pathlib import Path

from armature import atomic, paths
from armature.hierarchy import poses
from armature.view import server, static


def _pose(model: str, pose_name: str | None, poses_file: Path) -> dict[str, float]:
    return poses.resolve(model, pose_name, poses_file) if pose_name else static.defaults(model)


def can_open_browser() -> bool:
    """Whether a browser can show a page here: a display (X11, Wayland) or a desktop system with one."""
    if sys.platform in ("darwin", "win32"):
        return True
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return False
    try:
        webbrowser.get()
    except webbrowser.Error:
        return False
    return True


def run(
    model: str,
    pose_name: str | None = None,
    poses_file: Path | str | None = None,
    port: int = 0,
    static_dir: Path | str | None = None,
    open_browser: bool = True,
    stop: threading.Event | None = None,
) -> int:
    """Serve ``model``'s page until interrupted (or ``stop`` is set), or write it to ``static_dir``.

    Args:
        model: the model.
        pose_name: the set the page opens in; default the design default values.
        poses_file: the pose file; default ``poses/<model>.json`` (the one file a save writes).
        port: the port; 0 picks a free one.
        static_dir: write the static folder there instead of serving.
        open_browser: open the page where a browser exists.
        stop: an event that ends the serving (for tests); default none: until Ctrl-C or SIGTERM (the
            command line's handler cancels :mod:`armature.atomic`).

    Returns:
        The exit status, 0.

    Raises:
        PoseError: the pose or the pose file is refused.
        Refused: three.js is missing, or the model cannot be described.
        Failed: the port or the folder cannot be had.
    """
    path = Path(poses_file) if poses_file is not None else paths.pose_file(model)
    pose = _pose(model, pose_name, path)
    if static_dir is not None:
        print(static.write(static_dir, model, pose, path) / "index.html")
        return 0
    srv = server.start(server.View(model, pose, path), port)
    print(f"armature view {model}: {srv.url} (saves write {path}; Ctrl-C stops)", flush=True)
    if open_browser and can_open_browser():
        webbrowser.open(srv.url)
    stop = stop or threading.Event()
    try:  # until stopped: the command line's SIGTERM and SIGINT handler cancels (armature.atomic)
        while not stop.wait(0.2) and not atomic.is_cancelled():
            pass
    except KeyboardInterrupt:  # Ctrl-C where no handler took SIGINT
        pass
    finally:
        srv.shutdown()
        srv.server_close()
    return 0
