"""The motion as a video: MuJoCo's offscreen render of every frame of a run, encoded where the machine can.

:class:`Recorder` keeps the simulated state (``qpos``) of each frame while MuJoCo runs; :meth:`Recorder.write`
then frames the whole motion with one still camera (every body's origin and bounding box corners over every
frame, seen from the front left, as :meth:`armature.robots.simulate.Simulation.render`), renders each state
offscreen in the MJCF's own colours (the kit's colour table) and encodes the frames at the run's frame rate:

- ``mp4``: H.264 (``libx264``, or MPEG-4 part 2 where ffmpeg lacks it), by an ``ffmpeg`` on ``PATH``;
- ``webp``: an animated WebP, by Pillow (lossy, quality :data:`WEBP_QUALITY`): where there is no ffmpeg;
- ``gif``: an animated GIF, by Pillow (256 colours; GIF counts time in hundredths of a second, so a frame
  lasts ``round(100 / fps)`` of them: 24 fps plays at 25).

:func:`best_format` is the first of these the machine can write. MuJoCo renders offscreen through OpenGL:
``MUJOCO_GL=egl`` (Mesa's EGL, software where there is no GPU; the command sets it when there is no
display) or ``osmesa``.
"""

from __future__ import annotations

import io
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from armature import atomic
from armature.errors import Failed, InvalidValue, MissingTool

FORMATS = ("mp4", "webp", "gif")
"""The video formats, in the order :func:`best_format` prefers them."""
WEBP_QUALITY = 80
"""Pillow's WebP quality (0-100) for an animated WebP."""
AZIMUTH, ELEVATION = 215.0, -20.0
"""Degrees: MuJoCo's camera seen from the front left, a little from above (the kit's three-quarter view)."""
MARGIN = 1.25
"""The camera's distance per metre of the bounding box diagonal of what it frames (a pose)."""
MOTION_MARGIN = 0.95
"""The same for a motion's bounding box over every frame, which the model fills less of at any one time."""


def best_format() -> str:
    """``mp4`` where an ``ffmpeg`` is on ``PATH``, else ``webp`` where Pillow writes WebP, else ``gif``."""
    if shutil.which("ffmpeg"):
        return "mp4"
    from PIL import features

    return "webp" if features.check("webp") else "gif"


def describe(fmt: str) -> str:
    """What a video of ``fmt`` is, in a few words (the command says which it wrote)."""
    return {
        "mp4": "H.264 by ffmpeg",
        "webp": "an animated WebP by Pillow (an mp4 needs ffmpeg on PATH)",
        "gif": "an animated GIF by Pillow",
    }[fmt]


def camera(points: np.ndarray, margin: float = MARGIN) -> Any:
    """A ``mujoco.MjvCamera`` that frames ``points`` ((n, 3) float, metres, world) from the front left, at
    ``margin`` times their bounding box's diagonal."""
    import mujoco

    cam = mujoco.MjvCamera()
    lo, hi = points.min(axis=0), points.max(axis=0)
    cam.lookat[:] = (lo + hi) / 2
    cam.distance = margin * max(float(np.linalg.norm(hi - lo)), 0.05)
    cam.azimuth, cam.elevation = AZIMUTH, ELEVATION
    return cam


def world_points(data: Any, points: dict[str, np.ndarray]) -> np.ndarray:
    """(n, 3) float: every body's ``points`` (body frame, metres) where ``data`` puts the body now."""
    return np.concatenate(
        [pts @ data.body(name).xmat.reshape(3, 3).T + data.body(name).xpos for name, pts in points.items()]
    )


class Recorder:
    """The states of a run's frames, and the video of them (:mod:`armature.robots.video`).

    Args:
        mj: the ``mujoco.MjModel``.
        data: its ``mujoco.MjData`` (the run's; :meth:`write` renders on a copy).
        points: body -> (n, 3) float, its origin and bounding box corners, metres, body frame.
    """

    def __init__(self, mj: Any, data: Any, points: dict[str, np.ndarray]) -> None:
        self.mj, self.data, self.points = mj, data, points
        self.states: list[np.ndarray] = []
        self._lo = np.full(3, np.inf)
        self._hi = np.full(3, -np.inf)

    def record(self) -> None:
        """Keep the current state as the next frame."""
        self.states.append(self.data.qpos.copy())
        pts = world_points(self.data, self.points)
        self._lo, self._hi = np.minimum(self._lo, pts.min(axis=0)), np.maximum(self._hi, pts.max(axis=0))

    def frames(self, width: int, height: int) -> list[np.ndarray]:
        """Every recorded state rendered offscreen, the camera framing the whole motion.

        Returns:
            (height, width, 3) uint8 RGB pictures, one per frame.

        Raises:
            MissingTool: no OpenGL for offscreen rendering (set ``MUJOCO_GL=egl`` or ``osmesa``).
        """
        import mujoco

        try:
            renderer = mujoco.Renderer(self.mj, height, width)
        except Exception as exc:
            raise MissingTool(
                f"MuJoCo cannot render offscreen ({exc}); set MUJOCO_GL=egl or MUJOCO_GL=osmesa "
                "(Debian: libegl1, libosmesa6)"
            ) from None
        try:
            cam = camera(np.array([self._lo, self._hi]), MOTION_MARGIN)
            scratch = mujoco.MjData(self.mj)
            out = []
            for qpos in self.states:
                scratch.qpos[:] = qpos
                mujoco.mj_forward(self.mj, scratch)
                renderer.update_scene(scratch, camera=cam)
                out.append(renderer.render().copy())
            return out
        finally:
            renderer.close()

    def write(self, path: Path, fps: float, width: int = 640, height: int = 480, fmt: str | None = None) -> Path:
        """Render the frames and encode them into ``path`` (atomic) at ``fps``.

        Args:
            path: the file; its suffix is replaced by the format's.
            fps: frames per second (the run's).
            width: pixels (even, for H.264).
            height: pixels (even).
            fmt: ``mp4``, ``webp`` or ``gif``; default :func:`best_format`.

        Returns:
            The file written.

        Raises:
            InvalidValue: an unknown format, or no frames.
            MissingTool: no offscreen OpenGL, or ``mp4`` without an ffmpeg.
            Failed: ffmpeg failed.
        """
        fmt = fmt or best_format()
        if fmt not in FORMATS:
            raise InvalidValue(f"video format {fmt!r}: the formats are {', '.join(FORMATS)}")
        if not self.states:
            raise InvalidValue("no frames were recorded")
        return encode(self.frames(width, height), path.with_suffix(f".{fmt}"), fps, fmt)


def encode(frames: list[np.ndarray], path: Path, fps: float, fmt: str) -> Path:
    """Encode RGB pictures ((h, w, 3) uint8, one size) into ``path`` (atomic) as ``fmt`` at ``fps``.

    Raises:
        MissingTool: ``mp4`` without an ffmpeg on ``PATH``.
        Failed: ffmpeg failing (its last line).
    """
    if fmt == "mp4":
        data = _mp4(frames, fps)
    else:
        from PIL import Image

        pictures = [Image.fromarray(f) for f in frames]
        buffer = io.BytesIO()
        if fmt == "webp":
            options: dict[str, Any] = {"duration": round(1000 / fps), "quality": WEBP_QUALITY, "method": 4}
        else:
            pictures = [p.quantize(colors=256, method=Image.Quantize.MEDIANCUT) for p in pictures]
            options = {"duration": 10 * max(2, round(100 / fps)), "optimize": True}
        pictures[0].save(buffer, format=fmt.upper(), save_all=True, append_images=pictures[1:], loop=0, **options)
        data = buffer.getvalue()
    with atomic.target(path) as tmp:
        tmp.write_bytes(data)
    return path


def _mp4(frames: list[np.ndarray], fps: float) -> bytes:
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg is None:
        raise MissingTool("an mp4 needs ffmpeg on PATH (Debian: apt-get install ffmpeg); --video webp or gif")
    height, width = frames[0].shape[:2]
    encoders = subprocess.run([ffmpeg, "-hide_banner", "-encoders"], capture_output=True, text=True).stdout
    codec = ["-c:v", "libx264", "-preset", "medium", "-crf", "23"] if " libx264 " in encoders else ["-c:v", "mpeg4"]
    with tempfile.TemporaryDirectory(prefix="armature-video-") as work:
        out = Path(work) / "video.mp4"
        raw = ["-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{width}x{height}", "-r", f"{fps:g}", "-i", "-"]
        mp4 = [*codec, "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", str(out)]
        proc = subprocess.run(
            [ffmpeg, "-hide_banner", "-loglevel", "error", "-y", *raw, *mp4],
            input=b"".join(np.ascontiguousarray(f).tobytes() for f in frames),
            capture_output=True,
        )
        if proc.returncode != 0:
            last = (proc.stderr.decode(errors="replace").strip().splitlines() or ["no message"])[-1]
            raise Failed(f"ffmpeg could not encode the video: {last}")
        return out.read_bytes()
