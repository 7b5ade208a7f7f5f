"""The browser page in a real browser: Debian's chromium, headless (SwiftShader's WebGL), driven by Playwright.

The page computes every M_local in JavaScript from the kit's joint
description and three.js composes matrixWorld; here each node's matrixWorld,
read from the page (``window.armature.world``), is held equal to the kit's
``armature tree MODEL --pose P --json`` to 1e-6 mm, for every shipped pose
set through the sliders (the traffic's count and spacing too, which rebuild
its layout), at random poses drawn here and at the middle of every
animation scrubbed on the timeline. Then what a person does: a value past
a slider typed into its field (refused in one line, nothing moves), a click
on a part (its node selected in the tree and its matrices shown), the table
tab (``armature table``), play and pause, a set saved from the page into the
pose file after another program wrote one there, a shift-drag on the
gripper that poses its chain through the server (the sliders follow; the
page's matrices are the kit's at the pose answered), and the static folder
served by a plain file server.

One browser for the session (pytest-playwright's ``browser``), one page per model.
"""

from __future__ import annotations

import contextlib
import functools
import http.server
import io
import json
import random
import shutil
import threading
from pathlib import Path

import numpy as np
import pytest
from playwright.sync_api import Page

from armature import models, paths
from armature.hierarchy import animation, joints, poses, table, tree
from armature.kinematics import animations as solving
from armature.kinematics import chain
from armature.view import assets, server, static

from browser import camera, drag, open_page, part_point, save_as, set_by_sliders, status, worlds
from conftest import SEED, cli_main

MODELS = ("robot_arm", "car", "humanoid", "tray", "solar_system", "traffic")
"""The models the issue names; the crowd and the hotel have the same page (docs/view.md) and their
descriptions are held to their trees in tests/test_view_description.py."""
TOLERANCE = 1e-6
"""mm: how closely each matrixWorld entry equals the kit's."""
RANDOM_POSES = 3


@pytest.fixture(scope="module")
def pages(browser, tmp_path_factory):
    """model -> (its server, its page in the browser), each opened on first use; the servers save into
    copies of the pose files."""
    root = tmp_path_factory.mktemp("view-pages")
    made: dict[str, tuple[server.Server, Page]] = {}

    def get(model: str):
        if model not in made:
            copy = root / f"{model}.json"
            shutil.copyfile(paths.pose_file(model), copy)
            srv = server.start(server.View(model, static.defaults(model), copy))
            made[model] = (srv, open_page(browser, srv.url))
        return made[model]

    yield get
    for srv, page in made.values():
        page.close()
        srv.shutdown()
        srv.server_close()


def kit_worlds(model: str, pose_name: str) -> dict[str, np.ndarray]:
    """``armature tree MODEL --pose P --json``'s world matrices (the command run in this process)."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert cli_main("tree", model, "--pose", pose_name, "--json") == 0
    return {d["name"]: np.array(d["world"]) for d in json.loads(out.getvalue())}


def tree_worlds(model: str, pose: dict[str, float]) -> dict[str, np.ndarray]:
    """The kit's world matrices of ``model`` in ``pose`` (what ``armature tree --json`` prints)."""
    return {d["name"]: np.array(d["world"]) for d in tree.describe(models.get(model).build(pose))}


def assert_equal(page_worlds: dict[str, list[float]], kit: dict[str, np.ndarray], where: str) -> None:
    assert list(page_worlds) == list(kit), f"{where}: the page's nodes {list(page_worlds)[:6]}... are not the kit's"
    worst = max(float(np.max(np.abs(np.array(page_worlds[n]).reshape(4, 4) - kit[n]))) for n in kit)
    assert worst <= TOLERANCE, f"{where}: a matrixWorld entry is {worst:.3g} off the kit's"


def on_step(p: joints.Parameter, rng: random.Random) -> float:
    lo, hi, step = p.slider
    return lo + step * rng.randint(0, round((hi - lo) / step))


@pytest.mark.parametrize("model", MODELS)
def test_every_shipped_pose_through_the_sliders_is_the_kits(model, pages):
    _, page = pages(model)
    for name, pose in poses.resolve_all(model).items():
        shown = set_by_sliders(page, pose)
        assert shown == pose, name
        assert_equal(worlds(page), kit_worlds(model, name), f"{model} {name}")


@pytest.mark.parametrize("model", MODELS)
def test_random_poses_are_the_kits(model, pages):
    _, page = pages(model)
    rng = random.Random(f"{SEED}-page-{model}")
    for _ in range(RANDOM_POSES):
        pose = {p.name: on_step(p, rng) for p in joints.parameters(model)}
        set_by_sliders(page, pose)
        assert_equal(worlds(page), tree_worlds(model, pose), f"{model} at {pose}")


@pytest.mark.parametrize("model", MODELS)
def test_the_middle_of_every_animation_is_the_kits(model, pages):
    _, page = pages(model)
    table = solving.resolve_all(model)  # target keyframes solved, as every reader takes them
    assert page.evaluate("armature.animations()") == list(table)
    for name, anim in table.items():
        page.select_option("#animation", name)
        mid = anim.duration / 2
        page.evaluate(
            "(t) => { const s = document.getElementById('scrub'); s.value = String(t);"
            " s.dispatchEvent(new Event('input', { bubbles: true })); }",
            mid,
        )
        want = anim.pose_at(mid)
        got = page.evaluate("armature.pose()")
        assert max(abs(got[k] - want[k]) for k in want) <= 1e-9, (name, got, want)
        assert page.input_value(f'.parameter[data-name="{next(iter(anim.moving()))}"] input.field') != ""
        assert_equal(worlds(page), tree_worlds(model, want), f"{model} {name} at {mid:g} s")
        for i in anim.between:  # a segment the solver poses: the kit's pose at a sample of its middle
            start, end = anim.keyframes[i].time, anim.keyframes[i + 1].time
            t = round((start + end) / 2 * assets.PAGE_RATE) / assets.PAGE_RATE
            got = page.evaluate("([name, t]) => armature.seek(name, t)", [name, t])
            want = anim.pose_at(t)
            assert max(abs(got[k] - want[k]) for k in want) <= 1e-9, (name, t, got, want)
            assert_equal(worlds(page), tree_worlds(model, want), f"{model} {name} at {t:g} s (solved)")


def test_a_value_past_the_slider_cannot_be_entered(pages):
    _, page = pages("robot_arm")
    set_by_sliders(page, {"theta": 10, "phi": 0, "psi": 0})
    before = worlds(page)
    field = page.locator('.parameter[data-name="theta"] input.field')
    field.fill("181")
    field.press("Enter")
    shown = status(page)
    assert shown["refused"] and shown["text"] == "theta = 181: is outside the range of theta, [-180, 180]", shown
    assert page.evaluate("armature.pose()")["theta"] == 10 and field.input_value() == "10"
    assert worlds(page) == before
    with pytest.raises(Exception, match="psi = 151: is outside the range of psi"):
        page.evaluate("armature.setPose({phi: 5, psi: 151})")
    assert page.evaluate("armature.pose()")["phi"] == 0  # nothing of a refused call applied
    field.fill("-12.5")
    field.press("Enter")
    assert page.evaluate("armature.pose()")["theta"] == -12.5
    page.locator('.parameter[data-name="psi"] input.slider').press("ArrowRight")
    assert page.evaluate("armature.pose()")["psi"] == 1


def test_a_click_on_a_part_selects_its_node_and_shows_its_matrices(pages):
    _, page = pages("robot_arm")
    set_by_sliders(page, {"theta": 0, "phi": 0, "psi": 0})
    point = page.evaluate(
        """() => { const v = armature.viewer; const c = v.renderer.domElement.getBoundingClientRect();
        const m = v.scene.getObjectByName("lower_arm"); m.updateMatrixWorld(true);
        const p = m.localToWorld(new m.position.constructor(0, 0, 50)).project(v.camera);
        return [c.left + (p.x + 1) / 2 * c.width, c.top + (1 - p.y) / 2 * c.height]; }"""
    )
    page.mouse.click(*point)
    assert page.evaluate("armature.selected()") == "lower_arm"
    assert page.text_content("#tree .node.selected .node-name") == "lower_arm"
    set_by_sliders(page, {"theta": 30})
    # the tables follow on the next animation frame: M_world's cells are the node's matrixWorld (to 3-4 decimals)
    page.wait_for_function(
        """() => { const w = armature.world("lower_arm");
        const cells = [...document.querySelectorAll("#m-world td")].map((td) => Number(td.textContent));
        return cells.length === 16 && cells.every((v, i) => Math.abs(v - w[i]) < 1e-3); }""",
        timeout=10_000,
    )
    local = [float(td.text_content() or "nan") for td in page.query_selector_all("#m-local td")]
    assert np.allclose(local, page.evaluate("armature.local('lower_arm')"), atol=1e-3)
    page.click('#tree .node[data-node="gripper"]')
    assert page.evaluate("armature.selected()") == "gripper"


def test_a_set_saved_in_the_page_is_in_the_file(pages):
    srv, page = pages("robot_arm")
    path = srv.view.poses_file
    original = json.loads(path.read_text())
    set_by_sliders(page, {"theta": -35, "phi": 25, "psi": -70})
    gui = {"theta": "33", "phi": "-4", "psi": "5"}  # another program (the GUI) saves a set after the page loaded
    written = json.loads(path.read_text())
    written["parameterSets"]["from_gui"] = gui
    path.write_text(json.dumps(written, indent=4) + "\n")
    assert save_as(page, "page_pose") == f"saved page_pose in {path}"
    doc = json.loads(path.read_text())
    assert doc["parameterSets"]["page_pose"] == {"theta": "-35", "phi": "25", "psi": "-70"}
    assert doc["parameterSets"]["from_gui"] == gui
    assert list(doc["parameterSets"]) == [*original["parameterSets"], "from_gui", "page_pose"]
    del doc["parameterSets"]["from_gui"]
    assert {k: v for k, v in doc["parameterSets"].items() if k != "page_pose"} == original["parameterSets"]
    assert doc["animations"] == original["animations"]
    assert page.evaluate("[...document.querySelectorAll('#preset option')].map((o) => o.value)")[-1] == "page_pose"
    before = path.read_bytes()
    for name, line in (
        ("page_pose", "set 'page_pose': is in the file already"),
        ('say"hi', "a pose name may hold only letters, digits and _"),
        ("a/b", "a pose name may hold only letters, digits and _"),
    ):
        assert line in save_as(page, name) and status(page)["refused"], name
        assert path.read_bytes() == before, name


def test_the_table_tab_is_armature_table(pages):
    _, page = pages("robot_arm")
    pose = poses.resolve("robot_arm", "wave")
    set_by_sliders(page, pose)
    page.click('[data-show="table-tab"]')
    page.wait_for_timeout(200)  # filled on the next frame
    rows = page.evaluate(
        "[...document.querySelectorAll('#table tbody tr')].map((tr) => [...tr.cells].map((td) => td.textContent))"
    )
    page.click('[data-show="tree-tab"]')
    kit = table.of_tree(models.get("robot_arm").build(pose))
    assert [r[0] for r in rows] == [k.node for k in kit]
    for shown, row in zip(rows, kit):
        assert shown[1] == row.symbol
        for text, want in zip(shown[2:], (row.scale, row.rotate, row.translate)):
            assert np.allclose([float(v) for v in text.split()], want, atol=0.01), (row.node, text, want)


def test_play_moves_the_model_and_the_sliders(pages):
    _, page = pages("car")
    page.select_option("#animation", page.evaluate("armature.animations()[0]"))
    page.evaluate("armature.seek(armature.animations()[0], 0)")
    before = page.evaluate("armature.pose()")
    page.click("#play")
    page.wait_for_function("document.getElementById('scrub').valueAsNumber > 0.3", timeout=20_000)
    page.click("#play")  # pause
    t = page.evaluate("armature.time()")["t"]
    now = page.evaluate("armature.pose()")
    assert now != before
    anim = animation.resolve_all("car")[page.evaluate("armature.animations()[0]")]
    want = anim.pose_at(t)
    assert max(abs(now[k] - want[k]) for k in want) <= 1e-6
    field = page.input_value('.parameter[data-name="distance"] input.field')
    assert abs(float(field) - now["distance"]) <= 1e-6
    page.wait_for_timeout(200)
    assert page.evaluate("armature.time()") == {"animation": anim.name, "t": t, "playing": False}


def page_tip(page: Page, node: str) -> np.ndarray:
    """Where the page's matrixWorld puts ``node``'s named tip (else its origin; mm, world frame)."""
    world = np.array(page.evaluate("(n) => armature.world(n)", node)).reshape(4, 4)
    return (world @ np.array([*(chain.tip("robot_arm", node) or (0.0, 0.0, 0.0)), 1.0]))[:3]


def assert_answer_applied(page: Page, answer: dict) -> None:
    """The page holds the pose the server answered: its pose, its numeric fields, every matrixWorld the kit's."""
    pose = page.evaluate("armature.pose()")
    assert pose == answer["pose"], (pose, answer)
    for name, value in pose.items():
        shown = page.input_value(f'.parameter[data-name="{name}"] input.field')
        assert abs(float(shown) - value) <= 1e-9, (name, shown, value)
    assert_equal(worlds(page), tree_worlds("robot_arm", pose), f"robot_arm at the answered {pose}")
    assert np.allclose(page_tip(page, answer["node"]), answer["point"], atol=1e-6)


def test_a_shift_drag_on_the_gripper_poses_its_chain(pages):
    """A real mouse: shift-drag the gripper; the server's answer moves the sliders, the page's matrices are
    the kit's at the pose answered, the target moved in the plane facing the camera, the camera did not
    move. Then a plain drag from the same point orbits and poses nothing."""
    _, page = pages("robot_arm")
    start = {"theta": 20, "phi": 10, "psi": 60}
    set_by_sliders(page, start)
    tip = page_tip(page, "gripper")
    grab = part_point(page, "gripper")
    view = camera(page)
    sent = page.evaluate("armature.reaching().requests")
    drag(page, grab, (-45, -35), shift=True)
    page.wait_for_function("!armature.reaching().busy", timeout=30_000)
    assert camera(page) == view, "the camera moved during a shift-drag: orbiting was not off"
    state = page.evaluate("armature.reaching()")
    assert 1 <= state["requests"] - sent <= 4, state  # 4 moves: at most one request each
    answer = state["last"]["answer"]
    assert answer is not None and answer["reached"] and answer["residual"] <= 1e-3, state
    assert answer["pose"] != start
    assert_answer_applied(page, answer)
    facing = np.array(
        page.evaluate("armature.viewer.camera.getWorldDirection(armature.viewer.camera.up.clone()).toArray()")
    )
    moved = np.array(answer["target"]) - tip
    assert np.linalg.norm(moved) > 10 and abs(moved @ facing) <= 1e-6 * np.linalg.norm(moved), (moved, facing)
    assert page.evaluate("armature.viewer.scene.getObjectByName('reach-target').position.toArray()") == pytest.approx(
        answer["target"], abs=1e-9
    )
    assert page.text_content("#reach") == f"gripper's tip to ({', '.join(f'{c:.1f}' for c in answer['target'])}): " + (
        f"{answer['residual']:.6f} mm"
    )
    assert page.evaluate("armature.selected()") == "gripper"
    drag(page, grab, (60, 0), shift=False, moves=2)
    assert camera(page) != view, "a plain drag no longer orbits"
    assert page.evaluate("armature.pose()") == answer["pose"]
    assert page.evaluate("armature.reaching().requests") == state["requests"]


def test_targets_sent_meanwhile_are_one_request_the_latest(pages):
    """One request in flight: four targets sent at once are two requests, the first and the last."""
    _, page = pages("robot_arm")
    set_by_sliders(page, {"theta": 0, "phi": 0, "psi": 0})
    out = page.evaluate(
        """async () => {
        const before = armature.reaching().requests;
        const sent = [[150, -30, 60], [140, -20, 70], [130, -10, 80], [120, 0, 90]].map((t) => armature.reach("gripper", t));
        const all = await Promise.all(sent);
        return {requests: armature.reaching().requests - before, last: all[3], same: all.every((a) => a === all[3])};
        }"""
    )
    assert out["requests"] == 2 and out["same"], out
    answer = out["last"]["answer"]
    assert answer["target"] == [120, 0, 90] and answer["reached"], answer
    assert_answer_applied(page, answer)
    set_by_sliders(page, {"theta": 5})  # a slider moved: the target is gone
    assert page.is_hidden("#reach")
    assert not page.evaluate("armature.viewer.scene.getObjectByName('reach-target').visible")


def test_a_target_out_of_reach_takes_the_nearest_pose_and_says_how_far(pages):
    _, page = pages("robot_arm")
    set_by_sliders(page, {"theta": 0, "phi": 0, "psi": 0})
    answer = page.evaluate("armature.reach('gripper', [500, 0, 60])")["answer"]
    assert answer["reached"] is False and answer["residual"] > 250, answer
    assert_answer_applied(page, answer)
    assert page.text_content("#reach").endswith(f"out of reach, the nearest point {answer['residual']:.3f} mm away")
    refused = page.evaluate("armature.reach('nowhere', [0, 0, 0])")
    assert refused["answer"] is None and "no node 'nowhere'" in refused["error"], refused
    assert status(page) == {"text": refused["error"], "refused": True}
    assert page.evaluate("armature.pose()") == answer["pose"]


def test_the_static_folder_works_from_a_plain_file_server(browser, tmp_path):
    folder = static.write(tmp_path / "site", "traffic", static.defaults("traffic"))
    handler = functools.partial(_Quiet, directory=str(folder))
    files = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=files.serve_forever, daemon=True).start()
    try:
        page = open_page(browser, f"http://127.0.0.1:{files.server_address[1]}/")
        assert page.is_hidden("#save-as") and page.is_hidden("#save")
        pose = poses.resolve("traffic", "jam")
        page.select_option("#preset", "jam")
        assert page.evaluate("armature.pose()") == pose
        assert_equal(worlds(page), kit_worlds("traffic", "jam"), "the static traffic, jam")
        assert page.evaluate("armature.save") is None and page.evaluate("armature.reach") is None
        page.close()
    finally:
        files.shutdown()
        files.server_close()
    assert not any(p.name.startswith("three") for p in Path(folder, "page").iterdir())


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):
        return
