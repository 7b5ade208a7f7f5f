"""Writing a file all at once: to a temporary beside it, then a rename.

A reader never sees half a file, and a failed or killed writer leaves the
earlier file in place and no temporary behind (for a killed process, the
temporary is a dot-file that the next run of the same target removes).

:func:`cancel` (the command line's SIGTERM/SIGINT handler calls it) makes
every later rename refuse with :class:`Cancelled`: an interrupted export
finishes no file, whatever it was computing when the signal came.

A write the system refuses (a full disk, a quota, a read-only or forbidden
folder: :data:`armature.errors.WRITE_ERRNOS`) is one
:class:`armature.errors.WriteFailed` naming the file where the user will look
for it (``cannot write exports/a.stl: no space left on the device``), never
the temporary, and leaves nothing of the write behind. :func:`full` tells
whether a file system has room left, for the writers that are other
programs (OpenSCAD, FreeCAD), whose failures to write say less.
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

from armature import errors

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


def _refused(exc: OSError, *written: Path) -> bool:
    """A write error of :data:`armature.errors.WRITE_ERRNOS` on one of ``written`` (or below one), or on an open
    file (no name: a write, a flush, a close); not another file's read that happened in the block."""
    if not errors.refused_write(exc):
        return False
    if exc.filename is None:
        return True
    names = [Path(os.fsdecode(n)) for n in (exc.filename, exc.filename2) if n is not None]
    return any(name == w or w in name.parents for name in names for w in written)


@contextlib.contextmanager
def target(path: Path | str) -> Iterator[Path]:
    """A temporary path beside ``path``, renamed onto it when the block succeeds.

    The temporary starts with ``.<stem>.`` and keeps ``path``'s suffix
    (writers pick the format from it). On any exception it is removed and
    ``path`` is left as it was. The file gets the usual permissions
    (0666 less the umask), not mkstemp's 0600.

    Raises:
        WriteFailed: the system refused the write (of the temporary, in the
            block, or the folder): ``cannot write PATH: no space left on the
            device``; ``path`` is left as it was and the temporary removed.
        OSError: the block wrote nothing.
        Cancelled: :func:`cancel` was called; ``path`` is left as it was.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        for stale in path.parent.glob(f".{path.stem}.*.tmp{path.suffix}"):
            stale.unlink(missing_ok=True)
        fd, name = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}", dir=path.parent)
    except OSError as exc:
        if errors.refused_write(exc):
            raise errors.write_failed(path, exc) from None
        raise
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
    except OSError as exc:
        if _refused(exc, tmp, path):
            raise errors.write_failed(path, exc) from None
        raise
    finally:
        tmp.unlink(missing_ok=True)


def write(path: Path | str, data: bytes) -> Path:
    """``data`` into ``path`` all at once (:func:`target`); returns ``path``.

    Raises:
        WriteFailed: the system refused the write; ``path`` is left as it was.
    """
    with target(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


@contextlib.contextmanager
def _placed(work: Path, final: Path) -> Iterator[None]:
    """Name the refused writes of the block below ``work`` by their place below ``final``.

    A writer in a work folder (:func:`batch`) names its file in the work folder;
    the user looks for it where it goes: ``cannot write exports/a.stl``, not
    ``exports/.armature-12-x/a.stl``. A refused write on an open file (no
    name) is named ``final``.

    Raises:
        WriteFailed: a write below ``work`` that the system refused.
    """
    try:
        yield
    except errors.WriteFailed as exc:
        where = _place(exc.path, work, final)
        if where is None:
            raise
        raise errors.write_failed(where, exc.error, exc.hint) from None
    except OSError as exc:
        if not _refused(exc, work):
            raise
        names = [os.fsdecode(n) for n in (exc.filename, exc.filename2) if n is not None]
        where = next((p for p in (_place(n, work, final) for n in names) if p is not None), final)
        raise errors.write_failed(where, exc) from None


def _place(path: object, work: Path, final: Path) -> Path | None:
    try:
        return final / Path(str(path)).relative_to(work)
    except ValueError:
        return None


def full(path: Path | str) -> bool:
    """Whether the file system of ``path`` (a file or a folder; the nearest
    existing folder above it) has no block left to write.

    A writer that is another program may fail to say why it stopped
    (OpenSCAD 2021.01 leaves a short PNG and exits 0): a file system that is
    full after it ran is the cause. Root may write the blocks reserved for it,
    so they count as room for root.
    """
    place = Path(path)
    while not place.exists() and place != place.parent:
        place = place.parent
    try:
        st = os.statvfs(place)
    except OSError:
        return False
    free = st.f_bfree if os.geteuid() == 0 else st.f_bavail
    return free == 0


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
    A folder made in it replaces the earlier folder of its name whole (a
    URDF's ``<model>/`` and its meshes). A work folder left by a killed
    process (its pid is gone) is removed by the next batch in the same folder.

    Raises:
        Cancelled: :func:`cancel` was called.
        WriteFailed: the system refused a write (``folder`` itself, or a file
            written in the work folder, named by its place in ``folder``).
        OSError: ``folder`` cannot be made (a file in its way); the message
            says what to do.
    """
    folder = Path(folder)
    hint = "; choose another folder (--out DIR, or OUT=DIR for make) or make it writable"
    try:
        folder.mkdir(parents=True, exist_ok=True)
        _remove_stale_batches(folder)
        work = Path(tempfile.mkdtemp(prefix=f".armature-{os.getpid()}-", dir=folder))
    except OSError as exc:
        if errors.refused_write(exc):
            raise errors.write_failed(folder, exc, hint) from None
        raise errors.Refused(f"cannot write to {folder}: {exc.strerror or exc}{hint}") from None
    try:
        with _placed(work, folder):
            yield work
            if _cancelled.is_set():
                raise Cancelled(f"stopped before anything in {folder} was replaced")
            for made in sorted(work.iterdir()):
                _put(made, folder / made.name, work)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def _put(made: Path, place: Path, work: Path) -> None:
    """Move ``made`` onto ``place``; an earlier folder there goes into ``work`` first (removed with it)."""
    if made.is_dir() and place.is_dir() and not place.is_symlink():
        aside = Path(tempfile.mkdtemp(prefix=".replaced-", dir=work))
        os.replace(place, aside / place.name)
    os.replace(made, place)
