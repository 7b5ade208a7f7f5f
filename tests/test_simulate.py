"""armature simulate following the motion: feed-forward tracking at every frame, the car rolling on a floor,
the humanoid standing on it, the video, and the one line without the sim extra (docs/simulation.md)."""

import itertools
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco's first import in this process: offscreen renders

import numpy as np
import pytest

from armature.hierarchy import animation
from armature.robots import floor, mjcf, simulate, video

from conftest import cli_main

EVERY_FRAME_MM = 0.5  # the bound with feed-forward, at every frame
TRAVEL_PCT = 1.0
HEADING_DEG = 1.0
SLIP_PCT = 1.0
TILT_DEG = 2.0
FOOT_SLIP_MM = 1.0
# Today's servos alone (docs/simulation.md's table): the largest error at each keyframe of pick_and_place, mm.
SERVOS_ALONE_KEYFRAMES = {"robot_arm": [0.0, 0.394, 1.034, 0.573, 0.459, 0.153], "humanoid": [0.0, 0.343, 0.46]}


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    return tmp_path_factory.mktemp("sim")


@pytest.mark.parametrize("model, name", [("robot_arm", "pick_and_place"), ("humanoid", "wave_hello")])
def test_feedforward_holds_every_body_to_the_tree_at_every_frame(out, model, name):
    """With feed-forward every body is within 0.5 mm of the tree at every frame (not only the keyframes); the
    servos alone lag between keyframes and meet the keyframes as today."""
    sim = simulate.Simulation.load(model, mjcf.write(model, out))
    anim = animation.resolve(model, name)
    fed = simulate.track(sim, anim, 24.0, 0.25)
    assert len(fed.times) > 24 * anim.duration
    worst = fed.errors.max(axis=1)
    assert worst.max() < EVERY_FRAME_MM, (fed.times[worst.argmax()], worst.max())
    alone = simulate.track(sim, anim, 24.0, 0.25, feedforward=False)
    today = SERVOS_ALONE_KEYFRAMES[model]
    np.testing.assert_allclose([k.largest for k in alone.keyframes[: len(today)]], today, atol=0.02)
    assert alone.errors.max() > 3.0  # between keyframes the servos alone trail the moving target
    assert "servos alone" in simulate.format_report(alone) and "servos alone" not in simulate.format_report(fed)


def floor_faults(tracking) -> list[str]:
    """The issue's rule for a car on the floor, at every keyframe: travel within 1 % of the driving slider's
    change, heading within 1 degree of the tree's, no wheel slipping more than 1 %."""
    faults = []
    for k in tracking.keyframes:
        f = k.floor
        assert f is not None, "a run on the floor reads the floor at every keyframe"
        if abs(f.travel_error) > TRAVEL_PCT:
            faults.append(f"keyframe {k.index} {k.pose}: travel {f.travel:.1f} mm for {f.driven:.1f} mm")
        if abs(f.heading) > HEADING_DEG:
            faults.append(f"keyframe {k.index} {k.pose}: heading {f.heading:+.2f} degrees off the tree's")
        for wheel, slip in f.wheel_slip.items():
            if abs(slip) > SLIP_PCT:
                faults.append(f"keyframe {k.index} {k.pose}: {wheel} slips {slip:+.2f} %")
    return faults


def test_the_car_rolls_on_the_floor_as_its_pose_says(out):
    """The chassis free, carried by the wheels' contacts: its travel is the pose's distance, its heading the
    tree's, each wheel's turn times the kit's radius its path; a wheel made larger in the MJCF alone slips."""
    xml = floor.write("car", out)
    anim = animation.resolve("car", "drive_off")
    sim = simulate.Simulation.load("car", xml)
    assert sim.free_root == "chassis_free" and "distance" in sim.servos and "heading" not in sim.servos
    tracking = simulate.track(sim, anim, 24.0, 0.5)
    assert [k.pose for k in tracking.keyframes] == ["parked", "cruise", "drive_away", "drive_away"]
    last = tracking.keyframes[-2].floor
    assert last is not None and last.driven == pytest.approx(800.0) and len(last.wheel_slip) == 4 and not last.foot_slip
    assert floor_faults(tracking) == []
    assert max(abs(f.tilt) for f in tracking.floor) < 1.0  # on its four wheels all the way

    broken = xml.with_name("car_broken.xml")
    doc = ET.parse(xml)
    sphere = doc.getroot().find(".//geom[@name='rear_left_wheel_contact']")
    assert sphere is not None and float(sphere.get("size", "")) == pytest.approx(0.02)  # the wheel's own radius
    sphere.set("size", "0.021")  # 5 % larger, in the MJCF alone
    doc.write(broken)
    faults = floor_faults(simulate.track(simulate.Simulation.load("car", broken), anim, 24.0, 0.5))
    assert any("rear_left_wheel_spin slips" in f for f in faults), faults


def test_the_humanoid_stands_five_seconds_on_the_floor(out):
    """``stand`` held 5 s with the torso free: within 2 degrees of vertical, at the tree's height and each foot
    within 1 mm, every frame."""
    sim = simulate.Simulation.load("humanoid", floor.write("humanoid", out))
    tracking = simulate.track(sim, animation.still("humanoid", "stand", 5.0), 24.0, 0.0)
    assert tracking.times[-1] == pytest.approx(5.0)
    assert sorted(tracking.floor[0].foot_slip) == ["left_lower_leg", "right_lower_leg"]
    assert max(f.tilt for f in tracking.floor) < TILT_DEG
    assert max(abs(f.height) for f in tracking.floor) < FOOT_SLIP_MM  # on the floor, not sinking through it
    assert max(max(f.foot_slip.values()) for f in tracking.floor) < FOOT_SLIP_MM


def _frames(path):
    from PIL import Image, ImageSequence

    with Image.open(path) as image:  # Pillow's GIF writer merges a frame equal to the last into its duration
        frames = [(np.asarray(frame.convert("RGB")), frame.info["duration"]) for frame in ImageSequence.Iterator(image)]
    return [f for f, _ in frames], [d for _, d in frames]


@pytest.mark.parametrize("fmt", ["auto", "gif"])
def test_the_video_shows_the_motion(tmp_path, capsys, fmt):
    """``--video``: one frame per frame of the run at its rate, the arm moving in them, the kit's colours (the
    servos alone: half the steps' cost, and the video is what is tested)."""
    code = cli_main(
        "simulate", "robot_arm", "pick_and_place", "--out", str(tmp_path), "--fps", "4", "--settle", "0.5",
        "--video", fmt, "--video-size", "160x120", "--no-feedforward",
    )  # fmt: skip
    assert code == 0, capsys.readouterr().err
    want = video.best_format() if fmt == "auto" else fmt
    written = [p.name for p in tmp_path.glob("robot_arm-pick_and_place.*") if p.suffix not in (".csv", ".png")]
    assert written == [f"robot_arm-pick_and_place.{want}"]
    count = math.floor((animation.resolve("robot_arm", "pick_and_place").duration + 0.5) * 4) + 1  # k / 4 s
    if want == "mp4":  # Pillow reads no mp4: ffmpeg's own ffprobe counts its frames
        probe = subprocess.run(
            ["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
             "stream=nb_read_frames,width,height,codec_name,avg_frame_rate", "-of", "json", str(tmp_path / written[0])],
            capture_output=True, text=True, check=True,
        )  # fmt: skip
        stream = json.loads(probe.stdout)["streams"][0]
        assert (int(stream["nb_read_frames"]), stream["width"], stream["height"]) == (count, 160, 120), stream
        assert stream["avg_frame_rate"] == "4/1" and stream["codec_name"] in ("h264", "mpeg4")
        return
    frames, durations = _frames(tmp_path / written[0])
    assert sum(durations) == pytest.approx(count * durations[0], abs=1) and durations[0] in (250, 260)
    assert frames[0].shape == (120, 160, 3)
    moving = [np.abs(a.astype(int) - b.astype(int)).mean() for a, b in itertools.pairwise(frames)]
    assert max(moving) > 0.5 and frames[0].std() > 10  # the arm moves; a picture, not a blank
    orange = (frames[8][..., 0] > 180) & (frames[8][..., 1] > 90) & (frames[8][..., 1] < 200) & (frames[8][..., 2] < 80)
    assert orange.sum() > 20  # the arm's orange links (the kit's colour table), not MuJoCo's grey


def test_simulate_without_the_sim_extra_says_what_to_install(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco now raises ImportError, as if not installed
    assert cli_main("simulate", "robot_arm", "pick_and_place", "--out", str(tmp_path / "o")) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'armature[sim]'" in err and "mujoco" in err, err
    assert not (tmp_path / "o").exists()


def test_the_floor_model_frees_the_root_and_drives_the_wheels_through_a_differential():
    view = floor.robot_view.view("car")
    plan = floor.plan(view)
    assert plan.freed == ("heading", "distance") and plan.grounded == ("steer",)
    assert plan.drives == {"distance": ("rear_left_wheel_spin", "rear_right_wheel_spin")}  # the unsteered pair
    assert [w.radius for w in plan.wheels] == pytest.approx([0.020] * 4)
    humanoid = floor.plan(floor.robot_view.view("humanoid"))
    assert humanoid.freed == ("torso_turn",) and not humanoid.wheels
    assert set(humanoid.grounded) == {f"{s}_{j}" for s in ("left", "right") for j in ("hip", "hip_raise", "knee")}
