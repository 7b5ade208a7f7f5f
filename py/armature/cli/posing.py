"""The subcommands that read a model's joints, poses, tree and animations: ``joints``, ``poses``, ``tree``,
``table``, ``animations``; pose it in the browser page: ``view``; and pose it by target: ``reach``."""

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
            print(f"wrote {poses.merge(args.model, table, args.poses)}", file=sys.stderr)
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
    from armature.kinematics import animations

    table = animations.resolve_all(args.model, args.poses)
    if args.json:
        print(json.dumps([a.as_dict() for a in table.values()], indent=2))
        return 0
    for name, anim in table.items():
        keys = ", ".join(f"{k.label}@{k.time:g}s {k.easing}" for k in anim.keyframes)
        print(f"{name:<16}{anim.duration:>6g} s  {keys}")
        for i, k in enumerate(anim.keyframes):
            if k.reach is not None:  # the values solved for a target that differ from the keyframe before's
                before = anim.solved[i - 1] if i else {}
                values = "  ".join(f"{n}={v:g}" for n, v in anim.solved[i].items() if before.get(n) != v)
                print(f"{'':<16}  keyframe {i + 1}: {values or 'as keyframe ' + str(i)}")
    return 0


def _reach_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    p.add_argument("node", help="the node whose point should reach the target (armature tree MODEL lists them)")
    for axis in ("x", "y", "z"):
        p.add_argument(axis, help=f"the target's {axis.upper()}, mm, in the world frame")
    p.add_argument("--from", dest="start", metavar="POSE", help="the pose to start from (default the model's first)")
    command.poses_file(p)
    p.add_argument(
        "--point",
        metavar="x,y,z",
        help="the point of NODE that should reach the target, in NODE's frame "
        "(default its named tip where the model gives one, else its origin)",
    )
    p.add_argument("--level", action="store_true", help="keep NODE's Z axis vertical, pointing up")
    p.add_argument("--facing", metavar="x,y,z", help="point NODE's X axis this way")
    p.add_argument("--keep", metavar="JOINT,...", default="", help="joints that stay as they are")
    p.add_argument("--name", metavar="NEW", help="the parameter set --write adds")
    p.add_argument(
        "--write",
        action="store_true",
        help="add the solved pose to the pose file (poses/<model>.json, or --poses) as --name NEW, atomically",
    )
    command.json_output(p)


def _coordinate(text: str, axis: str) -> float:
    from armature.hierarchy import targets

    try:
        return poses.parse_value(text)
    except ValueError as exc:
        raise targets.TargetError(str(exc), axis, text) from None


def _reach(args: argparse.Namespace) -> int:
    from armature import paths
    from armature.hierarchy import targets
    from armature.kinematics import chain, solver

    if args.write != (args.name is not None):
        raise InvalidValue("--write adds the solved pose as --name NEW: give both, or neither")
    path = args.poses if args.poses is not None else paths.pose_file(args.model)
    names = poses.available(args.model, path)
    if args.name is not None:
        if not poses.SET_NAME.match(args.name):
            raise InvalidValue(f"--name {args.name!r}: a pose name may hold only letters, digits and _")
        if args.name in names:
            raise InvalidValue(f"{path}: --name {args.name!r}: the file has a pose of that name; choose another")
    start_name = args.start if args.start is not None else (names[0] if names else None)
    if start_name is None:
        raise InvalidValue(f"{path}: has no pose to start from")
    start = poses.resolve(args.model, start_name, path)
    target = [_coordinate(getattr(args, axis), axis.upper()) for axis in ("x", "y", "z")]
    options = solver.Options(
        point=None if args.point is None else targets.parse_vector(args.point, "--point"),
        level=args.level,
        facing=None if args.facing is None else targets.parse_vector(args.facing, "--facing"),
        keep=tuple(j.strip() for j in args.keep.split(",") if j.strip()),
    )
    solution = solver.solve(args.model, args.node, target, start, options)
    if args.write:
        print(f"wrote {poses.merge(args.model, {args.name: solution.pose}, path)} ({args.name})", file=sys.stderr)
    if args.json:
        print(json.dumps({"model": args.model, "from": start_name, "name": args.name, **solution.as_dict()}, indent=2))
        return 0
    tip = chain.tip(args.model, args.node)
    if options.point is not None:
        what = f"{args.node}'s point {solver.xyz(options.point)}"
    else:
        what = f"{args.node}'s tip {solver.xyz(tip)}" if tip is not None else f"{args.node}'s origin"
    held = "" if solution.tilt is None else f", {solution.tilt:.6f} degrees off {'level' if args.level else 'facing'}"
    print(
        f"{args.model}: {what} to {solver.xyz(solution.target)} from {start_name}: "
        f"{solution.residual:.6f} mm away{held}"
    )
    print(f"{'joint':<22}{'value':>14}{'was':>14}")
    for name in chain.of(args.model, args.node, start).names:  # every joint above the node, the kept ones too
        mark = "  changed" if name in solution.changed else ("  kept" if name in options.keep else "")
        print(f"{name:<22}{poses.text_of(solution.pose[name]):>14}{poses.text_of(start[name]):>14}{mark}")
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
    Command(
        "reach",
        "the pose that puts a point of a node on a target (inverse kinematics within the sliders)",
        _reach_arguments,
        _reach,
    ),
)
