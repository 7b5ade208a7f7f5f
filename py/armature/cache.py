"""The kit's cache on disk: every entry sealed with its digest, checked on read; a damaged one is a miss.

What the kit makes once and keeps for every later run (OpenSCAD's and build123d's
mesh of each symbol, the comparison's kept results, what each OpenSCAD engine
can do, the CSG and BREP of FreeCAD's documents) goes through :func:`entry`:

- an entry is one file, ``<cache>/<kind>/<key>.<format>.entry``: a header
  line (``armature-cache 1 sha256 <hex>``, :func:`seal`) holding the SHA-256
  of the payload after it, written to a temporary and renamed
  (:func:`armature.atomic.target`), under the entry's lock (``.lock`` beside
  it: two processes that miss one entry at once make it once);
- on read, the digest is checked and the payload decoded; an entry that is
  cut short, garbled, unreadable or not of its format is removed, made
  again and said once on stderr: ``armature: the cache entry for symbol
  'head' of humanoid (OpenSCAD's mesh) was damaged; made again``;
- a cache folder that cannot be written (read-only, a file in its place,
  a full disk) is said once, ``armature: the cache folder F cannot be
  written (...); working without a cache``, and the process goes on making
  what it needs, keeping nothing;
- a temporary left by a killed writer (its entry's lock is free) is removed
  the first time the process uses the folder.

The folder is ``$ARMATURE_CACHE``, else ``cache/`` in the virtualenv the kit
runs from, else ``$XDG_CACHE_HOME/armature`` (:func:`folder`). docs/faults.md
says what the kit promises under each fault.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import os
import pickle
import shutil
import sys
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Generic, TypeVar

from armature import atomic, errors

T = TypeVar("T")

MAGIC = b"armature-cache 1 sha256 "
"""The start of every entry; the payload's SHA-256 (64 hex digits) and a newline follow it."""
_HEADER = len(MAGIC) + 64 + 1
SUFFIX = ".entry"
"""The suffix of an entry's file (a kind's folder holds entries, their locks and nothing else of the kit's)."""


def folder() -> Path:
    """The kit's cache folder: ``$ARMATURE_CACHE``, else ``cache/`` in the
    virtualenv the kit runs from, else ``$XDG_CACHE_HOME/armature``."""
    if os.environ.get("ARMATURE_CACHE"):
        return Path(os.environ["ARMATURE_CACHE"])
    if sys.prefix != sys.base_prefix:
        return Path(sys.prefix) / "cache"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "armature"


@dataclass(frozen=True)
class Codec(Generic[T]):
    """How an entry's value becomes bytes and back.

    Attributes:
        suffix: the payload's format, in the entry's name (``npz``, ``json``).
        encode: the value's bytes.
        decode: the value of the bytes; raises (anything) on bytes that are not
            of the format: the entry is then damaged.
    """

    suffix: str
    encode: Callable[[T], bytes]
    decode: Callable[[bytes], T]


def _json_decode(data: bytes) -> Any:
    return json.loads(data.decode("utf-8"))


BYTES: Codec[bytes] = Codec("bin", bytes, bytes)
"""The payload as it is (a CSG text, a BREP)."""
JSON: Codec[Any] = Codec("json", lambda v: json.dumps(v, sort_keys=True).encode("utf-8"), _json_decode)
"""A JSON document."""
PICKLE: Codec[Any] = Codec("pkl", lambda v: pickle.dumps(v, protocol=pickle.HIGHEST_PROTOCOL), pickle.loads)
"""A pickled Python value (the kit's own results; the digest is checked before unpickling)."""


def seal(payload: bytes) -> bytes:
    """An entry's bytes: the header with ``payload``'s SHA-256, then ``payload``."""
    return MAGIC + hashlib.sha256(payload).hexdigest().encode("ascii") + b"\n" + payload


def unseal(data: bytes) -> bytes | None:
    """The payload of an entry's bytes, or ``None`` when they are not a whole entry (cut short, garbled, another
    program's file)."""
    if len(data) < _HEADER or not data.startswith(MAGIC) or data[_HEADER - 1 : _HEADER] != b"\n":
        return None
    payload = data[_HEADER:]
    digest = data[len(MAGIC) : _HEADER - 1]
    return payload if hashlib.sha256(payload).hexdigest().encode("ascii") == digest else None


_lock = threading.Lock()
_said: set[str] = set()
_unwritable: set[Path] = set()
_swept: set[Path] = set()


def say(line: str, about: object = None) -> None:
    """Print ``armature: <line>`` on stderr, once a process for each ``about`` (default the line itself)."""
    seen = f"{about}\0{line}"
    with _lock:  # one write a line: two threads' lines never interleave
        if seen in _said:
            return
        _said.add(seen)
        sys.stderr.write(f"armature: {line}\n")
        sys.stderr.flush()


def _give_up(root: Path, exc: OSError | errors.WriteFailed) -> None:
    """The cache folder ``root`` cannot be written: say so once, keep nothing more in it this process."""
    with _lock:
        _unwritable.add(root)
    why = errors.cause(exc.error if isinstance(exc, errors.WriteFailed) else exc)
    say(f"the cache folder {root} cannot be written ({why}); working without a cache", root)


def usable(root: Path | None = None) -> bool:
    """Whether the kit still keeps entries in ``root`` (default :func:`folder`) this process."""
    return (root or folder()) not in _unwritable


_MISS = object()


def _read(path: Path, label: str, codec: Codec[T]) -> Any:
    """The entry's value, or :data:`_MISS` (absent; or damaged: then removed and said)."""
    try:
        data = path.read_bytes()
    except (FileNotFoundError, NotADirectoryError):
        return _MISS
    except OSError as exc:
        return _damaged(path, label, f"could not be read ({errors.cause(exc)})")
    payload = unseal(data)
    if payload is None:
        return _damaged(path, label, "was damaged")
    try:
        return codec.decode(payload)
    except Exception:  # a whole entry the decoder refuses (a format of another version): damaged too
        return _damaged(path, label, "was damaged")


def _damaged(path: Path, label: str, how: str) -> Any:
    with contextlib.suppress(OSError):
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path)
        else:
            path.unlink(missing_ok=True)
    say(f"the cache entry for {label} {how}; made again", path)
    return _MISS


@contextlib.contextmanager
def _making(path: Path, root: Path) -> Iterator[bool]:
    """Hold the entry's lock while it is made; yields False (and says so once) when the folder cannot be written."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        lock = open(path.with_suffix(".lock"), "a")  # noqa: SIM115 (held across the yield)
    except OSError as exc:
        _give_up(root, exc)
        yield False
        return
    with lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        yield True


def sweep(kind: Path) -> None:
    """Remove the temporaries killed writers left in a kind's folder (those whose entry's lock is free: no
    writer at work). :func:`entry` calls it the first time a process uses the folder."""
    with _lock:
        _swept.add(kind)
    if not kind.is_dir():
        return
    for tmp in kind.glob(f".*.tmp{SUFFIX}"):
        entry = kind / f"{tmp.name[1:].split('.tmp', 1)[0].rsplit('.', 1)[0]}{SUFFIX}"
        with contextlib.suppress(OSError), open(entry.with_suffix(".lock"), "a") as lock:
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                continue  # its writer is at work
            tmp.unlink(missing_ok=True)


def path_of(kind: str, key: str, codec: Codec[Any], root: Path | None = None) -> Path:
    """The file of an entry: ``<cache>/<kind>/<key>.<format>.entry``."""
    return (root or folder()) / kind / f"{key}.{codec.suffix}{SUFFIX}"


def entry(kind: str, key: str, label: str, make: Callable[[], T], codec: Codec[T]) -> T:
    """The value kept as ``kind``/``key``, else ``make()``'s, kept for the next run.

    A damaged entry (cut short, garbled, unreadable, refused by ``codec``) is
    removed and made again, and said once on stderr naming ``label``. When
    the cache folder cannot be written, that is said once and the value is
    made and returned, nothing kept.

    Args:
        kind: the kind's folder (``symbols``, ``kept``, ``engines``, ``fcstd``).
        key: the entry's key: a digest of everything the value depends on.
        label: what the entry holds, for the line about it (``symbol 'head' (OpenSCAD's mesh)``).
        make: makes the value (called at most once; under the entry's lock).
        codec: the value's bytes and back.

    Raises:
        whatever ``make`` raises (nothing is kept then).
    """
    root = folder()
    if not usable(root):
        return make()
    path = path_of(kind, key, codec, root)
    if path.parent not in _swept:
        sweep(path.parent)
    hit = _read(path, label, codec)
    if hit is not _MISS:
        return hit
    with _making(path, root) as writable:
        if writable:
            hit = _read(path, label, codec)
            if hit is not _MISS:
                return hit
        value = make()
        if writable and usable(root):
            try:
                atomic.write(path, seal(codec.encode(value)))
            except (OSError, errors.WriteFailed) as exc:
                _give_up(root, exc)
    return value


def entries(root: Path | None = None) -> list[Path]:
    """Every entry's file in the cache (of every kind), sorted."""
    base = root or folder()
    return sorted(base.glob(f"*/*{SUFFIX}")) if base.is_dir() else []


def clear(kind: str, root: Path | None = None) -> None:
    """Remove a kind's entries, their locks and temporaries (of ``root``, default :func:`folder`)."""
    place = (root or folder()) / kind
    for f in [*place.glob(f"*{SUFFIX}"), *place.glob(f".*.tmp{SUFFIX}"), *place.glob("*.lock")]:
        f.unlink(missing_ok=True)
