"""armature.formats.step: FreeCAD 0.20 (the real freecadcmd) reads every model's STEP in
every shipped pose and finds exactly the model's parts, by name, each with
the volume of the kit's exact solid."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from armature import models
from armature.formats.step import write_step
from armature.hierarchy import poses
from armature.hierarchy.frames import translate
from armature.hierarchy.tree import world_matrices_recursive

from conftest import ROOT, WIDE, format_models, model_poses, run_cli, tool

VOLUME_RTOL = 1e-3
MERGE_OFF = {"hSTEP/ReadShapeCompoundMode": False, "ReduceObjects": True}
"""What docs/freecad.md asks of a FreeCAD user: untick "Enable STEP Compound merge"."""
KEEP_EVERY_NODE = {"hSTEP/ReadShapeCompoundMode": False, "ReduceObjects": False}
"""A tree with frames without geometry (the scenes' ``car<i>`` and ``figure<i>``, the solar system's orbits)
needs "Reduce number of objects" off too (docs/freecad.md): :func:`_prefs`."""
SHARED_POSE = ("traffic", "jam")
"""A scene of instances posed alike, read by FreeCAD besides the first poses: its STEP's compound symbols."""
BEYOND_FREECAD = {("crowd", "stadium")}
"""Poses whose STEP FreeCAD 0.20 does not read in any time a suite has: the
1000-figure stadium (11,000 parts; 42 MB, 6 minutes and 9.4 GB to write) was
still being imported after 20 minutes (docs/freecad.md). Left out even
with ``ARMATURE_LARGE=1``, where the test could only time out."""
STEP_POSES = [
    (model, pose)
    for model, pose in model_poses()
    if (model, pose) not in BEYOND_FREECAD
    and (WIDE or (pose == poses.available(model)[0] and model in format_models()))
]
"""Each model's first shipped pose; with ``ARMATURE_WIDE=1`` every other
shipped pose too (docs/make.md: why it is opt-in)."""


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
    for model, pose_name in dict.fromkeys([*STEP_POSES, SHARED_POSE]):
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
    found = {keys[path]: objects for path, objects in json.loads((work / "out.json").read_text()).items()}
    return {**found, "files": {key: path for path, key in keys.items()}}


GROUPS = ("App::LinkGroup", "App::Part")


def freecad_parts(objects, root, shared=None):
    """The parts FreeCAD shows, by name: part name -> volume of its solid,
    and each shared instance's link: instance -> (linked label, volume).

    A node is a group labelled with its name holding its solid (labelled
    ``<symbol>_shape``, a Part::Feature or, for a second instance of a
    symbol, an App::Link) and its child nodes; a leaf node, whose group has
    one element, FreeCAD folds into its solid, which then takes the node's name
    ("Reduce number of objects", on by default). A scene's instance that
    shares another's compound symbol (``shared``,
    :func:`armature.formats.step.shared_instances`) holds, for each child part of
    that one, an App::Link to it: its own parts have no objects of their own.

    Raises:
        AssertionError: labels FreeCAD made that are neither a node's nor a
            node's solid's (nor a shared instance's link), or a group without
            exactly one solid.
    """
    shared = shared or {}
    by_node = {n.name: n for n in root.walk()}
    hidden = {d.name for i in shared for c in by_node[i].children for d in c.walk()}  # inside a shared instance
    nodes = {name: n for name, n in by_node.items() if name not in hidden}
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
    out, links = {}, {}
    seen = set(nodes)
    for name, node in nodes.items():
        obj = by_label[name]
        if name in shared:
            assert obj["type"] in GROUPS, f"{name}: a shared instance is a group of links"
            held = [labels[e] for e in obj["elements"]]
            assert [h["type"] for h in held] == ["App::Link"] * len(node.children), (name, held)
            links[name] = [(h["linked"], h["volume"]) for h in held]
            seen.update(h["label"] for h in held)
            continue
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
    return out, links


def _check_freecad(objects, root):
    """FreeCAD's objects of ``root``'s STEP: every part FreeCAD shows by
    name, with its solid's volume; every shared instance (the STEP's
    compound symbols) a link to its pose's first instance's parts, with
    their volume, and posed as that one indeed (the Python tree)."""
    from armature.formats.step import shared_instances

    shared = shared_instances(root)
    found, links = freecad_parts(objects, root, shared)
    nodes = {n.name: n for n in root.walk()}
    volumes: dict[int, float] = {}  # a symbol's solid's volume, once (the hotel's 1400 parts are six solids)
    for n in root.walk():
        if n.shape is not None and id(n.shape) not in volumes:
            volumes[id(n.shape)] = n.shape.volume
    exact = {n.name: volumes[id(n.shape)] for n in root.walk() if n.shape is not None}
    assert sorted(found) == sorted(n for n in exact if not any(n.startswith(f"{i}_") for i in shared))
    for name, volume in found.items():
        assert volume == pytest.approx(exact[name], rel=VOLUME_RTOL), name
    assert sorted(links) == sorted(shared)
    world = world_matrices_recursive(root)
    for inst, source in shared.items():
        for (linked, volume), mine, theirs in zip(links[inst], nodes[inst].children, nodes[source].children):
            assert linked == theirs.name, (inst, linked)
            assert volume == pytest.approx(sum(exact[d.name] for d in mine.walk() if d.drawn), rel=VOLUME_RTOL)
            here, there = np.linalg.inv(world[inst]), np.linalg.inv(world[source])
            for a, b in zip(mine.walk(), theirs.walk()):
                assert a.symbol == b.symbol, (a.name, b.name)
                np.testing.assert_allclose(here @ world[a.name], there @ world[b.name], atol=1e-6, err_msg=a.name)
    return found, links


@pytest.mark.parametrize("model, pose_name", STEP_POSES)
def test_freecad_reads_every_part_by_name_with_its_volume(freecad, model, pose_name):
    _check_freecad(freecad[(model, pose_name)], _tree(model, pose_name))


def test_a_scenes_instances_posed_alike_are_one_compound_symbol_in_the_step(freecad):
    """The traffic's jam: ten cars posed alike; the STEP holds car0's parts
    once and cars 1 to 9 as further uses of them, and FreeCAD shows each as
    a link to car0's chassis, with its volume. The check fails where the
    sharing is wrong: a car moved in the tree alone no longer matches."""
    from armature.formats.step import shared_instances

    root = _tree(*SHARED_POSE)
    assert shared_instances(root) == {f"car{i}": "car0" for i in range(1, 10)}
    text = Path(freecad["files"][SHARED_POSE]).read_text()
    assert text.count("PRODUCT('car0_chassis'") == 1 and "PRODUCT('car1_chassis'" not in text
    assert all(f"PRODUCT('car{i}'" in text for i in range(10))
    found, links = _check_freecad(freecad[SHARED_POSE], root)
    assert links["car9"][0][0] == "car0_chassis" and "car9_chassis" not in found
    root.find("car3_front_left_wheel").location = translate((0, 0, 1)) * root.find("car3_front_left_wheel").place
    with pytest.raises(AssertionError):
        _check_freecad(freecad[SHARED_POSE], root)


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
