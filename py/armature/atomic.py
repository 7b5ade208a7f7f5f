"""Writing a file all at once: to a temporary beside it, then a rename.

A reader never sees half a file, and a failed or killed writer leaves the
earlier file in place and no temporary behind (for a killed process, the
temporary is a dot-file that the next run of the same target removes).
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path
from typing import Iterator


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
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
