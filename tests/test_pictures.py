"""armature.scad.pictures: `make pictures` removes the pictures of poses that no
longer exist, and nothing else."""

from armature.scad import pictures

from conftest import ROOT, run_cli

FOREIGN = [
    "notes.png",
    "freecad-humanoid.png",
    "car-ghost.jpg",
    "car-bad name.png",
    "spaceship-x.png",
    "humanoid-wave-old.png",
    "car-.png",
]
"""Files that are no picture of a kit's pose name: never removed."""


def _fill(folder, names):
    folder.mkdir(exist_ok=True)
    for name in names:
        (folder / name).write_bytes(b"\x89PNG\r\n\x1a\n")


def test_prune_removes_only_pictures_of_gone_poses(tmp_path):
    kept = ["car-parked.png", "robot_arm-wave.png", "traffic-jam.png", *FOREIGN]
    gone = ["car-ghost.png", "traffic-convoy.png", "humanoid-moonwalk.png"]
    _fill(tmp_path, kept + gone)
    assert pictures.prune(tmp_path) == sorted(tmp_path / n for n in gone)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(kept)
    assert pictures.prune(tmp_path) == []


def test_prune_of_one_model_leaves_the_others(tmp_path):
    _fill(tmp_path, ["car-ghost.png", "robot_arm-ghost.png"])
    assert pictures.prune(tmp_path, ["robot_arm"]) == [tmp_path / "robot_arm-ghost.png"]
    assert [p.name for p in tmp_path.iterdir()] == ["car-ghost.png"]


def test_the_command_renders_then_prunes(tmp_path):
    _fill(tmp_path, ["robot_arm-ghost.png", "car-ghost.png", "notes.png"])
    # --fps 1: the GIF's frames a second, not the README's 8 (its 37 frames were most of the test's 10 s)
    proc = run_cli("pictures", "--model", "robot_arm", "--out", str(tmp_path), "--size", "64x64", "--fps", "1")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[-1] == f"removed {tmp_path / 'robot_arm-ghost.png'} (no such pose)"
    from armature.hierarchy import animation, poses
    from armature.kinematics import animations

    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["car-ghost.png", "notes.png"]
        + [f"robot_arm-{p}.png" for p in poses.available("robot_arm")]
        + [f"robot_arm-{a}.gif" for a in animation.available("robot_arm")]
    )
    from PIL import Image

    from armature.scad.preview import frame_times

    for anim in animations.resolve_all("robot_arm").values():
        with Image.open(tmp_path / f"robot_arm-{anim.name}.gif") as gif:
            assert gif.n_frames == len(frame_times(anim, 1.0)), anim.name


def test_a_bad_fps_is_refused_before_any_picture(tmp_path):
    proc = run_cli("pictures", "--model", "robot_arm", "--out", str(tmp_path / "out"), "--fps", "0")
    assert proc.returncode == 2 and "--fps 0.0" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_the_readmes_pictures_are_all_of_existing_poses():
    assert pictures.stale(ROOT / "docs" / "pictures") == []
