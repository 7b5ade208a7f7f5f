"""armature.animation_scad: the OpenSCAD animation files, played by the real OpenSCAD.

OpenSCAD runs each file with ``--animate N`` (``$t = i / N``) and writes its
evaluated tree per frame; the node markers' world matrices (armature.csg) are
held equal to the kit's tree at the interpolated pose of the same time, for
every model's animation. The same files render their real geometry with no
warning (the runner's ``--hardwarnings`` and WARNING check).
"""

import numpy as np
import pytest

from armature import animation, animation_scad, csg, models
from armature.tree import world_matrices_recursive
from conftest import run_cli

STEPS = 10
MATRIX_ATOL = 1e-4        # the .csg's 6 significant digits
TRANSLATION_ATOL = 2e-3
TRANSLATION_RTOL = 5e-6   # 6 significant digits of a 2000 mm coordinate are 0.01 mm apart

ANIMATIONS = [(m, a) for m in models.names() for a in animation.available(m)]


def test_the_committed_files_are_the_generated_ones(tmp_path):
    written = animation_scad.write_all(tmp_path)
    assert sorted(p.name for p in written) == sorted(animation_scad.file_name(m, a) for m, a in ANIMATIONS)
    committed = sorted(p.name for p in animation_scad.ANIMATIONS_DIR.glob("*.scad"))
    assert committed == sorted(p.name for p in written), "run `make animations` and commit scad/animations/"
    for path in written:
        fresh = animation_scad.source(animation.resolve(*path.stem.split("-")), animation_scad.ANIMATIONS_DIR)
        assert (animation_scad.ANIMATIONS_DIR / path.name).read_text() == fresh, \
            f"scad/animations/{path.name} is stale: run `make animations` and commit it"


@pytest.mark.parametrize("model, name", ANIMATIONS)
def test_openscads_matrices_at_each_t_equal_the_kits(model, name):
    anim = animation.resolve(model, name)
    scad = animation_scad.ANIMATIONS_DIR / animation_scad.file_name(model, name)
    frames = csg.animated_frames(scad, STEPS)
    build = models.get(model).build
    assert len(frames) == STEPS
    moved = False
    for i, theirs in enumerate(frames):
        t = (i / STEPS) * anim.duration     # OpenSCAD's $t times the duration, as the file computes it
        ours = world_matrices_recursive(build(anim.pose_at(t)))
        assert list(theirs) == list(ours), i
        for node, frame in theirs.items():
            np.testing.assert_allclose(frame.matrix[:3, :3], ours[node][:3, :3], atol=MATRIX_ATOL,
                                       err_msg=f"frame {i} (t = {t:g} s) {node}")
            np.testing.assert_allclose(frame.matrix[:3, 3], ours[node][:3, 3], atol=TRANSLATION_ATOL,
                                       rtol=TRANSLATION_RTOL, err_msg=f"frame {i} (t = {t:g} s) {node}")
        if i and any(not np.allclose(theirs[n].matrix, frames[0][n].matrix, atol=1e-3) for n in theirs):
            moved = True
    assert moved, "nothing moves in OpenSCAD's animation"


@pytest.mark.parametrize("model, name", ANIMATIONS)
def test_the_file_renders_its_geometry_without_a_warning(model, name):
    """Every module with its real geometry (show_frames off), two frames."""
    scad = animation_scad.ANIMATIONS_DIR / animation_scad.file_name(model, name)
    texts = csg.animated_trees(scad, 2, {"show_frames": False})
    assert len(texts) == 2 and all("cylinder(" in t or "cube(" in t for t in texts)


def test_a_frame_of_openscad_eased_otherwise_is_found(tmp_path):
    """One keyframe's time shifted by 10 % in the OpenSCAD file only: the matrices differ."""
    anim = animation.resolve("robot_arm", "pick_and_place")
    k = anim.keyframes[2]
    shifted = animation.Animation(anim.model, anim.name, (*anim.keyframes[:2], animation.Keyframe(
        k.pose, k.time * 1.1, k.easing), *anim.keyframes[3:]), anim.poses, anim.path)
    frames = csg.animated_frames(animation_scad.write(shifted, tmp_path / "shifted.scad"), STEPS)
    build = models.get("robot_arm").build
    worst = 0.0
    for i, theirs in enumerate(frames):
        ours = world_matrices_recursive(build(anim.pose_at(i / STEPS * anim.duration)))
        worst = max(worst, max(np.abs(theirs[n].matrix[:3, 3] - ours[n][:3, 3]).max() for n in ours))
    assert worst > 1.0, worst


def test_the_cli_writes_one_file(tmp_path):
    out = tmp_path / "arm.scad"
    proc = run_cli("animate", "robot_arm", "pick_and_place", "--scad", str(out))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == str(out)
    text = out.read_text()
    assert "include <" in text and "armature_animate(" in text and "$t * 4.6" in text
