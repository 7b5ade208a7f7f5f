"""armature.scad.preview: an animation as a GIF, rendered by the real OpenSCAD, assembled by Pillow."""

import numpy as np
from PIL import GifImagePlugin, Image

from armature.hierarchy import animation
from armature.scad import preview

from conftest import run_cli


def test_a_preview_gif_moves(tmp_path):
    out = tmp_path / "arm.gif"
    proc = run_cli("preview", "robot_arm", "pick_and_place", "--fps", "2", "--size", "120x120", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == str(out) and sorted(p.name for p in tmp_path.iterdir()) == ["arm.gif"]
    anim = animation.resolve("robot_arm", "pick_and_place")
    gif = Image.open(out)
    assert isinstance(gif, GifImagePlugin.GifImageFile) and gif.size == (120, 120)
    assert gif.n_frames == len(preview.frame_times(anim, 2)) == 11
    frames = []
    for i in range(gif.n_frames):
        gif.seek(i)
        frames.append(np.asarray(gif.convert("L"), dtype=int))
    # something is drawn, and it moves: the pick frame (t = 1 s) differs from the first
    assert (frames[0] < 200).sum() > 200
    assert np.abs(frames[2] - frames[0]).sum() > 1000
    # the animation ends where it began (rest): the last frame is the first
    assert np.abs(frames[-1] - frames[0]).max() == 0
