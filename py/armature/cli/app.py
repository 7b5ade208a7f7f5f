"""The ``armature`` command line: the parser, built from each subcommand's own arguments, and :func:`main`.

``armature --help`` lists the subcommands and ``armature COMMAND --help`` gives one's usage, both made from
the parser (:func:`usage_markdown` writes them for docs/commands.md). The subcommands that run OpenSCAD
take ``--engine manifold|cgal``, as ``ARMATURE_ENGINE`` does (:mod:`armature.scad.engines`).

Exit codes: 0 success; 1 ``compare`` found a mismatch, or the machine failed a good request (a full disk:
:class:`armature.errors.Failed`), or a bug in the kit (with its traceback); 2 refused input or a missing
tool (:class:`armature.errors.Refused`: one line naming the file, the pose and the value).
"""

from __future__ import annotations

import argparse
import signal
import sys
import traceback
from collections.abc import Iterator, Sequence
from typing import NoReturn

from armature.cli import checking, exporting, posing, rendering, robotics
from armature.cli.command import Command

COMMAND_MODULES = (posing, exporting, rendering, checking, robotics)
"""The modules whose ``COMMANDS`` make up ``armature``, in the order ``--help`` lists them."""

BUG = "armature: this is a bug in the kit, not a fault of the input: please report it with the traceback above"


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, exit 2, like every other refusal
        self.exit(2, f"{self.prog}: error: {message}\n")


def commands() -> Iterator[Command]:
    """Every subcommand, in ``--help``'s order."""
    for module in COMMAND_MODULES:
        yield from module.COMMANDS


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``armature``: one subparser per :class:`~armature.cli.command.Command`."""
    from armature import models

    parser = _Parser(
        prog="armature",
        description=f"Armature: articulated models in OpenSCAD and build123d. The models: {', '.join(models.names())}.",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for cmd in commands():
        p = sub.add_parser(cmd.name, help=cmd.help, description=cmd.help)
        cmd.arguments(p)
        p.set_defaults(run=cmd.run)
    return parser


def usage_markdown() -> str:
    """docs/commands.md: every subcommand's help and usage, from the parser (at a fixed width of 100)."""
    out = [
        "# Commands",
        "",
        "Every subcommand of `armature`, as its `--help` prints it (`armature export --help`). This page is made",
        "from the parser, and a test holds the two equal: after a change to a subcommand, write it again with",
        "",
        "```sh",
        ".venv/bin/python -c 'from armature.cli import app; print(app.usage_markdown(), end=\"\")' > docs/commands.md",
        "```",
        "",
        "Exit codes: 0 success; 1 a mismatch found, a good request the machine could not carry out (a full",
        "disk), or a bug in the kit (with its traceback); 2 refused input or a missing tool, in one line.",
        "",
    ]
    for cmd in commands():
        p = _Parser(
            prog=f"armature {cmd.name}",
            description=cmd.help,
            formatter_class=lambda prog: argparse.HelpFormatter(prog, width=100),
        )
        cmd.arguments(p)
        text = p.format_help().replace("usage: ", "", 1).rstrip()
        out += [f"## {cmd.name}", "", "```text", text, "```", ""]
    return "\n".join(out)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code.

    The run's signal handlers (SIGTERM, SIGINT: stop OpenSCAD, write nothing
    more) and its ``--engine`` hold while it runs; a caller that runs it in
    its own process gets both back as they were.
    """
    from armature import atomic, errors
    from armature.scad import engine_choice, openscad

    args = build_parser().parse_args(argv)
    for stream in (sys.stdout, sys.stderr):  # the tree's box drawing, under LANG=C too
        if hasattr(stream, "reconfigure") and (stream.encoding or "").lower() in ("ascii", "ansi_x3.4-1968"):
            stream.reconfigure(encoding="utf-8")
    stopped: list[int] = []

    def stop(signum: int, frame) -> None:
        # Kill OpenSCAD and refuse every rename: the command then fails at its
        # next write, every temporary is removed, no export is replaced. No
        # exception is raised here: it could land inside a C extension's import.
        stopped.append(signum)
        openscad.cancel_all()

    # The handlers and the engine hold for this run only: a caller that runs
    # main() in its own process (the suite, a script) gets both back as they were.
    handlers = {sig: signal.signal(sig, stop) for sig in (signal.SIGTERM, signal.SIGINT)}
    try:
        with engine_choice.using(getattr(args, "engine", None)):
            engine_choice.forced()  # a bad ARMATURE_ENGINE: one line, exit 2, before any work
            code = int(args.run(args))
        if stopped:
            raise atomic.Cancelled("stopped")
        return code
    except atomic.Cancelled:  # (first: a cancelled write is no refusal)
        signum = stopped[0] if stopped else signal.SIGTERM
        print(f"armature: stopped by signal {signum}; exports left as they were", file=sys.stderr)
        return 128 + signum
    except errors.ArmatureError as exc:
        print(f"armature: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except OSError as exc:  # the machine, not the input: a file the command was given could not be used
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"armature: error: {where}{errors.cause(exc)}", file=sys.stderr)
        return 1
    except Exception:
        traceback.print_exc()
        print(BUG, file=sys.stderr)
        return 1
    finally:
        for sig, handler in handlers.items():
            if handler is not None:  # None: a handler not set from Python, which cannot be put back
                signal.signal(sig, handler)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
