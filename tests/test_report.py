"""armature.comparison.report: a failed comparison shows where, in files a person and CI can read.

The fault is real: a copy of scad/ and poses/ whose robot arm has the elbow
1 degree off in the .scad file alone (``rotate([0, psi + 1, 0])``), found by
the kit through ``ARMATURE_ROOT``.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from armature import models
from armature.comparison import compare, mismatch, report

from conftest import ARMATURE, ROOT, cli_main, model_poses

ELBOW = "translate([0, ELBOW_OFFSET, LOWER_ARM_LENGTH]) rotate([0, psi, 0]) {"
MISMATCHING = ["upper_arm", "gripper"]
"""The elbow moves the upper arm and the gripper on it; base and lower arm pass."""


@pytest.fixture(scope="module")
def broken_root(tmp_path_factory) -> Path:
    """A copy of scad/ and poses/ with the robot arm's elbow 1 degree off in the .scad file."""
    root = tmp_path_factory.mktemp("broken")
    for name in ("scad", "poses"):
        shutil.copytree(ROOT / name, root / name, symlinks=True)
    scad = root / "scad" / "robot_arm.scad"
    text = scad.read_text(encoding="utf-8")
    assert text.count(ELBOW) == 1, f"{scad}: the elbow's rotate() moved; update ELBOW"
    scad.write_text(text.replace(ELBOW, ELBOW.replace("psi", "psi + 1")))
    return root


def run(*args: str, root: Path | None = None, cwd: Path = ROOT, **env: str) -> subprocess.CompletedProcess:
    environ = {**os.environ, **env}
    environ.pop("ARMATURE_ROOT", None)
    if root is not None:
        environ["ARMATURE_ROOT"] = str(root)
    return subprocess.run(
        list(args),
        cwd=cwd,
        env=environ,
        capture_output=True,
        text=True,
        encoding="utf-8",
        stdin=subprocess.DEVNULL,
        timeout=900,
    )


def colour_pixels(png: Path) -> dict[str, int]:
    """How many pixels of the two views (below the caption) are orange and blue.

    Orange: red well above blue (OpenSCAD's); blue: blue well above red
    (build123d's, translucent, so lighter where it lies over the background).
    """
    pixels = np.asarray(Image.open(png).convert("RGB"), dtype=float)[100:] / 255
    r, g, b = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    return {"openscad": int(((r - b > 0.4) & (r > g)).sum()), "build123d": int(((b - r > 0.3) & (b > g)).sum())}


def test_a_joint_off_in_the_scad_file_shows_in_a_picture_per_mismatching_part(broken_root, tmp_path, monkeypatch):
    """The issue's 1 and 2: exit 1, the report, one picture per mismatching
    part and none for the parts that pass; then, restored, exit 0 and the
    report only (the earlier pictures gone from the folder). ``armature
    compare`` through cli.main in this process (a new interpreter's imports
    were 4 s a run; the junit test below runs pytest as make test does)."""
    from armature import paths

    out = tmp_path / "report"
    # --whole parts: the whole against the union of OpenSCAD's parts (the default's CGAL union is slow)
    with monkeypatch.context() as broken:
        broken.setattr(paths, "SCAD_DIR", broken_root / "scad")
        code = cli_main("compare", "robot_arm", "wave", "--whole", "parts", "--report", str(out))
    assert code == 1
    pictures = [f"robot_arm-wave-{p}.png" for p in MISMATCHING]
    assert sorted(p.name for p in out.iterdir()) == sorted(["report.md", "report.json", *pictures])

    data = json.loads((out / "report.json").read_text(encoding="utf-8"))
    (comparison,) = data["comparisons"]
    assert comparison["failed"] == [*MISMATCHING, "whole"] and data["ok"] is False
    assert [p["file"] for p in comparison["pictures"]] == pictures
    # which way: build123d's parts are turned 1 degree against OpenSCAD's, about
    # the elbow's axis (Y turned by theta = -35 about Z)
    elbow = np.array([np.sin(np.radians(35)), np.cos(np.radians(35)), 0.0])
    for p in comparison["pictures"]:
        assert p["turn_degrees"] == pytest.approx(1.0, abs=0.02), p
        assert abs(np.dot(p["turn_axis"], elbow)) > 0.999, p
        figures = next(x for x in comparison["parts"] if x["name"] == p["part"])["figures"]
        assert np.linalg.norm(p["offset"]) == pytest.approx(
            max(f["value"] for f in figures if f["where"] is not None), rel=1e-3
        )
    assert re.match(r"\d{4}\.\d{2}", data["engine"]["OpenSCAD"]), data["engine"]
    assert set(data["engine"]) >= {"OpenSCAD", "build123d", "armature"}
    for part in comparison["parts"]:
        for figure in part["figures"]:  # the surface figures say where; a volume is everywhere
            assert (figure["where"] is not None and len(figure["where"]) == 3) == (
                figure["name"] != "symmetric difference mm3"
            )

    md = (out / "report.md").read_text(encoding="utf-8")
    assert "## robot_arm wave: FAIL" in md and "### whole (parts)" in md
    for name in ("base", "lower_arm", *MISMATCHING):
        assert re.search(rf"^\| {name} \| (?:surface|placement)[^|]+ \| [0-9.]+ \| [0-9.]+ \| \(", md, re.M), name
    for name in pictures:
        assert f"]({name})" in md
    assert "orange" in md and "blue" in md  # which colour is which
    assert md.count("part is turned 1.00\u00b0 against OpenSCAD's") == 2
    assert f"| build123d | {data['engine']['build123d']} |" in md

    for name in pictures:
        png = out / name
        with Image.open(png) as image:
            assert image.format == "PNG" and image.size[0] > 2 * mismatch.PANEL[0]
        # both implementations are in the views, each in its colour
        counts = colour_pixels(png)
        assert min(counts.values()) > 500, (name, counts)

    assert cli_main("compare", "robot_arm", "wave", "--whole", "parts", "--report", str(out)) == 0
    assert sorted(p.name for p in out.iterdir()) == ["report.json", "report.md"]
    data = json.loads((out / "report.json").read_text(encoding="utf-8"))
    assert data["ok"] is True and data["comparisons"][0]["pictures"] == []
    assert "## robot_arm wave: PASS" in (out / "report.md").read_text(encoding="utf-8")


def test_write_refuses_a_mismatch_without_its_meshes_and_writes_nothing(tmp_path):
    r = compare.compare("robot_arm", "wave", python_pose={"psi": -49.0}, whole=None, parts=["gripper"])
    with pytest.raises(ValueError, match=r"robot_arm wave: no meshes of gripper .*keep_meshes=True"):
        report.write(r, tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_the_suite_writes_junit_xml_the_failing_reports_and_the_step_summary(broken_root, tmp_path):
    """The issue's 3, on one case: pytest with --junitxml as make test runs it,
    on the broken copy: a case named by its model and pose, its failure
    message names its pictures, the pictures are there, and the file
    GITHUB_STEP_SUMMARY names receives the comparison table."""
    reports, summary, junit = tmp_path / "reports", tmp_path / "summary.md", tmp_path / "junit.xml"
    summary.write_text("earlier steps' summary\n", encoding="utf-8")
    proc = run(
        sys.executable,
        "-m",
        "pytest",
        "-p",
        "no:cacheprovider",
        "-q",
        f"--junitxml={junit}",
        "tests/test_compare.py",
        "-k",
        "every_model and robot_arm-wave",
        root=broken_root,
        ARMATURE_REPORTS=str(reports),
        GITHUB_STEP_SUMMARY=str(summary),
    )
    assert proc.returncode == 1, proc.stdout + proc.stderr

    cases = {c.get("name"): c for c in ET.parse(junit).getroot().iter("testcase")}
    assert sorted(c or "" for c in cases) == ["test_every_model_in_every_pose_agrees[robot_arm-wave]"]
    assert all(c.get("classname") == "tests.test_compare" for c in cases.values())
    failure = cases["test_every_model_in_every_pose_agrees[robot_arm-wave]"].find("failure")
    assert failure is not None
    folder = reports / "robot_arm-wave"
    for part in MISMATCHING:
        picture = folder / f"robot_arm-wave-{part}.png"
        assert str(picture) in failure.get("message", "") + (failure.text or ""), failure.get("message")
        assert picture.is_file()
    assert sorted(p.name for p in reports.iterdir()) == ["robot_arm-wave"]

    text = summary.read_text(encoding="utf-8")
    assert text.startswith("earlier steps' summary\n")  # appended, not replaced
    assert "| model | pose | parts | worst part |" in text
    assert re.search(
        r"^\| robot_arm \| wave \| 4 \| gripper \| (?:surface|placement)[^|]+ \| [0-9.]+ \| [0-9.]+ \| .*\*\*FAIL\*\*: upper_arm, "
        r"gripper, whole \|$",
        text,
        re.M,
    ), text


def test_there_is_one_comparison_case_per_model_and_pose():
    """The comparison test is parametrized by (model, pose), every pose of
    every pose file once: JUnit names a case ``...[<model>-<pose>]``, one each."""
    import test_compare

    (mark,) = [m for m in test_compare.test_every_model_in_every_pose_agrees.pytestmark if m.name == "parametrize"]
    assert mark.args[0] == "model, pose_name"
    cases = [tuple(v) for v in mark.args[1]]
    assert cases == model_poses() and len(set(cases)) == len(cases)
    assert {m for m, _ in cases} == set(models.names())


def test_a_report_folder_that_is_a_file_is_refused_before_any_work(tmp_path):
    taken = tmp_path / "report"
    taken.write_text("a file\n", encoding="utf-8")
    proc = run(*ARMATURE, "compare", "robot_arm", "wave", "--report", str(taken))
    assert proc.returncode == 2
    assert proc.stderr == f"armature: error: report folder {taken}: is a file, not a folder; give another\n"
    assert proc.stdout == ""  # nothing compared
    assert taken.read_text(encoding="utf-8") == "a file\n"
