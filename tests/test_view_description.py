"""The joint description the browser page computes from (armature.view.description), read back in Python.

A description is taken from a model's tree in ONE pose (its first) and then
held equal to the tree the model builds at every shipped pose and at random
ones (names, parents, symbols and every M_local to 1e-9): so it is a
description of the model, not of that pose, the scenes' counts and spacings
included (a scene is one instance template). It carries no matrix of a
pose: only factors and formulas. tests/test_view_page.py holds the page's
JavaScript reading of the same description equal to ``armature tree``.
"""

from __future__ import annotations

import copy
import json
import random

import pytest

from armature import models
from armature.hierarchy import joints, poses
from armature.view import description, formula

from conftest import LARGE_POSES, SEED

RANDOM_POSES = 3
SCENE_COUNT_MAX = 12
"""The largest count a random pose of a scene takes here (the crowd's 1000 figures are its stadium pose's)."""


def random_pose(model: str, rng: random.Random) -> dict[str, float]:
    """A pose on the sliders' steps, as the Customizer would give one; a scene's counts kept small."""
    pose = {}
    for p in joints.parameters(model):
        lo, hi, step = p.slider
        value = lo + step * rng.randint(0, round((hi - lo) / step))
        if p.tab == joints.SCENE_TAB and step == 1 and lo >= 1:  # a count: of instances, floors, rooms
            value = min(value, SCENE_COUNT_MAX)
        pose[p.name] = value
    return pose


@pytest.mark.parametrize("model", models.names())
def test_one_description_gives_every_pose_back(model):
    table = poses.resolve_all(model)
    first = next(iter(table.values()))
    described = description.describe(model, first)
    for name, pose in table.items():
        if (model, name) not in LARGE_POSES:
            description.check(described, pose)
    rng = random.Random(f"{SEED}-{model}")
    for _ in range(RANDOM_POSES):
        description.check(described, random_pose(model, rng))


@pytest.mark.parametrize("model", models.names())
def test_a_description_holds_factors_not_matrices_of_a_pose(model):
    """Every factor is a translate, a rotate, a joint or a fixed matrix; every joint's value is a formula
    of the model's parameters (and of the instance's index in a scene's template), read in file order."""
    described = description.describe(model, poses.resolve(model, poses.available(model)[0]))
    names = {p.name for p in joints.parameters(model)}
    json.dumps(described, allow_nan=False)
    stack = [(described["tree"], False)]
    while stack:
        node, in_template = stack.pop()
        for f in node["factors"]:
            assert len({"translate", "rotate", "joint", "matrix"} & set(f)) == 1, f
            if "joint" in f:
                allowed = names | ({"i"} if in_template else set())
                assert formula.variables(f["value"]) <= allowed, (node["name"], f)
        stack += [(c, in_template) for c in node["children"]]
        if "instances" in node:
            stack.append((node["instances"]["body"], True))
    assert described["scene"] == ("instances" in described["tree"]) == joints.is_scene(model)


def test_a_description_off_by_one_factor_is_refused():
    """The check can fail: the robot arm's described elbow offset moved by 1e-6 mm."""
    pose = poses.resolve("robot_arm", "wave")
    described = description.describe("robot_arm", pose)
    broken = copy.deepcopy(described)
    upper = broken["tree"]["children"][0]["children"][0]
    assert upper["name"] == "upper_arm" and "translate" in upper["factors"][0]
    upper["factors"][0]["translate"][2] += 1e-6
    with pytest.raises(description.DescriptionError, match="upper_arm: the description's M_local is 1e-06 off"):
        description.check(broken, pose)


def test_a_joint_no_formula_drives_is_refused(monkeypatch):
    """The crowd without its joint_formula: its figures' joints are driven by no parameter of the crowd."""
    import dataclasses

    from armature.models import crowd

    monkeypatch.setattr(crowd, "MODEL", dataclasses.replace(crowd.MODEL, joint_formula=None))
    with pytest.raises(description.DescriptionError, match="joint figure0_torso_turn is driven by torso_turn"):
        description.describe("crowd", poses.resolve("crowd", "single"))


@pytest.mark.parametrize(
    ("f", "env", "value"),
    [
        (["*", 2, "x", 3], {"x": 1.5}, 9.0),
        (["-", 1, ["/", 6, 4]], {}, -0.5),
        (["mod", -7, 3], {}, 2.0),
        (["floor", ["/", 79, 40]], {}, 1.0),
        (["sin", 30], {}, 0.5),
        (["min", ["max", "x", 0], 180], {"x": 400}, 180.0),
    ],
)
def test_formulas(f, env, value):
    assert formula.evaluate(f, env) == pytest.approx(value, abs=1e-15)


@pytest.mark.parametrize(
    ("f", "why"),
    [
        (["pow", 2, 3], "not a number, a variable"),
        (["-", 1], "- takes 2"),
        ("y", "'y' is not a parameter"),
        (True, "boolean"),
    ],
)
def test_bad_formulas_are_refused(f, why):
    with pytest.raises(formula.FormulaError, match=why):
        formula.evaluate(f, {"x": 1})
