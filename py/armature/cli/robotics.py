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
        video_size=runs.video_size(args.video_size),
    )
    print(simulate.format_report(report))
    if args.video:
        from armature.robots import video

        print(f"video: {report.renders[-1]} ({video.describe(report.renders[-1].suffix[1:])})")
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
        "drive the MJCF's servos through an animation in MuJoCo (with feed-forward; on a floor; as a video); "
        "report how far each body is from the kit's tree at every keyframe",
        _simulate_arguments,
        _simulate,
    ),
)
