"""The ``armature`` command line.

::

    armature joints MODEL [--json]              name, range and default of each joint
    armature poses MODEL [--poses FILE] [--json] the poses of a model and their values
    armature poses MODEL --from F.FCStd [--json] [--write]   the poses of a FreeCAD document's Pose sheet
    armature plan POSE [--model M] [--poses F]  the models that have POSE (checked), one a line
    armature export MODEL POSE [--poses F] [--out DIR] [--only openscad|build123d] [--format stl,3mf,step,glb]
    armature urdf MODEL [--out DIR]             DIR/<model>/<model>.urdf and meshes/<symbol>.stl
    armature mjcf MODEL [--out DIR]             DIR/<model>/<model>.xml (MuJoCo) and meshes/<symbol>.stl
    armature simulate MODEL ANIM [--out DIR] [--fps N] [--settle S] [--render]   MuJoCo tracks the animation
    armature tree MODEL --pose P [--json]       the tree, each node's local and world matrix
    armature table MODEL --pose P [--json] [--source python|openscad]   the linear model table
    armature render MODEL POSE --out F.png [--view front|side|iso]
    armature pictures [--model M] [--out DIR]   every pose to DIR/<model>-<pose>.png; removes those of gone poses
    armature compare MODEL [POSE] [--poses F] [--json] [--whole openscad|parts|none] [--report DIR] [--with freecad]
    armature freecad MODEL [--out DIR] [--poses F]   DIR/<model>.FCStd, posed by its Pose sheet (docs/freecad-document.md)
    armature clean [--out DIR] [--dry-run]      remove the kit's exports from DIR, nothing else
    armature engines [--json]                   the OpenSCAD engines found, and which one renders
    armature animations MODEL [--poses F] [--json]   the animations of a model and their keyframes
    armature preview MODEL ANIM --out F.gif [--fps 8] [--size 240x240]   an animated GIF, by OpenSCAD
    armature gltf MODEL POSE [--poses F] [--out DIR]   a still pose as <model>-<pose>.glb
    armature scad-animations [--out DIR]        scad/animations/<model>-<anim>.scad, played by $t
    armature animate MODEL ANIM [--fps N] [--out DIR] [--scad F.scad] [--frames] [--poses F]   <model>-<anim>.glb

The commands that run OpenSCAD (export, table --source openscad, render,
pictures, compare) take ``--engine manifold|cgal``, as
``ARMATURE_ENGINE`` does (:mod:`armature.engines`).

Exit codes: 0 success; 1 ``compare`` found a mismatch; 2 refused input or a
failed run (the one-line message names the file, the pose and the value).
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
from pathlib import Path
from typing import NoReturn, Sequence

from armature import joints, models, poses


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, exit 2, like every other refusal
        self.exit(2, f"{self.prog}: error: {message}\n")


def _model_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("model", help=f"the model: {', '.join(models.names())}")


def _poses_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--poses", type=Path, metavar="FILE",
                   help="take the parameter sets from FILE instead of poses/<model>.json")


def _deflection(text: str) -> float:
    """``--deflection``: a number of millimetres, 0.001 to 5."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--deflection {text!r}: not a number of millimetres") from None
    if not 0.001 <= value <= 5:
        raise argparse.ArgumentTypeError(f"--deflection {text!r}: give 0.001 to 5 mm")
    return value


def _engine_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--engine", choices=("manifold", "cgal"), default=None,
                   help="the OpenSCAD backend: manifold (fast, OpenSCAD 2025) or cgal (2021.01's, the GUI's); "
                        "default $ARMATURE_ENGINE, else the fastest found")


def _posed_parser(sub, name: str, help: str) -> argparse.ArgumentParser:
    """A sub-command that takes MODEL --pose P [--poses F] [--json]."""
    p = sub.add_parser(name, help=help)
    _model_arg(p)
    p.add_argument("--pose", required=True, help="the pose (parameter set)")
    _poses_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    return p


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``armature``."""
    parser = _Parser(prog="armature", description="Armature: articulated models in OpenSCAD and build123d.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    p: argparse.ArgumentParser

    p = sub.add_parser("joints", help="name, range and default of each joint of a model")
    _model_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON")

    p = sub.add_parser("poses", help="the poses of a model, checked, with their values")
    _model_arg(p)
    _poses_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--from", dest="from_fcstd", type=Path, metavar="FILE.FCStd",
                   help="read the poses from the Pose sheet of a FreeCAD document (armature freecad) instead")
    p.add_argument("--write", action="store_true",
                   help="with --from: merge them into the pose file (poses/<model>.json, or --poses), atomically")

    p = sub.add_parser("plan", help="check an export request; print the models that have the pose")
    p.add_argument("pose", help="the pose (parameter set)")
    p.add_argument("--model", help="only this model")
    _poses_arg(p)

    p = sub.add_parser("export", help="write the posed model's STL and 3MF from both implementations")
    _model_arg(p)
    p.add_argument("pose", help="the pose (parameter set)")
    _poses_arg(p)
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="output folder (default exports/)")
    p.add_argument("--only", choices=("openscad", "build123d"), help="one implementation only")
    p.add_argument("--deflection", type=_deflection, default=None, metavar="MM",
                   help="how far build123d's exported facets may lie from the exact surface, mm "
                        "(default 0.1, the exports' own: within twice OpenSCAD's triangle count; "
                        "0.02 is the comparison's mesh)")
    _engine_arg(p)
    p.add_argument("--format", default="stl,3mf", metavar="LIST",
                   help="comma list of stl, 3mf, step, glb (default stl,3mf; OpenSCAD writes no STEP; glb: the tree, <model>-<pose>.glb)")

    p = sub.add_parser("freecad", help="write the model as a parametric FreeCAD document, DIR/<model>.FCStd, "
                                       "posed by its Pose sheet (a scene: <model>-count<N>.FCStd per count)")
    _model_arg(p)
    _poses_arg(p)
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="output folder (default exports/)")

    p = sub.add_parser("urdf", help="write the model's URDF: links, joints, limits and inertials, meshes in metres")
    _model_arg(p)
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="write DIR/<model>/<model>.urdf and DIR/<model>/meshes/ (default exports/urdf)")

    p = sub.add_parser("mjcf", help="write the model's MuJoCo model: bodies, joints, servos, inertials, meshes")
    _model_arg(p)
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="write DIR/<model>/<model>.xml and DIR/<model>/meshes/ (default exports/mjcf)")

    p = sub.add_parser("simulate", help="drive the MJCF's servos through an animation in MuJoCo; report how far "
                                        "each body is from the kit's tree at every keyframe")
    _model_arg(p)
    p.add_argument("animation", help="the animation (armature animations MODEL)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="write DIR/<model>-<anim>.csv and .png there (default exports/simulation)")
    p.add_argument("--poses", type=Path, default=None, metavar="FILE",
                   help="the pose file (default poses/<model>.json)")
    p.add_argument("--fps", type=float, default=24.0, help="rows of the CSV per second, as the glTF's frames (24)")
    p.add_argument("--settle", type=float, default=1.0, metavar="S",
                   help="seconds the last pose is held after the animation (1)")
    p.add_argument("--render", action="store_true",
                   help="also render each keyframe offscreen, DIR/<model>-<anim>-<i>-<pose>.png (MUJOCO_GL=egl/osmesa)")

    p = _posed_parser(sub, "tree", "the model's tree: each node with its local and world matrix")
    p.add_argument("--traversal", choices=("recursive", "stack"), default="recursive",
                   help="which traversal computes the world matrices (they agree)")

    p = _posed_parser(sub, "table", "the linear model table: symbol, scale, rotate, translate per instance")
    p.add_argument("--source", choices=("python", "openscad"), default="python",
                   help="read the matrices from the Python tree or from OpenSCAD's evaluated tree")
    _engine_arg(p)

    p = sub.add_parser("render", help="render a pose to PNG with OpenSCAD")
    _model_arg(p)
    p.add_argument("pose", help="the pose (parameter set)")
    _poses_arg(p)
    p.add_argument("--out", type=Path, required=True, metavar="FILE.png", help="the PNG to write")
    p.add_argument("--view", default="iso", help="front, side or iso (default)")
    p.add_argument("--size", default="480x480", help="WIDTHxHEIGHT in pixels")
    _engine_arg(p)

    p = sub.add_parser("pictures", help="render every pose of every model (or --model) to DIR/<model>-<pose>.png, "
                                        "every animation to DIR/<model>-<animation>.gif, the symbol set to "
                                        "DIR/symbols.png, and remove the "
                                        "pictures of poses that no longer exist")
    p.add_argument("--model", help="only this model")
    p.add_argument("--out", type=Path, default=Path("docs/pictures"), metavar="DIR")
    p.add_argument("--view", default="iso", help="front, side or iso (default)")
    p.add_argument("--size", default="360x360", help="WIDTHxHEIGHT in pixels")
    _engine_arg(p)

    p = sub.add_parser("compare", help="compare OpenSCAD's and build123d's meshes, part by part")
    _model_arg(p)
    p.add_argument("pose", nargs="?", help="the pose (default: every pose of the file)")
    _poses_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--whole", choices=("auto", "openscad", "parts", "none"), default="auto",
                   help="compare the whole model against OpenSCAD's own render of it, against the union of "
                        "OpenSCAD's placed symbol meshes (fast; a scene instance pose by instance pose), or not "
                        "at all; auto (default): openscad for a model, parts for a scene")
    p.add_argument("--report", type=Path, metavar="DIR",
                   help="also write DIR/report.md, DIR/report.json and a picture of each part out of "
                        "tolerance, DIR/<model>-<pose>-<part>.png")
    _engine_arg(p)
    p.add_argument("--with", dest="with_side", choices=("build123d", "freecad"), default="build123d",
                   help="the side held against OpenSCAD's: build123d (default), or FreeCAD's posed document "
                        "(armature freecad; its parts where FreeCAD's expressions put them)")

    p = sub.add_parser("engines", help="the OpenSCAD engines found (version, Manifold or CGAL) and which one renders")
    p.add_argument("--json", action="store_true", help="print JSON")

    p = sub.add_parser("clean", help="remove the exports (and left-over work files) the kit wrote in a folder, "
                                     "nothing else")
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="the exports folder (default exports/)")
    p.add_argument("--dry-run", action="store_true", help="only list what would be removed")
    p = sub.add_parser("animations", help="the animations of a model, checked, with their keyframes")
    _model_arg(p)
    _poses_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON")

    p = sub.add_parser("animate", help="write an animation as an animated glTF (<model>-<animation>.glb), "
                                       "or as an OpenSCAD file driven by $t (--scad)")
    _model_arg(p)
    p.add_argument("animation", help="the animation")
    _poses_arg(p)
    p.add_argument("--fps", type=float, default=24.0, help="frames per second of the glTF's samples (default 24)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="output folder (default exports/)")
    p.add_argument("--scad", type=Path, metavar="FILE.scad",
                   help="write the OpenSCAD animation file (View > Animate in the GUI) instead of the glTF")
    p.add_argument("--frames", action="store_true",
                   help="also write every frame's STL and 3MF from both implementations "
                        "(<model>-<animation>_f<i>-<implementation>.<ext>) and compare them like poses: "
                        "every frame's world matrices, the meshes of the first, middle and last; exit 1 on a mismatch")
    p = sub.add_parser("preview", help="render an animation frame by frame with OpenSCAD into an animated GIF")
    _model_arg(p)
    p.add_argument("animation", help="the animation")
    _poses_arg(p)
    p.add_argument("--out", type=Path, required=True, metavar="FILE.gif", help="the GIF to write")
    p.add_argument("--fps", type=float, default=8.0, help="frames per second (default 8)")
    p.add_argument("--size", default="240x240", help="WIDTHxHEIGHT in pixels")

    p = sub.add_parser("gltf", help="write a still pose as glTF (<model>-<pose>.glb): the tree's hierarchy, "
                                    "no animation")
    _model_arg(p)
    p.add_argument("pose", help="the pose (parameter set)")
    _poses_arg(p)
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="output folder (default exports/)")

    p = sub.add_parser("scad-animations", help="write every model's OpenSCAD animation files "
                                               "(scad/animations/<model>-<animation>.scad)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="output folder (default scad/animations/)")
    return parser


def _cmd_preview(args: argparse.Namespace) -> int:
    from armature import animation, preview

    anim = animation.resolve(args.model, args.animation, args.poses)
    print(preview.write_gif(anim, args.out, args.fps, _size(args.size)))
    return 0


def _cmd_gltf(args: argparse.Namespace) -> int:
    from armature import gltf, paths

    pose = poses.resolve(args.model, args.pose, args.poses)
    out = args.out if args.out is not None else paths.EXPORTS_DIR
    print(gltf.write_pose(args.model, pose, out / f"{args.model}-{args.pose}.glb"))
    return 0


def _cmd_scad_animations(args: argparse.Namespace) -> int:
    from armature import animation_scad

    for path in animation_scad.write_all(args.out):
        print(path)
    return 0


def _cmd_animations(args: argparse.Namespace) -> int:
    from armature import animation

    table = animation.resolve_all(args.model, args.poses)
    if args.json:
        print(json.dumps([a.as_dict() for a in table.values()], indent=2))
        return 0
    for name, anim in table.items():
        keys = ", ".join(f"{k.pose}@{k.time:g}s {k.easing}" for k in anim.keyframes)
        print(f"{name:<16}{anim.duration:>6g} s  {keys}")
    return 0


def _cmd_animate(args: argparse.Namespace) -> int:
    from armature import animation

    anim = animation.resolve(args.model, args.animation, args.poses)
    animation.sample_times(anim.duration, args.fps)  # a bad --fps is refused before build123d loads
    if args.scad is not None:
        from armature import animation_scad

        print(animation_scad.write(anim, args.scad))
        return 0
    from armature import gltf, paths

    out = args.out if args.out is not None else paths.EXPORTS_DIR
    print(gltf.write_animation(anim, out / f"{anim.model}-{anim.name}.glb", args.fps))
    if not args.frames:
        return 0
    from armature import animation_frames

    every = animation_frames.frames(anim, args.fps)
    for i, frame in enumerate(every, start=1):
        if sys.stderr.isatty():
            print(f"\rframe {i}/{len(every)}", end="", file=sys.stderr, flush=True)
        from armature import export

        for path in export.export(export.Plan(anim.model, frame.name, frame.pose, anim.path), out):
            print(path)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    errors = animation_frames.matrix_errors(anim, args.fps)
    worst = max(range(len(errors)), key=errors.__getitem__)
    matrices_ok = errors[worst] <= 2e-3
    print(f"world matrices of {len(errors)} frames: largest difference {errors[worst]:.6f} "
          f"(frame {worst}) {'ok' if matrices_ok else 'MISMATCH'}")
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
        from armature import fcstd_poses

        table = fcstd_poses.read(args.model, args.from_fcstd)
        if args.write:
            print(f"wrote {fcstd_poses.merge(args.model, table, args.poses)}", file=sys.stderr)
    else:
        table = poses.resolve_all(args.model, args.poses)
    if args.json:
        print(json.dumps(table, indent=2))
        return 0
    for name, pose in table.items():
        print(f"{name:<14}" + "  ".join(f"{k}={v:g}" for k, v in pose.items()))
    return 0


def _cmd_plan(args: argparse.Namespace) -> int:
    from armature import export

    for job in export.plan(args.pose, args.model, args.poses):
        print(job.model)
    return 0


def _cmd_export(args: argparse.Namespace) -> int:
    from armature import engine_choice, export

    formats = export.parse_formats(args.format)
    (job,) = export.plan(args.pose, args.model, args.poses)
    impls = (args.only,) if args.only else export.IMPLEMENTATIONS
    if "openscad" in impls:
        engine_choice.choose("mesh")  # no engine for it: one line before any folder is made
    for path in export.export(job, args.out, impls, formats, export.deflection(args.deflection)):
        print(path)
    return 0


def _cmd_freecad(args: argparse.Namespace) -> int:
    from armature import fcstd

    for path in fcstd.write(args.model, args.out, args.poses):
        print(path)
    return 0


def _cmd_urdf(args: argparse.Namespace) -> int:
    from armature import urdf

    print(urdf.write(args.model, args.out))
    return 0


def _cmd_mjcf(args: argparse.Namespace) -> int:
    from armature import mjcf

    print(mjcf.write(args.model, args.out))
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    from armature import simulate

    print(simulate.format_report(simulate.run_command(args.model, args.animation, args.out, poses_file=args.poses,
                                                      fps=args.fps, settle=args.settle, render=args.render)))
    return 0


def _cmd_tree(args: argparse.Namespace) -> int:
    from armature import tree

    root = models.get(args.model).build(poses.resolve(args.model, args.pose, args.poses))
    if args.json:
        print(json.dumps(tree.describe(root, args.traversal), indent=2))
    else:
        print(tree.format_tree(root, args.traversal))
    return 0


def _cmd_table(args: argparse.Namespace) -> int:
    from armature import table

    pose = poses.resolve(args.model, args.pose, args.poses)
    rows = table.openscad_table(args.model, pose) if args.source == "openscad" \
        else table.python_table(args.model, pose)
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
    from armature import pictures

    print(pictures.render(args.model, args.pose, args.out, args.view, _size(args.size), args.poses))
    return 0


def _cmd_pictures(args: argparse.Namespace) -> int:
    from armature import pictures

    from armature import animation, preview

    chosen = [args.model] if args.model else list(models.names())
    for model in chosen:
        for pose in poses.available(model):
            out = args.out / pictures.picture_name(model, pose)
            print(pictures.render(model, pose, out, args.view, _size(args.size)))
        for anim in animation.resolve_all(model).values():
            print(preview.write_gif(anim, args.out / f"{model}-{anim.name}.gif"))
    if not args.model:
        print(pictures.symbols(args.out / "symbols.png"))
    for path in pictures.prune(args.out, chosen):
        print(f"removed {path} (no such pose)")
    return 0


def _cmd_compare(args: argparse.Namespace) -> int:
    from armature import compare

    names = [args.pose] if args.pose else poses.available(args.model, args.poses)
    if args.with_side == "freecad":
        from armature import fcstd_compare

        reports = fcstd_compare.compare_freecad(args.model, names, args.poses)
        print(json.dumps([r.as_dict() for r in reports], indent=2) if args.json else
              "\n\n".join(r.table() for r in reports))
        return 0 if all(r.ok for r in reports) else 1
    whole = {"none": None}.get(args.whole, args.whole)  # "auto": compare_pose's own rule
    keep = args.report is not None
    if keep:
        from armature import report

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
    from armature import clean, paths

    folder = args.out if args.out is not None else paths.EXPORTS_DIR
    found = clean.clean(folder, dry_run=args.dry_run)
    print("\n".join(clean.report(folder, found, dry_run=args.dry_run)))
    return 0


def _cmd_engines(args: argparse.Namespace) -> int:
    from armature import engine_choice

    data = engine_choice.report()
    print(json.dumps(data, indent=2) if args.json else engine_choice.format_report(data))
    return 0


_COMMANDS = {"joints": _cmd_joints, "poses": _cmd_poses, "plan": _cmd_plan, "export": _cmd_export,
             "urdf": _cmd_urdf, "mjcf": _cmd_mjcf, "simulate": _cmd_simulate, "freecad": _cmd_freecad,
             "tree": _cmd_tree, "table": _cmd_table, "render": _cmd_render, "pictures": _cmd_pictures,
             "compare": _cmd_compare, "clean": _cmd_clean, "animations": _cmd_animations,
             "animate": _cmd_animate, "scad-animations": _cmd_scad_animations,
             "gltf": _cmd_gltf, "preview": _cmd_preview, "engines": _cmd_engines}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    from armature import atomic, engine_choice, openscad
    from armature.openscad import OpenSCADError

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

    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, stop)
    try:
        engine_choice.select(getattr(args, "engine", None))
        engine_choice.forced()  # a bad ARMATURE_ENGINE: one line, exit 2, before any work
        code = _COMMANDS[args.command](args)
        if stopped:
            raise atomic.Cancelled("stopped")
        return code
    except atomic.Cancelled:
        signum = stopped[0] if stopped else signal.SIGTERM
        print(f"armature: stopped by signal {signum}; exports left as they were", file=sys.stderr)
        return 128 + signum
    except (poses.PoseError, OpenSCADError, KeyError, ValueError, OSError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else str(exc)
        print(f"armature: error: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
