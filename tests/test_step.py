"""armature.step: FreeCAD 0.20 (the real freecadcmd) reads every model's STEP in
every shipped pose and finds exactly the model's parts, by name, each with
the volume of the kit's exact solid."""

import json
import os
import subprocess

import pytest

from armature import models, poses
from armature.step import write_step

from conftest import ROOT, WIDE, model_poses, run_cli, tool

VOLUME_RTOL = 1e-3
MERGE_OFF = {"hSTEP/ReadShapeCompoundMode": False, "ReduceObjects": True}
"""What docs/freecad.md asks of a FreeCAD user: untick "Enable STEP Compound merge"."""
KEEP_EVERY_NODE = {"hSTEP/ReadShapeCompoundMode": False, "ReduceObjects": False}
"""A tree with frames without geometry (the scenes' ``car<i>`` and ``figure<i>``, the solar system's orbits)
needs "Reduce number of objects" off too (docs/freecad.md): :func:`_prefs`."""
BEYOND_FREECAD = {("crowd", "stadium")}
"""Poses whose STEP FreeCAD 0.20 does not read in any time a suite has: the
1000-figure stadium (11,000 parts; 42 MB, 6 minutes and 9.4 GB to write) was
still being imported after 20 minutes (2026-12-16, docs/freecad.md). Left out even
with ``ARMATURE_LARGE=1``, where the test could only time out."""
STEP_POSES = [
    (model, pose)
    for model, pose in model_poses()
    if (model, pose) not in BEYOND_FREECAD and (WIDE or pose == poses.available(model)[0])
]
"""Each model's first shipped pose; with ``ARMATURE_WIDE=1`` every other
shipped pose too (the fixture took 69 s so, of a suite over five minutes;
2026-12-17)."""


def _tree(model, pose_name):
    return models.get(model).build(poses.resolve(model, pose_name))


def _prefs(root):
    """:data:`KEEP_EVERY_NODE` for a tree with a frame without geometry, else :data:`MERGE_OFF`."""
    return KEEP_EVERY_NODE if any(not n.drawn for n in root.walk()) else MERGE_OFF


@pytest.fixture(scope="session")
def freecad(tmp_path_factory):
    """Every model's STEP in every shipped pose, imported by ONE freecadcmd process.

    Returns:
        (model, pose) -> the objects FreeCAD made (type, label, volume, elements).
    """
    freecadcmd = tool("freecadcmd", "freecad")
    work = tmp_path_factory.mktemp("freecad")
    jobs, keys = [], {}
    for model, pose_name in STEP_POSES:
        step = work / f"{model}-{pose_name}.step"
        root = _tree(model, pose_name)
        write_step(root, step)
        jobs.append({"step": str(step), "prefs": _prefs(root)})
        keys[str(step)] = (model, pose_name)
    (work / "jobs.json").write_text(json.dumps(jobs))
    home = work / "home"  # FreeCAD's user preferences stay below tmp_path
    home.mkdir()
    env = {
        **os.environ,
        "HOME": str(home),
        "XDG_CONFIG_HOME": str(home / ".config"),
        "XDG_DATA_HOME": str(home / ".local"),
        "XDG_CACHE_HOME": str(home / ".cache"),
        "ARMATURE_FREECAD_JOBS": str(work / "jobs.json"),
        "ARMATURE_FREECAD_OUT": str(work / "out.json"),
    }
    proc = subprocess.run(
        [freecadcmd, str(ROOT / "tests" / "freecad_step_parts.py")],
        env=env,
        cwd=work,
        capture_output=True,
        text=True,
        errors="replace",
        timeout=600,
        stdin=subprocess.DEVNULL,
    )
    assert proc.returncode == 0 and (work / "out.json").exists(), proc.stdout[-3000:] + proc.stderr[-3000:]
    # OCCT's STEP reader counts what it could not parse and FreeCAD prints it:
    # "**** ERR StepFile : Incorrect Syntax : Fails Count : 20 ****"
    complaints = [line for line in (proc.stdout + proc.stderr).splitlines() if "ERR StepFile" in line]
    assert complaints == [], complaints[:5]
    return {keys[path]: objects for path, objects in json.loads((work / "out.json").read_text()).items()}


GROUPS = ("App::LinkGroup", "App::Part")


def freecad_parts(objects, root):
    """The parts FreeCAD shows, by name: part name -> volume of its solid.

    A node is a group labelled with its name holding its solid (labelled
    ``<symbol>_shape``, a Part::Feature or, for a second instance of a
    symbol, an App::Link) and its child nodes; a leaf node, whose group has
    one element, FreeCAD folds into its solid, which then takes the node's name
    ("Reduce number of objects", on by default).

    Raises:
        AssertionError: labels FreeCAD made that are neither a node's nor a
            node's solid's, or a group without exactly one solid.
    """
    nodes = {n.name: n for n in root.walk()}
    # With "Reduce number of objects" off, FreeCAD puts a group for the file around the root.
    objects = [
        o
        for o in objects
        if not (
            o["type"] in GROUPS
            and o["elements"] == [root.name]
            and o["label"].startswith(root.name)
            and o["label"] != root.name
        )
    ]
    by_label = {o["label"]: o for o in objects if o["type"] != "App::Origin" and o["label"] in nodes}
    assert sorted(by_label) == sorted(nodes), "FreeCAD's part names differ from the tree's"
    labels = {o["label"]: o for o in objects}
    out = {}
    seen = set(nodes)
    for name, node in nodes.items():
        obj = by_label[name]
        if obj["type"] not in GROUPS:
            assert node.shape is not None and not node.children, f"{name}: folded, but it is not a leaf part"
            out[name] = obj["volume"]
            continue
        solids = [labels[e] for e in obj["elements"] if e not in nodes]
        if node.shape is None:
            assert solids == [], f"{name}: a frame without geometry holds {solids}"
            continue
        assert len(solids) == 1 and solids[0]["label"].startswith(f"{node.symbol}_shape"), (name, solids)
        out[name] = solids[0]["volume"]
        seen.add(solids[0]["label"])
    assert sorted(labels) == sorted(seen), "FreeCAD made objects that are no part"
    return out


@pytest.mark.parametrize("model, pose_name", STEP_POSES)
def test_freecad_reads_every_part_by_name_with_its_volume(freecad, model, pose_name):
    root = _tree(model, pose_name)
    found = freecad_parts(freecad[(model, pose_name)], root)
    exact = {n.name: n.shape.volume for n in root.walk() if n.shape is not None}
    assert sorted(found) == sorted(exact)
    for name, volume in exact.items():
        assert found[name] == pytest.approx(volume, rel=VOLUME_RTOL), name


def test_export_writes_the_step_file_with_format_step(tmp_path):
    proc = run_cli("export", "robot_arm", "wave", "--only", "build123d", "--format", "step", "--out", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    assert [p.name for p in tmp_path.iterdir()] == ["robot_arm-wave-build123d.step"]
    text = (tmp_path / "robot_arm-wave-build123d.step").read_text()
    assert text.startswith("ISO-10303-21;")
    for name in ("base", "lower_arm", "upper_arm", "gripper"):
        assert f"PRODUCT('{name}'" in text


def test_the_same_pose_gives_the_same_bytes(tmp_path):
    root = _tree("car", "turn_left")  # four instances of one wheel
    a, b = write_step(root, tmp_path / "a.step"), write_step(root, tmp_path / "b.step")
    assert a.read_bytes() == b.read_bytes()


def test_an_unknown_format_is_one_line_and_writes_nothing(tmp_path):
    proc = run_cli("export", "robot_arm", "wave", "--format", "stl,obj", "--out", str(tmp_path / "out"))
    assert proc.returncode == 2
    assert proc.stderr.strip() == (
        "armature: error: --format 'stl,obj': unknown format 'obj' (formats: stl, 3mf, step, glb)"
    )
    assert not (tmp_path / "out").exists()
