"""Random poses: the two implementations agree on poses nobody wrote by hand.

Each run draws new poses: the seed is fresh each run (or ``ARMATURE_SEED``),
printed in pytest's header and in every failure, so a failing pose can be
drawn again (``ARMATURE_SEED=<seed> make test``). Every parameter is drawn
uniformly across its whole slider, scene sizes too (a traffic scene's
``count``, 1 to 30 cars, a crowd's 1 to 1000 figures); ``ARMATURE_RANDOM_POSES``
examples per model (default 1; ``ARMATURE_WIDE=1`` makes it 3). The comparison is ``armature compare``'s: every part, then the
whole model against the union of OpenSCAD's parts. A scene is compared part
by part on three of its instances (cars or figures: the first, the last and
one drawn at random) and by the world matrix of every node of every
instance against OpenSCAD's own (its CSG tree): every instance's geometry
is the same few symbols, so that covers the scene while a run stays bounded.
"""

import os
import zlib

import numpy as np
import pytest

from armature import models
from armature.comparison import compare
from armature.hierarchy import joints, poses
from armature.hierarchy.tree import world_matrices_recursive
from armature.scad import csg

from conftest import SEED, WIDE

EXAMPLES = int(os.environ.get("ARMATURE_RANDOM_POSES", "3" if WIDE else "1"))


def random_pose(model: str, rng: np.random.Generator) -> dict[str, float]:
    """A complete pose of ``model``: every parameter uniform over its slider
    (whole numbers where the slider's step is whole and the parameter is a
    scene's, like ``count``), joints rounded to 1/1000 degree or mm."""
    pose = {}
    for p in joints.parameters(model):
        lo, hi, step = p.slider
        if not p.is_joint and float(step).is_integer():
            pose[p.name] = float(rng.integers(int(lo), int(hi), endpoint=True))
        else:
            pose[p.name] = round(float(rng.uniform(lo, hi)), 3)
    return pose


def test_random_poses_explore_every_slider():
    """Never the shipped all-defaults pose; scene sizes across their slider."""
    rng = np.random.default_rng(SEED)
    for model in models.names():
        defaults = {p.name: p.default for p in joints.parameters(model)}
        drawn = [random_pose(model, rng) for _ in range(200)]
        assert all(d != defaults for d in drawn)
        for p in joints.parameters(model):
            values = [d[p.name] for d in drawn]
            lo, hi, _ = p.slider
            assert lo <= min(values) and max(values) <= hi
            span = hi - lo
            assert max(values) - min(values) > 0.8 * span, f"{model}.{p.name} keeps to a corner of its slider"


@pytest.mark.parametrize("example", range(EXAMPLES))
@pytest.mark.parametrize("model", models.names())
def test_random_poses_agree(model, example, record):
    rng = np.random.default_rng([SEED, zlib.crc32(model.encode()), example])
    raw = random_pose(model, rng)
    pose = poses.validate(model, "random", raw, "<random>")
    label = f"random {example}"
    where = f"ARMATURE_SEED={SEED} example {example}: {raw}"
    if not joints.is_scene(model):
        # A model may keep its whole out of random poses (its module's RANDOM_WHOLE = False, with why): its
        # parts and placements are compared here, its whole in every shipped pose.
        whole = "parts" if getattr(models.module(model), "RANDOM_WHOLE", True) else None
        report = record(compare.compare_pose(model, pose, label, whole=whole))
        assert report.ok, f"{where}\n{report.table()}"
        return
    root = models.get(model).build(pose)
    ours = world_matrices_recursive(root)
    theirs = csg.node_frames(model, pose)
    assert list(theirs) == list(ours), where
    for name, frame in theirs.items():
        np.testing.assert_allclose(frame.matrix[:3, :3], ours[name][:3, :3], atol=1e-4, err_msg=f"{where}: {name}")
        np.testing.assert_allclose(frame.matrix[:3, 3], ours[name][:3, 3], atol=2e-3, err_msg=f"{where}: {name}")
    instances = root.children  # car0, car1, ... or figure0, ..., or room_0_00, room_0_01, ...
    count = len(instances)
    chosen = sorted({0, count - 1, int(rng.integers(0, count))})
    parts = [n.name for i in chosen for n in instances[i].walk() if n.drawn]  # each instance's own subtree
    assert parts, f"{where}: the chosen instances {chosen} draw nothing"
    report = record(
        compare.compare_pose(model, pose, f"{label} ({count} instances: {chosen})", whole=None, parts=parts)
    )
    assert report.ok, f"{where}\n{report.table()}"
