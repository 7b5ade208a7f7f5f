"""Hostile pose files: every one is refused in one line that names it, with a
non-zero exit, nothing written and no earlier export changed.

The corpus is ``tests/bad_poses/``; EXPECTED holds, for each file, the pose
asked for and what the message must say (after the file's path). A file in
the folder without an entry here fails the suite, so the two cannot drift.
"""

import subprocess

import pytest

from conftest import ROOT, cli_main, run_cli, snapshot

CORPUS = ROOT / "tests" / "bad_poses"

SET = "set 'wave': "
EXPECTED = {
    "malformed.json": ("wave", "malformed JSON at line 2 column 1"),
    "empty.json": ("wave", "is empty"),
    "whitespace_only.json": ("wave", "is empty"),
    "top_level_array.json": ("wave", "top level is a JSON array"),
    "top_level_string.json": ("wave", "top level is a JSON string"),
    "no_parameter_sets.json": ("wave", 'has no "parameterSets"'),
    "parameter_sets_array.json": ("wave", '"parameterSets" is a JSON array'),
    "set_is_a_string.json": ("wave", SET + "is a JSON string, not an object"),
    "wrong_version.json": ("wave", "fileFormatVersion '2' is not"),
    "value_array.json": ("wave", SET + "theta = [4, 5, 6]: is a JSON array, not a number"),
    "value_object.json": ("wave", SET + 'theta = {"value": "1"}: is a JSON object'),
    "value_boolean.json": ("wave", SET + "theta = true: is a JSON boolean"),
    "value_null.json": ("wave", SET + "theta = null: is a JSON null"),
    "value_empty_string.json": ("wave", SET + "theta = '': is empty"),
    "value_nan_literal.json": ("wave", SET + "theta = NaN: is a bare NaN"),
    "value_nan_string.json": ("wave", SET + "theta = 'NaN': is not a number"),
    "value_infinity_literal.json": ("wave", SET + "theta = -Infinity: is a bare -Infinity"),
    "value_inf_string.json": ("wave", SET + "theta = 'inf': is not a number"),
    "value_overflow.json": ("wave", SET + "theta = Infinity: is not a finite number"),
    "value_1e308.json": ("wave", SET + "theta = 1e+308: is outside the range of theta, [-180, 180]"),
    "value_1e308_string.json": ("wave", SET + "theta = '1e308': is outside the range of theta"),
    "value_with_units.json": ("wave", SET + "theta = '30deg': is not a number"),
    "value_hex.json": ("wave", SET + "theta = '0x1e': is not a number"),
    "value_padded.json": ("wave", SET + "theta = ' 30': is not a number"),
    "value_expression.json": ("wave", SET + "theta = '15 + 15': is not a number"),
    "value_openscad_code.json": ("wave", SET + "theta = '0); import(\"/etc/passwd\"); (0': is not a number"),
    "value_out_of_range.json": ("wave", SET + "theta = '500': is outside the range of theta, [-180, 180]"),
    "value_below_range.json": ("wave", SET + "phi = -90.5: is outside the range of phi, [-90, 90]"),
    "unknown_joint.json": ("wave", SET + "elbow = '10': unknown parameter for robot_arm"),
    "unknown_joint_code.json": ("wave", SET + "theta); import(\"x = '1': unknown parameter"),
    "duplicate_joint.json": ("wave", SET + "theta = '2': the key appears twice in the set"),
    "duplicate_set.json": ("wave", SET + 'appears twice in "parameterSets"'),
    "duplicate_top_key.json": ("wave", "the key 'parameterSets' appears twice at the top level"),
    "set_name_with_space.json": ("my wave", "set 'my wave': a pose name may hold only letters"),
    "byte_order_mark.json": ("wave", "starts with a UTF-8 byte-order mark"),
    "not_utf8.json": ("wave", "is not UTF-8"),
    "utf16.json": ("wave", "is not UTF-8"),
    "fixed_dimension_changed.json": ("wave", SET + "LOWER_ARM_LENGTH = '150': is fixed in robot_arm.scad as 100"),
    "unknown_set.json": ("moonwalk", "set 'moonwalk': no such pose for robot_arm (it has: wave)"),
}


def test_every_corpus_file_has_an_expectation():
    assert sorted(p.name for p in CORPUS.iterdir()) == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_cli_refuses(name, exports_dir, capsys):
    """Every corpus file through the command's own code in this process
    (``cli.main``: 43 new interpreters cost the run 17 s of CPU); the same
    refusals by the installed command in a process of its own:
    :func:`test_the_command_refuses_in_a_process_of_its_own`, and by make:
    :func:`test_make_export_refuses`."""
    pose, message = EXPECTED[name]
    path = CORPUS / name
    before = snapshot(exports_dir)
    code = cli_main("export", "robot_arm", pose, "--poses", str(path), "--out", str(exports_dir))
    out, err = capsys.readouterr()
    assert code == 2
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"armature: error: {path}: ")
    assert message in lines[0]
    assert snapshot(exports_dir) == before


@pytest.mark.parametrize("name", ["value_out_of_range.json", "value_nan_literal.json", "unknown_joint.json"])
def test_the_command_refuses_in_a_process_of_its_own(name, exports_dir):
    """Three of the corpus by ``python -m armature``: its exit status and its one line on stderr."""
    pose, message = EXPECTED[name]
    path = CORPUS / name
    before = snapshot(exports_dir)
    proc = run_cli("export", "robot_arm", pose, "--poses", str(path), "--out", str(exports_dir))
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith(f"armature: error: {path}: ")
    assert message in lines[0]
    assert snapshot(exports_dir) == before


@pytest.mark.parametrize(
    "name", ["value_openscad_code.json", "value_nan_literal.json", "byte_order_mark.json", "duplicate_joint.json"]
)
def test_make_export_refuses(name, exports_dir):
    pose, message = EXPECTED[name]
    before = snapshot(exports_dir)
    proc = subprocess.run(
        [
            "make",
            "--no-print-directory",
            "export",
            f"POSE={pose}",
            "MODEL=robot_arm",
            f"POSES={CORPUS / name}",
            f"OUT={exports_dir}",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        encoding="utf-8",
        errors="replace",
        stdin=subprocess.DEVNULL,
        timeout=300,
    )
    assert proc.returncode != 0
    assert message in proc.stderr
    assert snapshot(exports_dir) == before
