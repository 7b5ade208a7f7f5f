"""The subcommands for robot tools: ``urdf``, ``mjcf``, ``simulate``."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

from armature.cli import command
from armature.cli.command import Command


def _robot_file(name: str, suffix: str, help: str, write: Callable[[str, Path | None], Path]) -> Command:
    """The subcommand ``name`` writing a robot's file of ``suffix`` and its meshes with ``write(model, out)``
    (``urdf`` and ``mjcf``: one shape, two formats)."""

    def arguments(p: argparse.ArgumentParser) -> None:
        command.model(p)
        p.add_argument(
            "--out",
            type=Path,
            default=None,
            metavar="DIR",
            help=f"write DIR/<model>/<model>{suffix} and DIR/<model>/meshes/ (default exports/{name})",
        )

    def run(args: argparse.Namespace) -> int:
        print(write(args.model, args.out))
        return 0

    return Command(name, help, arguments, run)


def _urdf(model: str, out: Path | None) -> Path:
    from armature.robots import urdf

    return urdf.write(model, out)


def _mjcf(model: str, out: Path | None) -> Path:
    from armature.robots import mjcf

    return mjcf.write(model, out)


def _simulate_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    p.add_argument("animation", help="the animation (armature animations MODEL), or a pose held still --settle seconds")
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
    p.add_argument(
        "--no-feedforward",
        dest="feedforward",
        action="store_false",
        help="the servos' position targets alone, without the velocity and the inverse-dynamics torque",
    )
    p.add_argument(
        "--floor", action="store_true", help="the root free on a floor: the car rolls on its wheels, a figure stands"
    )
    p.add_argument(
        "--video",
        nargs="?",
        const="auto",
        default=None,
        choices=("auto", "mp4", "webp", "gif"),
        help="also write DIR/<model>-<anim>.mp4 (auto: mp4 where ffmpeg is on PATH, else an animated WebP)",
    )
    p.add_argument(
        "--video-size", default="640x480", metavar="WxH", help="the video's width and height in pixels (640x480)"
    )


def _simulate(args: argparse.Namespace) -> int:
    from armature.robots import runs, simulate

    report = runs.run_command(
        args.model,
        args.animation,
        args.out,
        poses_file=args.poses,
        fps=args.fps,
        settle=args.settle,
        render=args.render,
        feedforward=args.feedforward,
        on_floor=args.floor,
        video_format=args.video,
        video_size=command.size(args.video_size, "--video-size"),
    )
    print(simulate.format_report(report))
    if args.video:
        from armature.robots import video

        print(f"video: {report.renders[-1]} ({video.describe(report.renders[-1].suffix[1:])})")
    return 0


COMMANDS = (
    _robot_file(
        "urdf", ".urdf", "write the model's URDF: links, joints, limits and inertials, meshes in metres", _urdf
    ),
    _robot_file("mjcf", ".xml", "write the model's MuJoCo model: bodies, joints, servos, inertials, meshes", _mjcf),
    Command(
        "simulate",
        "drive the MJCF's servos through an animation in MuJoCo (with feed-forward; on a floor; as a video); "
        "report how far each body is from the kit's tree at every keyframe",
        _simulate_arguments,
        _simulate,
    ),
)
