"""The one strict OpenSCAD runner of the kit.

Every OpenSCAD call goes through :func:`run`: it asks :mod:`armature.scad.engines`
which engine renders the output (the Manifold one for meshes where there is
one, a native binary for PNG; ``OPENSCAD`` may name the binary,
``ARMATURE_ENGINE`` or ``--engine`` force a backend), passes the pose as a
parameter set (``-p``/``-P``) that the kit writes itself from checked
numbers, bounds the run in time, treats any ``ERROR:`` or ``WARNING:`` in the
log as failure (``--hardwarnings`` as well) on every engine, and writes to a
temporary file beside the target that is renamed into place only when the
run succeeded. A failed or killed run leaves the earlier file
untouched and no temporary behind.
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import re
import shutil
import signal
import subprocess
import tempfile
import threading
from collections.abc import Mapping
from pathlib import Path

from armature import atomic, errors
from armature.errors import InvalidValue
from armature.hierarchy.joints import customizer_names
from armature.scad import engine_choice, wasm_server
from armature.scad.engines import MIN_VERSION, OpenSCAD, OpenSCADError, check_version, find  # noqa: F401

DEFAULT_TIMEOUT = float(os.environ.get("ARMATURE_OPENSCAD_TIMEOUT", "600"))
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_TEXT = re.compile(r"^[A-Za-z0-9_]*$")
_FORMATS = {".stl": "binstl", ".3mf": "3mf", ".csg": "csg", ".png": None, ".off": "off"}
_OUTPUTS = {".csg": "csg", ".png": "png"}  # what engine_choice.choose() is asked for; the rest are meshes
CAMERA = "--camera=0,0,0,0,0,0,500"
"""The camera every run that gives none is given (its pictures give their own).
The models assign ``$vpr``/``$vpt``/``$vpd`` (the GUI's opening view, the
lib's ``framing()``); OpenSCAD 2025 (the wasm engine) warns at any assigned
``$vp*``, undef too ("Unable to convert $vpr=undef ..."), unless a camera is
given; 2021.01 takes undef silently. The camera changes no mesh, tree or log."""

Value = float | int | bool | str

_running: set[subprocess.Popen] = set()
_running_lock = threading.RLock()
"""Held to start or end a run; :func:`cancel_all` takes it from a signal handler, which runs in the main
thread, perhaps while that thread holds it (re-entrant: no deadlock)."""


def checked_value(name: str, value: Value) -> Value:
    """A parameter value as the kit hands it to OpenSCAD: a checked number,
    a boolean, or a plain identifier-like string (a part name)."""
    if not _NAME.match(name):
        raise InvalidValue(f"parameter name {name!r} is not an OpenSCAD identifier")
    if isinstance(value, bool):
        return value
    if isinstance(value, (int, float)):
        if not math.isfinite(value):
            raise InvalidValue(f"{name} = {value!r} is not a finite number")
        return float(value)
    if isinstance(value, str) and _TEXT.match(value):
        return value
    raise InvalidValue(f"{name} = {value!r}: only numbers, booleans and names reach OpenSCAD")


def _scad_value(value: Value) -> str:
    """A checked value (:func:`checked_value`) as OpenSCAD source, for ``-D``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return f'"{value}"'


def run(
    scad: Path | str,
    out: Path | str,
    params: Mapping[str, Value] | None = None,
    *,
    timeout: float | None = None,
    extra_args: tuple[str, ...] = (),
) -> str:
    """Run OpenSCAD on ``scad`` and write ``out`` atomically.

    Args:
        scad: the .scad file.
        out: the output; its suffix picks the format (.stl is binary STL,
            .3mf, .csg, .off, .png).
        params: parameter name -> value. The ones the file's Customizer
            shows go into a one-set parameter file (``-p``/``-P``), as the
            GUI's presets do; the others (``part``, ``show_frames``, a
            dimension) as ``-D name=value``, because OpenSCAD 2025 applies a
            set to the Customizer's parameters only
            (:func:`armature.hierarchy.joints.customizer_names`). Only finite numbers,
            booleans and identifier-like strings are accepted.
        timeout: seconds before the run is killed; default
            ``$ARMATURE_OPENSCAD_TIMEOUT`` or 600.
        extra_args: further command-line arguments (``--imgsize=...``);
            without a ``--camera`` among them, :data:`CAMERA` is given.

    Returns:
        OpenSCAD's stderr (its log).

    Raises:
        OpenSCADError: non-zero exit, ``ERROR:`` or ``WARNING:`` in the log,
            no output, or time-out. ``out`` is then left as it was.
        WriteFailed: ``out`` (or OpenSCAD's file in the kit's temporary folder)
            could not be written: its file system is full, though OpenSCAD
            may say nothing of it (2021.01 leaves half a PNG and exits 0).
        ValueError: a parameter that is not a plain value.
    """
    scad, out = Path(scad), Path(out)
    suffix = out.suffix.lower()
    if suffix not in _FORMATS:
        raise InvalidValue(f"{out}: OpenSCAD cannot export {suffix or 'a file without suffix'}")
    checked = {k: checked_value(k, v) for k, v in (params or {}).items()}
    shown = customizer_names(scad.read_text(encoding="utf-8")) if scad.is_file() else set()
    in_set = {k: v for k, v in checked.items() if k in shown}
    defines = [arg for k, v in checked.items() if k not in shown for arg in ("-D", f"{k}={_scad_value(v)}")]
    choice = engine_choice.choose(_OUTPUTS.get(suffix, "mesh"))
    with tempfile.TemporaryDirectory(prefix="armature-") as work:
        set_file = Path(work) / "pose.json"
        atomic.write(set_file, json.dumps({"fileFormatVersion": "1", "parameterSets": {"armature": in_set}}).encode())
        via_stl = suffix == ".3mf" and not choice.engine.three_mf
        with atomic.target(out) as tmp:
            rendered = Path(work) / "model.stl" if via_stl else tmp
            fmt = _FORMATS[rendered.suffix]
            camera = [] if any(a.startswith("--camera") for a in extra_args) else [CAMERA]
            cmd = [
                *_display(suffix),
                *choice.argv(),
                "-p",
                str(set_file),
                "-P",
                "armature",
                *defines,
                "-o",
                str(rendered),
                *(["--export-format", fmt] if fmt else []),
                *camera,
                *extra_args,
                str(scad),
            ]
            named = out if rendered == tmp else rendered
            try:
                log = execute(cmd, timeout if timeout is not None else DEFAULT_TIMEOUT, scad, choice.environment())
            except OpenSCADError as exc:
                _written(rendered, named, str(exc))
                raise
            _written(rendered, named, log)
            if rendered.stat().st_size == 0:
                raise OpenSCADError(f"{scad}: OpenSCAD wrote nothing to {out.name}")
            if via_stl:
                stl_to_3mf(rendered, tmp)
    return log


_UNWRITTEN = ("write error", "Error writing", "cannot write")
"""What OpenSCAD's log says when it could not write its output: 2021.01's STL and CSG
(``ERROR: "x.stl" write error. (Disk full?)``), its PNG (``Error writing to ostream``,
and exit 0 with half a picture), the wasm launcher's copy out (``cannot write x: ENOSPC``)."""


def _written(rendered: Path, shown: Path, log: str) -> None:
    """Raise when OpenSCAD could not write ``rendered`` (shown to the user as ``shown``).

    Raises:
        WriteFailed: its file system is full (OpenSCAD may exit 0 on it).
        Failed: its log says it could not write, for another cause.
    """
    if atomic.full(rendered):
        raise errors.write_failed(shown, OSError(errno.ENOSPC, "no space"))
    said = [line for line in log.splitlines() if any(w in line for w in _UNWRITTEN)]
    if said:
        raise errors.Failed(f"cannot write {shown}: OpenSCAD could not write it ({said[0].strip()[:120]})")


def stl_to_3mf(stl: Path | str, out: Path | str) -> None:
    """OpenSCAD's mesh as 2021.01 writes a 3MF: one object, "OpenSCAD Model",
    millimetres, no colour (for an engine whose 3MF export is broken).

    ``out`` is written as it is: wrap it in :func:`armature.atomic.target`.
    """
    from armature.formats import threemf
    from armature.meshes.mesh import clean, read

    threemf.write(out, [("OpenSCAD Model", None, clean(read(stl)))])


def _display(suffix: str) -> list[str]:
    """A PNG needs an X display: run under ``xvfb-run`` when there is none."""
    if suffix != ".png" or os.environ.get("DISPLAY"):
        return []
    xvfb = shutil.which("xvfb-run")
    if xvfb is None:
        raise OpenSCADError("rendering a PNG needs a display or xvfb-run (`make setup` installs xvfb)")
    return [xvfb, "-a", "-s", "-screen 0 1280x1024x24"]


def cancel_all() -> None:
    """Stop every OpenSCAD run of this process and refuse new ones.

    Called from the command line's SIGTERM/SIGINT handler: the runs' threads
    then see their OpenSCAD die, raise, and leave no output behind.
    """
    atomic.cancel()
    with _running_lock:
        for proc in list(_running):
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)  # its thread reaps it


def execute(cmd: list[str], timeout: float, scad: Path, env: dict[str, str] | None = None) -> str:
    """Run one OpenSCAD command line strictly and return its log.

    A run of the wasm engine goes to a server that stays loaded
    (:mod:`armature.scad.wasm_server`), any other to a process of its own;
    both are bound by ``timeout`` and stopped by :func:`cancel_all`.

    Args:
        cmd: the command line.
        timeout: seconds before it is killed.
        scad: the file it reads, named in the errors; its folder is the run's.
        env: its environment (default this process's).

    Raises:
        OpenSCADError: it failed, warned, or ran out of time.
        Cancelled: the kit is stopping (a signal).
    """
    if wasm_server.serves(cmd):
        return _served(cmd, timeout, scad, env)
    with _running_lock:
        if atomic.is_cancelled():
            raise atomic.Cancelled(f"{scad}: not started, stopping")
        proc = subprocess.Popen(
            cmd,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=True,
            cwd=scad.parent,
            env=env,
        )
        _running.add(proc)
    try:
        return _wait(proc, timeout, scad)
    finally:
        with _running_lock:
            _running.discard(proc)


def _served(cmd: list[str], timeout: float, scad: Path, env: dict[str, str] | None) -> str:
    """:func:`execute` of a wasm run, on a server."""

    def started(proc: subprocess.Popen) -> None:
        with _running_lock:
            _running.add(proc)
        if atomic.is_cancelled():  # the signal came while the run was handed over: its server goes
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)

    def ended(proc: subprocess.Popen) -> None:
        with _running_lock:
            _running.discard(proc)

    if atomic.is_cancelled():
        raise atomic.Cancelled(f"{scad}: not started, stopping")
    try:
        answer = wasm_server.run(cmd, scad.parent, env, timeout, started, ended)
    except wasm_server.TimedOut:
        raise OpenSCADError(f"{scad}: OpenSCAD ran longer than {timeout:g} s and was stopped") from None
    except wasm_server.Died as exc:
        if atomic.is_cancelled():
            raise atomic.Cancelled(f"{scad}: OpenSCAD stopped") from None
        raise OpenSCADError(f"{scad}: OpenSCAD failed ({exc})") from None
    return _checked(answer.status, answer.log, scad)


def _kill(proc: subprocess.Popen) -> None:
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate()


def _wait(proc: subprocess.Popen, timeout: float, scad: Path) -> str:
    try:
        stdout, stderr = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        _kill(proc)
        raise OpenSCADError(f"{scad}: OpenSCAD ran longer than {timeout:g} s and was stopped") from None
    except BaseException:  # Ctrl-C or SIGTERM: take OpenSCAD down too; the caller cleans up
        _kill(proc)
        raise
    return _checked(proc.returncode, (stdout or "") + (stderr or ""), scad)


def _checked(status: int, log: str, scad: Path) -> str:
    """``log``, when the run of ``scad`` exited 0 with no ``ERROR:`` or ``WARNING:`` line.

    Raises:
        Cancelled: the kit is stopping (the run was killed for it).
        OpenSCADError: a non-zero status, or such a line.
    """
    if atomic.is_cancelled():
        raise atomic.Cancelled(f"{scad}: OpenSCAD stopped")
    bad = [line for line in log.splitlines() if line.startswith(("ERROR:", "WARNING:"))]
    if status != 0 or bad:
        lines = bad or log.strip().splitlines()[-1:] or [f"exit {status}"]
        raise OpenSCADError(f"{scad}: OpenSCAD failed (exit {status}): {'; '.join(lines[:3])}")
    return log
