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
    armature pictures [--model M] [--out DIR] [--fps 8]   every pose to DIR/<model>-<pose>.png, each animation a GIF; removes those of gone poses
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
``ARMATURE_ENGINE`` does (:mod:`armature.scad.engines`).

Exit codes: 0 success; 1 ``compare`` found a mismatch; 2 refused input or a
failed run (the one-line message names the file, the pose and the value).
"""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from armature import models
from armature.hierarchy import poses


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, exit 2, like every other refusal
        self.exit(2, f"{self.prog}: error: {message}\n")


def _model_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("model", help=f"the model: {', '.join(models.names())}")


def _poses_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--poses", type=Path, metavar="FILE", help="take the parameter sets from FILE instead of poses/<model>.json"
    )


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
    p.add_argument(
        "--engine",
        choices=("manifold", "cgal"),
        default=None,
        help="the OpenSCAD backend: manifold (fast, OpenSCAD 2025) or cgal (2021.01's, the GUI's); "
        "default $ARMATURE_ENGINE, else the fastest found",
    )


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
    p.add_argument(
        "--deflection",
        type=_deflection,
        default=None,
        metavar="MM",
        help="how far build123d's exported facets may lie from the exact surface, mm "
        "(default 0.1, the exports' own: within twice OpenSCAD's triangle count; "
        "0.02 is the comparison's mesh)",
    )
    _engine_arg(p)
    p.add_argument(
        "--format",
        default="stl,3mf",
        metavar="LIST",
        help="comma list of stl, 3mf, step, glb (default stl,3mf; OpenSCAD writes no STEP; glb: the tree, <model>-<pose>.glb)",
    )

    p = sub.add_parser(
        "freecad",
        help="write the model as a parametric FreeCAD document, DIR/<model>.FCStd, "
        "posed by its Pose sheet (a scene: <model>-count<N>.FCStd per count)",
    )
    _model_arg(p)
    _poses_arg(p)
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="output folder (default exports/)")

    p = sub.add_parser("urdf", help="write the model's URDF: links, joints, limits and inertials, meshes in metres")
    _model_arg(p)
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="write DIR/<model>/<model>.urdf and DIR/<model>/meshes/ (default exports/urdf)",
    )

    p = sub.add_parser("mjcf", help="write the model's MuJoCo model: bodies, joints, servos, inertials, meshes")
    _model_arg(p)
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="write DIR/<model>/<model>.xml and DIR/<model>/meshes/ (default exports/mjcf)",
    )

    p = sub.add_parser(
        "simulate",
        help="drive the MJCF's servos through an animation in MuJoCo; report how far "
        "each body is from the kit's tree at every keyframe",
    )
    _model_arg(p)
    p.add_argument("animation", help="the animation (armature animations MODEL)")
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="write DIR/<model>-<anim>.csv and .png there (default exports/simulation)",
    )
    p.add_argument(
        "--poses", type=Path, default=None, metavar="FILE", help="the pose file (default poses/<model>.json)"
    )
    p.add_argument("--fps", type=float, default=24.0, help="rows of the CSV per second, as the glTF's frames (24)")
    p.add_argument(
        "--settle", type=float, default=1.0, metavar="S", help="seconds the last pose is held after the animation (1)"
    )
    p.add_argument(
        "--render",
        action="store_true",
        help="also render each keyframe offscreen, DIR/<model>-<anim>-<i>-<pose>.png (MUJOCO_GL=egl/osmesa)",
    )

    p = _posed_parser(sub, "tree", "the model's tree: each node with its local and world matrix")
    p.add_argument(
        "--traversal",
        choices=("recursive", "stack"),
        default="recursive",
        help="which traversal computes the world matrices (they agree)",
    )

    p = _posed_parser(sub, "table", "the linear model table: symbol, scale, rotate, translate per instance")
    p.add_argument(
        "--source",
        choices=("python", "openscad"),
        default="python",
        help="read the matrices from the Python tree or from OpenSCAD's evaluated tree",
    )
    _engine_arg(p)

    p = sub.add_parser("render", help="render a pose to PNG with OpenSCAD")
    _model_arg(p)
    p.add_argument("pose", help="the pose (parameter set)")
    _poses_arg(p)
    p.add_argument("--out", type=Path, required=True, metavar="FILE.png", help="the PNG to write")
    p.add_argument("--view", default="iso", help="front, side or iso (default)")
    p.add_argument("--size", default="480x480", help="WIDTHxHEIGHT in pixels")
    _engine_arg(p)

    p = sub.add_parser(
        "pictures",
        help="render every pose of every model (or --model) to DIR/<model>-<pose>.png, "
        "every animation to DIR/<model>-<animation>.gif, the symbol set to "
        "DIR/symbols.png, and remove the "
        "pictures of poses that no longer exist",
    )
    p.add_argument("--model", help="only this model")
    p.add_argument("--out", type=Path, default=Path("docs/pictures"), metavar="DIR")
    p.add_argument("--view", default="iso", help="front, side or iso (default)")
    p.add_argument("--size", default="360x360", help="WIDTHxHEIGHT in pixels")
    p.add_argument(
        "--fps", type=float, default=8.0, help="the animations' GIFs: frames per second (default 8, the README's)"
    )
    _engine_arg(p)

    p = sub.add_parser("compare", help="compare OpenSCAD's and build123d's meshes, part by part")
    _model_arg(p)
    p.add_argument("pose", nargs="?", help="the pose (default: every pose of the file)")
    _poses_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON")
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
    _engine_arg(p)
    p.add_argument(
        "--with",
        dest="with_side",
        choices=("build123d", "freecad"),
        default="build123d",
        help="the side held against OpenSCAD's: build123d (default), or FreeCAD's posed document "
        "(armature freecad; its parts where FreeCAD's expressions put them)",
    )

    p = sub.add_parser("engines", help="the OpenSCAD engines found (version, Manifold or CGAL) and which one renders")
    p.add_argument("--json", action="store_true", help="print JSON")

    p = sub.add_parser(
        "clean", help="remove the exports (and left-over work files) the kit wrote in a folder, nothing else"
    )
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="the exports folder (default exports/)")
    p.add_argument("--dry-run", action="store_true", help="only list what would be removed")
    p = sub.add_parser("animations", help="the animations of a model, checked, with their keyframes")
    _model_arg(p)
    _poses_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON")

    p = sub.add_parser(
        "animate",
        help="write an animation as an animated glTF (<model>-<animation>.glb), "
        "or as an OpenSCAD file driven by $t (--scad)",
    )
    _model_arg(p)
    p.add_argument("animation", help="the animation")
    _poses_arg(p)
    p.add_argument("--fps", type=float, default=24.0, help="frames per second of the glTF's samples (default 24)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="output folder (default exports/)")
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
    p = sub.add_parser("preview", help="render an animation frame by frame with OpenSCAD into an animated GIF")
    _model_arg(p)
    p.add_argument("animation", help="the animation")
    _poses_arg(p)
    p.add_argument("--out", type=Path, required=True, metavar="FILE.gif", help="the GIF to write")
    p.add_argument("--fps", type=float, default=8.0, help="frames per second (default 8)")
    p.add_argument("--size", default="240x240", help="WIDTHxHEIGHT in pixels")

    p = sub.add_parser(
        "gltf", help="write a still pose as glTF (<model>-<pose>.glb): the tree's hierarchy, no animation"
    )
    _model_arg(p)
    p.add_argument("pose", help="the pose (parameter set)")
    _poses_arg(p)
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="output folder (default exports/)")

    p = sub.add_parser(
        "scad-animations",
        help="write every model's OpenSCAD animation files (scad/animations/<model>-<animation>.scad)",
    )
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="output folder (default scad/animations/)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    from armature import atomic
    from armature.cli import commands
    from armature.errors import ArmatureError
    from armature.scad import engine_choice, openscad
    from armature.scad.openscad import OpenSCADError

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
        code = commands.COMMANDS[args.command](args)
        if stopped:
            raise atomic.Cancelled("stopped")
        return code
    except atomic.Cancelled:
        signum = stopped[0] if stopped else signal.SIGTERM
        print(f"armature: stopped by signal {signum}; exports left as they were", file=sys.stderr)
        return 128 + signum
    except ArmatureError as exc:  # the kit's own: its line, its exit code (a refused write: 1)
        print(f"armature: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except (poses.PoseError, OpenSCADError, KeyError, ValueError, OSError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else str(exc)
        print(f"armature: error: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
