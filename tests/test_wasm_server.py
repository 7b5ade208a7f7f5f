"""armature.scad.wasm_server: the wasm engine's runs served by Node processes that stay (real Node, real
OpenSCAD 2025.01.19).

Each served run is the command line's run: the same bytes out, a fresh OpenSCAD (nothing of one run seen
by the next), the time limit, the kit's cancelling; a server that dies between runs is replaced, one that
dies during a run fails that run in one line; one past its runs or memory is let go; the servers end with
their process. ``make setup`` installs the engine: these tests fail (never skip) where it is missing.
"""

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from armature.scad import engine_choice, engines, openscad, wasm_server

from conftest import ROOT, ended, snapshot

SLOW = "reps = 100;\ns = [for (j = [0:reps - 1]) for (i = [0:99999]) sin(i)];\necho(len(s));\ncube(1);\n"
"""A run that takes about 4 s a hundred ``reps`` (a list comprehension: no geometry to speak of)."""


@pytest.fixture
def wasm() -> engine_choice.Choice:
    """The wasm engine with Manifold, as the runner renders meshes on it."""
    found, missing = engines.survey()
    (engine,) = [e for e in found if e.kind == "wasm"] or pytest.fail(f"no wasm engine: {missing}")
    return engine_choice.Choice(engine, "manifold")


def _cmd(choice: engine_choice.Choice, out: Path, scad: Path, *defines: str) -> list[str]:
    return [*choice.argv(), *defines, "-o", str(out), openscad.CAMERA, str(scad)]


def _served(choice: engine_choice.Choice, out: Path, scad: Path, *defines: str, timeout: float = 300) -> str:
    return openscad.execute(_cmd(choice, out, scad, *defines), timeout, scad, choice.environment())


def _servers() -> set[int]:
    return {p.pid for p in wasm_server.idle_servers()}


@pytest.fixture(autouse=True)
def _own_servers():
    """Each test starts with no idle server of this process, and leaves none."""
    wasm_server.close_all()
    yield
    wasm_server.close_all()


def test_a_served_run_writes_the_bytes_of_a_run_of_its_own_and_one_server_serves_many(wasm, tmp_path, monkeypatch):
    """A symbol's STL and a model's CSG tree, served twice, are byte for byte the launcher's as a process of
    its own (ARMATURE_OPENSCAD_SERVE=0); the four served runs went to one server."""
    scad = tmp_path / "part.scad"
    scad.write_text(f'include <{ROOT / "scad" / "humanoid.scad"}>\npart = "__symbol__";\n_torso_shape();\n')
    outputs = {}
    for how in ("alone", "served"):
        monkeypatch.setenv(wasm_server.SERVE_ENV, "0" if how == "alone" else "1")
        for run in (1, 2):
            for suffix in ("stl", "csg"):
                out = tmp_path / f"{how}{run}.{suffix}"
                _served(wasm, out, scad)
                outputs[how, run, suffix] = out.read_bytes()
        if how == "alone":
            assert _servers() == set(), "ARMATURE_OPENSCAD_SERVE=0 starts no server"
    for run in (1, 2):
        for suffix in ("stl", "csg"):
            assert outputs["served", run, suffix] == outputs["alone", 1, suffix], (run, suffix)
    assert len(outputs["served", 1, "stl"]) > 10_000
    assert len(_servers()) == 1, "one server took the four runs, one after another"


def test_nothing_of_one_run_reaches_the_next(wasm, tmp_path):
    """Each run is a fresh OpenSCAD: a file the first run read (copied into its file system) is gone for the
    second once it is gone from the disk; the second fails on it as a run of its own would."""
    (tmp_path / "sizes.scad").write_text("w = 2;\n")
    scad = tmp_path / "main.scad"
    scad.write_text("include <sizes.scad>\ncube(w);\n")
    _served(wasm, tmp_path / "first.stl", scad)
    (server,) = _servers()
    (tmp_path / "sizes.scad").unlink()
    with pytest.raises(openscad.OpenSCADError, match=r"OpenSCAD failed \(exit \d+\): WARNING: Can't open include"):
        _served(wasm, tmp_path / "second.stl", scad)
    assert _servers() == {server}, "the same server ran both"
    assert not (tmp_path / "second.stl").exists()


def test_a_server_that_died_between_runs_is_replaced(wasm, tmp_path):
    scad = tmp_path / "cube.scad"
    scad.write_text("cube(1);\n")
    _served(wasm, tmp_path / "a.stl", scad)
    (first,) = _servers()
    os.kill(first, signal.SIGKILL)
    assert ended(first)
    _served(wasm, tmp_path / "b.stl", scad)
    assert (tmp_path / "b.stl").stat().st_size > 0
    assert _servers() - {first} and first not in _servers()


@pytest.mark.parametrize("bound", ["runs", "memory"])
def test_a_server_past_its_bound_is_let_go_and_a_new_one_serves(wasm, tmp_path, monkeypatch, bound):
    """After :data:`MAX_JOBS` runs, or past :data:`MAX_RSS` bytes after a run, a server is let go (it ends)
    and the next run starts a new one."""
    if bound == "runs":
        monkeypatch.setattr(wasm_server, "MAX_JOBS", 2)
    else:
        monkeypatch.setattr(wasm_server, "MAX_RSS", 1)
    scad = tmp_path / "cube.scad"
    scad.write_text("cube(1);\n")
    seen = []
    for n in range(3):
        _served(wasm, tmp_path / f"{n}.stl", scad)
        seen.append(_servers())
    if bound == "runs":
        (first,) = seen[0]
        assert seen[1] == set() and ended(first), "let go after its second run"
        assert len(seen[2]) == 1 and first not in seen[2]
    else:
        assert seen == [set(), set(), set()], "every server past 1 byte after its run"
    assert all((tmp_path / f"{n}.stl").stat().st_size > 0 for n in range(3))


def _when_running(pids: list[int], act, within: float = 60) -> None:
    """Call ``act(pid)`` once a server of this process is in a run (its process title says so)."""
    deadline = time.monotonic() + within
    while time.monotonic() < deadline:
        out = subprocess.run(
            ["pgrep", "-P", str(os.getpid()), "-f", "^openscad-wasm running"], capture_output=True, text=True
        )
        if out.stdout.split():
            pid = int(out.stdout.split()[0])
            pids.append(pid)
            act(pid)
            return
        time.sleep(0.02)
    raise AssertionError("no server was ever in a run")


def test_a_server_killed_during_a_run_fails_that_run_in_one_line_and_writes_nothing(wasm, tmp_path):
    scad = tmp_path / "slow.scad"
    scad.write_text(SLOW)
    out = tmp_path / "out"
    out.mkdir()
    (out / "slow.stl").write_bytes(b"the earlier file")
    before = snapshot(out)
    pids: list[int] = []
    killer = threading.Thread(target=_when_running, args=(pids, lambda pid: os.kill(pid, signal.SIGKILL)))
    killer.start()
    with pytest.raises(openscad.OpenSCADError) as caught:
        openscad.run(scad, out / "slow.stl", {"reps": 1000})
    killer.join()
    message = str(caught.value)
    assert "OpenSCAD failed (the wasm engine's Node process ended mid-run (killed by SIGKILL))" in message, message
    assert len(message.splitlines()) == 1
    assert snapshot(out) == before, "the earlier file stays, no temporary"
    assert pids and ended(pids[0]) and pids[0] not in _servers()


def test_a_run_past_its_time_limit_is_stopped_with_its_server(wasm, tmp_path):
    scad = tmp_path / "slow.scad"
    scad.write_text(SLOW)
    pids: list[int] = []
    watcher = threading.Thread(target=_when_running, args=(pids, lambda pid: None))
    watcher.start()
    started = time.monotonic()
    with pytest.raises(openscad.OpenSCADError, match=r"ran longer than 1 s and was stopped"):
        openscad.run(scad, tmp_path / "slow.stl", {"reps": 1000}, timeout=1)
    watcher.join()
    assert time.monotonic() - started < 30, "stopped at its limit, not at the end of the run"
    assert pids and ended(pids[0]) and _servers() == set()
    assert list(tmp_path.iterdir()) == [scad]


def test_runs_at_once_get_a_server_each(wasm, tmp_path):
    scad = tmp_path / "slow.scad"
    scad.write_text(SLOW)
    errors: list[BaseException] = []

    def render(name: str) -> None:
        try:
            openscad.run(scad, tmp_path / f"{name}.stl", {"reps": 5})
        except BaseException as exc:  # the test's thread: the assertion below shows it
            errors.append(exc)

    threads = [threading.Thread(target=render, args=(n,)) for n in ("a", "b")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert (tmp_path / "a.stl").read_bytes() == (tmp_path / "b.stl").read_bytes()
    assert len(_servers()) == 2, "two runs at once, two servers, both kept"


def test_cancelling_stops_a_served_run_and_lets_every_server_go(wasm, tmp_path):
    """The kit stopping (SIGTERM, Ctrl-C: :func:`armature.scad.openscad.cancel_all`) kills the server in a run
    at once (the run raises Cancelled and writes nothing); the idle one ends with the process. In a process
    of its own: the cancelling is for the whole process."""
    (tmp_path / "cube.scad").write_text("cube(1);\n")
    (tmp_path / "slow.scad").write_text(SLOW)
    script = f"""
import os, subprocess, threading, time
from armature import atomic
from armature.scad import openscad, wasm_server
cubes = [threading.Thread(target=openscad.run, args=({str(tmp_path / "cube.scad")!r}, {str(tmp_path)!r} + f"/{{n}}.stl"))
         for n in range(2)]
[t.start() for t in cubes], [t.join() for t in cubes]
print("idle", *[p.pid for p in wasm_server.idle_servers()], flush=True)
def cancel_when_running():
    while True:
        out = subprocess.run(["pgrep", "-P", str(os.getpid()), "-f", "^openscad-wasm running"],
                             capture_output=True, text=True).stdout.split()
        if out:
            print("running", out[0], flush=True)
            global asked
            asked = time.monotonic()
            openscad.cancel_all()
            return
        time.sleep(0.02)
threading.Thread(target=cancel_when_running).start()
try:
    openscad.run({str(tmp_path / "slow.scad")!r}, {str(tmp_path / "slow.stl")!r}, {{"reps": 1000}})
except atomic.Cancelled as exc:
    print("cancelled", round(time.monotonic() - asked, 1), flush=True)
"""
    proc = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL
    )
    assert proc.returncode == 0, proc.stderr
    said = dict(line.split(" ", 1) for line in proc.stdout.splitlines())
    assert said.keys() == {"idle", "running", "cancelled"}, proc.stdout
    servers, running = {int(p) for p in said["idle"].split()}, int(said["running"])
    assert len(servers) == 2 and running in servers, "two cubes at once made two servers; the slow run took one"
    assert float(said["cancelled"]) < 10, "the run in progress (40 s of work) was stopped at once"
    assert all(ended(p) for p in servers)
    assert not (tmp_path / "slow.stl").exists()


@pytest.mark.parametrize("end", ["exits", "is killed"])
def test_the_servers_end_with_their_process(wasm, tmp_path, end):
    """A process that rendered and then exits, or is killed (SIGKILL: no atexit), leaves no server behind:
    the servers end at the end of their stdin."""
    (tmp_path / "cube.scad").write_text("cube(1);\n")
    script = (
        "import os, signal, sys\n"
        "from armature.scad import openscad, wasm_server\n"
        f"openscad.run({str(tmp_path / 'cube.scad')!r}, {str(tmp_path / 'cube.stl')!r})\n"
        "print(*[p.pid for p in wasm_server.idle_servers()], flush=True)\n"
        + ("os.kill(os.getpid(), signal.SIGKILL)\n" if end == "is killed" else "")
    )
    proc = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL
    )
    assert proc.returncode == (-signal.SIGKILL if end == "is killed" else 0), proc.stderr
    (pid,) = [int(p) for p in proc.stdout.split()]
    assert ended(pid), f"server {pid} outlived its process"
