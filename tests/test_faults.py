"""Faults the kit survives (docs/faults.md), each made for real.

- A damaged cache entry (cut to half, 32 bytes garbled in the middle) is a
  miss: the next export gives the reference bytes and says one line per
  entry, no traceback; a cache folder that cannot be written is one line.
- A full output file system (a tmpfs of its own, filled): exit 1, one line
  naming the file and "no space", nothing of the write left and the
  folder's other files as they were, for every writer.
- SIGKILL and SIGINT at random moments of a real export once it writes,
  then a clean export: the reference bytes, no stray temporary in the
  output folder or the cache.

``make test`` damages the entries of robot_arm's export (every one, half
truncated and half garbled, in one run) and kills its export twice (a
SIGKILL, a SIGINT);
``ARMATURE_WIDE=1`` damages robot_arm's, the humanoid's and the hotel's,
every entry truncated then every entry garbled, and kills the humanoid's
export 20 times (docs/make.md). The kill moments come from the run's seed
(``ARMATURE_SEED``).
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from armature import cache
from armature.exports import export, symbols
from armature.scad import engines

from conftest import ARMATURE, ROOT, SEED, WIDE, cli_main, export_pose, snapshot, suite_pose, suite_poses

DAMAGED = ["robot_arm", "humanoid", "hotel"] if WIDE else ["robot_arm"]
KILLS = int(os.environ.get("ARMATURE_KILLS") or (20 if WIDE else 2))
KILLED = "humanoid" if WIDE else "robot_arm"
LINE = re.compile(r"armature: the cache entry for .+ (was damaged|could not be read \(.+\)); made again")


# --- the damage -----------------------------------------------------------------------------------------------


def damage(path: Path, how: str) -> None:
    """Damage one cache entry as a disk error or an interrupted copy would: ``truncated`` to half its bytes,
    or ``garbled``: 32 bytes in its middle turned (each made another byte)."""
    data = path.read_bytes()
    if how == "truncated":
        path.write_bytes(data[: len(data) // 2])
    else:
        mid = len(data) // 2
        path.write_bytes(data[: mid - 16] + bytes(b ^ 0xA5 for b in data[mid - 16 : mid + 16]) + data[mid + 16 :])
    assert path.read_bytes() != data and len(data) > 64, f"{path}: not damaged ({how})"


def drawn(model: str) -> list[str]:
    """The symbols the suite's export of ``model`` draws (its pose at the suite's size)."""
    from armature import models

    root = models.get(model).build(suite_pose(model, export_pose(model)))
    return sorted({n.symbol for n in root.walk() if n.drawn})


def mesh_entries(model: str, kernel: str, root: Path | None = None) -> list[Path]:
    """The cache entries of the symbol meshes an export of ``model`` reads from one kernel."""
    if kernel == "openscad":
        keys = [symbols.openscad_key(model, s) for s in drawn(model)]
    else:
        keys = [symbols.build123d_key(model, s, export.EXPORT_DEFLECTION) for s in drawn(model)]
    return [cache.path_of("symbols", k, symbols.MESHES, root) for k in keys]


def export_entries(model: str, into: Path) -> list[Path]:
    """Copy from this run's kit cache into the cache folder ``into`` the entries an export of ``model`` reads
    (its symbols' meshes from both kernels, this machine's engines' answers), made there first by the
    suite's shared export of the model; returns them."""
    wanted = [*mesh_entries(model, "openscad"), *mesh_entries(model, "build123d")]
    commands = [list(e.command) for e in engines.survey()[0]]
    for answer in sorted((cache.folder() / "engines").glob(f"*{cache.SUFFIX}")):
        payload = cache.unseal(answer.read_bytes())
        if payload is not None and cache.JSON.decode(payload).get("command") in commands:
            wanted.append(answer)
    copied = []
    for path in wanted:
        assert path.is_file(), f"{path}: the suite's export of {model} did not make it"
        copy = into / path.relative_to(cache.folder())
        copy.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, copy)
        copied.append(copy)
    return sorted(copied)


def stray(folder: Path) -> list[str]:
    """What a cache folder holds that is neither an entry nor a lock (a temporary left behind)."""
    return sorted(
        str(p.relative_to(folder))
        for p in folder.rglob("*")
        if p.is_file() and not p.name.endswith((cache.SUFFIX, ".lock"))
    )


def _env(kit_cache: Path, work: Path) -> dict[str, str]:
    """A command's environment: its own cache and its own temporary folder (its OpenSCAD runs are found by it)."""
    work.mkdir(parents=True, exist_ok=True)
    return {**os.environ, "ARMATURE_CACHE": str(kit_cache), "TMPDIR": str(work)}


def _export(model: str, out: Path, kit_cache: Path, work: Path) -> subprocess.Popen:
    """``armature export`` of the suite's export of ``model`` (its pose, at the suite's size)."""
    size = suite_poses(model)
    return subprocess.Popen(
        [*ARMATURE, "export", model, export_pose(model), "--out", str(out), *(["--poses", str(size)] if size else [])],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        encoding="utf-8",
        errors="replace",
        stdin=subprocess.DEVNULL,
        env=_env(kit_cache, work),
    )


def _reference(exported, model: str) -> dict[str, bytes]:
    """The reference bytes of an export of ``model``: the suite's own export of it (an intact cache)."""
    return {p.name: p.read_bytes() for p in exported(model).values()}


@pytest.mark.parametrize("model", DAMAGED)
def test_every_damaged_cache_entry_is_made_again_and_said_once(model, exported, tmp_path):
    """Every entry an export reads, damaged: the export gives the reference bytes, one line per entry, no
    traceback; each entry is whole again after it. ``make test``: half the entries truncated, half garbled,
    one export; ``ARMATURE_WIDE=1``: every entry truncated, an export, every entry garbled, an export."""
    reference = _reference(exported, model)
    kit_cache = tmp_path / "cache"
    entries = export_entries(model, kit_cache)
    rounds = [("truncated", "garbled")] if not WIDE else [("truncated",), ("garbled",)]
    for i, hows in enumerate(rounds):
        for n, path in enumerate(entries):
            damage(path, hows[n % len(hows)])
        out = tmp_path / f"out{i}"
        proc = _export(model, out, kit_cache, tmp_path / "work")
        _, err = proc.communicate(timeout=1200)
        assert proc.returncode == 0, err
        assert "Traceback" not in err, err
        lines = err.strip().splitlines()
        assert len(lines) == len(entries) and all(LINE.fullmatch(line) for line in lines), err
        assert {p.name: p.read_bytes() for p in out.iterdir()} == reference
        assert cache.entries(kit_cache) == entries, "an export read an entry not counted, or made none again"
        assert all(cache.unseal(p.read_bytes()) is not None for p in entries), "an entry was not made again"
        assert stray(kit_cache) == []


def test_a_cache_folder_that_cannot_be_written_is_one_line_and_the_kit_works_without_it(
    exported, tmp_path, monkeypatch, capsys
):
    """A file where the cache folder should be, and a read-only one (as root: a read-only mount; else: a
    folder without write permission): build123d's STL is the suite's own bytes, and one line says the cache
    is not kept."""
    reference = exported("robot_arm")["build123d.stl"]
    blocked = tmp_path / "blocked"
    blocked.write_text("a file where the cache folder should be\n")
    read_only = tmp_path / "read-only"
    read_only.mkdir()
    mounted = os.geteuid() == 0 and _mount(read_only, "ro,size=1m")
    if not mounted:
        read_only.chmod(0o555)
    try:
        for folder, cause in ((blocked, "not a directory"), (read_only, "read-only|permission denied")):
            monkeypatch.setenv("ARMATURE_CACHE", str(folder))
            out = tmp_path / f"out-{folder.name}"
            capsys.readouterr()
            argv = ["export", "robot_arm", export_pose("robot_arm"), "--only", "build123d", "--format", "stl"]
            assert cli_main(*argv, "--out", str(out)) == 0
            err = capsys.readouterr().err
            assert re.fullmatch(
                rf"armature: the cache folder {re.escape(str(folder))} cannot be written \(.*({cause}).*\); "
                r"working without a cache\n",
                err,
            ), err
            assert (out / reference.name).read_bytes() == reference.read_bytes()
    finally:
        if mounted:
            subprocess.run(["umount", "-l", str(read_only)], check=False)
        read_only.chmod(0o755)
    assert blocked.read_text() == "a file where the cache folder should be\n"


def test_a_damaged_entry_of_each_kind_is_a_miss_said_once(tmp_path, monkeypatch, capsys):
    """The cache's own rule, on each codec the kit keeps (a mesh, JSON, a pickle, bytes): an entry truncated,
    garbled, of another format (its digest whole, its payload refused), or a folder in its place, is removed,
    made again and said once; a whole one is read and not made; the first use of a kind's folder removes a
    killed writer's temporary, not that of a writer at work."""
    import numpy as np

    from armature.meshes.posed import Mesh

    monkeypatch.setenv("ARMATURE_CACHE", str(tmp_path / "cache"))
    values = {
        symbols.MESHES: Mesh(np.eye(3), np.array([[0, 1, 2]])),
        cache.JSON: {"command": ["openscad"], "version": [2021, 1]},
        cache.PICKLE: ("faced mesh", np.arange(5.0)),
        cache.BYTES: b"group() { cube(size = [1, 1, 1]); }\n",
    }
    made: list[str] = []

    def get(codec, key, kind="test"):
        def make():
            made.append(key)
            return values[codec]

        return cache.entry(kind, key, f"the test's {key}", make, codec)

    for n, codec in enumerate(values):
        refusable = codec is not cache.BYTES  # bytes are any bytes: only the digest can refuse them
        for how in ("truncated", "garbled", *(["refused"] if refusable else []), "folder"):
            key = f"{how}{n}"
            get(codec, key)
            path = cache.path_of("test", key, codec)
            if how == "refused":
                path.write_bytes(cache.seal(b"\x00not a value of this format"))
            elif how == "folder":
                path.unlink()
                (path / "inside").mkdir(parents=True)
            else:
                damage(path, how)
            made.clear()
            capsys.readouterr()
            again = get(codec, key)
            assert made == [key], (codec.suffix, how)
            assert repr(again) == repr(values[codec])
            said = "could not be read (is a directory)" if how == "folder" else "was damaged"
            assert capsys.readouterr().err == f"armature: the cache entry for the test's {key} {said}; made again\n"
            made.clear()
            get(codec, key)
            assert made == [] and capsys.readouterr().err == "", "a whole entry was made again, or said"
    # a kind's folder this process has not used: temporaries of two other entries, one's writer at work
    left, busy = (cache.path_of("swept", key, symbols.MESHES) for key in ("left", "busy"))
    left.parent.mkdir(parents=True)
    killed, working = (p.with_name(f".{p.stem}.abc123.tmp{cache.SUFFIX}") for p in (left, busy))
    killed.write_bytes(b"half an entry")
    working.write_bytes(b"an entry being written")
    with open(busy.with_suffix(".lock"), "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        get(symbols.MESHES, "first", "swept")
        assert not killed.exists(), "a killed writer's temporary was left"
        assert working.exists(), "the temporary of a writer at work was removed"


# --- a full disk ----------------------------------------------------------------------------------------------


def _mount(folder: Path, options: str) -> bool:
    """Mount a tmpfs on ``folder`` (root only); whether it was."""
    proc = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(folder)], capture_output=True, text=True, check=False
    )
    return proc.returncode == 0


class Disk:
    """A small file system of its own (a tmpfs), and a way to leave only so many bytes free on it."""

    def __init__(self, root: Path) -> None:
        self.root = root

    def fill(self, room: int) -> None:
        """Leave ``room`` bytes free (to a page): a filler file takes the rest."""
        st = os.statvfs(self.root)
        free = st.f_bavail * st.f_frsize
        with open(self.root / "filler.bin", "ab") as f:
            f.write(b"\0" * max(0, free - room))
        st = os.statvfs(self.root)
        assert st.f_bavail * st.f_frsize <= room + st.f_frsize


@pytest.fixture
def disk(tmp_path):
    """A 16 MB tmpfs for the output, unmounted after the test (root: CI runs as root)."""
    root = tmp_path / "disk"
    root.mkdir()
    if os.geteuid() != 0 or not _mount(root, "size=16m,mode=0755"):
        pytest.skip("a file system of its own for the output needs root (mount -t tmpfs); CI runs as root")
    try:
        yield Disk(root)
    finally:
        subprocess.run(["umount", "-l", str(root)], check=False)


@pytest.fixture(scope="module")
def references(tmp_path_factory):
    """robot_arm's export in every format, its FreeCAD document, a picture: their sizes set the room a test
    leaves."""
    folder = tmp_path_factory.mktemp("references")
    assert (
        cli_main("export", "robot_arm", export_pose("robot_arm"), "--out", str(folder), "--format", "stl,3mf,step,glb")
        == 0
    )
    assert cli_main("freecad", "robot_arm", "--out", str(folder)) == 0
    assert cli_main("render", "robot_arm", export_pose("robot_arm"), "--out", str(folder / "robot_arm.png")) == 0
    return folder


def _full_disk_refuses(disk: Disk, room: int, argv: list[str], written: str, capsys, out: Path) -> None:
    """Run ``armature ARGV`` on ``disk`` with ``room`` bytes free: exit 1, one line naming ``written`` (a
    pattern) and no space; ``out`` as it was."""
    before = snapshot(out)
    disk.fill(room)
    capsys.readouterr()
    assert cli_main(*argv) == 1
    err = capsys.readouterr().err
    assert re.fullmatch(
        rf"armature: error: cannot write {re.escape(str(out))}/{written}: no space left on the device\n", err
    ), err
    assert snapshot(out) == before, "the write left something, or changed another file"


@pytest.fixture
def out(disk) -> Path:
    """The output folder on the small disk, holding an earlier export and a file of the user's."""
    folder = disk.root / "out"
    folder.mkdir()
    (folder / "notes.txt").write_text("the user's own\n")
    (folder / "robot_arm-wave-openscad.stl").write_bytes(b"an earlier export")
    return folder


@pytest.mark.parametrize("fmt", ["stl", "3mf", "step", "glb"])
def test_a_full_disk_fails_an_export_in_one_line(fmt, disk, out, references, capsys):
    """Room for half the file: ``cannot write <out>/<file>: no space left on the device``, exit 1, nothing of
    the export left (the 3MF too: lib3mf had aborted the process)."""
    made = sorted(references.glob(f"*.{fmt}"))
    room = min(p.stat().st_size for p in made) // 2
    argv = ["export", "robot_arm", export_pose("robot_arm"), "--out", str(out), "--format", fmt]
    _full_disk_refuses(disk, room, argv, rf"robot_arm-{export_pose('robot_arm')}(-\w+)?\.{fmt}", capsys, out)


def test_a_full_disk_fails_a_freecad_document_in_one_line(disk, out, references, capsys):
    room = (references / "robot_arm.FCStd").stat().st_size // 2
    _full_disk_refuses(disk, room, ["freecad", "robot_arm", "--out", str(out)], r"robot_arm\.FCStd", capsys, out)


def test_a_full_disk_fails_an_openscad_picture_in_one_line(disk, out, references, capsys):
    """OpenSCAD writes the PNG itself (2021.01 leaves half a picture on a full disk and exits 0): the kit
    finds the file system full after its run."""
    room = (references / "robot_arm.png").stat().st_size // 2
    argv = ["render", "robot_arm", export_pose("robot_arm"), "--out", str(out / "robot_arm.png")]
    _full_disk_refuses(disk, room, argv, r"robot_arm\.png", capsys, out)


def test_a_full_disk_fails_a_urdf_in_one_line(disk, out, capsys):
    _full_disk_refuses(disk, 0, ["urdf", "robot_arm", "--out", str(out)], r"robot_arm/meshes/\w+\.stl", capsys, out)


def test_a_full_disk_fails_poses_write_in_one_line(disk, out, references, capsys):
    """``poses --from doc.FCStd --write`` into a pose file on a full disk: the pose file stays as it was."""
    from armature import paths

    pose_file = out / "robot_arm.json"
    shutil.copyfile(paths.pose_file("robot_arm"), pose_file)
    argv = ["poses", "robot_arm", "--from", str(references / "robot_arm.FCStd"), "--write", "--poses", str(pose_file)]
    _full_disk_refuses(disk, 0, argv, r"robot_arm\.json", capsys, out)


def test_a_full_disk_fails_the_browser_pages_save_in_one_line(disk, out):
    """The page's save (``armature view``'s server, POST /api/save) into a pose file on a full disk: 507 and
    the one line, in the page; the pose file as it was."""
    from armature import paths
    from armature.view import server, static
    from test_view_server import new_set, save

    pose_file = out / "robot_arm.json"
    shutil.copyfile(paths.pose_file("robot_arm"), pose_file)
    srv = server.start(server.View("robot_arm", static.defaults("robot_arm"), pose_file))
    try:
        before = snapshot(out)
        disk.fill(0)
        status, answer = save(srv, {"name": "from_page", "values": new_set(theta=10), "replace": False})
    finally:
        srv.shutdown()
        srv.server_close()
    assert status == 507, answer
    assert answer["error"] == f"cannot write {pose_file}: no space left on the device"
    assert snapshot(out) == before


# --- killed -----------------------------------------------------------------------------------------------------


def _reap(work: Path) -> None:
    """Kill what a killed export left running (its OpenSCAD runs, in their own sessions, named by ``work``)."""
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        found = subprocess.run(["pgrep", "-f", re.escape(str(work))], capture_output=True, text=True).stdout.split()
        found = [p for p in found if int(p) != os.getpid()]
        if not found:
            return
        for pid in found:
            with contextlib.suppress(ProcessLookupError):
                os.kill(int(pid), signal.SIGKILL)
        time.sleep(0.1)
    raise AssertionError(f"processes of {work} still run")


def _writing(out: Path, proc: subprocess.Popen) -> float:
    """When the export ``proc`` began to write (its work folder appeared in ``out``), or ended first."""
    while not any(out.glob(f".armature-{proc.pid}-*")) and proc.poll() is None:
        time.sleep(0.01)
    return time.monotonic()


def test_an_export_killed_at_random_moments_leaves_nothing_and_the_next_gives_the_reference(exported, tmp_path):
    """SIGKILL (and SIGINT, every third from the second) at random moments of a real export once it writes
    (its work folder is in the output folder; it makes its build123d meshes' cache entries), then a clean
    export: the reference bytes, nothing else in the output folder but the user's file, no temporary in the
    cache. A SIGINT is one line, exit 130."""
    reference = _reference(exported, KILLED)
    kit_cache = tmp_path / "cache"
    export_entries(KILLED, kit_cache)
    out, work = tmp_path / "out", tmp_path / "work"
    out.mkdir()
    (out / "notes.txt").write_text("the user's own\n")
    draw = random.Random(SEED)
    tail = 3.0  # seconds an export runs once it writes: the moments are drawn over it (longer where one ran longer)
    for i in range(KILLS):
        sig = signal.SIGINT if i % 3 == 1 else signal.SIGKILL  # the suite's two: a SIGKILL, then a SIGINT
        for entry in mesh_entries(KILLED, "build123d", kit_cache):
            entry.unlink(missing_ok=True)  # each run makes cache entries
        proc = _export(KILLED, out, kit_cache, work)
        began = _writing(out, proc)
        moment = began + draw.uniform(0.0, tail)
        try:
            _, err = proc.communicate(timeout=max(0.0, moment - time.monotonic()))
            tail = max(tail, time.monotonic() - began)  # it finished first: the next moment may be later
        except subprocess.TimeoutExpired:
            proc.send_signal(sig)
            _, err = proc.communicate(timeout=120)
            if sig == signal.SIGINT:
                assert proc.returncode in (0, 130), err
                assert "Traceback" not in err and len(err.strip().splitlines()) <= 1, err
        _reap(work)
    proc = _export(KILLED, out, kit_cache, work)
    _, err = proc.communicate(timeout=1200)
    assert proc.returncode == 0, err
    assert sorted(p.name for p in out.iterdir()) == sorted([*reference, "notes.txt"])
    assert {name: (out / name).read_bytes() for name in reference} == reference
    assert stray(kit_cache) == []


if __name__ == "__main__":  # pragma: no cover
    sys.exit(pytest.main([__file__, "-q"]))
