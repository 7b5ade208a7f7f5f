"""armature.formats.gltf: the animated .glb, read by other programs than the kit's writer.

The kit writes glTF with its own code (json, struct, numpy); here it is read
by pygltflib, evaluated by this file's own sampler interpolation (LINEAR:
lerp for translations, slerp for rotations), checked by the Khronos validator
(npm gltf-validator) and imported by Blender 4.5 (PyPI's bpy, in its own
virtualenv ``.venv/blender``; ``make setup`` installs both).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pygltflib
import pytest
from build123d import Color

from armature import models
from armature.formats import gltf
from armature.hierarchy import animation, poses, tree
from armature.hierarchy.tree import world_matrices_recursive
from armature.meshes.mesh import tessellate

from conftest import ROOT, animated_models, cli_main, first_animation, format_models, run_cli, snapshot, suite_animation

FPS = 24
ANIMATIONS = {m: first_animation(m) for m in format_models(animated_models())}
NODE_MODULES = Path(sys.prefix) / "node" / "node_modules"  # make setup: npm install --prefix .venv/node
BLENDER_PYTHON = Path(sys.prefix) / "blender" / "bin" / "python"  # make setup: bpy in .venv/blender
TRANSLATION_ATOL = 1e-3  # mm, the bound
ROTATION_ATOL = 1e-6


@pytest.fixture(scope="module")
def glbs(tmp_path_factory):
    """Each model's first animation as .glb (at the suite's size: conftest.suite_poses), written once for the module."""
    out = tmp_path_factory.mktemp("glb")
    return {m: gltf.write_animation(suite_animation(m, a), out / f"{m}-{a}.glb", FPS) for m, a in ANIMATIONS.items()}


# -- an independent reader: pygltflib for the file, our own evaluation of it ----------

_COMPONENTS = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}
_DTYPES = {pygltflib.FLOAT: np.float32, pygltflib.UNSIGNED_INT: np.uint32}


def accessor(doc: pygltflib.GLTF2, index: int) -> np.ndarray:
    """An accessor's data as (count, components) (or (count,)) array."""
    acc = doc.accessors[index]
    view = doc.bufferViews[acc.bufferView]
    blob = doc.binary_blob()
    n = _COMPONENTS[acc.type]
    start = (view.byteOffset or 0) + (acc.byteOffset or 0)
    data = np.frombuffer(blob, dtype=_DTYPES[acc.componentType], count=acc.count * n, offset=start)
    return data.reshape(acc.count, n) if n > 1 else data


def slerp(a: np.ndarray, b: np.ndarray, u: float) -> np.ndarray:
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    dot = float(np.dot(a, b))
    if dot < 0:
        b, dot = -b, -dot
    if dot > 0.9999995:
        q = a + (b - a) * u
    else:
        theta = math.acos(dot)
        q = (math.sin((1 - u) * theta) * a + math.sin(u * theta) * b) / math.sin(theta)
    return q / np.linalg.norm(q)


def sample(times: np.ndarray, values: np.ndarray, t: float, path: str) -> np.ndarray:
    """A LINEAR sampler's value at ``t`` (glTF 2.0, Appendix C)."""
    if t <= times[0]:
        return values[0].astype(float)
    if t >= times[-1]:
        return values[-1].astype(float)
    k = int(np.searchsorted(times, t, side="right")) - 1
    u = (t - times[k]) / (times[k + 1] - times[k])
    a, b = values[k].astype(float), values[k + 1].astype(float)
    return slerp(a, b, u) if path == "rotation" else a + (b - a) * u


def trs(translation, rotation, scale) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = gltf.quaternion_matrix(rotation) @ np.diag(scale)
    m[:3, 3] = translation
    return m


def worlds_at(doc: pygltflib.GLTF2, t: float | None) -> dict[str, np.ndarray]:
    """Every node's world matrix at time ``t`` from the file alone (``None``: no animation)."""
    local = {}
    for i, node in enumerate(doc.nodes):
        assert node.matrix is None, node.name
        local[i] = [
            np.array(node.translation or [0, 0, 0], float),
            np.array(node.rotation or [0, 0, 0, 1], float),
            np.array(node.scale or [1, 1, 1], float),
        ]
    if t is not None:
        (anim,) = doc.animations
        for channel in anim.channels:
            sampler = anim.samplers[channel.sampler]
            assert sampler.interpolation == "LINEAR"
            value = sample(accessor(doc, sampler.input), accessor(doc, sampler.output), t, channel.target.path)
            local[channel.target.node][{"translation": 0, "rotation": 1, "scale": 2}[channel.target.path]] = value
    out: dict[str, np.ndarray] = {}

    def visit(i: int, parent: np.ndarray) -> None:
        world = parent @ trs(*local[i])
        out[doc.nodes[i].name] = world
        for c in doc.nodes[i].children or []:
            visit(c, world)

    for i in doc.scenes[doc.scene].nodes:
        visit(i, np.eye(4))
    return out


def in_kit_frame(worlds: dict[str, np.ndarray], model: str) -> dict[str, np.ndarray]:
    """The root's conversion (Y up, metres) taken out: the kit's world matrices (Z up, mm)."""
    back = np.linalg.inv(worlds[gltf.root_name(model)])
    return {name: back @ m for name, m in worlds.items() if name != gltf.root_name(model)}


def check_times(anim: animation.Animation) -> list[float]:
    """Five sampled times spread over the animation, and every keyframe's time."""
    samples = anim.sample_times(FPS)
    picks = [float(samples[i]) for i in np.linspace(0, len(samples) - 1, 5).round().astype(int)]
    return sorted(set(picks) | {k.time for k in anim.keyframes})


# -- the tests --------------------------------------------------------------------------


@pytest.mark.parametrize("model", format_models(animated_models()))
def test_nodes_and_hierarchy_are_the_trees(model, glbs):
    doc = pygltflib.GLTF2().load_binary(str(glbs[model]))
    anim = suite_animation(model, ANIMATIONS[model])
    described = tree.describe(models.get(model).build(anim.pose_at(0)))
    root = doc.nodes[doc.scenes[doc.scene].nodes[0]]
    assert doc.scenes[doc.scene].nodes == [0] and root.name == gltf.root_name(model) == f"{model} (Y up, m)"
    assert root.rotation == pytest.approx(gltf.ROOT_ROTATION) and root.scale == pytest.approx(gltf.ROOT_SCALE)
    assert [doc.nodes[c].name for c in root.children] == [described[0]["name"]]
    parent = {doc.nodes[c].name: n.name for n in doc.nodes for c in (n.children or [])}
    assert [n.name for n in doc.nodes[1:]] == [d["name"] for d in described]
    assert {d["name"]: d["parent"] or root.name for d in described} == parent
    for node in doc.nodes[1:]:
        assert node.scale is None and node.matrix is None, node.name  # M_local: translation + rotation only


def test_the_humanoids_hierarchy_is_armature_tree_json(glbs):
    doc = pygltflib.GLTF2().load_binary(str(glbs["humanoid"]))
    proc = run_cli("tree", "humanoid", "--pose", "stand", "--json")
    assert proc.returncode == 0, proc.stderr
    listed = json.loads(proc.stdout)
    parent = {doc.nodes[c].name: n.name for n in doc.nodes for c in (n.children or [])}
    assert [n.name for n in doc.nodes[1:]] == [d["name"] for d in listed]
    assert {d["name"]: d["parent"] or "humanoid (Y up, m)" for d in listed} == parent


@pytest.mark.parametrize("model", format_models(animated_models()))
def test_world_matrices_from_the_samplers_are_the_kits(model, glbs):
    """At five sampled times and every keyframe's time, every node's world
    matrix, computed from the file's own animation samplers, is the kit's tree
    at the interpolated pose, to 1e-3 mm, once the root's conversion is out."""
    doc = pygltflib.GLTF2().load_binary(str(glbs[model]))
    anim = suite_animation(model, ANIMATIONS[model])
    np.testing.assert_allclose(worlds_at(doc, 0)[gltf.root_name(model)], gltf.root_matrix(), atol=1e-12)
    build = models.get(model).build
    for t in check_times(anim):
        theirs = in_kit_frame(worlds_at(doc, t), model)
        ours = world_matrices_recursive(build(anim.pose_at(t)))
        assert list(theirs) == list(ours)
        for name, m in ours.items():
            np.testing.assert_allclose(
                theirs[name][:3, 3], m[:3, 3], atol=TRANSLATION_ATOL, rtol=0, err_msg=f"{model} t = {t:g} s {name}"
            )
            np.testing.assert_allclose(
                theirs[name][:3, :3], m[:3, :3], atol=ROTATION_ATOL, err_msg=f"{model} t = {t:g} s {name}"
            )


@pytest.mark.parametrize("model", format_models(animated_models()))
def test_channels_move_the_nodes_that_move_at_the_frame_rate(model, glbs):
    doc = pygltflib.GLTF2().load_binary(str(glbs[model]))
    anim = suite_animation(model, ANIMATIONS[model])
    (clip,) = doc.animations
    assert clip.name == anim.name
    build = models.get(model).build
    series = [world_matrices_recursive(build(anim.pose_at(float(t)))) for t in anim.sample_times(FPS)]
    locals_ = [{n.name: n.local_matrix() for n in build(anim.pose_at(float(t))).walk()} for t in anim.sample_times(FPS)]
    moving = {name for name in series[0] if any(not np.allclose(s[name], locals_[0][name]) for s in locals_)}
    targets = {doc.nodes[c.target.node].name for c in clip.channels}
    assert targets == moving and moving
    for s in clip.samplers:
        times = accessor(doc, s.input)
        np.testing.assert_allclose(times, anim.sample_times(FPS), atol=1e-6)
        assert times[0] == 0 and times[-1] == pytest.approx(anim.duration)
        frames = np.diff(times)
        assert frames.max() <= 1 / FPS + 1e-6  # no gap longer than a frame
        assert s.interpolation == "LINEAR"


@pytest.mark.parametrize("model", format_models(animated_models()))
def test_one_mesh_per_symbol_with_its_colour_in_its_own_frame(model, glbs):
    doc = pygltflib.GLTF2().load_binary(str(glbs[model]))
    root = models.get(model).build(suite_animation(model, ANIMATIONS[model]).pose_at(0))
    nodes = {n.name: n for n in doc.nodes}
    symbols: dict[str, set[int | None]] = {}
    for part in root.walk():
        node = nodes[part.name]
        if part.shape is None:
            assert node.mesh is None
            continue
        symbols.setdefault(part.symbol, set()).add(node.mesh)
        mesh = doc.meshes[node.mesh]
        assert mesh.name == part.symbol
        material = doc.materials[mesh.primitives[0].material]
        assert material.pbrMetallicRoughness.baseColorFactor == pytest.approx(list(Color(part.color)), abs=1e-6)
    assert all(len(m) == 1 for m in symbols.values()), symbols  # every instance uses one mesh
    assert len(doc.meshes) == len(symbols)
    if model == "car":
        assert (
            len(
                {
                    nodes[w].mesh
                    for w in ("front_left_wheel", "front_right_wheel", "rear_left_wheel", "rear_right_wheel")
                }
            )
            == 1
        )
    # the geometry unposed, in the part's own frame: the same vertices the kit tessellates
    part = next(p for p in root.walk() if p.shape is not None)
    vertices = accessor(doc, doc.meshes[nodes[part.name].mesh].primitives[0].attributes.POSITION)
    np.testing.assert_allclose(vertices, np.asarray(tessellate(part.shape).vertices), atol=1e-4)


def validate(path) -> dict:
    script = ROOT / "tests" / "tools" / "validate_gltf.cjs"
    if not (NODE_MODULES / "gltf-validator").is_dir():
        pytest.fail(f"the Khronos glTF validator is missing from {NODE_MODULES}: run `make setup`", pytrace=False)
    proc = subprocess.run(
        ["node", str(script), str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "NODE_PATH": str(NODE_MODULES)},
        stdin=subprocess.DEVNULL,
    )
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


@pytest.mark.parametrize("model", format_models(animated_models()))
def test_the_khronos_validator_finds_no_error(model, glbs):
    report = validate(glbs[model])
    assert report["errors"] == 0 and report["warnings"] == 0, report["first"]
    assert report["info"]["animationCount"] == 1


def test_the_khronos_validator_finds_a_broken_file(tmp_path, glbs):
    """The check can fail: a POSITION accessor without its bounds is an error."""
    doc = pygltflib.GLTF2().load_binary(str(glbs["robot_arm"]))
    doc.accessors[doc.meshes[0].primitives[0].attributes.POSITION].min = None
    broken = tmp_path / "broken.glb"
    doc.save_binary(str(broken))
    assert validate(broken)["errors"] >= 1


def test_blender_imports_every_models_glb(glbs):
    """Blender 4.5 (bpy from PyPI) imports each .glb headless: its objects are the
    tree's nodes under the model's root, and the one action spans the animation's frames."""
    if not BLENDER_PYTHON.exists():
        pytest.fail(f"{BLENDER_PYTHON} is missing: run `make setup` (it installs PyPI's bpy there)", pytrace=False)
    proc = subprocess.run(
        [str(BLENDER_PYTHON), str(ROOT / "tests" / "tools" / "blender_import.py"), *map(str, glbs.values())],
        capture_output=True,
        text=True,
        timeout=300,
        stdin=subprocess.DEVNULL,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    reports = [json.loads(line) for line in proc.stdout.splitlines() if line.startswith("{")]
    assert len(reports) == len(glbs)
    for model, report in zip(glbs, reports):
        anim = suite_animation(model, ANIMATIONS[model])
        described = tree.describe(models.get(model).build(anim.pose_at(0)))
        assert report["result"] == ["FINISHED"] and report["blender"].startswith("4.5")
        root = gltf.root_name(model)
        assert report["objects"] == {root: None, **{d["name"]: d["parent"] or root for d in described}}
        assert {d["name"] for d in described if d["name"] in report["meshes"]} == {
            n.name for n in models.get(model).build(anim.pose_at(0)).walk() if n.shape is not None
        }
        (frame_range,) = report["actions"].values()
        assert report["fps"] == FPS
        assert frame_range == pytest.approx([0, anim.duration * FPS], abs=1e-3), (model, frame_range)


def test_a_still_pose_as_glb(tmp_path):
    out = tmp_path / "glb"
    proc = run_cli("gltf", "robot_arm", "wave", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    path = out / "robot_arm-wave.glb"
    assert proc.stdout.strip() == str(path) and sorted(os.listdir(out)) == [path.name]
    doc = pygltflib.GLTF2().load_binary(str(path))
    assert not doc.animations
    theirs = in_kit_frame(worlds_at(doc, None), "robot_arm")
    ours = world_matrices_recursive(models.get("robot_arm").build(poses.resolve("robot_arm", "wave")))
    assert list(theirs) == list(ours)
    for name in ours:
        np.testing.assert_allclose(theirs[name], ours[name], atol=TRANSLATION_ATOL)
    assert validate(path)["errors"] == 0


def test_animate_refuses_a_bad_fps(exports_dir):
    """The written file itself: test_animation_frames runs `armature animate` end to end."""
    before = snapshot(exports_dir)
    for fps in ("0", "-24", "nan"):
        proc = run_cli("animate", "robot_arm", "pick_and_place", "--fps", fps, "--out", str(exports_dir))
        assert proc.returncode == 2 and len(proc.stderr.splitlines()) == 1 and "--fps" in proc.stderr, proc.stderr
    assert snapshot(exports_dir) == before


def test_export_format_glb_writes_the_still_glb_alone(tmp_path, capsys):
    """``armature export robot_arm wave --format glb`` (``cli.main`` in this
    process): exactly ``robot_arm-wave.glb``, the bytes ``armature gltf``
    writes, read back by pygltflib with the tree's node names."""
    out = tmp_path / "out"
    assert cli_main("export", "robot_arm", "wave", "--format", "glb", "--out", str(out)) == 0
    assert sorted(p.name for p in out.iterdir()) == ["robot_arm-wave.glb"]
    assert capsys.readouterr().out.split() == [str(out / "robot_arm-wave.glb")]
    assert (out / "robot_arm-wave.glb").read_bytes() == gltf.pose_bytes("robot_arm", poses.resolve("robot_arm", "wave"))
    doc = pygltflib.GLTF2().load(str(out / "robot_arm-wave.glb"))
    names = {n.name for n in doc.nodes}
    assert {"base", "lower_arm", "upper_arm", "gripper"} <= names, names
    from armature.exports import export

    assert [p.name for p in export.export_paths("robot_arm", "wave", out, ("glb",))] == ["robot_arm-wave.glb"]
