"""armature.scad.gui_animations: the OpenSCAD animation files, played by the real OpenSCAD.

OpenSCAD runs each file with ``--animate N`` (``$t = i / N``) and writes its
evaluated tree per frame; the node markers' world matrices (armature.scad.csg) are
held equal to the kit's tree at the interpolated pose of the same time, for
every model's animation. The same files render their real geometry with no
warning (the runner's ``--hardwarnings`` and WARNING check).
"""

import numpy as np
import pytest

from armature import models
from armature.hierarchy import animation
from armature.hierarchy.tree import world_matrices_recursive
from armature.kinematics import animations
from armature.scad import csg, gui_animations

from conftest import ROOT, run_cli, suite_animation, suite_poses

STEPS = 10
MATRIX_ATOL = 1e-4  # the .csg's 6 significant digits
TRANSLATION_ATOL = 2e-3
TRANSLATION_RTOL = 5e-6  # 6 significant digits of a 2000 mm coordinate are 0.01 mm apart

ANIMATIONS = [(m, a) for m in models.names() for a in animation.available(m)]


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    """Every animation's file as ``make animations`` writes it, written to a
    temporary folder: <file name> -> path."""
    return {p.name: p for p in gui_animations.write_all(tmp_path_factory.mktemp("animations"))}


def test_the_generated_files_are_every_animations_and_not_in_git(generated):
    """scad/animations/ is generated (``make animations``, which ``make test``
    and ``make pictures`` run first), git-ignored, never committed by hand:
    a new model's commit is its three files and its link. Files there now
    must be the fresh ones (make wrote them; a stale one says to run it)."""
    import subprocess

    assert sorted(generated) == sorted(gui_animations.file_name(m, a) for m, a in ANIMATIONS)
    probe = gui_animations.ANIMATIONS_DIR / "any_model-any_animation.scad"
    ignored = subprocess.run(["git", "check-ignore", "-q", str(probe)], cwd=ROOT, stdin=subprocess.DEVNULL)
    assert ignored.returncode == 0, "scad/animations/*.scad must be git-ignored (make animations writes them)"
    tracked = subprocess.run(["git", "ls-files", "scad/animations"], cwd=ROOT, capture_output=True, text=True)
    assert tracked.stdout.strip() in ("", "scad/animations/.gitignore"), tracked.stdout
    for path in gui_animations.ANIMATIONS_DIR.glob("*.scad"):
        assert path.name in generated, f"scad/animations/{path.name}: no such animation; run `make animations`"
        fresh = gui_animations.source(animations.resolve(*path.stem.split("-", 1)), gui_animations.ANIMATIONS_DIR)
        assert path.read_text() == fresh, f"scad/animations/{path.name} is stale: run `make animations`"


def test_make_animations_removes_the_files_of_gone_animations(tmp_path):
    gone = tmp_path / "robot_arm-old_dance.scad"
    gone.write_text("// Armature animation 'old_dance' of robot_arm: 1 s, 2 keyframes\n")
    mine = tmp_path / "notes.scad"
    mine.write_text("// not the kit's\n")
    written = gui_animations.write_all(tmp_path)
    assert not gone.exists() and mine.exists() and all(p.exists() for p in written)


@pytest.mark.parametrize("model, name", ANIMATIONS)
def test_openscads_matrices_at_each_t_equal_the_kits(generated, model, name, tmp_path):
    """Played at the suite's size (conftest.suite_poses): a model that sets
    one is played from a file written for it, as make animations writes the
    shipped one. An animation with a solved segment (a target on a line) is
    played from a file written for the test's Steps: its table holds the
    solved pose at each of them (the shipped file, at each of its own)."""
    anim = suite_animation(model, name)
    scad = (
        generated[gui_animations.file_name(model, name)]
        if suite_poses(model) is None and not anim.between
        else gui_animations.write(anim, tmp_path / gui_animations.file_name(model, name), STEPS)
    )
    frames = csg.animated_frames(scad, STEPS)
    build = models.get(model).build
    assert len(frames) == STEPS
    moved = False
    for i, theirs in enumerate(frames):
        t = (i / STEPS) * anim.duration  # OpenSCAD's $t times the duration, as the file computes it
        ours = world_matrices_recursive(build(anim.pose_at(t)))
        assert list(theirs) == list(ours), i
        for node, frame in theirs.items():
            np.testing.assert_allclose(
                frame.matrix[:3, :3], ours[node][:3, :3], atol=MATRIX_ATOL, err_msg=f"frame {i} (t = {t:g} s) {node}"
            )
            np.testing.assert_allclose(
                frame.matrix[:3, 3],
                ours[node][:3, 3],
                atol=TRANSLATION_ATOL,
                rtol=TRANSLATION_RTOL,
                err_msg=f"frame {i} (t = {t:g} s) {node}",
            )
        if i and any(not np.allclose(theirs[n].matrix, frames[0][n].matrix, atol=1e-3) for n in theirs):
            moved = True
    assert moved, "nothing moves in OpenSCAD's animation"


@pytest.mark.parametrize("model, name", ANIMATIONS)
def test_the_file_renders_its_geometry_without_a_warning(generated, model, name):
    """Every module with its real geometry (show_frames off), two frames."""
    scad = generated[gui_animations.file_name(model, name)]
    texts = csg.animated_trees(scad, 2, {"show_frames": False})
    assert len(texts) == 2 and all("cylinder(" in t or "cube(" in t for t in texts)


def test_a_frame_of_openscad_eased_otherwise_is_found(tmp_path):
    """One keyframe's time shifted by 10 % in the OpenSCAD file only: the matrices differ."""
    anim = animation.resolve("robot_arm", "pick_and_place")
    k = anim.keyframes[2]
    shifted = animation.Animation(
        anim.model,
        anim.name,
        (*anim.keyframes[:2], animation.Keyframe(k.pose, k.time * 1.1, k.easing), *anim.keyframes[3:]),
        anim.poses,
        anim.path,
    )
    frames = csg.animated_frames(gui_animations.write(shifted, tmp_path / "shifted.scad"), STEPS)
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
