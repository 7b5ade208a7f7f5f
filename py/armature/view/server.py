"""The page's server (``armature view MODEL``): thin, local, and strict about who it answers.

It serves the page, three.js, ``model.json`` and ``model.glb``, and takes two
calls: one write, ``POST /api/save`` (:func:`armature.view.saving.save`), and
``POST /api/reach``, a dragged part's chain solved (:func:`armature.view.reaching.reach`),
which writes nothing. Each request is checked in this order, and each check
has a test that fails without it (tests/test_view_server.py):

1. **Host**: the server listens on 127.0.0.1 only, and answers only a
   ``Host`` of ``127.0.0.1:<port>`` or ``localhost:<port>``; any other (a
   page of another site whose name was pointed at 127.0.0.1: DNS rebinding)
   gets 403.
2. **Its own files only**: a path is one of the page's files, three.js's
   :data:`armature.view.assets.THREE_FILES`, ``/``, ``/model.json`` or
   ``/model.glb``; a ``..`` or an absolute path (``/page//etc/passwd``),
   plain or percent-encoded, gets 404, and so does a page file that resolves
   outside the page's folder.
3. **A token for calls**: ``POST`` needs the ``X-Armature-Token`` of the
   page this server served (a fresh random one a run, in the page's config);
   without it, 403.
4. **A bounded body**: a ``Content-Length`` over the call's bound
   (:data:`CALLS`: 64 KiB a save, 4 KiB a reach) gets 413 before any of it is
   read; none gets 411.
5. **One file written**: a save writes the model's pose file (fixed when
   the server starts: ``poses/<model>.json`` or ``--poses FILE``) and
   nothing else, atomically; a refused one answers 400 or 409 with
   ``{"error": one line}`` and leaves the file as it was, and so does a
   write the system refuses (a full disk: 507, ``cannot write F: no space
   left on the device``). A reach refused (an unknown node, a node no joint
   moves, a value that is not a number or past its slider) answers 400 with
   its one line; a target out of reach is answered, 200 with ``reached:
   false`` and the nearest point (:mod:`armature.view.reaching`).
"""

from __future__ import annotations

import hmac
import json
import secrets
import threading
import urllib.parse
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path, PurePosixPath
from typing import Any

from armature.errors import Failed, Refused, WriteFailed
from armature.hierarchy import poses
from armature.view import assets, description, reaching, saving

HOST = "127.0.0.1"
"""The only address the server listens on."""

MAX_BODY = 64 * 1024
"""Bytes: the largest request body the server reads (a save's)."""

CALLS = {"/api/save": MAX_BODY, "/api/reach": reaching.MAX_BODY}
"""The calls ``POST`` takes, each with the largest body it reads (bytes)."""

DRAIN = 4 * 1024 * 1024
"""Bytes: how much of a refused body the server lets the client send (and drops) before it closes."""

TOKEN_HEADER = "X-Armature-Token"


class View:
    """What one server serves: a model in a pose, its pose file, and the page's token.

    Attributes:
        model: the model.
        pose: the pose the page opens in.
        poses_file: the one file a save writes.
        token: the page's write token.
    """

    def __init__(self, model: str, pose: dict[str, float], poses_file: Path) -> None:
        self.model, self.pose, self.poses_file = model, pose, Path(poses_file)
        self.token = secrets.token_urlsafe(32)
        self.three = assets.three_dir()
        self.lock = threading.Lock()
        self._description = description.describe(model, pose)
        self.glb = assets.model_glb(model, pose)  # before serving: a request then writes nothing but a save

    def data(self) -> dict[str, Any]:
        """``model.json``: the description, and the pose file's sets and animations as they are now."""
        return assets.model_data(self.model, self.pose, self.poses_file, True, self._description)

    def index(self) -> str:
        return assets.index(self.model, self._description["scene"], {"mode": "server", "token": self.token}, "./three/")


def own_file(root: Path, relative: str) -> Path | None:
    """``root / relative`` where that is a file inside ``root``; ``None`` for a ``..``, an absolute path or
    anything that resolves outside ``root`` (a link out of it)."""
    rel = PurePosixPath(relative)
    if rel.is_absolute() or ".." in rel.parts or "\\" in relative or "\0" in relative:
        return None
    target = (root / rel).resolve()
    if not target.is_relative_to(root.resolve()) or not target.is_file():
        return None
    return target


def body_ok(length: int, limit: int = MAX_BODY) -> bool:
    """A request body of ``length`` bytes is one the server reads for a call whose bound is ``limit``
    (:data:`CALLS`)."""
    return length <= limit


class Handler(BaseHTTPRequestHandler):
    """One request to the page's server (:class:`Server`'s ``view``)."""

    server: Server
    protocol_version = "HTTP/1.1"

    def log_message(self, format: str, *args: Any) -> None:  # the command prints its URL, not every request
        return

    # -- answers ---------------------------------------------------------------------------------------

    def answer(self, status: int, body: bytes, media: str) -> None:
        self.send_response(status)
        self.send_header("Content-Type", media)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.send_header("X-Content-Type-Options", "nosniff")
        self.send_header("Referrer-Policy", "no-referrer")
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def refuse(self, status: int, line: str) -> None:
        self.close_connection = True
        self.answer(status, json.dumps({"error": line}).encode("utf-8"), assets.MEDIA[".json"])

    def discard(self, length: int) -> None:
        """After refusing a body unread: let the client finish sending it (at most :data:`DRAIN` bytes, for
        at most a second), so that it reads the answer instead of a reset connection. Nothing is kept."""
        self.connection.settimeout(1.0)
        left = min(length, DRAIN)
        try:
            while left > 0:
                chunk = self.connection.recv(min(left, 65536))
                if not chunk:
                    break
                left -= len(chunk)
        except OSError:
            pass

    def token_ok(self) -> bool:
        """The request carries the token of the page this server served."""
        return hmac.compare_digest(self.headers.get(TOKEN_HEADER, ""), self.server.view.token)

    def host_ok(self) -> bool:
        """The request's ``Host`` is this server's own: 127.0.0.1 or localhost, on its port."""
        port = self.server.server_address[1]
        return self.headers.get("Host", "") in (f"{HOST}:{port}", f"localhost:{port}")

    # -- methods ---------------------------------------------------------------------------------------

    def do_GET(self) -> None:
        if not self.host_ok():
            return self.refuse(HTTPStatus.FORBIDDEN, "this server answers only 127.0.0.1 and localhost on its port")
        path = urllib.parse.unquote(urllib.parse.urlsplit(self.path).path)
        view = self.server.view
        if path == "/":
            return self.answer(200, view.index().encode("utf-8"), assets.MEDIA[".html"])
        if path == "/model.json":
            try:
                data = view.data()
            except (Refused, ValueError) as exc:
                return self.refuse(HTTPStatus.CONFLICT, str(exc))
            return self.answer(200, json.dumps(data).encode("utf-8"), assets.MEDIA[".json"])
        if path == "/model.glb":
            return self.answer(200, view.glb, assets.MEDIA[".glb"])
        file = self.file(path)
        if file is None:
            return self.refuse(HTTPStatus.NOT_FOUND, f"no such file: {path}")
        return self.answer(200, file.read_bytes(), assets.MEDIA.get(file.suffix, assets.MEDIA[""]))

    do_HEAD = do_GET

    def file(self, path: str) -> Path | None:
        """The page's or three.js's file of a request's path, or ``None``."""
        if path.startswith("/page/"):
            return own_file(assets.PAGE_DIR, path.removeprefix("/page/"))
        if path.startswith("/three/") and path.removeprefix("/three/") in assets.THREE_FILES:
            return own_file(self.server.view.three, path.removeprefix("/three/"))
        return None

    def do_POST(self) -> None:
        if not self.host_ok():
            return self.refuse(HTTPStatus.FORBIDDEN, "this server answers only 127.0.0.1 and localhost on its port")
        call = urllib.parse.urlsplit(self.path).path
        if call not in CALLS:
            return self.refuse(HTTPStatus.NOT_FOUND, f"no such call: {self.path}")
        view = self.server.view
        if not self.token_ok():
            return self.refuse(HTTPStatus.FORBIDDEN, "a call needs the token of the page this server served")
        length = self.headers.get("Content-Length")
        if length is None or not length.isdigit():
            return self.refuse(HTTPStatus.LENGTH_REQUIRED, "a call needs a Content-Length")
        if not body_ok(int(length), CALLS[call]):
            self.refuse(HTTPStatus.REQUEST_ENTITY_TOO_LARGE, f"the body is {length} bytes; at most {CALLS[call]}")
            return self.discard(int(length))
        raw = self.rfile.read(int(length))
        try:
            request = json.loads(raw.decode("utf-8"))
            if not isinstance(request, dict):
                raise ValueError("not a JSON object")
        except (UnicodeDecodeError, ValueError) as exc:
            return self.refuse(HTTPStatus.BAD_REQUEST, f"the body is not a JSON object: {exc}")
        if call == "/api/reach":
            return self.reach(request)
        try:
            with view.lock:
                done = saving.save(
                    view.model,
                    view.poses_file,
                    request.get("name"),
                    request.get("values"),
                    bool(request.get("replace")),
                    request.get("base"),
                )
        except saving.SaveRefused as exc:
            return self.refuse(HTTPStatus.CONFLICT, str(exc))
        except (poses.PoseError, Refused, ValueError) as exc:
            return self.refuse(HTTPStatus.BAD_REQUEST, str(exc))
        except Failed as exc:  # the machine refused the write (a full disk): its one line, the file as it was
            status = (
                HTTPStatus.INSUFFICIENT_STORAGE if isinstance(exc, WriteFailed) else HTTPStatus.INTERNAL_SERVER_ERROR
            )
            return self.refuse(status, str(exc))
        done["file"] = assets.shown_path(view.poses_file)
        self.answer(200, json.dumps(done).encode("utf-8"), assets.MEDIA[".json"])

    def reach(self, request: dict[str, Any]) -> None:
        """``POST /api/reach``: the solved pose, or a refusal's one line (400). Writes nothing."""
        try:
            answer = reaching.reach(self.server.view.model, request)
        except Refused as exc:
            return self.refuse(HTTPStatus.BAD_REQUEST, str(exc))
        self.answer(200, json.dumps(answer).encode("utf-8"), assets.MEDIA[".json"])

    def do_PUT(self) -> None:
        self.refuse(
            HTTPStatus.METHOD_NOT_ALLOWED, "the page's server takes GET, and POST /api/save and /api/reach only"
        )

    do_DELETE = do_PATCH = do_PUT


class Server(ThreadingHTTPServer):
    """The page's HTTP server on 127.0.0.1 (:data:`HOST`).

    Attributes:
        view: what it serves.
    """

    daemon_threads = True
    allow_reuse_address = False

    def __init__(self, view: View, port: int = 0) -> None:
        self.view = view
        super().__init__((HOST, port), Handler)

    @property
    def url(self) -> str:
        """``http://127.0.0.1:<port>/``."""
        return f"http://{HOST}:{self.server_address[1]}/"


def start(view: View, port: int = 0) -> Server:
    """A :class:`Server` for ``view`` on ``port`` (0: a free one), serving in a thread of its own.

    Raises:
        Failed: the port cannot be had.
    """
    try:
        server = Server(view, port)
    except OSError as exc:
        raise Failed(f"cannot listen on {HOST}:{port}: {exc.strerror or exc}") from None
    threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True).start()
    return server
