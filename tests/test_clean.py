"""make clean / armature clean: the kit's exports go, everything else stays."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

from armature import atomic, models
from armature.exports import clean, export
from armature.hierarchy import poses
from test_makefile import make, tree

from conftest import ROOT, export_pose, run_cli


def _dead_pid() -> int:
    proc = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True, encoding="utf-8"
    )
    return int(proc.stdout)


def _folder_of_exports_and_other_things(folder, exported):
    """A folder holding the kit's real exports, its left-overs, and files that are not the kit's.

    Returns:
        (the kit's entries, the foreign tree before) as names and :func:`tree`.
    """
    folder.mkdir()
    kit = []
    for path in exported("robot_arm").values():  # the four real files of `armature export`
        shutil.copy(path, folder / path.name)
        kit.append(path.name)
    pose = export_pose("robot_arm")
    # an export of a pose from another pose file (POSES=), a temporary of a killed run, a dead export's work folder
    for name in ("robot_arm-my_pose-build123d.3mf", f".robot_arm-{pose}-openscad.k2j4h6g8.tmp.stl"):
        (folder / name).write_bytes(b"written by the kit")
        kit.append(name)
    work = folder / f".armature-{_dead_pid()}-abcd1234"
    work.mkdir()
    (work / f"robot_arm-{pose}-openscad.stl").write_bytes(b"half an export")
    kit.append(work.name)

    foreign = folder / "sub"
    foreign.mkdir()
    (foreign / "thesis.docx").write_bytes(b"three years of work")
    (foreign / f"robot_arm-{pose}-openscad.stl").write_bytes(b"below the folder: not the kit's to remove")
    for name in (
        "notes.txt",
        ".gitignore",
        "README.md",
        f"spaceship-{pose}-openscad.stl",
        f"robot_arm-{pose}-openscad.stl.bak",
        f"robot_arm-{pose}-blender.stl",
        f"robot_arm-{pose}-openscad.txt",
        f"Robot_arm-{pose}-openscad.stl",
        f"robot_arm-{pose}-openscad.STL",
        f"robot_arm-{pose}-x-openscad.stl",
        "robot_arm--openscad.stl",
        f"robot_arm-{pose}-openscad.stl~",
        f".robot_arm-{pose}-openscad.stl.swp",
        ".armature-notes",
        f".armature-{_dead_pid()}-has space",
    ):
        (folder / name).write_bytes(b"the user's")
    (folder / f"robot_arm-{pose}-openscad.stl.d").mkdir()
    (folder / "robot_arm-reach-openscad.stl").mkdir()  # a folder with an export's name
    (folder / "robot_arm-reach-openscad.stl" / "inside.txt").write_bytes(b"the user's")
    (folder / "robot_arm-fold-openscad.stl").symlink_to("notes.txt")  # a link with an export's name
    live = folder / f".armature-{os.getpid()}-live1234"  # a running export's work folder
    live.mkdir()
    (live / "robot_arm-fold-openscad.stl").write_bytes(b"being written")
    return sorted(kit), {k: v for k, v in tree(folder).items() if k.split("/")[0] not in kit}


def test_make_clean_removes_the_kits_exports_and_nothing_else(tmp_path, exported):
    folder = tmp_path / "prints"
    kit, foreign = _folder_of_exports_and_other_things(folder, exported)
    proc = make("clean", f"OUT={folder}/sub/..")  # `..` in OUT: still only the kit's files in that folder
    assert proc.returncode == 0, proc.stderr
    assert tree(folder) == foreign, "a foreign file was removed or changed"
    assert not any((folder / name).exists() for name in kit)
    shown = f"{folder}/sub/.."
    assert proc.stdout.splitlines() == [
        f"removed {shown}/{name}" + ("/ (work folder of a stopped export)" if name.startswith(".armature-") else "")
        for name in kit
    ] + [
        f"armature clean: removed {len(kit)} of the kit's exports and work files from {shown}; "
        f"{len(list(folder.iterdir()))} other entries left as they were"
    ]
    again = make("clean", f"OUT={folder}")
    assert again.returncode == 0 and "nothing the kit wrote in" in again.stdout
    assert tree(folder) == foreign


def test_clean_dry_run_lists_and_removes_nothing(tmp_path, exported):
    folder = tmp_path / "prints"
    kit, _ = _folder_of_exports_and_other_things(folder, exported)
    before = tree(folder)
    proc = run_cli("clean", "--out", str(folder), "--dry-run")
    assert proc.returncode == 0, proc.stderr
    assert sorted(line.split()[2].rstrip("/").rsplit("/", 1)[1] for line in proc.stdout.splitlines()[:-1]) == kit
    assert tree(folder) == before


def test_clean_of_a_missing_folder_or_a_file(tmp_path):
    proc = make("clean", f"OUT={tmp_path}/none")
    assert proc.returncode == 0 and "does not exist; nothing to remove" in proc.stdout
    assert not (tmp_path / "none").exists()
    (tmp_path / "notes.txt").write_text("the user's")
    proc = run_cli("clean", "--out", str(tmp_path / "notes.txt"))
    assert proc.returncode == 2
    assert proc.stderr.splitlines() == [
        f"armature: error: {tmp_path}/notes.txt: not a folder; give the exports folder (OUT=DIR, --out DIR)"
    ]
    assert (tmp_path / "notes.txt").read_text() == "the user's"


def test_clean_knows_every_name_export_writes():
    """The names are written twice (clean.py must not load numpy): held together here."""
    assert set(export.IMPLEMENTATIONS) == set(clean.IMPLEMENTATIONS)
    assert set(export.FORMATS) <= set(clean.EXTENSIONS)
    for model in models.names():
        for pose in poses.available(model):
            for path in export.export_paths(model, pose, formats=export.FORMATS):
                assert clean.kind_of(path.name) == "export", path.name
    assert clean.kind_of("spaceship-wave-openscad.stl") is None


def test_clean_knows_the_temporaries_and_work_folders_atomic_makes(tmp_path):
    with atomic.target(tmp_path / "robot_arm-wave-build123d.3mf") as tmp:
        assert clean.kind_of(tmp.name) == "temporary", tmp.name
        tmp.write_bytes(b"x")
    with atomic.batch(tmp_path) as work:
        assert atomic._BATCH.fullmatch(work.name), work.name
        assert atomic.stale_batches(tmp_path) == []  # this process is alive: its work folder stays
        assert [f.path for f in clean.find(tmp_path)] == [tmp_path / "robot_arm-wave-build123d.3mf"]
        (work / "robot_arm-wave-openscad.stl").write_bytes(b"x")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robot_arm-wave-build123d.3mf", "robot_arm-wave-openscad.stl"]


def test_make_clean_runs_without_the_virtualenv(tmp_path):
    """`make clean` runs the checkout's py/ on the system's Python: clean loads neither numpy nor build123d."""
    (tmp_path / "robot_arm-wave-openscad.stl").write_bytes(b"x")
    code = (
        "import sys; from armature.cli import app; code = app.main(['clean', '--out', sys.argv[1]]); "
        "assert not {'numpy', 'build123d'} & set(sys.modules), 'clean loaded numpy'; sys.exit(code)"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path)],
        capture_output=True,
        text=True,
        encoding="utf-8",
        stdin=subprocess.DEVNULL,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    assert list(tmp_path.iterdir()) == []
    (tmp_path / "robot_arm-wave-openscad.stl").write_bytes(b"x")
    proc = subprocess.run(
        ["make", "--no-print-directory", "clean", f"OUT={tmp_path}", "VENV=no-such-venv"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        encoding="utf-8",
        stdin=subprocess.DEVNULL,
        env={"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)},
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    assert list(tmp_path.iterdir()) == []
