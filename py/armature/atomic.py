"""Writing a file all at once: to a temporary beside it, then a rename.

A reader never sees half a file, and a failed or killed writer leaves the
earlier file in place and no temporary behind (for a killed process, the
temporary is a dot-file that the next run of the same target removes).

:func:`cancel` (the command line's SIGTERM/SIGINT handler calls it) makes
every later rename refuse with :class:`Cancelled`: an interrupted export
finishes no file, whatever it was computing when the signal came.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import tempfile
import threading
from collections.abc import Iterator
from pathlib import Path

from armature.errors import Refused

_cancelled = threading.Event()


class Cancelled(RuntimeError):
    """The process was told to stop; nothing more is put in place."""


def cancel() -> None:
    """Refuse every rename from now on (for signal handlers)."""
    _cancelled.set()


def is_cancelled() -> bool:
    """True once :func:`cancel` was called."""
    return _cancelled.is_set()


def check() -> None:
    """A long job's step between two pieces of work: stop there once told to.

    Raises:
        Cancelled: :func:`cancel` was called.
    """
    if _cancelled.is_set():
        raise Cancelled("stopped")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def target(path: Path | str) -> Iterator[Path]:
    """A temporary path beside ``path``, renamed onto it when the block succeeds.

    The temporary starts with ``.<stem>.`` and keeps ``path``'s suffix
    (writers pick the format from it). On any exception it is removed and
    ``path`` is left as it was. The file gets the usual permissions
    (0666 less the umask), not mkstemp's 0600.

    Raises:
        OSError: the block wrote nothing.
        Cancelled: :func:`cancel` was called; ``path`` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    for stale in path.parent.glob(f".{path.stem}.*.tmp{path.suffix}"):
        stale.unlink(missing_ok=True)
    fd, name = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}", dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        if not tmp.exists() or tmp.stat().st_size == 0:
            raise OSError(f"nothing was written for {path}")
        os.chmod(tmp, 0o666 & ~_umask())
        if _cancelled.is_set():
            raise Cancelled(f"stopped before {path} was replaced")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


_BATCH = re.compile(r"\.armature-(\d+)-[A-Za-z0-9_]+")  # mkdtemp(prefix=".armature-<pid>-")


def stale_batches(folder: Path | str) -> list[Path]:
    """The work folders of :func:`batch` in ``folder`` whose process is gone.

    Only ``.armature-<pid>-<letters, digits, _>`` folders (not links) directly in
    ``folder``; the work folder of a running process is not listed.
    """
    stale: list[Path] = []
    for work in Path(folder).glob(".armature-*-*"):
        match = _BATCH.fullmatch(work.name)
        if match and work.is_dir() and not work.is_symlink() and not _alive(int(match.group(1))):
            stale.append(work)
    return sorted(stale)


def _remove_stale_batches(folder: Path) -> None:
    for work in stale_batches(folder):
        shutil.rmtree(work, ignore_errors=True)


@contextlib.contextmanager
def batch(folder: Path | str) -> Iterator[Path]:
    """All or nothing for several files: a work folder inside ``folder``.

    Write the files into the yielded folder (under their final names); when
    the block succeeds they are all moved into ``folder``; when it fails, or
    the process was told to stop, none is, and the work folder is removed.
    A work folder left by a killed process (its pid is gone) is removed by
    the next batch in the same folder.

    Raises:
        Cancelled: :func:`cancel` was called.
        OSError: ``folder`` cannot be written; the message says what to do.
    """
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        _remove_stale_batches(folder)
        work = Path(tempfile.mkdtemp(prefix=f".armature-{os.getpid()}-", dir=folder))
    except OSError as exc:
        raise Refused(
            f"cannot write to {folder}: {exc.strerror or exc}; choose another folder "
            "(--out DIR, or OUT=DIR for make) or make it writable"
        ) from None
    try:
        yield work
        if _cancelled.is_set():
            raise Cancelled(f"stopped before anything in {folder} was replaced")
        for made in sorted(work.iterdir()):
            os.replace(made, folder / made.name)
    finally:
        shutil.rmtree(work, ignore_errors=True)
