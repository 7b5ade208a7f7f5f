"""The subcommands that read a model's joints, poses, tree and animations: ``joints``, ``poses``, ``tree``,
``table``, ``animations``, and pose it in the browser page: ``view``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from armature import models
from armature.cli import command
from armature.cli.command import Command
from armature.errors import InvalidValue
from armature.hierarchy import joints, poses


def _joints(args: argparse.Namespace) -> int:
    params = joints.parameters(args.model)
    if args.json:
        print(json.dumps([p.as_dict() for p in params], indent=2))
        return 0
    print(f"{'joint':<14}{'min':>8}{'max':>8}{'default':>9}  description")
    for p in params:
        lo = "" if p.minimum is None else f"{p.minimum:g}"
        hi = "" if p.maximum is None else f"{p.maximum:g}"
        print(f"{p.name:<14}{lo:>8}{hi:>8}{p.default:>9g}  {p.description}")
    return 0


def _joints_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    command.json_output(p)


def _poses_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    command.poses_file(p)
    command.json_output(p)
    p.add_argument(
        "--from",
        dest="from_fcstd",
        type=Path,
        metavar="FILE.FCStd",
        help="read the poses from the Pose sheet of a FreeCAD document (armature freecad) instead",
    )
    p.add_argument(
        "--write",
        action="store_true",
        help="with --from: merge them into the pose file (poses/<model>.json, or --poses), atomically",
    )


def _poses(args: argparse.Namespace) -> int:
    if args.write and args.from_fcstd is None:
        raise InvalidValue("--write takes the poses of --from FILE.FCStd")
    if args.from_fcstd is not None:
        from armature.freecad import pose_sheet

        table = pose_sheet.read(args.model, args.from_fcstd)
        if args.write:
            print(f"wrote {pose_sheet.merge(args.model, table, args.poses)}", file=sys.stderr)
    else:
        table = poses.resolve_all(args.model, args.poses)
    if args.json:
        print(json.dumps(table, indent=2))
        return 0
    for name, pose in table.items():
        print(f"{name:<14}" + "  ".join(f"{k}={v:g}" for k, v in pose.items()))
    return 0


def _tree_arguments(p: argparse.ArgumentParser) -> None:
    command.posed(p)
    p.add_argument(
        "--traversal",
        choices=("recursive", "stack"),
        default="recursive",
        help="which traversal computes the world matrices (they agree)",
    )


def _tree(args: argparse.Namespace) -> int:
    from armature.hierarchy import tree

    root = models.get(args.model).build(poses.resolve(args.model, args.pose, args.poses))
    if args.json:
        print(json.dumps(tree.describe(root, args.traversal), indent=2))
    else:
        print(tree.format_tree(root, args.traversal))
    return 0


def _table_arguments(p: argparse.ArgumentParser) -> None:
    command.posed(p)
    p.add_argument(
        "--source",
        choices=("python", "openscad"),
        default="python",
        help="read the matrices from the Python tree or from OpenSCAD's evaluated tree",
    )
    command.engine(p)


def _table(args: argparse.Namespace) -> int:
    from armature.hierarchy import table
    from armature.scad import csg

    pose = poses.resolve(args.model, args.pose, args.poses)
    if args.source == "openscad":
        rows = csg.table(args.model, pose)
    else:
        rows = table.of_tree(models.get(args.model).build(pose))
    if args.json:
        print(json.dumps([r.as_dict() for r in rows], indent=2))
    else:
        print(table.format_table(rows))
    return 0


def _animations_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    command.poses_file(p)
    command.json_output(p)


def _animations(args: argparse.Namespace) -> int:
    from armature.hierarchy import animation

    table = animation.resolve_all(args.model, args.poses)
    if args.json:
        print(json.dumps([a.as_dict() for a in table.values()], indent=2))
        return 0
    for name, anim in table.items():
        keys = ", ".join(f"{k.pose}@{k.time:g}s {k.easing}" for k in anim.keyframes)
        print(f"{name:<16}{anim.duration:>6g} s  {keys}")
    return 0


def _port(text: str) -> int:
    if not text.isdigit() or not 0 <= int(text) <= 65535:
        raise argparse.ArgumentTypeError(f"{text!r} is not a port (0 to 65535; 0 picks a free one)")
    return int(text)


def _view_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    p.add_argument("--pose", default=None, help="the preset the page opens in (default: the design default values)")
    command.poses_file(p)
    p.add_argument("--port", type=_port, default=0, help="the port on 127.0.0.1 (default: a free one)")
    p.add_argument("--static", type=Path, default=None, metavar="DIR", help="write the page as a folder instead")
    p.add_argument("--no-browser", action="store_true", help="print the URL only; open no browser")


def _view(args: argparse.Namespace) -> int:
    from armature.view import launch

    return launch.run(args.model, args.pose, args.poses, args.port, args.static, not args.no_browser)


COMMANDS = (
    Command("joints", "name, range and default of each joint of a model", _joints_arguments, _joints),
    Command("poses", "the poses of a model, checked, with their values", _poses_arguments, _poses),
    Command("tree", "the model's tree: each node with its local and world matrix", _tree_arguments, _tree),
    Command("table", "the linear model table: symbol, scale, rotate, translate per instance", _table_arguments, _table),
    Command(
        "animations", "the animations of a model, checked, with their keyframes", _animations_arguments, _animations
    ),
    Command(
        "view",
        "pose the model live in a browser: a page on 127.0.0.1 (its joints as sliders, the tree and its matrices, "
        "the presets saved into the pose file), or the page as a static folder (--static DIR)",
        _view_arguments,
        _view,
    ),
)
