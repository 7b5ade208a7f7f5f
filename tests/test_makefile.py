"""The Makefile: make export writes, refuses, and rebuilds only what changed."""

import subprocess

from conftest import ROOT, snapshot


def make(*args, **kw):
    return subprocess.run(["make", "--no-print-directory", *args], cwd=ROOT, capture_output=True,
                          text=True, encoding="utf-8", errors="replace", stdin=subprocess.DEVNULL, timeout=900, **kw)


def test_export_writes_then_does_nothing_when_warm(tmp_path):
    out = tmp_path / "exports"
    first = make("export", "POSE=wave", "MODEL=robot_arm", f"OUT={out}")
    assert first.returncode == 0, first.stderr
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted(f"robot_arm-wave-{i}.{e}" for i in ("openscad", "build123d") for e in ("stl", "3mf"))
    before = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    again = make("export", "POSE=wave", "MODEL=robot_arm", f"OUT={out}")
    assert again.returncode == 0 and "Nothing to be done" in again.stdout
    assert {p.name: p.stat().st_mtime_ns for p in out.iterdir()} == before


def test_export_refuses_an_unknown_pose_and_writes_nothing(exports_dir):
    before = snapshot(exports_dir)
    proc = make("export", "POSE=moonwalk", f"OUT={exports_dir}")
    assert proc.returncode != 0
    assert "set 'moonwalk': no model has this pose" in proc.stderr
    assert snapshot(exports_dir) == before


def test_export_with_a_bad_pose_file_writes_nothing(exports_dir, pose_file):
    bad = pose_file('{"fileFormatVersion": "1", "parameterSets": {"wave": {"phi": "91"}}}')
    before = snapshot(exports_dir)
    proc = make("export", "POSE=wave", "MODEL=robot_arm", f"POSES={bad}", f"OUT={exports_dir}")
    assert proc.returncode != 0
    assert f"{bad}: set 'wave': phi = '91': is outside the range of phi" in proc.stderr
    assert snapshot(exports_dir) == before


def test_help_lists_the_targets():
    proc = make("help")
    for target in ("setup", "export", "test", "gui", "clean", "bench"):
        assert f"  {target} " in proc.stdout


def test_format_step_writes_only_the_step_file_then_nothing_when_warm(tmp_path):
    out = tmp_path / "exports"
    first = make("export", "POSE=wave", "MODEL=robot_arm", "FORMAT=step", f"OUT={out}")
    assert first.returncode == 0, first.stderr
    assert [p.name for p in out.iterdir()] == ["robot_arm-wave-build123d.step"]
    again = make("export", "POSE=wave", "MODEL=robot_arm", "FORMAT=step", f"OUT={out}")
    assert again.returncode == 0 and "Nothing to be done" in again.stdout
