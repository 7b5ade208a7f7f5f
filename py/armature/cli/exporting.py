"""The subcommands that write files: ``plan``, ``export``, ``gltf``, ``animate``, ``scad-animations``,
``freecad``, ``clean``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from armature.cli import command
from armature.cli.command import Command
from armature.hierarchy import poses


def _plan_arguments(p: argparse.ArgumentParser) -> None:
    command.pose(p)
    p.add_argument("--model", help="only this model")
    command.poses_file(p)


def _plan(args: argparse.Namespace) -> int:
    from armature.exports import export

    for job in export.plan(args.pose, args.model, args.poses):
        print(job.model)
    return 0


def _export_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    command.pose(p)
    command.poses_file(p)
    command.out_folder(p)
    p.add_argument("--only", choices=("openscad", "build123d"), help="one implementation only")
    p.add_argument(
        "--deflection",
        type=command.deflection,
        default=None,
        metavar="MM",
        help="how far build123d's exported facets may lie from the exact surface, mm "
        "(default 0.1, the exports' own: within twice OpenSCAD's triangle count; "
        "0.02 is the comparison's mesh)",
    )
    command.engine(p)
    p.add_argument(
        "--format",
        default="stl,3mf",
        metavar="LIST",
        help="comma list of stl, 3mf, step, glb (default stl,3mf; OpenSCAD writes no STEP; glb: the tree, "
        "<model>-<pose>.glb)",
    )


def _export(args: argparse.Namespace) -> int:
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


def _gltf_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    command.pose(p)
    command.poses_file(p)
    command.out_folder(p)


def _gltf(args: argparse.Namespace) -> int:
    from armature import paths
    from armature.exports import export
    from armature.formats import gltf

    pose = poses.resolve(args.model, args.pose, args.poses)
    out = args.out if args.out is not None else paths.EXPORTS_DIR
    print(gltf.write_pose(args.model, pose, out / export.export_name(args.model, args.pose, "", "glb")))
    return 0


def _animate_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    p.add_argument("animation", help="the animation")
    command.poses_file(p)
    p.add_argument("--fps", type=float, default=24.0, help="frames per second of the glTF's samples (default 24)")
    command.out_folder(p)
    p.add_argument(
        "--scad",
        type=Path,
        metavar="FILE.scad",
        help="write the OpenSCAD animation file (View > Animate in the GUI) instead of the glTF",
    )
    p.add_argument(
        "--frames",
        action="store_true",
        help="also write every frame's STL and 3MF from both implementations "
        "(<model>-<animation>_f<i>-<implementation>.<ext>) and compare them like poses: "
        "every frame's world matrices, the meshes of the first, middle and last; exit 1 on a mismatch",
    )


def _animate(args: argparse.Namespace) -> int:
    from armature.hierarchy import animation
    from armature.kinematics import animations

    anim = animations.resolve(args.model, args.animation, args.poses)
    animation.sample_times(anim.duration, args.fps)  # a bad --fps is refused before build123d loads
    if args.scad is not None:
        from armature.scad import gui_animations

        print(gui_animations.write(anim, args.scad))
        return 0
    from armature import paths
    from armature.exports import export
    from armature.formats import gltf

    out = args.out if args.out is not None else paths.EXPORTS_DIR
    print(gltf.write_animation(anim, out / export.export_name(anim.model, anim.name, "", "glb"), args.fps))
    if not args.frames:
        return 0
    from armature.comparison import animation_frames, compare

    every = animation_frames.frames(anim, args.fps)
    for i, frame in enumerate(every, start=1):
        if sys.stderr.isatty():
            print(f"\rframe {i}/{len(every)}", end="", file=sys.stderr, flush=True)
        for path in export.export(export.Plan(anim.model, frame.name, frame.pose, anim.path), out):
            print(path)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    errors = animation_frames.matrix_errors(anim, args.fps)
    worst = max(range(len(errors)), key=errors.__getitem__)
    matrices_ok = errors[worst] <= compare.PLACEMENT_TOLERANCE
    print(
        f"world matrices of {len(errors)} frames: largest difference {errors[worst]:.6f} "
        f"(frame {worst}) {'ok' if matrices_ok else 'MISMATCH'}"
    )
    reports = animation_frames.compare_frames(anim, args.fps)
    print("\n\n".join(r.table() for r in reports))
    return 0 if matrices_ok and all(r.ok for r in reports) else 1


def _scad_animations_arguments(p: argparse.ArgumentParser) -> None:
    command.out_folder(p, "scad/animations/")


def _scad_animations(args: argparse.Namespace) -> int:
    from armature.scad import gui_animations

    for path in gui_animations.write_all(args.out):
        print(path)
    return 0


def _freecad_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    command.poses_file(p)
    command.out_folder(p)


def _freecad(args: argparse.Namespace) -> int:
    from armature.freecad import fcstd

    for path in fcstd.write(args.model, args.out, args.poses):
        print(path)
    return 0


def _clean_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="the exports folder (default exports/)")
    p.add_argument("--dry-run", action="store_true", help="only list what would be removed")


def _clean(args: argparse.Namespace) -> int:
    from armature import paths
    from armature.exports import clean

    folder = args.out if args.out is not None else paths.EXPORTS_DIR
    found = clean.clean(folder, dry_run=args.dry_run)
    print("\n".join(clean.report(folder, found, dry_run=args.dry_run)))
    return 0


COMMANDS = (
    Command("plan", "check an export request; print the models that have the pose", _plan_arguments, _plan),
    Command("export", "write the posed model's STL and 3MF from both implementations", _export_arguments, _export),
    Command(
        "gltf",
        "write a still pose as glTF (<model>-<pose>.glb): the tree's hierarchy, no animation",
        _gltf_arguments,
        _gltf,
    ),
    Command(
        "animate",
        "write an animation as an animated glTF (<model>-<animation>.glb), or as an OpenSCAD file driven by $t "
        "(--scad)",
        _animate_arguments,
        _animate,
    ),
    Command(
        "scad-animations",
        "write every model's OpenSCAD animation files (scad/animations/<model>-<animation>.scad)",
        _scad_animations_arguments,
        _scad_animations,
    ),
    Command(
        "freecad",
        "write the model as a parametric FreeCAD document, DIR/<model>.FCStd, posed by its Pose sheet "
        "(a scene: <model>-count<N>.FCStd per count)",
        _freecad_arguments,
        _freecad,
    ),
    Command(
        "clean",
        "remove the exports (and left-over work files) the kit wrote in a folder, nothing else",
        _clean_arguments,
        _clean,
    ),
)
