"""The subcommands for robot tools: ``urdf``, ``mjcf``, ``simulate``."""

from __future__ import annotations

import argparse
from pathlib import Path

from armature.cli import command
from armature.cli.command import Command


def _urdf_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="write DIR/<model>/<model>.urdf and DIR/<model>/meshes/ (default exports/urdf)",
    )


def _urdf(args: argparse.Namespace) -> int:
    from armature.robots import urdf

    print(urdf.write(args.model, args.out))
    return 0


def _mjcf_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="write DIR/<model>/<model>.xml and DIR/<model>/meshes/ (default exports/mjcf)",
    )


def _mjcf(args: argparse.Namespace) -> int:
    from armature.robots import mjcf

    print(mjcf.write(args.model, args.out))
    return 0


def _simulate_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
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


def _simulate(args: argparse.Namespace) -> int:
    from armature.robots import simulate

    report = simulate.run_command(
        args.model,
        args.animation,
        args.out,
        poses_file=args.poses,
        fps=args.fps,
        settle=args.settle,
        render=args.render,
    )
    print(simulate.format_report(report))
    return 0


COMMANDS = (
    Command(
        "urdf", "write the model's URDF: links, joints, limits and inertials, meshes in metres", _urdf_arguments, _urdf
    ),
    Command(
        "mjcf", "write the model's MuJoCo model: bodies, joints, servos, inertials, meshes", _mjcf_arguments, _mjcf
    ),
    Command(
        "simulate",
        "drive the MJCF's servos through an animation in MuJoCo; report how far each body is from the kit's tree "
        "at every keyframe",
        _simulate_arguments,
        _simulate,
    ),
)
