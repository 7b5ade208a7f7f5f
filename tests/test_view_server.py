"""The browser page's server (armature.view.server), over real HTTP on 127.0.0.1: its checks and its saves.

Each security check of the server is a function here that raises
AssertionError when the server lets through what it must refuse. Each is
run against the real server (it must pass) and against the same server
with that one check taken out (monkeypatched: the bind address 0.0.0.0,
every Host accepted, every path joined as it comes, any token taken, any
body read): there it must fail, so no check's test can pass by accident.

The saves are the page's (POST /api/save, as api.js sends it), checked
value by value against the pose file; every refusal leaves the file's bytes
as they were; the reaches (POST /api/reach) are held to the kit's tree at
the pose answered. tests/test_view_page.py drives the same through a browser.
"""

from __future__ import annotations

import hashlib
import http.client
import json
import os
import shutil
import signal
import socket
import subprocess
import urllib.request
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

from armature import models, paths
from armature.hierarchy import animation, joints, poses, tree
from armature.kinematics import chain, solver
from armature.view import assets, reaching, server, static

from conftest import ARMATURE, ROOT, cli_main

MODEL = "robot_arm"


def tree_digest(*folders: Path) -> dict[str, str]:
    """Every file below ``folders`` (hidden ones too) -> its sha256."""
    out = {}
    for folder in folders:
        for p in sorted(folder.rglob("*")):
            if p.is_file() and "__pycache__" not in p.parts:
                out[str(p)] = hashlib.sha256(p.read_bytes()).hexdigest()
    return out


@pytest.fixture(scope="module")
def view_root(tmp_path_factory) -> Path:
    """A folder holding a copy of poses/robot_arm.json, the one file the servers here may write."""
    root = tmp_path_factory.mktemp("view")
    (root / "poses").mkdir()
    shutil.copyfile(paths.pose_file(MODEL), root / "poses" / f"{MODEL}.json")
    return root


@pytest.fixture(scope="module")
def made(view_root) -> server.View:
    """The model's page, made once (its description and glTF)."""
    return server.View(MODEL, static.defaults(MODEL), view_root / "poses" / f"{MODEL}.json")


@pytest.fixture
def serve(made, view_root) -> Iterator[Callable[[], server.Server]]:
    """Start a server for the model (after the test's monkeypatches); stopped at the test's end. The pose
    file is put back as shipped before each test."""
    shutil.copyfile(paths.pose_file(MODEL), made.poses_file)
    started: list[server.Server] = []

    def start() -> server.Server:
        srv = server.start(made)
        started.append(srv)
        return srv

    yield start
    for srv in started:
        srv.shutdown()
        srv.server_close()


def request(
    srv: server.Server,
    method: str,
    path: str,
    body: bytes | None = None,
    headers: dict[str, str] | None = None,
    host: str | None = None,
) -> tuple[int, bytes]:
    """One raw HTTP request (the path sent as it is, not normalised); (status, body)."""
    port = srv.server_address[1]
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    try:
        conn.putrequest(method, path, skip_host=True, skip_accept_encoding=True)
        conn.putheader("Host", host if host is not None else f"127.0.0.1:{port}")
        for k, v in (headers or {}).items():
            conn.putheader(k, v)
        if body is not None and "Content-Length" not in (headers or {}):
            conn.putheader("Content-Length", str(len(body)))
        conn.endheaders(body)
        response = conn.getresponse()
        return response.status, response.read()
    finally:
        conn.close()


def save(srv: server.Server, payload: dict, token: str | None = None, **kw) -> tuple[int, dict]:
    token = srv.view.token if token is None else token
    status, body = request(
        srv, "POST", "/api/save", json.dumps(payload).encode(), {"X-Armature-Token": token, **kw.get("headers", {})}
    )
    return status, json.loads(body)


def new_set(**values) -> dict:
    pose = {p.name: str(int(p.default)) for p in joints.parameters(MODEL)}
    pose.update({k: str(v) for k, v in values.items()})
    return pose


# --- the checks, each a function that raises where the server lets a thing through ---------------------------


def check_loopback_only(srv: server.Server) -> None:
    """Bound to 127.0.0.1 alone: another address of the loopback range (127.0.0.2) finds nothing there."""
    assert srv.server_address[0] == "127.0.0.1"
    port = srv.server_address[1]
    with socket.socket() as s:
        s.settimeout(5)
        assert s.connect_ex(("127.0.0.2", port)) != 0, "the server answers on 127.0.0.2: it is not bound to 127.0.0.1"


def check_host(srv: server.Server) -> None:
    """Only a Host of 127.0.0.1 or localhost on the server's port is answered; a rebinding page's gets 403."""
    port = srv.server_address[1]
    for host in (f"127.0.0.1:{port}", f"localhost:{port}"):
        assert request(srv, "GET", "/", host=host)[0] == 200, host
    before = srv.view.poses_file.read_bytes()
    for host in ("attacker.example", f"attacker.example:{port}", f"127.0.0.1:{port + 1}", "127.0.0.1", ""):
        status, _ = request(srv, "GET", "/model.json", host=host)
        assert status == 403, f"Host {host!r}: {status}"
        assert srv.view.token.encode() not in request(srv, "GET", "/", host=host)[1], host
        conn_status, _ = request(
            srv,
            "POST",
            "/api/save",
            json.dumps({"name": "rebound", "values": new_set(), "replace": False}).encode(),
            {"X-Armature-Token": srv.view.token},
            host=host,
        )
        assert conn_status == 403, f"POST with Host {host!r}: {conn_status}"
    assert srv.view.poses_file.read_bytes() == before


ESCAPES = (
    "/page/" + "../" * 12 + "etc/passwd",
    "/page/" + "%2e%2e/" * 12 + "etc/passwd",
    "/page//etc/passwd",
    "/page/%2fetc%2fpasswd",
    "/page/../__init__.py",
    "/page/../server.py",
)


def check_own_files(srv: server.Server) -> None:
    """The page's files and three.js's are served; a .. or an absolute path, plain or encoded, gets 404."""
    for path in ("/page/main.js", "/page/armature.css", "/three/build/three.module.js", "/model.json", "/model.glb"):
        assert request(srv, "GET", path)[0] == 200, path
    for path in (*ESCAPES, "/three/" + "../" * 12 + "etc/passwd", "/scad/robot_arm.scad", "/poses/robot_arm.json"):
        status, body = request(srv, "GET", path)
        assert status == 404, f"{path}: {status} ({len(body)} bytes)"


def check_token(srv: server.Server) -> None:
    """A write without the page's token, or with another, gets 403 and writes nothing."""
    before = srv.view.poses_file.read_bytes()
    for token in ("", "x" * 43, srv.view.token[:-1] + ("A" if srv.view.token[-1] != "A" else "B")):
        status, answer = save(srv, {"name": "tokenless", "values": new_set(theta=5), "replace": False}, token=token)
        assert status == 403, f"token {token!r}: {status} {answer}"
    assert srv.view.poses_file.read_bytes() == before


def check_body_bound(srv: server.Server) -> None:
    """A body over 64 KiB gets 413 (1 MiB sent), and the file is unchanged; none at all gets 411."""
    before = srv.view.poses_file.read_bytes()
    huge = {"name": "huge", "values": new_set(), "replace": False, "pad": "x" * (1 << 20)}
    status, answer = save(srv, huge)
    assert status == 413, f"1 MiB body: {status} {answer}"
    assert "at most 65536" in answer["error"]
    status, _ = request(srv, "POST", "/api/save", None, {"X-Armature-Token": srv.view.token})
    assert status == 411
    assert srv.view.poses_file.read_bytes() == before


def reach(srv: server.Server, payload: dict, token: str | None = None) -> tuple[int, dict]:
    """POST /api/reach as the page's api.js sends it; (status, the JSON answer)."""
    token = srv.view.token if token is None else token
    status, answer = request(srv, "POST", "/api/reach", json.dumps(payload).encode(), {"X-Armature-Token": token})
    return status, json.loads(answer)


GOOD_REACH = {"node": "gripper", "to": [150, -30, 60], "pose": {"theta": 0, "phi": 0, "psi": 0}}


def check_reach_token(srv: server.Server) -> None:
    """A reach without the page's token, or with another, gets 403 (it solves nothing for another site)."""
    for token in ("", srv.view.token[:-1] + ("A" if srv.view.token[-1] != "A" else "B")):
        status, answer = reach(srv, GOOD_REACH, token=token)
        assert status == 403, f"reach with token {token!r}: {status} {answer}"


def check_reach_body_bound(srv: server.Server) -> None:
    """A reach's body over its 4 KiB bound gets 413 unread, though a save's 64 KiB would take it."""
    padded = {**GOOD_REACH, "pad": "x" * (reaching.MAX_BODY + 1024)}
    assert len(json.dumps(padded)) < server.MAX_BODY
    status, answer = reach(srv, padded)
    assert status == 413, f"a {len(json.dumps(padded))}-byte reach: {status} {answer}"
    assert f"at most {reaching.MAX_BODY}" in answer["error"]


def _joined(root: Path, rel: str) -> Path | None:
    """A server's file lookup without the check: the path joined to the folder as it comes."""
    return root / rel if (root / rel).is_file() else None


CHECKS = {
    "loopback": (check_loopback_only, lambda mp: mp.setattr(server, "HOST", "0.0.0.0")),
    "host": (check_host, lambda mp: mp.setattr(server.Handler, "host_ok", lambda self: True)),
    "files": (check_own_files, lambda mp: mp.setattr(server, "own_file", _joined)),
    "token": (check_token, lambda mp: mp.setattr(server.Handler, "token_ok", lambda self: True)),
    "body": (check_body_bound, lambda mp: mp.setattr(server, "body_ok", lambda length, limit=0: True)),
    "reach token": (check_reach_token, lambda mp: mp.setattr(server.Handler, "token_ok", lambda self: True)),
    "reach body": (check_reach_body_bound, lambda mp: mp.setattr(server, "body_ok", lambda length, limit=0: True)),
}
"""Each check, and how to take it out of the server."""


@pytest.mark.parametrize("name", list(CHECKS))
def test_the_server_refuses(name, serve):
    check, _ = CHECKS[name]
    check(serve())


@pytest.mark.parametrize("name", list(CHECKS))
def test_each_check_fails_with_its_check_taken_out(name, serve, monkeypatch):
    check, take_out = CHECKS[name]
    take_out(monkeypatch)
    srv = serve()
    with pytest.raises(AssertionError):
        check(srv)


def test_a_session_writes_nothing_but_the_pose_file(serve, made, view_root, kit_cache, tmp_path, monkeypatch):
    """GETs, good and refused saves: afterwards only poses/robot_arm.json differs, in the server's folder,
    the checkout's scad/ and poses/ and the kit's cache alike. The cache is this test's own copy (hard links:
    an entry is replaced, never written in place), so the other worker's entries are not counted."""
    own_cache = tmp_path / "cache"
    shutil.copytree(kit_cache, own_cache, copy_function=os.link)
    monkeypatch.setenv("ARMATURE_CACHE", str(own_cache))
    srv = serve()
    folders = (view_root, paths.SCAD_DIR, paths.POSES_DIR, own_cache)
    before = tree_digest(*folders)
    for path in ("/", "/model.json", "/model.glb", "/page/main.js", "/three/build/three.core.js", *ESCAPES):
        request(srv, "GET", path)
    assert save(srv, {"name": "written", "values": new_set(theta=7), "replace": False})[0] == 200
    for name in ("../../scad/robot_arm", "/tmp/x", "written"):
        assert save(srv, {"name": name, "values": new_set(), "replace": False})[0] in (400, 409)
    after = tree_digest(*folders)
    changed = sorted(k for k in before.keys() | after.keys() if before.get(k) != after.get(k))
    assert changed == [str(made.poses_file)], changed


# --- saving --------------------------------------------------------------------------------------------------


def test_a_new_set_is_written_exactly_and_everything_else_kept(serve):
    srv = serve()
    path = srv.view.poses_file
    original = json.loads(path.read_text())
    values = new_set(theta=-35, phi=12.5, psi=90)
    status, answer = save(srv, {"name": "from_page", "values": values, "replace": False})
    assert status == 200, answer
    doc = json.loads(path.read_text())
    assert doc["parameterSets"]["from_page"] == {"theta": "-35", "phi": "12.5", "psi": "90"}
    assert list(doc["parameterSets"]) == [*original["parameterSets"], "from_page"]
    for name, body in original["parameterSets"].items():
        assert doc["parameterSets"][name] == body, name
    assert doc["animations"] == original["animations"]
    assert set(doc) == set(original)
    assert path.read_text() == json.dumps(doc, indent=4) + "\n"  # the kit's (and the GUI's) layout
    assert poses.resolve(MODEL, "from_page", path) == {"theta": -35.0, "phi": 12.5, "psi": 90.0}
    assert animation.resolve_all(MODEL, path).keys() == animation.resolve_all(MODEL).keys()
    assert answer["sets"]["from_page"] == {"theta": -35.0, "phi": 12.5, "psi": 90.0}


REFUSED = {
    "past the slider": ({"name": "too_far", "values": new_set(theta=181), "replace": False}, 400, "theta = '181'"),
    "duplicate name": ({"name": "wave", "values": new_set(), "replace": False}, 409, "'wave': is in the file already"),
    "a quote": ({"name": 'say"hi', "values": new_set(), "replace": False}, 400, "letters, digits and _"),
    "a slash": ({"name": "a/b", "values": new_set(), "replace": False}, 400, "letters, digits and _"),
    "not a number": ({"name": "nan", "values": new_set(phi="NaN"), "replace": False}, 400, "phi = 'NaN'"),
    "unknown joint": ({"name": "extra", "values": {**new_set(), "elbow": "3"}, "replace": False}, 400, "elbow"),
}


@pytest.mark.parametrize("case", list(REFUSED))
def test_a_refused_save_is_one_line_and_leaves_the_file(case, serve):
    srv = serve()
    payload, want_status, want_text = REFUSED[case]
    before = srv.view.poses_file.read_bytes()
    status, answer = save(srv, payload)
    assert status == want_status, answer
    assert want_text in answer["error"] and "\n" not in answer["error"], answer
    assert str(srv.view.poses_file) in answer["error"]
    assert srv.view.poses_file.read_bytes() == before


def test_a_set_another_program_wrote_meanwhile_survives(serve):
    """The page read the file; the GUI then saved a set into it; the page's save keeps that set."""
    srv = serve()
    status, first = request(srv, "GET", "/model.json")
    raw = json.loads(first)["raw"]
    path = srv.view.poses_file
    doc = json.loads(path.read_text())
    doc["parameterSets"]["from_gui"] = {"theta": "33", "phi": "-4", "psi": "5"}
    path.write_text(json.dumps(doc, indent=4) + "\n")
    status, answer = save(srv, {"name": "from_page", "values": new_set(theta=1), "replace": False})
    assert status == 200, answer
    status, answer = save(srv, {"name": "wave", "values": new_set(theta=2), "replace": True, "base": raw["wave"]})
    assert status == 200, answer
    now = json.loads(path.read_text())["parameterSets"]
    assert now["from_gui"] == {"theta": "33", "phi": "-4", "psi": "5"}
    assert now["from_page"]["theta"] == "1" and now["wave"]["theta"] == "2"
    assert list(now)[-2:] == ["from_gui", "from_page"]


def test_a_set_both_changed_is_refused_in_one_line(serve):
    srv = serve()
    raw = json.loads(request(srv, "GET", "/model.json")[1])["raw"]
    path = srv.view.poses_file
    doc = json.loads(path.read_text())
    doc["parameterSets"]["wave"]["theta"] = "44"  # the GUI saved over wave meanwhile
    path.write_text(json.dumps(doc, indent=4) + "\n")
    before = path.read_bytes()
    status, answer = save(srv, {"name": "wave", "values": new_set(theta=3), "replace": True, "base": raw["wave"]})
    assert status == 409, answer
    assert "'wave': was changed in the file since the page read it" in answer["error"]
    assert path.read_bytes() == before


def test_the_page_carries_its_token_and_three_js_is_the_pinned_one(serve):
    srv = serve()
    status, page = request(srv, "GET", "/")
    assert status == 200 and srv.view.token.encode() in page
    status, three = request(srv, "GET", "/three/package.json")
    assert status == 200 and json.loads(three)["version"] == assets.THREE_VERSION
    assert b"https://" not in page and b"http://" not in page  # nothing from elsewhere: the page works offline


def test_armature_view_serves_until_stopped_and_writes_a_static_folder(tmp_path):
    """The subcommand as a person runs it: it prints its URL, serves the page, stops on SIGTERM (exit
    128 + 15); --static writes the folder; a port past 65535 is refused in one line."""
    proc = subprocess.Popen(
        [*ARMATURE, "view", MODEL, "--no-browser", "--poses", str(tmp_path / "poses.json")],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "DISPLAY": ""},
    )
    shutil.copyfile(paths.pose_file(MODEL), tmp_path / "poses.json")
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        assert line.startswith(f"armature view {MODEL}: http://127.0.0.1:"), (
            line,
            proc.stderr.read() if proc.stderr else "",
        )
        url = line.split(": ", 1)[1].split(" ", 1)[0]
        with urllib.request.urlopen(url, timeout=30) as page:
            assert page.status == 200 and b"<title>robot_arm" in page.read()
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=30) == 128 + signal.SIGTERM
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert cli_main("view", MODEL, "--static", str(tmp_path / "site")) == 0
    assert sorted(p.name for p in (tmp_path / "site").iterdir()) == [
        "index.html",
        "model.glb",
        "model.json",
        "page",
        "three",
    ]
    assert cli_main("view", MODEL, "--port", "70000") == 2


# --- reaching ------------------------------------------------------------------------------------------------


def kit_tip(model: str, node: str, pose: dict[str, float]) -> np.ndarray:
    """Where the kit's tree puts ``node``'s named tip (else its origin) at ``pose`` (mm, world frame)."""
    world = {d["name"]: np.array(d["world"]) for d in tree.describe(models.get(model).build(pose))}[node]
    return (world @ np.array([*(chain.tip(model, node) or (0.0, 0.0, 0.0)), 1.0]))[:3]


@pytest.mark.parametrize("to, reached", [([150, -30, 60], True), ([500, 0, 60], False)], ids=["near", "far"])
def test_a_reach_answers_a_pose_and_where_it_puts_the_tip(to, reached, serve):
    """Reached or not, a pose inside the sliders, where the kit's tree puts the tip at it and how far that is from
    the target (out of reach: the nearest point found, and the refusal's line as the message); nothing written."""
    srv = serve()
    before = srv.view.poses_file.read_bytes()
    status, answer = reach(srv, {**GOOD_REACH, "to": to, "pose": {"theta": "10", "phi": -20, "psi": 30}})
    assert status == 200 and answer["reached"] is reached and answer["target"] == to, answer
    assert all(p.minimum <= answer["pose"][p.name] <= p.maximum for p in joints.parameters(MODEL)), answer["pose"]
    assert np.allclose(kit_tip(MODEL, "gripper", answer["pose"]), answer["point"], atol=1e-6)
    assert np.linalg.norm(np.array(answer["point"]) - to) == pytest.approx(answer["residual"], abs=1e-9)
    nearest = f"out of reach; the nearest reachable point is {solver.xyz(answer['point'])}, {answer['residual']:.3f} mm"
    assert answer["residual"] <= 1e-3 if reached else (answer["residual"] > 1 and nearest in answer["message"])
    assert srv.view.poses_file.read_bytes() == before


REACH_REFUSED: dict[str, tuple[dict, str]] = {
    "unknown node": ({**GOOD_REACH, "node": "elbow"}, "no node 'elbow'"),
    "a node not a name": ({**GOOD_REACH, "node": 3}, "node = 3: is not the name of a node"),
    "a target not a number": ({**GOOD_REACH, "to": [150, "far", 60]}, 'to = [150, "far", 60]: a coordinate is not a'),
    "a target of two": ({**GOOD_REACH, "to": [150, 60]}, "to = [150, 60]: is not an array of three numbers"),
    "a boolean": ({**GOOD_REACH, "to": [150, True, 60]}, "a coordinate is a JSON boolean, not a number"),
    "a pose value not a number": ({**GOOD_REACH, "pose": {"theta": "NaN"}}, "theta = 'NaN': is not a number"),
    "a pose past a slider": ({**GOOD_REACH, "pose": {"psi": 151}}, "psi = 151: is outside the range of psi"),
    "an unknown joint": ({**GOOD_REACH, "pose": {"elbow": 3}}, "elbow = 3: unknown parameter for robot_arm"),
    "no target": ({"node": "gripper", "pose": {}}, "'to' is missing"),
    "an unknown key": ({**GOOD_REACH, "level": True}, "level = true: is not a key of a reach"),
}


@pytest.mark.parametrize("case", list(REACH_REFUSED))
def test_a_wrong_reach_is_refused_in_one_line(case, serve):
    srv = serve()
    payload, line = REACH_REFUSED[case]
    status, answer = reach(srv, payload)
    assert status == 400, answer
    assert line in answer["error"] and "\n" not in answer["error"], answer


def test_a_node_no_joint_moves_is_refused():
    """The solar system's ecliptic has no joint above it (the robot arm's every node turns with theta)."""
    with pytest.raises(chain.NoJoint, match="no joint moves 'ecliptic'"):
        reaching.reach("solar_system", {"node": "ecliptic", "to": [1, 2, 3], "pose": {}})
