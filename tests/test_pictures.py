"""armature.pictures: `make pictures` removes the pictures of poses that no
longer exist, and nothing else."""

from armature import pictures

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
    proc = run_cli("pictures", "--model", "robot_arm", "--out", str(tmp_path), "--size", "64x64")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[-1] == f"removed {tmp_path / 'robot_arm-ghost.png'} (no such pose)"
    from armature import animation, poses

    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["car-ghost.png", "notes.png"]
        + [f"robot_arm-{p}.png" for p in poses.available("robot_arm")]
        + [f"robot_arm-{a}.gif" for a in animation.resolve_all("robot_arm")]
    )


def test_the_readmes_pictures_are_all_of_existing_poses():
    assert pictures.stale(ROOT / "docs" / "pictures") == []
