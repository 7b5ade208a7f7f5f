"""armature.cli: the command line as a user runs it."""

import json
import signal

import pytest

from armature.cli import app
from armature.hierarchy import frames, joints

from conftest import ROOT, run_cli


@pytest.mark.parametrize("command", ["joints", "poses", "plan", "export", "urdf", "compare"])
def test_every_command_has_help(command):
    proc = run_cli(command, "--help")
    assert proc.returncode == 0 and "usage: armature" in proc.stdout


def test_joints_json_gives_name_range_default():
    proc = run_cli("joints", "robot_arm", "--json")
    assert proc.returncode == 0
    data = json.loads(proc.stdout)
    assert [d["name"] for d in data] == ["theta", "phi", "psi"]
    assert data == [p.as_dict() for p in joints.parameters("robot_arm")]
    assert {"minimum", "maximum", "default"} <= set(data[0])


def test_poses_lists_every_pose():
    proc = run_cli("poses", "robot_arm")
    assert proc.returncode == 0
    assert [line.split()[0] for line in proc.stdout.splitlines()] == [
        "rest",
        "reach",
        "wave",
        "fold",
        "pick",
        "lift",
        "place",
    ]


def test_compare_prints_each_part_with_distance_and_tolerance():
    proc = run_cli("compare", "robot_arm", "wave")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "robot_arm wave: PASS" in proc.stdout
    for part in ("base", "lower_arm", "upper_arm", "gripper"):
        row = next(line for line in proc.stdout.splitlines() if line.startswith(part + " "))
        value, tolerance = (float(x) for x in row.split()[1:3])
        assert 0 <= value <= tolerance


def test_compare_exits_1_on_a_mismatch(monkeypatch, capsys):
    from build123d import Location

    monkeypatch.setattr(frames, "rotate", lambda a: frames.from_location(Location((0, 0, 0), tuple(a))))
    assert app.main(["compare", "robot_arm", "rest", "--whole", "none"]) == 1
    rows = {
        line.split()[0]: line
        for line in capsys.readouterr().out.splitlines()
        if line.split() and line.split()[0] in ("base", "lower_arm", "upper_arm", "gripper")
    }
    assert sorted(rows) == ["base", "gripper", "lower_arm", "upper_arm"]
    assert [p for p, line in rows.items() if "MISMATCH" in line] == ["gripper"]  # exactly the broken part
    assert all(line.endswith(" ok") for p, line in rows.items() if p != "gripper")


def test_unknown_model_and_pose_are_one_line_errors():
    for args in (["poses", "spaceship"], ["export", "robot_arm", "moonwalk"], ["plan", "moonwalk"]):
        proc = run_cli(*args)
        assert proc.returncode == 2
        assert len(proc.stderr.strip().splitlines()) == 1 and "armature: error:" in proc.stderr


def test_tree_prints_root_children_and_matrices():
    proc = run_cli("tree", "robot_arm", "--pose", "wave")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("base  (root")
    assert sum("M_world" in line for line in lines) == 4
    assert any("└── lower_arm  (parent base" in line for line in lines)


def test_tree_json_carries_local_and_world_for_both_traversals():
    a = json.loads(run_cli("tree", "robot_arm", "--pose", "fold", "--json").stdout)
    b = json.loads(run_cli("tree", "robot_arm", "--pose", "fold", "--json", "--traversal", "stack").stdout)
    assert [n["name"] for n in a] == ["base", "lower_arm", "upper_arm", "gripper"]
    assert a == b
    assert a[0]["parent"] is None and a[1]["parent"] == "base"


def test_table_from_python_and_from_openscad(tmp_path):
    py = json.loads(run_cli("table", "robot_arm", "--pose", "reach", "--json").stdout)
    scad = json.loads(run_cli("table", "robot_arm", "--pose", "reach", "--json", "--source", "openscad").stdout)
    assert [r["node"] for r in py] == [r["node"] for r in scad] == ["base", "lower_arm", "upper_arm", "gripper"]


def test_render_writes_a_png(tmp_path):
    out = tmp_path / "arm.png"
    proc = run_cli("render", "robot_arm", "wave", "--out", str(out), "--size", "200x160")
    assert proc.returncode == 0, proc.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_commands_page_is_the_parser():
    """docs/commands.md is every subcommand's help as the parser prints it (never written by hand)."""
    page = (ROOT / "docs" / "commands.md").read_text(encoding="utf-8")
    assert page == app.usage_markdown(), (
        "docs/commands.md is not the parser's: write it again with "
        ".venv/bin/python -c 'from armature.cli import app; print(app.usage_markdown(), end=\"\")' > docs/commands.md"
    )
    assert [c.name for c in app.commands()] == [line[3:] for line in page.splitlines() if line.startswith("## ")]


@pytest.mark.parametrize("bug", [KeyError("theta"), ValueError("could not broadcast"), TypeError("unhashable")])
def test_a_bug_inside_the_kit_exits_1_and_says_it_is_a_bug(monkeypatch, capsys, bug):
    """A KeyError (or any other exception that is not the kit's own) raised by the kit's code is a bug:
    its traceback, a line asking to report it, exit 1; never the one-line refusal of bad input."""
    from armature.hierarchy import tree

    def broken(root, traversal="recursive"):
        raise bug

    monkeypatch.setattr(tree, "format_tree", broken)
    assert app.main(["tree", "robot_arm", "--pose", "wave"]) == 1
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err and type(bug).__name__ in err
    assert err.rstrip().endswith(app.BUG)
    assert "armature: error:" not in err


def test_a_refusal_is_still_one_line_exit_2(capsys):
    """The kit's own refusals (an unknown model, a pose file's bad value) stay one line, exit 2."""
    assert app.main(["tree", "no_such_model", "--pose", "wave"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("armature: error: unknown model 'no_such_model'")
    assert app.main(["tree", "robot_arm", "--pose", "no_such_pose"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no_such_pose" in err and "Traceback" not in err


def test_a_failure_of_the_machine_exits_1_in_one_line(tmp_path, capsys):
    """A good request the machine cannot carry out (the output folder is a file) is one line naming it."""
    from armature import errors

    blocker = tmp_path / "exports"
    blocker.write_text("a file where the folder should be")
    code = app.main(["export", "robot_arm", "wave", "--only", "build123d", "--out", str(blocker / "sub")])
    err = capsys.readouterr().err
    assert code in (errors.Refused.exit_code, errors.Failed.exit_code) and err.count("\n") == 1, err
    assert str(blocker) in err and "Traceback" not in err


@pytest.mark.parametrize("pose, code", [("wave", 0), ("moonwalk", 2)])
def test_a_run_in_this_process_gives_back_its_engine_and_signal_handlers(pose, code, monkeypatch, capsys):
    """``main()`` run by a caller in its own process (the suite, a script):
    ``--engine`` holds for that run only, passed or refused (a worker of the
    suite that had once run ``--engine cgal`` here rendered every later mesh
    on CGAL, a tray's whole in a minute, not 3 s), and SIGINT and SIGTERM are
    the caller's handlers again."""
    from armature.scad import engine_choice

    monkeypatch.delenv("ARMATURE_ENGINE", raising=False)
    handlers = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    assert app.main(["table", "robot_arm", "--pose", pose, "--engine", "cgal"]) == code
    assert engine_choice.forced() is None
    assert engine_choice.choose("mesh", note=False).backend == "manifold"
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == handlers


@pytest.mark.parametrize(
    "argv, option",
    [
        (["render", "robot_arm", "wave", "--out", "x.png", "--size", "200"], "--size"),
        (["render", "robot_arm", "wave", "--out", "x.png", "--size=-20x10"], "--size"),
        (["simulate", "robot_arm", "pick_and_place", "--video", "webp", "--video-size", "64by48"], "--video-size"),
    ],
)
def test_a_bad_picture_size_is_one_line_exit_2_naming_its_option(argv, option, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert app.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"armature: error: {option} ") and "WIDTHxHEIGHT" in err[0], err
    assert list(tmp_path.iterdir()) == []
