"""The subcommands that hold the two implementations equal and report on the machine: ``compare``,
``engines``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from armature.cli import command
from armature.cli.command import Command
from armature.hierarchy import poses


def _compare_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    p.add_argument("pose", nargs="?", help="the pose (default: every pose of the file)")
    command.poses_file(p)
    command.json_output(p)
    p.add_argument(
        "--whole",
        choices=("auto", "openscad", "parts", "none"),
        default="auto",
        help="compare the whole model against OpenSCAD's own render of it, against the union of "
        "OpenSCAD's placed symbol meshes (fast; a scene instance pose by instance pose), or not "
        "at all; auto (default): openscad for a model, parts for a scene",
    )
    p.add_argument(
        "--report",
        type=Path,
        metavar="DIR",
        help="also write DIR/report.md, DIR/report.json and a picture of each part out of "
        "tolerance, DIR/<model>-<pose>-<part>.png",
    )
    command.engine(p)
    p.add_argument(
        "--with",
        dest="with_side",
        choices=("build123d", "freecad"),
        default="build123d",
        help="the side held against OpenSCAD's: build123d (default), or FreeCAD's posed document "
        "(armature freecad; its parts where FreeCAD's expressions put them)",
    )


def _compare(args: argparse.Namespace) -> int:
    from armature.comparison import compare

    names = [args.pose] if args.pose else poses.available(args.model, args.poses)
    if args.with_side == "freecad":
        from armature.freecad import third_side

        reports = third_side.compare_freecad(args.model, names, args.poses)
        print(
            json.dumps([r.as_dict() for r in reports], indent=2)
            if args.json
            else "\n\n".join(r.table() for r in reports)
        )
        return 0 if all(r.ok for r in reports) else 1
    whole = {"none": None}.get(args.whole, args.whole)  # "auto": compare_pose's own rule
    keep = args.report is not None
    if keep:
        from armature.comparison import report

        report.check_folder(args.report)  # before the comparisons, which take a while
    reports = [compare.compare(args.model, n, poses_file=args.poses, whole=whole, keep_meshes=keep) for n in names]
    if keep:
        written = report.write(reports, args.report)
        print("\n".join(str(p) for p in written), file=sys.stderr)
    if args.json:
        print(json.dumps([r.as_dict() for r in reports], indent=2))
    else:
        print("\n\n".join(r.table() for r in reports))
    return 0 if all(r.ok for r in reports) else 1


def _engines(args: argparse.Namespace) -> int:
    from armature.scad import engine_choice

    data = engine_choice.report()
    print(json.dumps(data, indent=2) if args.json else engine_choice.format_report(data))
    return 0


COMMANDS = (
    Command("compare", "compare OpenSCAD's and build123d's meshes, part by part", _compare_arguments, _compare),
    Command(
        "engines",
        "the OpenSCAD engines found (version, Manifold or CGAL) and which one renders",
        command.json_output,
        _engines,
    ),
)
