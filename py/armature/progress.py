"""Progress on a terminal: one line rewritten in place, nothing when output is not a terminal.

``armature export`` of a scene (instances, figures) and ``armature animate``
(frames) report here; a pipe, a log or CI sees nothing of it.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import TextIO

AFTER = 1.0
"""Seconds a job runs before its progress shows (a quick one stays silent)."""


def reporter(label: str, stream: TextIO | None = None, after: float = AFTER) -> Callable[[int, int], None] | None:
    """A ``(done, total)`` callback that rewrites ``label: done/total`` on
    ``stream`` (default stderr), or ``None`` when ``stream`` is not a terminal.

    The line shows once the job has run ``after`` seconds, and ends with a
    newline when ``done == total``.
    """
    out = stream if stream is not None else sys.stderr
    if not out.isatty():
        return None
    start = time.monotonic()
    shown = [False]

    def report(done: int, total: int) -> None:
        if not shown[0] and time.monotonic() - start < after:
            return
        shown[0] = True
        out.write(f"\r{label}: {done}/{total}")
        if done >= total:
            out.write("\n")
        out.flush()

    return report
