"""A new model is three files (and the pose file's link), for the suite too.

docs/new-model.md's example is a whole model, the desk lamp the kit ships (three joints, no animation):
the page's files are the shipped files, byte for byte, so the model a reader copies from the page is the
one ``make test`` passes. Every per-model test states its rule for any model; the lamp, with no animation
and one joint a node, holds them to it.
"""

import re

import pytest

from conftest import ROOT, animated_models, unanimated_line

PAGE = ROOT / "docs" / "new-model.md"
EXAMPLE = ("scad/desk_lamp.scad", "py/armature/models/desk_lamp.py", "poses/desk_lamp.json")


def page_files() -> dict[str, str]:
    """The page's code blocks that a line naming a file introduces (`` `scad/desk_lamp.scad`: ``)."""
    text = PAGE.read_text(encoding="utf-8")
    blocks = re.findall(r"^`([\w/.]+)`:\n\n```\w+\n(.*?)^```$", text, flags=re.M | re.S)
    return dict(blocks)


def test_the_pages_example_is_the_shipped_desk_lamp():
    """Each file of the example, as the page shows it, is the shipped file; the link is shown too."""
    shown = page_files()
    assert sorted(shown) == sorted(EXAMPLE), f"docs/new-model.md shows {sorted(shown)}, not the lamp's three files"
    for name in EXAMPLE:
        assert shown[name] == (ROOT / name).read_text(encoding="utf-8"), (
            f"docs/new-model.md's {name} is not the shipped file: copy the file into the page"
        )
    assert (ROOT / "scad" / "desk_lamp.json").readlink().as_posix() == "../poses/desk_lamp.json"
    assert "ln -s ../poses/desk_lamp.json desk_lamp.json" in PAGE.read_text(encoding="utf-8")


def test_a_model_without_an_animation_is_left_out_of_the_animation_tests_with_one_line():
    """The lamp has no animation (the page says one is optional): the animation tests leave it out, and the
    run says so in one line at its end, rather than failing or collecting nothing."""
    from armature.hierarchy import animation

    assert not animation.available("desk_lamp") and "desk_lamp" not in animated_models()
    assert unanimated_line("desk_lamp") == (
        'desk_lamp: no animation in poses/desk_lamp.json ("animations"): the animation tests '
        "(glTF, OpenSCAD's $t, frames) leave it out"
    )


def test_a_scene_may_take_another_size_in_the_whole_file_checks_and_the_suite_says_so(monkeypatch):
    """``SUITE_SIZE`` in a scene's module (the hotel's 200 rooms): the
    whole-file checks read a pose file of that size, every set, animations as
    they were; the suite says so in one line; a name that is no Scene
    parameter is refused. (The traffic given one here, in this process.)"""
    from armature import models
    from armature.hierarchy import animation, poses

    from conftest import suite_animation, suite_pose, suite_poses, suite_size, suite_size_line

    assert suite_poses("traffic") is None and suite_size("traffic") == {}
    import dataclasses

    traffic = models.module("traffic")
    monkeypatch.setattr(traffic, "MODEL", dataclasses.replace(traffic.MODEL, suite_size={"count": 2}))
    path = suite_poses("traffic")
    assert path is not None and path == suite_poses("traffic")
    assert list(poses.read_sets(path)) == poses.available("traffic")
    for name in poses.available("traffic"):
        assert suite_pose("traffic", name) == {**poses.resolve("traffic", name), "count": 2.0}, name
    anim = suite_animation("traffic", "move_off")
    assert anim.keyframes == animation.resolve("traffic", "move_off").keyframes
    assert {p["count"] for p in anim.poses.values()} == {2.0}
    assert suite_size_line("traffic").startswith("traffic: the whole-file checks") and "count = 2" in suite_size_line(
        "traffic"
    )
    monkeypatch.setattr(traffic, "MODEL", dataclasses.replace(traffic.MODEL, suite_size={"steer": 2}))
    with pytest.raises(AssertionError, match=r"traffic: Model\(suite_size=...\): \[.steer.\] are not Scene parameters"):
        suite_size("traffic")
