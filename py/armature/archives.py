"""Zip archives read in bounded memory: every FCStd, 3MF or other zip the kit reads goes through here.

A zip says in its central directory how many members it holds and how large
each inflates; a hostile one lies, or tells the truth about a member of a
gigabyte that inflates from a few kilobytes (a zip bomb). Before anything is
inflated the archive is checked against bounds of the kit's own, each
refused in one line naming the file (:class:`ArchiveRefused`, exit 2):

- the end of its central directory read first, from the file's last bytes:
  at most :data:`ENTRY_LIMIT` members and :data:`DIRECTORY_LIMIT` bytes of
  directory (Python's ``zipfile`` keeps an object per member);
- a member is read only when its declared size is at most
  :data:`MEMBER_LIMIT` (the members a reader keeps whole: at most
  :data:`TOTAL_LIMIT` together);
- a member is inflated as a stream that stops at its declared size: one that
  inflates to more (or to other bytes than its CRC says) is refused as damaged.

:func:`member` gives a member as such a stream (a reader that parses as it
reads, the FCStd's ``Document.xml``, holds a chunk at a time); :func:`read`
and :func:`read_all` give bytes; :func:`check` checks a zip that another
library then opens itself (trimesh's 3MF reader inflates no more than the
declared sizes it was shown).
"""

from __future__ import annotations

import contextlib
import io
import struct
import zipfile
import zlib
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any, BinaryIO

from armature.errors import Refused

MEMBER_LIMIT = 256 * 2**20
"""Bytes one member may inflate to: 256 MiB, seven times the largest the kit
writes (the crowd's 1000-figure stadium: a 36 MB ``Document.xml``)."""
TOTAL_LIMIT = 2**30
"""Bytes the members one reader keeps whole may inflate to together (1 GiB)."""
ENTRY_LIMIT = 10_000
"""Members a zip may hold (an FCStd of the kit's holds a dozen, a 3MF a handful)."""
DIRECTORY_LIMIT = 16 * 2**20
"""Bytes its central directory may take (16 MiB)."""

_END = b"PK\x05\x06"
_END64_LOCATOR = b"PK\x06\x07"
_END64 = b"PK\x06\x06"
_CHUNK = 1 << 16


class ArchiveRefused(Refused, ValueError):
    """A zip the kit will not read: not a zip, past one of this module's bounds, or damaged (exit 2).

    Attributes:
        path: the archive.
    """

    def __init__(self, path: Path | str, reason: str) -> None:
        self.path = Path(path)
        super().__init__(f"{path}: {reason}")


def _mib(n: int) -> str:
    return f"{n / 2**20:g} MiB"


def _directory(path: Path) -> tuple[int, int]:
    """(members, central directory bytes) from the end records, before ``zipfile`` reads the directory."""
    try:
        with open(path, "rb") as f:
            size = f.seek(0, io.SEEK_END)
            tail_size = min(size, 22 + 0xFFFF + 20)  # the end record, its comment, the zip64 locator before it
            f.seek(size - tail_size)
            tail = f.read(tail_size)
            at = tail.rfind(_END)
            if at < 0 or len(tail) - at < 22:
                raise ArchiveRefused(path, "is not a zip archive (it has no end of central directory)")
            entries, directory = struct.unpack("<HI", tail[at + 10 : at + 16])
            if entries == 0xFFFF or directory == 0xFFFFFFFF:  # zip64: the sizes are in the zip64 end record
                locator = tail[at - 20 : at] if at >= 20 else b""
                if not locator.startswith(_END64_LOCATOR):
                    raise ArchiveRefused(path, "is not a zip archive (its zip64 end record is missing)")
                (offset,) = struct.unpack("<Q", locator[8:16])
                f.seek(offset)
                record = f.read(56)
                if len(record) < 56 or not record.startswith(_END64):
                    raise ArchiveRefused(path, "is not a zip archive (its zip64 end record is damaged)")
                entries, directory = struct.unpack("<QQ", record[32:48])
    except OSError as exc:
        raise ArchiveRefused(path, f"cannot be read: {exc.strerror or exc}") from None
    return entries, directory


@contextlib.contextmanager
def _open(path: Path | str) -> Iterator[zipfile.ZipFile]:
    path = Path(path)
    entries, directory = _directory(path)
    if entries > ENTRY_LIMIT:
        raise ArchiveRefused(path, f"holds {entries} members, past the kit's bound of {ENTRY_LIMIT} for a zip")
    if directory > DIRECTORY_LIMIT:
        raise ArchiveRefused(
            path, f"has a central directory of {directory} bytes, past the kit's bound of {_mib(DIRECTORY_LIMIT)}"
        )
    try:
        z = zipfile.ZipFile(path)
    except (zipfile.BadZipFile, zlib.error, EOFError, NotImplementedError, RuntimeError) as exc:
        raise ArchiveRefused(path, f"is not a zip archive the kit can read: {exc}") from None
    except OSError as exc:
        raise ArchiveRefused(path, f"cannot be read: {exc.strerror or exc}") from None
    with z:
        yield z


def _checked(path: Path, info: zipfile.ZipInfo, limit: int) -> None:
    if info.file_size > limit:
        raise ArchiveRefused(
            path,
            f"{info.filename} would inflate to {info.file_size} bytes, past the kit's bound of {_mib(limit)} "
            "for one member of a zip",
        )


class _Bounded(io.RawIOBase):
    """A member's inflating stream that yields at most its declared size and refuses a damaged one."""

    def __init__(self, raw: IO[bytes], path: Path, info: zipfile.ZipInfo) -> None:
        super().__init__()
        self._raw, self._path, self._info, self._left = raw, path, info, info.file_size

    def readable(self) -> bool:
        return True

    def readinto(self, buffer: Any) -> int:  # a writable buffer, as io's
        want = min(len(buffer), _CHUNK)
        try:
            data = self._raw.read(want)
            if not data and self._left > 0:
                raise EOFError(f"{self._left} bytes short of its declared size")
            if len(data) > self._left:
                raise EOFError(f"it inflates past its declared {self._info.file_size} bytes")
        except (zipfile.BadZipFile, zlib.error, EOFError, NotImplementedError, RuntimeError) as exc:
            raise ArchiveRefused(self._path, f"{self._info.filename} is damaged: {exc}") from None
        self._left -= len(data)
        buffer[: len(data)] = data
        return len(data)


@contextlib.contextmanager
def _stream(z: zipfile.ZipFile, path: Path, info: zipfile.ZipInfo) -> Iterator[BinaryIO]:
    try:
        raw = z.open(info)
    except (zipfile.BadZipFile, zlib.error, NotImplementedError, RuntimeError) as exc:
        raise ArchiveRefused(path, f"{info.filename} cannot be read: {exc}") from None
    with raw, io.BufferedReader(_Bounded(raw, path, info), _CHUNK) as stream:
        yield stream


@contextlib.contextmanager
def member(path: Path | str, name: str, limit: int = MEMBER_LIMIT) -> Iterator[BinaryIO]:
    """A member of a zip as a stream, inflated as it is read.

    Args:
        path: the zip.
        name: the member (``Document.xml``).
        limit: the most bytes it may declare.

    Yields:
        A binary stream of the member's bytes, never more than its declared size.

    Raises:
        ArchiveRefused: not a zip, no such member, past a bound, or damaged (also while reading).
    """
    path = Path(path)
    with _open(path) as z:
        try:
            info = z.getinfo(name)
        except KeyError:
            raise ArchiveRefused(path, f"has no member {name}") from None
        _checked(path, info, limit)
        with _stream(z, path, info) as stream:
            yield stream


def read(path: Path | str, name: str, limit: int = MEMBER_LIMIT) -> bytes:
    """A member of a zip, whole (:func:`member`'s bounds)."""
    with member(path, name, limit) as stream:
        return stream.read()


def _within(path: Path, infos: list[zipfile.ZipInfo], limit: int, total: int) -> None:
    for info in infos:
        _checked(path, info, limit)
    declared = sum(info.file_size for info in infos)
    if declared > total:
        raise ArchiveRefused(
            path, f"its members would inflate to {declared} bytes together, past the kit's bound of {_mib(total)}"
        )


def check(path: Path | str, limit: int = MEMBER_LIMIT, total: int = TOTAL_LIMIT) -> list[zipfile.ZipInfo]:
    """Check a zip against the bounds without inflating it, for a reader that opens it itself.

    Returns:
        Its members, in the directory's order.

    Raises:
        ArchiveRefused: not a zip, or a member past ``limit``, or all together past ``total``.
    """
    path = Path(path)
    with _open(path) as z:
        infos = z.infolist()
    _within(path, infos, limit, total)
    return infos


def read_all(path: Path | str, limit: int = MEMBER_LIMIT, total: int = TOTAL_LIMIT) -> dict[str, bytes]:
    """Every member of a zip, whole, in the directory's order (:func:`check`'s bounds, then :func:`member`'s).

    Raises:
        ArchiveRefused: as :func:`check`, or a member damaged.
    """
    path = Path(path)
    out: dict[str, bytes] = {}
    with _open(path) as z:
        infos = z.infolist()
        _within(path, infos, limit, total)
        for info in infos:
            with _stream(z, path, info) as stream:
                out[info.filename] = stream.read()
    return out
