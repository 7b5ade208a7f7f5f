"""armature.hierarchy.joints: the Customizer parameters are the one source of the joints."""

import re

import pytest

from armature import models, paths
from armature.hierarchy import joints

SCAD = """
/* [Joints] */
// Base turn
theta = 0; // [-180:1:180]
// Two-number slider
phi = 5; // [-90:90]
/* [Scene] */
count = 3; // [1:1:30]
label = "x";
/* [Hidden] */
part = "all";
secret = 7;
module m() { }
after = 1; // [0:1:2]
"""


def test_parse_reads_sliders_tabs_and_descriptions():
    params = {p.name: p for p in joints.parse_parameters(SCAD)}
    assert list(params) == ["theta", "phi", "count"]
    theta = params["theta"]
    assert (theta.minimum, theta.step, theta.maximum, theta.default) == (-180, 1, 180, 0)
    assert theta.description == "Base turn" and theta.tab == "Joints" and theta.is_joint
    assert (params["phi"].minimum, params["phi"].maximum, params["phi"].step) == (-90, 90, 1)
    assert params["count"].tab == "Scene" and not params["count"].is_joint


def test_parse_refuses_a_default_outside_its_slider():
    with pytest.raises(ValueError, match=r"x.scad:2: a = 5 lies outside"):
        joints.parse_parameters("/* [Joints] */\na = 5; // [0:1:3]\n", "x.scad")


def test_parse_refuses_an_empty_range():
    with pytest.raises(ValueError, match="empty"):
        joints.parse_parameters("a = 0; // [3:1:0]\n")


def test_check_names_the_range():
    (p,) = joints.parse_parameters("/* [Joints] */\nphi = 0; // [-90:1:90]\n")
    p.check(90.0)
    with pytest.raises(ValueError, match=r"outside the range of phi, \[-90, 90\]"):
        p.check(90.5)
    with pytest.raises(ValueError, match="not a finite"):
        p.check(float("nan"))


def test_robot_arm_joints_come_from_its_scad_file():
    names = [j.name for j in joints.joints("robot_arm")]
    assert names == ["theta", "phi", "psi"]
    text = paths.scad_file("robot_arm").read_text()
    for j in joints.joints("robot_arm"):
        found = re.search(rf"^{j.name} = (.+)$", text, re.M)
        assert found is not None, f"no assignment of {j.name}"
        line = found.group(1)
        assert f"[{j.minimum:g}:{j.step:g}:{j.maximum:g}]" in line


@pytest.mark.parametrize("model", models.names())
def test_every_model_has_joints_each_with_a_slider(model):
    params = joints.parameters(model)
    assert any(p.is_joint for p in params)
    for p in params:
        assert p.minimum is not None, f"{model}.{p.name} has no slider range"


def test_unknown_model():
    with pytest.raises(KeyError, match="unknown model 'nope'"):
        joints.parameters("nope")


def test_customizer_names_are_the_shown_literals():
    text = 'a = 1; // [0:5]\nb = "x";\nc = 2 * a;\nd = true;\n/* [Hidden] */\npart = "all";\nmodule m() {}\ne = 3;\n'
    assert joints.customizer_names(text) == {"a", "b", "d"}
