"""The GUI's opening view: every model framed whole, in every shipped pose (``make test``: one a model,
drawn by the run's seed; ``ARMATURE_WIDE=1``: every one).

Each model's .scad file assigns ``$vpr``, ``$vpt`` and ``$vpd`` while the
GUI's view is its default one (the lib's ``framing()``) and undef otherwise,
so the command line never sees them. To read the values the GUI gets, a
copy of ``scad/`` has ``_framing = framing();`` replaced by
``_framing = true;`` and OpenSCAD evaluates it (``-o x.csg``, with the node
markers and an ``echo`` of the three), where the file assigns them, as the
GUI does. Every corner of every drawn part's box (OpenSCAD's symbol mesh,
placed by OpenSCAD's world matrix of the node) must then lie within 10
degrees of the view's axis (the GUI's field of view is 22.5 degrees high),
in front of the eye. The real opening views are the screenshots of
docs/colours.md (tools/gui_screenshot.py).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from armature.exports import symbols
from armature.hierarchy import joints, poses
from armature.scad import csg

from conftest import ROOT, sampled_model_poses, tool

HALF_ANGLE = 10.0
"""Degrees: how far from the view's axis a part may be (the lib's view_distance())."""
ALLOWED = "WARNING: Viewall and autocenter disabled in favor of $vp*"
"""The one warning an assigned $vp* gives on the command line (why the files assign undef there)."""
_ECHO = re.compile(r"^ECHO: view = (\[.*\])$", re.MULTILINE)


@pytest.fixture(scope="module")
def framed(tmp_path_factory) -> Path:
    """A copy of scad/ whose models frame their view whatever the viewport."""
    root = tmp_path_factory.mktemp("framed")
    shutil.copytree(ROOT / "scad", root / "scad", symlinks=True)
    found = 0
    for path in (root / "scad").glob("*.scad"):
        text = path.read_text()
        if "_framing = framing();" in text:
            path.write_text(text.replace("_framing = framing();", "_framing = true;"))
            found += 1
    assert found >= 3, "no model assigns _framing = framing(); any more"
    return root / "scad"


def opening_view(scad: Path, pose: dict, tmp_path: Path) -> tuple[list, list, float, str]:
    """($vpr, $vpt, $vpd, the node markers' CSG) as the GUI would get them."""
    sets = tmp_path / "pose.json"
    shown = joints.customizer_names(scad.read_text())
    sets.write_text(
        json.dumps(
            {"fileFormatVersion": "1", "parameterSets": {"armature": {k: v for k, v in pose.items() if k in shown}}}
        )
    )
    out = tmp_path / "view.csg"
    done = subprocess.run(
        [
            tool("openscad"),
            "-p",
            str(sets),
            "-P",
            "armature",
            "-D",
            "show_frames=true",
            "-D",
            "_echo_view = echo(view = [$vpr, $vpt, $vpd]) 0;",
            "-o",
            str(out),
            str(scad),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=scad.parent,
        check=False,
    )
    log = done.stdout + done.stderr
    bad = [line for line in log.splitlines() if line.startswith(("WARNING:", "ERROR:")) and line != ALLOWED]
    assert done.returncode == 0 and not bad, f"{scad.name}: {bad or log[-500:]}"
    m = _ECHO.search(log)
    assert m, f"{scad.name}: no echo of the view:\n{log[-500:]}"
    vpr, vpt, vpd = json.loads(m.group(1))
    return vpr, vpt, vpd, out.read_text()


def eye_direction(vpr) -> np.ndarray:
    """From the view's centre to the eye: OpenSCAD's rotate(vpr) of +Z."""
    rx, ry, rz = np.radians(vpr)
    x = np.array([[1, 0, 0], [0, np.cos(rx), -np.sin(rx)], [0, np.sin(rx), np.cos(rx)]])
    y = np.array([[np.cos(ry), 0, np.sin(ry)], [0, 1, 0], [-np.sin(ry), 0, np.cos(ry)]])
    z = np.array([[np.cos(rz), -np.sin(rz), 0], [np.sin(rz), np.cos(rz), 0], [0, 0, 1]])
    return z @ y @ x @ np.array([0.0, 0.0, 1.0])


def box_corners(vertices: np.ndarray) -> np.ndarray:
    """(8, 3) float: the corners of the axis-aligned box of (n, 3) float vertices."""
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])


def test_the_eye_direction_is_openscads():
    # View > Right is [90, 0, 90] (the eye on +X), View > Front [90, 0, 0] (on -Y), Top [0, 0, 0].
    assert eye_direction([90, 0, 90]) == pytest.approx([1, 0, 0], abs=1e-9)
    assert eye_direction([90, 0, 0]) == pytest.approx([0, -1, 0], abs=1e-9)
    assert eye_direction([0, 0, 0]) == pytest.approx([0, 0, 1], abs=1e-9)


@pytest.mark.parametrize("model, pose_name", sampled_model_poses())
def test_the_gui_opens_on_the_whole_model_from_three_quarters(model, pose_name, framed, tmp_path):
    vpr, vpt, vpd, tree = opening_view(framed / f"{model}.scad", poses.resolve(model, pose_name), tmp_path)
    assert vpr == [62, 0, 50], (
        f"{model}: $vpr {vpr} is not the kit's three-quarter view: end scad/{model}.scad with the four framing "
        "lines (_framing, $vpr, $vpt, $vpd) and a view_box() as docs/new-model.md shows"
    )
    frames = [f for f in csg.parse_frames(tree) if f.color is not None]
    assert frames, (
        f"{model}: no tinted node in the tree: give scad/{model}.scad a colour table, {model}_colours(), and set "
        "$colours from it in the model's top module (docs/new-model.md)"
    )
    meshes = symbols.openscad_meshes(model, {f.symbol for f in frames})
    corners = {s: np.c_[box_corners(np.asarray(m.vertices)), np.ones(8)] for s, m in meshes.items()}
    centre = np.asarray(vpt, dtype=float)
    eye = centre + vpd * eye_direction(vpr)
    axis = (centre - eye) / np.linalg.norm(centre - eye)
    worst, where = 0.0, ""
    for f in frames:
        world = (corners[f.symbol] @ f.matrix.T)[:, :3] - eye
        along = world @ axis
        assert (along > 0).all(), f"{model} {pose_name}: {f.name} is behind the eye"
        angle = float(np.degrees(np.arccos(np.clip(along / np.linalg.norm(world, axis=1), -1, 1))).max())
        if angle > worst:
            worst, where = angle, f.name
    assert worst <= HALF_ANGLE, (
        f"{model} {pose_name}: {where} is {worst:.1f} degrees off the view's axis "
        f"(at most {HALF_ANGLE}): out of the GUI's opening view ($vpt {vpt}, $vpd {vpd:.0f}); make "
        f"scad/{model}.scad's view_box() hold it (docs/new-model.md)"
    )
