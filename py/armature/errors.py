"""The kit's own exceptions: what the ``armature`` command prints in one line, and with which exit code.

Every error the user can act on is an :class:`ArmatureError`; anything else that escapes a command is a bug
in the kit, and the command line shows it as one (a traceback, a line asking to report it, exit 1).

- :class:`Refused` (exit 2): the input is wrong (a pose, a value, a model's name, a file's content:
  :class:`InvalidValue`, :class:`UnknownName`) or a tool the command needs is missing (:class:`MissingTool`).
  The message names the file, the pose and the value.
- :class:`Failed` (exit 1): the input was right and the machine failed the kit: no space left on a device,
  a read-only folder, a program the kit ran that crashed. The message names the file and the cause.
"""

from __future__ import annotations

import errno


class ArmatureError(Exception):
    """An error the user can act on, shown in one line.

    Attributes:
        exit_code: the command's exit status for it.
    """

    exit_code: int = 2


class Refused(ArmatureError):
    """Refused input: a bad pose or value, an unknown model or node, a file that is not what it should be, a
    missing tool (exit 2)."""

    exit_code = 2


class InvalidValue(Refused, ValueError):
    """A value the kit cannot take: a joint value, a pose file's entry, an option, a ``.scad`` declaration.

    A :class:`ValueError` too, as build123d and numpy raise for out-of-range input.
    """


class MissingTool(Refused):
    """A program or library the command needs is not installed; the message says how to install it."""


class Failed(ArmatureError):
    """A good request the machine could not carry out: a full disk, a read-only folder, a crashed program
    (exit 1)."""

    exit_code = 1


class UnknownName(Refused, KeyError):
    """A name that is not one of the kit's (a model, a node, a symbol, an animation).

    A :class:`KeyError` too, so a lookup's caller may catch either; its message is the text, not its ``repr``.
    """

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


_CAUSES = {
    errno.ENOSPC: "no space left on the device",
    errno.EDQUOT: "the disk quota is exceeded",
    errno.EROFS: "the file system is read-only",
    errno.EACCES: "permission denied",
    errno.EPERM: "operation not permitted",
    errno.EFBIG: "the file is larger than this process may write",
}


def cause(error: OSError) -> str:
    """A short cause of an operating-system error: ``no space left on the device`` for ENOSPC, else its strerror."""
    return _CAUSES.get(error.errno or 0) or (error.strerror or str(error)).lower()


def write_failed(path: object, error: OSError) -> Failed:
    """The :class:`Failed` of a write to ``path`` that the system refused: ``cannot write PATH: no space left
    on the device``."""
    return Failed(f"cannot write {path}: {cause(error)}")
