"""armature.comparison.figures: the comparison's terminal table says what failed, with numbers.

Real one-sided edits in a copy of the checkout, compared by ``armature
compare`` as a user runs it: the robot arm's elbow turned 1 degree more in
the .scad file only (the placement of the upper arm and the gripper), and
its base plate made a cone on both sides whose top radius is 0.5 mm larger
in the .scad file only (a cone, and the top cap it spills over)."""

import re

import pytest

from conftest import checkout_copy, edit_once, run_in_copy

ROW = re.compile(r"^(?P<part>\w+)\s+[\d.]+\s+[\d.]+\s+.*(?P<result>ok|MISMATCH: .*)$")
FIGURE = re.compile(
    r"^\s{4}(?P<name>placement mm|surface \S+|symmetric difference mm3)\s+"
    r"(?P<value>[\d.]+|nan) > (?P<tolerance>[\d.]+)(?P<rest>.*)$"
)


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    """The terminal table of ``armature compare robot_arm wave`` in the edited copy:
    part -> (its row's result, [(figure, value, tolerance, the rest of its line)])."""
    root = checkout_copy(tmp_path_factory.mktemp("figures"))
    scad, py = root / "scad" / "robot_arm.scad", root / "py" / "armature" / "models" / "robot_arm.py"
    edit_once(
        scad,
        "translate([0, ELBOW_OFFSET, LOWER_ARM_LENGTH]) rotate([0, psi, 0])",
        "translate([0, ELBOW_OFFSET, LOWER_ARM_LENGTH]) rotate([0, psi + 1, 0])",
    )
    edit_once(
        scad,
        "cylinder(h = BASE_PLATE_HEIGHT, r = BASE_RADIUS);",
        "cylinder(h = BASE_PLATE_HEIGHT, r1 = BASE_RADIUS, r2 = BASE_RADIUS - 5 + 0.5);",
    )
    edit_once(
        py,
        "cylinder(BASE_PLATE_HEIGHT, BASE_RADIUS)",
        "cylinder(BASE_PLATE_HEIGHT, r1=BASE_RADIUS, r2=BASE_RADIUS - 5)",
    )
    proc = run_in_copy(root, "-m", "armature", "compare", "robot_arm", "wave", "--whole", "none")
    assert proc.returncode == 1, proc.stdout[-3000:] + proc.stderr[-3000:]
    parts: dict[str, tuple[str, list]] = {}
    current = None
    for line in proc.stdout.splitlines():
        if (m := ROW.match(line)) and m["part"] in ("base", "lower_arm", "upper_arm", "gripper"):
            current = m["part"]
            parts[current] = (m["result"], [])
        elif (f := FIGURE.match(line)) and current:
            parts[current][1].append((f["name"], float(f["value"]), float(f["tolerance"]), f["rest"]))
    return parts, proc.stdout


def test_a_placement_error_shows_its_millimetres_and_tolerance(table):
    parts, text = table
    assert [p for p, (result, _) in parts.items() if result != "ok"] == ["base", "upper_arm", "gripper"], text
    for part in ("upper_arm", "gripper"):
        (figure,) = parts[part][1]
        name, value, tolerance, rest = figure
        assert name == "placement mm" and value > 1.0 and 0 < tolerance < 0.01, text  # about 86 mm x 1 degree
        assert "in build123d" in rest and "in OpenSCAD" in rest


def test_a_cones_radius_off_names_the_cone_with_its_figures(table):
    parts, text = table
    figures = {name: (value, tolerance, rest) for name, value, tolerance, rest in parts["base"][1]}
    assert {"surface openscad->build123d", "surface build123d->openscad"} <= set(figures), text
    for name in ("surface openscad->build123d", "surface build123d->openscad"):
        value, tolerance, rest = figures[name]
        assert value > tolerance and 0.3 < value < 0.6, text
        kinds = dict(re.findall(r"([a-z ]+?) ([\d.]+) > [\d.-]+", rest.split("out of tolerance: ")[1]))
        assert "cone" in {k.strip().removesuffix(" near curved edge") for k in kinds}, rest
    assert all(not figs for result, figs in (parts["lower_arm"],)), text  # a part that passes: no lines
