"""The subcommands that render pictures with OpenSCAD: ``render``, ``pictures``, ``preview``."""

from __future__ import annotations

import argparse
from pathlib import Path

from armature import models
from armature.cli import command
from armature.cli.command import Command
from armature.hierarchy import poses


def _render_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    command.pose(p)
    command.poses_file(p)
    p.add_argument("--out", type=Path, required=True, metavar="FILE.png", help="the PNG to write")
    p.add_argument("--view", default="iso", help="front, side or iso (default)")
    p.add_argument("--size", default="480x480", help="WIDTHxHEIGHT in pixels")
    command.engine(p)


def _render(args: argparse.Namespace) -> int:
    from armature.scad import pictures

    print(pictures.render(args.model, args.pose, args.out, args.view, command.size(args.size), args.poses))
    return 0


def _pictures_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--model", help="only this model")
    p.add_argument("--out", type=Path, default=Path("docs/pictures"), metavar="DIR")
    p.add_argument("--view", default="iso", help="front, side or iso (default)")
    p.add_argument("--size", default="360x360", help="WIDTHxHEIGHT in pixels")
    p.add_argument(
        "--fps", type=float, default=8.0, help="the animations' GIFs: frames per second (default 8, the README's)"
    )
    command.engine(p)


def _pictures(args: argparse.Namespace) -> int:
    from armature.hierarchy import animation
    from armature.kinematics import animations
    from armature.scad import pictures, preview

    animation.sample_times(1.0, args.fps)  # a bad --fps is refused before any picture
    chosen = [args.model] if args.model else list(models.names())
    for model in chosen:
        for pose in poses.available(model):
            out = args.out / pictures.picture_name(model, pose)
            print(pictures.render(model, pose, out, args.view, command.size(args.size)))
        for anim in animations.resolve_all(model).values():
            print(preview.write_gif(anim, args.out / f"{model}-{anim.name}.gif", args.fps))
    if not args.model:
        print(pictures.symbols(args.out / "symbols.png"))
    for path in pictures.prune(args.out, chosen):
        print(f"removed {path} (no such pose)")
    return 0


def _preview_arguments(p: argparse.ArgumentParser) -> None:
    command.model(p)
    p.add_argument("animation", help="the animation")
    command.poses_file(p)
    p.add_argument("--out", type=Path, required=True, metavar="FILE.gif", help="the GIF to write")
    p.add_argument("--fps", type=float, default=8.0, help="frames per second (default 8)")
    p.add_argument("--size", default="240x240", help="WIDTHxHEIGHT in pixels")


def _preview(args: argparse.Namespace) -> int:
    from armature.kinematics import animations
    from armature.scad import preview

    anim = animations.resolve(args.model, args.animation, args.poses)
    print(preview.write_gif(anim, args.out, args.fps, command.size(args.size)))
    return 0


COMMANDS = (
    Command("render", "render a pose to PNG with OpenSCAD", _render_arguments, _render),
    Command(
        "pictures",
        "render every pose of every model (or --model) to DIR/<model>-<pose>.png, every animation to "
        "DIR/<model>-<animation>.gif, the symbol set to DIR/symbols.png, and remove the pictures of poses that "
        "no longer exist",
        _pictures_arguments,
        _pictures,
    ),
    Command(
        "preview",
        "render an animation frame by frame with OpenSCAD into an animated GIF",
        _preview_arguments,
        _preview,
    ),
)
