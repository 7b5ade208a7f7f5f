"""armature.scad.openscad: the one strict runner (real OpenSCAD, real failures)."""

import pytest

from armature.scad import openscad

CUBE = "size = 10;\ncube(size);\n"


def _scad(tmp_path, text, name="m.scad"):
    path = tmp_path / name
    path.write_text(text)
    return path


def _leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def test_run_writes_the_output_and_passes_parameters(tmp_path):
    out = tmp_path / "out" / "cube.csg"
    openscad.run(_scad(tmp_path, CUBE), out, {"size": 7})
    assert "cube(size = [7, 7, 7]" in out.read_text()
    assert _leftovers(out.parent) == []


@pytest.mark.parametrize(
    "text, what",
    [
        ("cube(undefined_size);\n", "WARNING"),
        ("cube(10)\n", "ERROR"),
    ],
)
def test_warnings_and_errors_fail_and_keep_the_earlier_file(tmp_path, text, what):
    out = tmp_path / "m.stl"
    out.write_bytes(b"earlier")
    with pytest.raises(openscad.OpenSCADError, match=what):
        openscad.run(_scad(tmp_path, text), out)
    assert out.read_bytes() == b"earlier"
    assert _leftovers(tmp_path) == []


def test_a_run_past_its_time_is_killed_and_leaves_nothing(tmp_path):
    slow = "for (i = [0:60]) translate([i / 3, 0, 0]) sphere(r = 5, $fn = 90);\n"
    out = tmp_path / "slow.stl"
    out.write_bytes(b"earlier")
    with pytest.raises(openscad.OpenSCADError, match=r"longer than 0\.5 s"):
        openscad.run(_scad(tmp_path, slow), out, timeout=0.5)
    assert out.read_bytes() == b"earlier"
    assert _leftovers(tmp_path) == []


@pytest.mark.parametrize(
    "value",
    [
        '0); import("/etc/passwd"); (0',
        "1 + 1",
        float("nan"),
        float("inf"),
        [1, 2],
        None,
    ],
)
def test_only_checked_plain_values_reach_openscad(tmp_path, value):
    out = tmp_path / "m.csg"
    with pytest.raises(ValueError, match="size"):
        openscad.run(_scad(tmp_path, CUBE), out, {"size": value})
    assert not out.exists()


def test_a_missing_openscad_says_what_to_do(monkeypatch):
    openscad.find.cache_clear()
    monkeypatch.setenv("OPENSCAD", "/nonexistent/openscad")
    try:
        with pytest.raises(openscad.OpenSCADError, match="make setup"):
            openscad.find()
    finally:
        openscad.find.cache_clear()


@pytest.mark.parametrize(
    "text, ok",
    [
        ("OpenSCAD version 2021.01", True),
        ("OpenSCAD version 2025.01.19", True),
        ("OpenSCAD version 2019.05", False),
        ("OpenSCAD version 2015.03-2", False),
        ("bash: no such thing", False),
    ],
)
def test_an_openscad_too_old_says_what_to_do(text, ok):
    if ok:
        assert openscad.check_version(text)[:2] >= (2021, 1)
    else:
        with pytest.raises(openscad.OpenSCADError, match=r"2021\.01 or newer|does not look like OpenSCAD"):
            openscad.check_version(text, "/opt/old/openscad")


def test_the_binary_is_2021_01_or_newer():
    assert openscad.find().version[:2] >= (2021, 1)


def test_unknown_output_format_is_refused(tmp_path):
    with pytest.raises(ValueError, match=r"\.xyz"):
        openscad.run(_scad(tmp_path, CUBE), tmp_path / "m.xyz")


@pytest.mark.parametrize("backend", ["manifold", "cgal"])
def test_hidden_and_shown_parameters_reach_both_engines(tmp_path, backend):
    """A Customizer parameter goes in the parameter set; a hidden one (``part``)
    as ``-D``, since OpenSCAD 2025 applies a set to shown parameters only."""
    from armature.scad import engine_choice

    scad = _scad(
        tmp_path,
        'size = 10; // [1:20]\n/* [Hidden] */\npart = "all";\nif (part == "box") cube(size); else sphere(size);\n',
    )
    out = tmp_path / "m.csg"
    with engine_choice.using(backend):
        openscad.run(scad, out, {"size": 7, "part": "box"})
    assert "cube(size = [7, 7, 7]" in out.read_text()
