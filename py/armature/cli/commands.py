"""What each ``armature`` subcommand does with its parsed arguments (:mod:`armature.cli` parses them).

Each command is a short function that calls the one module that does the
work and prints its result; :data:`COMMANDS` maps the subcommand's name to
it. A refusal is an exception (``PoseError``, ``ValueError``, ...) that
:func:`armature.cli.main` prints in one line, exit 2.
"""

from __future__ import annotations

import argparse
import json
import sys

from armature import models
from armature.hierarchy import joints, poses


def _cmd_preview(args: argparse.Namespace) -> int:
    from armature.kinematics import animations
    from armature.scad import preview

    anim = animations.resolve(args.model, args.animation, args.poses)
    print(preview.write_gif(anim, args.out, args.fps, _size(args.size)))
    return 0


def _cmd_gltf(args: argparse.Namespace) -> int:
    from armature import paths
    from armature.formats import gltf

    pose = poses.resolve(args.model, args.pose, args.poses)
    out = args.out if args.out is not None else paths.EXPORTS_DIR
    print(gltf.write_pose(args.model, pose, out / f"{args.model}-{args.pose}.glb"))
    return 0


def _cmd_scad_animations(args: argparse.Namespace) -> int:
    from armature.scad import gui_animations

    for path in gui_animations.write_all(args.out):
        print(path)
    return 0


def _cmd_animations(args: argparse.Namespace) -> int:
    from armature.kinematics import animations

    table = animations.resolve_all(args.model, args.poses)
    if args.json:
        print(json.dumps([a.as_dict() for a in table.values()], indent=2))
        return 0
    for name, anim in table.items():
        keys = ", ".join(f"{k.label}@{k.time:g}s {k.easing}" for k in anim.keyframes)
        print(f"{name:<16}{anim.duration:>6g} s  {keys}")
        for i, k in enumerate(anim.keyframes):
            if k.reach is not None:  # the solved values of a target
                values = "  ".join(f"{n}={v:g}" for n, v in anim.solved[i].items())
                print(f"{'':<16}  keyframe {i + 1}: {values}")
    return 0


def _cmd_animate(args: argparse.Namespace) -> int:
    from armature.hierarchy import animation
    from armature.kinematics import animations

    anim = animations.resolve(args.model, args.animation, args.poses)
    animation.sample_times(anim.duration, args.fps)  # a bad --fps is refused before build123d loads
    if args.scad is not None:
        from armature.scad import gui_animations

        print(gui_animations.write(anim, args.scad))
        return 0
    from armature import paths
    from armature.formats import gltf

    out = args.out if args.out is not None else paths.EXPORTS_DIR
    print(gltf.write_animation(anim, out / f"{anim.model}-{anim.name}.glb", args.fps))
    if not args.frames:
        return 0
    from armature.comparison import animation_frames

    every = animation_frames.frames(anim, args.fps)
    for i, frame in enumerate(every, start=1):
        if sys.stderr.isatty():
            print(f"\rframe {i}/{len(every)}", end="", file=sys.stderr, flush=True)
        from armature.exports import export

        for path in export.export(export.Plan(anim.model, frame.name, frame.pose, anim.path), out):
            print(path)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    errors = animation_frames.matrix_errors(anim, args.fps)
    worst = max(range(len(errors)), key=errors.__getitem__)
    matrices_ok = errors[worst] <= 2e-3
    print(
        f"world matrices of {len(errors)} frames: largest difference {errors[worst]:.6f} "
        f"(frame {worst}) {'ok' if matrices_ok else 'MISMATCH'}"
    )
    reports = animation_frames.compare_frames(anim, args.fps)
    print("\n\n".join(r.table() for r in reports))
    return 0 if matrices_ok and all(r.ok for r in reports) else 1


def _cmd_joints(args: argparse.Namespace) -> int:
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


def _cmd_poses(args: argparse.Namespace) -> int:
    if args.write and args.from_fcstd is None:
        raise ValueError("--write takes the poses of --from FILE.FCStd")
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


def _cmd_plan(args: argparse.Namespace) -> int:
    from armature.exports import export

    for job in export.plan(args.pose, args.model, args.poses):
        print(job.model)
    return 0


def _cmd_export(args: argparse.Namespace) -> int:
    from armature.exports import export
    from armature.scad import engine_choice

    formats = export.parse_formats(args.format)
    (job,) = export.plan(args.pose, args.model, args.poses)
    impls = (args.only,) if args.only else export.IMPLEMENTATIONS
    if "openscad" in impls:
        engine_choice.choose("mesh")  # no engine for it: one line before any folder is made
    for path in export.export(job, args.out, impls, formats, export.deflection(args.deflection)):
        print(path)
    return 0


def _cmd_freecad(args: argparse.Namespace) -> int:
    from armature.freecad import fcstd

    for path in fcstd.write(args.model, args.out, args.poses):
        print(path)
    return 0


def _cmd_urdf(args: argparse.Namespace) -> int:
    from armature.robots import urdf

    print(urdf.write(args.model, args.out))
    return 0


def _cmd_mjcf(args: argparse.Namespace) -> int:
    from armature.robots import mjcf

    print(mjcf.write(args.model, args.out))
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    from armature.robots import simulate

    print(
        simulate.format_report(
            simulate.run_command(
                args.model,
                args.animation,
                args.out,
                poses_file=args.poses,
                fps=args.fps,
                settle=args.settle,
                render=args.render,
            )
        )
    )
    return 0


def _cmd_tree(args: argparse.Namespace) -> int:
    from armature.hierarchy import tree

    root = models.get(args.model).build(poses.resolve(args.model, args.pose, args.poses))
    if args.json:
        print(json.dumps(tree.describe(root, args.traversal), indent=2))
    else:
        print(tree.format_tree(root, args.traversal))
    return 0


def _cmd_table(args: argparse.Namespace) -> int:
    from armature.hierarchy import table
    from armature.scad import csg

    pose = poses.resolve(args.model, args.pose, args.poses)
    rows = (
        csg.table(args.model, pose) if args.source == "openscad" else table.of_tree(models.get(args.model).build(pose))
    )
    if args.json:
        print(json.dumps([r.as_dict() for r in rows], indent=2))
    else:
        print(table.format_table(rows))
    return 0


def _size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ValueError(f"--size {text!r}: give WIDTHxHEIGHT, like 480x480") from None
    return width, height


def _cmd_render(args: argparse.Namespace) -> int:
    from armature.scad import pictures

    print(pictures.render(args.model, args.pose, args.out, args.view, _size(args.size), args.poses))
    return 0


def _cmd_pictures(args: argparse.Namespace) -> int:
    from armature.hierarchy import animation
    from armature.kinematics import animations
    from armature.scad import pictures, preview

    animation.sample_times(1.0, args.fps)  # a bad --fps is refused before any picture
    chosen = [args.model] if args.model else list(models.names())
    for model in chosen:
        for pose in poses.available(model):
            out = args.out / pictures.picture_name(model, pose)
            print(pictures.render(model, pose, out, args.view, _size(args.size)))
        for anim in animations.resolve_all(model).values():
            print(preview.write_gif(anim, args.out / f"{model}-{anim.name}.gif", args.fps))
    if not args.model:
        print(pictures.symbols(args.out / "symbols.png"))
    for path in pictures.prune(args.out, chosen):
        print(f"removed {path} (no such pose)")
    return 0


def _cmd_compare(args: argparse.Namespace) -> int:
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


def _cmd_clean(args: argparse.Namespace) -> int:
    from armature import paths
    from armature.exports import clean

    folder = args.out if args.out is not None else paths.EXPORTS_DIR
    found = clean.clean(folder, dry_run=args.dry_run)
    print("\n".join(clean.report(folder, found, dry_run=args.dry_run)))
    return 0


def _cmd_engines(args: argparse.Namespace) -> int:
    from armature.scad import engine_choice

    data = engine_choice.report()
    print(json.dumps(data, indent=2) if args.json else engine_choice.format_report(data))
    return 0


COMMANDS = {
    "joints": _cmd_joints,
    "poses": _cmd_poses,
    "plan": _cmd_plan,
    "export": _cmd_export,
    "urdf": _cmd_urdf,
    "mjcf": _cmd_mjcf,
    "simulate": _cmd_simulate,
    "freecad": _cmd_freecad,
    "tree": _cmd_tree,
    "table": _cmd_table,
    "render": _cmd_render,
    "pictures": _cmd_pictures,
    "compare": _cmd_compare,
    "clean": _cmd_clean,
    "animations": _cmd_animations,
    "animate": _cmd_animate,
    "scad-animations": _cmd_scad_animations,
    "gltf": _cmd_gltf,
    "preview": _cmd_preview,
    "engines": _cmd_engines,
}
