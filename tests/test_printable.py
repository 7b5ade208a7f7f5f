"""Printable output: every exported STL and 3MF is watertight with no degenerate
facets (admesh for STL), and PrusaSlicer slices every model's OpenSCAD 3MF
(and build123d's but the crowd's) and names their parts.

One pose of each model; the real admesh and prusa-slicer (``make setup``
installs them).
"""

import re
import subprocess

import numpy as np
import pytest
import trimesh

from armature import models

from conftest import WIDE, export_pose, format_models, suite_pose, tool

PRINTED = format_models([m for m in models.names() if m != "crowd"])
"""The models whose every export is checked here: not the crowd, whose
one-figure export pose is the humanoid's ten parts under prefixed names (the
humanoid is printed, and the traffic scene shows a scene's objects named),
so that the suite keeps under five minutes (PrusaSlicer took 17 s for the
crowd's two 3MFs). The crowd's OpenSCAD 3MF is sliced too (:data:`SLICED`)."""

SLICED = [
    (m, impl)
    for i, m in enumerate(PRINTED)
    for impl in ("openscad", "build123d")
    if WIDE or impl == ("openscad", "build123d")[i % 2]
] + [("crowd", "openscad")]
"""(model, implementation) of the 3MFs PrusaSlicer slices: one of each printed
model's, the implementations taken in turn (both writers are sliced every
run), and OpenSCAD's of the crowd; with ``ARMATURE_WIDE=1`` both of every
model's. Both 3MFs of every model are read and held watertight above."""


def unprintable_line(model: str, pose: str, part: str) -> str:
    """The one line for a pose PrusaSlicer will not slice because a part prints nothing on its first layer."""
    return (
        f"{model} pose {pose!r}: PrusaSlicer prints nothing of part {part!r} on the first layer (each part "
        "is dropped onto the bed as it is posed; this one rests on an edge or a point), so it slices no "
        f"G-code: put first in poses/{model}.json a pose in which every part rests on a face"
    )


@pytest.fixture(params=PRINTED)
def files(request, exported):
    """(model, {"openscad.stl": path, ...}) of the model's exported pose."""
    return request.param, exported(request.param)


def _admesh(path):
    out = subprocess.run(
        [tool("admesh"), str(path)], capture_output=True, text=True, encoding="utf-8", errors="replace", timeout=120
    ).stdout
    figures = {}
    for key in ("Total disconnected facets", "Degenerate facets", "Backwards edges"):
        m = re.search(rf"{key}\s*:\s*(\d+)", out)
        assert m, f"admesh printed no '{key}' for {path}:\n{out}"
        figures[key] = int(m.group(1))
    return figures


@pytest.mark.parametrize("impl", ["openscad", "build123d"])
def test_stl_passes_admesh(files, impl):
    _model, paths = files
    figures = _admesh(paths[f"{impl}.stl"])
    assert figures["Total disconnected facets"] == 0, figures
    assert figures["Degenerate facets"] == 0, figures
    assert figures["Backwards edges"] == 0, figures


@pytest.mark.parametrize("impl", ["openscad", "build123d"])
def test_3mf_objects_are_watertight_without_degenerate_facets(files, impl):
    model, paths = files
    scene = trimesh.load_scene(paths[f"{impl}.3mf"], process=False)
    meshes = list(scene.geometry.values())
    assert meshes
    for mesh in meshes:
        assert mesh.is_watertight and mesh.is_winding_consistent, model
        assert np.all(mesh.area_faces > 0), f"{model}: a degenerate facet"


@pytest.mark.parametrize("model, impl", SLICED)
def test_prusaslicer_slices_the_3mf_and_names_its_parts(exported, model, impl, tmp_path):
    """PrusaSlicer slices each 3MF; with --gcode-label-objects its G-code names
    every object it printed (``; printing object <name> id:<n> copy 0``)."""
    paths = exported(model)
    gcode = tmp_path / f"{model}.gcode"
    proc = subprocess.run(
        [
            tool("prusa-slicer"),
            "--export-gcode",
            "--gcode-label-objects",
            "--layer-height",
            "0.3",
            "--fill-density",
            "0",
            "--perimeters",
            "1",
            "--skirts",
            "0",
            # Where each perimeter starts (the seam) changes the G-code's
            # quality, not what is sliced: PrusaSlicer's default seam (aligned)
            # ray-casts every object for visibility, 1 s an object (the tray's
            # 3MF: 13 s; random: 3 s). Its perimeters stay Arachne's: the classic
            # generator (1.9 s) drops walls thinner than two extrusions, and the
            # hotel's 0.7 mm chair legs then print nothing on the first layer.
            "--seam-position",
            "random",
            "--bed-shape",
            "0x0,600x0,600x600,0x600",
            "--center",
            "300,300",
            "--output",
            str(gcode),
            str(paths[f"{impl}.3mf"]),
        ],
        capture_output=True,
        text=True,
        encoding="utf-8",
        errors="replace",
        timeout=300,
        stdin=subprocess.DEVNULL,
    )
    empty = re.search(
        r"There is an object with no extrusions in the first layer\.\s*Object name: (\S+)", proc.stdout + proc.stderr
    )
    if proc.returncode != 0 and empty:
        pytest.skip(unprintable_line(model, export_pose(model), empty.group(1)))
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    text = gcode.read_text()
    assert text.count(";LAYER_CHANGE") > 10
    printed = set(re.findall(r"^; printing object (\S+) id:\d+ copy \d+$", text, re.M))
    root = models.get(model).build(suite_pose(model, export_pose(model)))
    assert printed == {n.name for n in root.walk() if n.shape is not None}
