"""What a subcommand is (:class:`Command`: its name, its help, its arguments, what it does) and the arguments
many of them share.

Each command module of this package lists its subcommands as ``COMMANDS``; :mod:`armature.cli.app`
builds the parser from them, so a subcommand's arguments are written once, beside the function that uses
them.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from armature.errors import InvalidValue


@dataclass(frozen=True)
class Command:
    """One subcommand of ``armature``.

    Attributes:
        name: the subcommand, as typed (``export``).
        help: one line for ``armature --help``.
        arguments: adds the subcommand's arguments to its parser.
        run: does the work with the parsed arguments; returns the exit code.
    """

    name: str
    help: str
    arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


def model(p: argparse.ArgumentParser) -> None:
    """The positional ``MODEL``."""
    p.add_argument("model", help="the model: a scad/<model>.scad of the kit (armature --help lists them)")


def pose(p: argparse.ArgumentParser) -> None:
    """The positional ``POSE``."""
    p.add_argument("pose", help="the pose (parameter set)")


def poses_file(p: argparse.ArgumentParser) -> None:
    """``--poses FILE``: another pose file than ``poses/<model>.json``."""
    p.add_argument(
        "--poses", type=Path, metavar="FILE", help="take the parameter sets from FILE instead of poses/<model>.json"
    )


def json_output(p: argparse.ArgumentParser) -> None:
    """``--json``."""
    p.add_argument("--json", action="store_true", help="print JSON")


def out_folder(p: argparse.ArgumentParser, default: str = "exports/") -> None:
    """``--out DIR``: the output folder (``None`` when not given: the command's default)."""
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help=f"output folder (default {default})")


def engine(p: argparse.ArgumentParser) -> None:
    """``--engine manifold|cgal``, for the commands that run OpenSCAD."""
    p.add_argument(
        "--engine",
        choices=("manifold", "cgal"),
        default=None,
        help="the OpenSCAD backend: manifold (fast, OpenSCAD 2025) or cgal (2021.01's, the GUI's); "
        "default $ARMATURE_ENGINE, else the fastest found",
    )


def posed(p: argparse.ArgumentParser) -> None:
    """``MODEL --pose P [--poses F] [--json]``."""
    model(p)
    p.add_argument("--pose", required=True, help="the pose (parameter set)")
    poses_file(p)
    json_output(p)


def deflection(text: str) -> float:
    """``--deflection``: a number of millimetres, 0.001 to 5.

    Raises:
        argparse.ArgumentTypeError: not a number, or out of range.
    """
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--deflection {text!r}: not a number of millimetres") from None
    if not 0.001 <= value <= 5:
        raise argparse.ArgumentTypeError(f"--deflection {text!r}: give 0.001 to 5 mm")
    return value


def size(text: str, option: str = "--size") -> tuple[int, int]:
    """``WIDTHxHEIGHT`` in pixels, the value of ``option`` (``--size``, ``--video-size``).

    Raises:
        InvalidValue: not two whole numbers joined by ``x``.
    """
    parts = text.lower().split("x")
    if len(parts) != 2 or not all(p.isdigit() for p in parts):
        raise InvalidValue(f"{option} {text!r}: give WIDTHxHEIGHT in pixels, like 480x480")
    return int(parts[0]), int(parts[1])
