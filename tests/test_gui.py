"""The OpenSCAD GUI round trip, for real: no mocks.

A copy of ``scad/`` and ``poses/`` (the ``scad/robot_arm.json ->
../poses/robot_arm.json`` link kept) goes to a temporary root; the browser
page (``armature view``, in Debian's chromium) first saves a set,
``page_pose``, into the copy's pose file; then an Xvfb of its own runs the
OpenSCAD 2021.01 GUI on that file, and xdotool drives the Customizer the way
a person would:

1. the mouse wheel over the preset drop-down walks the sets in file order
   (``design default values``, rest, reach, wave, ...) to ``wave``;
2. "+" opens "Create new set of parameter"; the name ``gui_pose`` is typed
   and the GUI writes the file: ``gui_pose`` must hold wave's values, which
   shows the GUI listed the presets and applied the one picked;
3. the Joints group is opened, theta's spin box set to 12, and "save preset"
   writes ``gui_pose`` again, now theta 12, phi -15, psi -50;
4. the kit (``ARMATURE_ROOT`` = the copy) lists the new pose and exports it.

Widgets are found at fixed coordinates. They stay put because the test fixes
everything the layout depends on: the screen (1200x960, 96 dpi), the window
(moved to 0,0 and sized 1200x940; there is no window manager), an empty HOME
(no saved dock layout) and the font (a fontconfig file that knows only
DejaVu Sans). Before each click the test checks a pixel of the widget it is
about to use (a white line edit, a grey button), so a changed layout fails
with a clear message and a screenshot, never with a click in the wrong place.

Needs the Debian packages xvfb, xdotool, imagemagick (``import``),
fonts-dejavu-core and openscad; a missing one is a failure, not a skip.
"""

from __future__ import annotations

import contextlib
import json
import os
import select
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest

from conftest import ARMATURE, ROOT, run_cli

MODEL = "robot_arm"
POSE = "gui_pose"
WAVE = {"theta": "-35", "phi": "-15", "psi": "-50"}
PAGE_POSE = "page_pose"
PAGE_VALUES = {"theta": "20", "phi": "-30", "psi": "45"}
"""The set the browser page saves before the GUI opens the file."""
EDITED = {"theta": "12", "phi": "-15", "psi": "-50"}

SCREEN = (1200, 960)
WINDOW = (1200, 940)
# Customizer widgets, in screen pixels, for WINDOW at 0,0 with DejaVu Sans at 96 dpi.
PRESET = (960, 83)  # the preset drop-down (its editable line: typing there renames a set)
PRESET_WHITE = (960, 76)  # white only once the Customizer is enabled (after the first parse)
ADD = (1031, 83)  # "+": asks for a name, then writes a new set
ADD_FACE = (1031, 76)
SAVE = (1147, 83)  # "save preset": writes the current set
SAVE_FACE = (1147, 76)
JOINTS = (878, 112)  # the "Joints" group header (closed at start)
THETA = (1150, 146)  # theta's spin box, once the group is open
THETA_WHITE = (1160, 140)

TOOLS = {"Xvfb": "xvfb", "xdotool": "xdotool", "import": "imagemagick", "openscad": "openscad"}
DEJAVU = ("/usr/share/fonts/truetype/dejavu", "/usr/share/fonts/dejavu", "/usr/share/fonts/TTF")
BUDGET = 80.0  # seconds for the GUI part; the test as a whole stays under 90 s on 2 cores


class Gui:
    """One Xvfb and one OpenSCAD GUI, both started and stopped by this test."""

    def __init__(self, work: Path) -> None:
        self.work = work
        self.deadline = time.monotonic() + BUDGET
        self.procs: list[subprocess.Popen] = []
        self.display = ""
        self.window = ""
        self.shots = 0
        self.openscad_log = work / "openscad.log"

    # -- processes ---------------------------------------------------------

    def start_xvfb(self) -> None:
        read, write = os.pipe()
        try:
            proc = subprocess.Popen(
                [
                    "Xvfb",
                    "-displayfd",
                    str(write),
                    "-screen",
                    "0",
                    f"{SCREEN[0]}x{SCREEN[1]}x24",
                    "-dpi",
                    "96",
                    "-nolisten",
                    "tcp",
                    "-noreset",
                ],
                pass_fds=(write,),
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                stderr=open(self.work / "xvfb.log", "wb"),
                start_new_session=True,
            )
            self.procs.append(proc)
            os.close(write)
            write = -1
            number = b""
            while not number.endswith(b"\n"):
                ready, _, _ = select.select([read], [], [], self.left(10))
                chunk = os.read(read, 16) if ready else b""
                if not chunk:
                    self.fail(
                        f"Xvfb gave no display number (exit status {proc.poll()}); see {self.work / 'xvfb.log'}",
                        shot=False,
                    )
                number += chunk
        finally:
            os.close(read)
            if write != -1:
                os.close(write)
        self.display = f":{int(number)}"

    def start_openscad(self, scad: Path) -> None:
        home = self.work / "home"
        runtime = home / "runtime"
        runtime.mkdir(parents=True)
        runtime.chmod(0o700)
        fonts = self.work / "fonts.conf"
        fonts.write_text(
            '<?xml version="1.0"?>\n<!DOCTYPE fontconfig SYSTEM "fonts.dtd">\n<fontconfig>\n'
            f"  <dir>{dejavu_dir()}</dir>\n  <cachedir>{self.work / 'fontcache'}</cachedir>\n"
            '  <match target="pattern"><edit name="family" mode="prepend" binding="strong">'
            "<string>DejaVu Sans</string></edit></match>\n</fontconfig>\n"
        )
        env = {
            "PATH": os.environ.get("PATH", "/usr/bin:/bin"),
            "DISPLAY": self.display,
            "HOME": str(home),
            "XDG_CONFIG_HOME": str(home / ".config"),
            "XDG_CACHE_HOME": str(home / ".cache"),
            "XDG_DATA_HOME": str(home / ".local/share"),
            "XDG_RUNTIME_DIR": str(runtime),
            "QT_QPA_PLATFORM": "xcb",
            "FONTCONFIG_FILE": str(fonts),
            "LANG": "C.UTF-8",
            "LC_ALL": "C.UTF-8",
        }
        self.procs.append(
            subprocess.Popen(
                [shutil.which("openscad") or "openscad", str(scad)],
                cwd=scad.parent,
                env=env,
                stdin=subprocess.DEVNULL,
                stdout=open(self.openscad_log, "wb"),
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
        )

    def stop(self) -> None:
        """OpenSCAD first, then Xvfb: each by its own process group, TERM then KILL."""
        for proc in reversed(self.procs):
            if proc.poll() is None:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(proc.pid, signal.SIGTERM)
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=5)

    # -- time and failure --------------------------------------------------

    def left(self, at_most: float) -> float:
        left = self.deadline - time.monotonic()
        if left <= 0:
            self.fail(f"the GUI round trip took longer than {BUDGET:.0f} s")
        return min(at_most, left)

    def fail(self, message: str, shot: bool = True) -> None:
        where = ""
        if shot and self.display:
            try:
                path = self.screenshot("failure")
                where = f"; screenshot {path}"
            except Exception as exc:  # the failure itself matters more
                where = f"; no screenshot ({exc})"
        log = ""
        said = self.openscad_log.read_text(errors="replace").strip() if self.openscad_log.exists() else ""
        if said:
            log = "\nOpenSCAD said:\n" + said[-2000:]
        pytest.fail(f"{message}{where}{log}", pytrace=False)

    # -- X -------------------------------------------------------------------

    def x(self, *args: str, timeout: float = 10) -> str:
        """Run an X client (xdotool, import) on our display."""
        try:
            proc = subprocess.run(
                args,
                env={**os.environ, "DISPLAY": self.display},
                capture_output=True,
                timeout=self.left(timeout),
                stdin=subprocess.DEVNULL,
            )
        except subprocess.TimeoutExpired:
            self.fail(f"{' '.join(args)}: no answer in {timeout} s")
        if proc.returncode != 0:
            self.fail(
                f"{' '.join(args)}: exit status {proc.returncode}: {proc.stderr.decode(errors='replace').strip()}",
                shot=False,
            )
        return proc.stdout.decode(errors="replace")

    def screenshot(self, name: str) -> Path:
        self.shots += 1
        path = self.work / f"{self.shots:02d}-{name}.png"
        subprocess.run(
            ["import", "-display", self.display, "-window", "root", str(path)],
            capture_output=True,
            timeout=10,
            stdin=subprocess.DEVNULL,
        )
        return path

    def pixels(self) -> bytes:
        raw = subprocess.run(
            ["import", "-display", self.display, "-window", "root", "-depth", "8", "rgb:-"],
            capture_output=True,
            timeout=self.left(10),
            stdin=subprocess.DEVNULL,
        ).stdout
        if len(raw) != SCREEN[0] * SCREEN[1] * 3:
            self.fail(f"import gave {len(raw)} bytes for a {SCREEN[0]}x{SCREEN[1]} screen", shot=False)
        return raw

    @staticmethod
    def pixel(raw: bytes, at: tuple[int, int]) -> tuple[int, int, int]:
        i = (at[1] * SCREEN[0] + at[0]) * 3
        return raw[i], raw[i + 1], raw[i + 2]

    def wait_for_pixels(self, what: str, timeout: float, **points: tuple[tuple[int, int], str]) -> None:
        """Wait until every point has its colour: ``white`` (a line edit or spin box)
        or ``face`` (a button's light grey face)."""
        end = time.monotonic() + timeout
        while True:
            raw = self.pixels()
            seen = {name: self.pixel(raw, at) for name, (at, _) in points.items()}
            if all(colour_is(seen[name], colour) for name, (_, colour) in points.items()):
                return
            if time.monotonic() > end:
                self.fail(
                    f"{what}: the Customizer does not look as expected "
                    f"(pixels {seen}, wanted {{{', '.join(f'{n}: {c}' for n, (_, c) in points.items())}}}); "
                    "a different OpenSCAD build or font changes the layout"
                )
            time.sleep(0.2)

    def click(self, at: tuple[int, int]) -> None:
        self.x("xdotool", "mousemove", "--sync", str(at[0]), str(at[1]), "click", "1")

    def find_window(self, pattern: str, timeout: float) -> str:
        end = time.monotonic() + timeout
        while True:
            proc = subprocess.run(
                ["xdotool", "search", "--onlyvisible", "--name", pattern],
                env={**os.environ, "DISPLAY": self.display},
                capture_output=True,
                text=True,
                encoding="utf-8",
                errors="replace",
                timeout=self.left(10),
                stdin=subprocess.DEVNULL,
            )
            found = proc.stdout.split()
            if found:
                return found[0]
            if self.procs[-1].poll() is not None:
                self.fail(f"OpenSCAD exited with status {self.procs[-1].returncode}", shot=False)
            if time.monotonic() > end:
                self.fail(f"no window named {pattern!r} after {timeout} s")
            time.sleep(0.2)

    def place_main_window(self) -> None:
        """Move and size the main window until it stays so (there is no window manager)."""
        end = time.monotonic() + 15
        want = f"Position: 0,0 (screen: 0)\n  Geometry: {WINDOW[0]}x{WINDOW[1]}"
        while True:
            self.x("xdotool", "windowmove", self.window, "0", "0", "windowsize", self.window, *map(str, WINDOW))
            time.sleep(0.5)
            if want in self.x("xdotool", "getwindowgeometry", self.window):
                return
            if time.monotonic() > end:
                self.fail("the OpenSCAD window does not keep its size and place")


def colour_is(rgb: tuple[int, int, int], colour: str) -> bool:
    if colour == "white":
        return min(rgb) >= 250
    if colour == "face":  # an enabled button: light grey, not the dock's 239 nor white
        return all(244 <= c <= 252 for c in rgb) and max(rgb) - min(rgb) <= 3
    raise ValueError(colour)


def dejavu_dir() -> str:
    for folder in DEJAVU:
        if Path(folder, "DejaVuSans.ttf").exists():
            return folder
    pytest.fail(
        "the GUI test pins the font to DejaVu Sans: install fonts-dejavu-core "
        f"(looked for DejaVuSans.ttf in {', '.join(DEJAVU)})",
        pytrace=False,
    )


def check_tools() -> None:
    missing = sorted({pkg for tool, pkg in TOOLS.items() if shutil.which(tool) is None})
    if missing:
        pytest.fail(
            f"the GUI test needs {', '.join(missing)}: apt-get install {' '.join(missing)} (make setup installs them)",
            pytrace=False,
        )
    dejavu_dir()


def copy_tree(dest: Path) -> Path:
    """scad/ (with lib/) and poses/ into dest; symbolic links stay links."""
    for name in ("scad", "poses"):
        shutil.copytree(ROOT / name, dest / name, symlinks=True)
    link = dest / "scad" / f"{MODEL}.json"
    assert link.is_symlink() and os.readlink(link) == f"../poses/{MODEL}.json", (
        f"{ROOT / 'scad' / (MODEL + '.json')} should be a link to ../poses/{MODEL}.json"
    )
    return dest


def wait_for_file(path: Path, pred, what: str, gui: Gui, timeout: float = 10) -> str:
    """Poll ``path`` until ``pred(parsed JSON)`` holds; return its text."""
    end = time.monotonic() + timeout
    text = ""
    while True:
        try:
            text = path.read_text()
            if pred(json.loads(text)):
                return text
        except (OSError, ValueError):
            pass
        if time.monotonic() > end:
            gui.fail(f"{what}: {path} did not change as expected in {timeout} s; it holds:\n{text}")
        time.sleep(gui.left(0.1))


def joints_of(doc: dict, name: str) -> dict:
    body = doc.get("parameterSets", {}).get(name, {})
    return {k: body.get(k) for k in ("theta", "phi", "psi")}


def save_from_the_page(browser, pose_file: Path) -> dict:
    """The browser page (armature view) saves :data:`PAGE_POSE` into ``pose_file``, as a person would: the
    sliders moved, a name typed, "save as". The GUI's round trip then starts from the file the page wrote."""
    from armature.view import server, static

    from browser import open_page, save_as, set_by_sliders

    srv = server.start(server.View(MODEL, static.defaults(MODEL), pose_file))
    try:
        page = open_page(browser, srv.url)
        set_by_sliders(page, {k: float(v) for k, v in PAGE_VALUES.items()})
        line = save_as(page, PAGE_POSE)
        page.close()
    finally:
        srv.shutdown()
        srv.server_close()
    assert line == f"saved {PAGE_POSE} in {pose_file}", line
    return json.loads(pose_file.read_text())


@pytest.fixture(scope="module")
def round_trip(tmp_path_factory, browser):
    """Drive the GUI once, on a pose file the browser page has just saved a set into; hand the tests what
    the page and the GUI wrote, at each step."""
    check_tools()
    base = tmp_path_factory.mktemp("gui")
    root = copy_tree(base / "root")
    link, pose_file = root / "scad" / f"{MODEL}.json", root / "poses" / f"{MODEL}.json"
    shipped = json.loads(pose_file.read_text())
    original = save_from_the_page(browser, pose_file)
    work = base / "gui"
    work.mkdir()
    gui = Gui(work)
    started = time.monotonic()
    try:
        gui.start_xvfb()
        gui.start_openscad(root / "scad" / f"{MODEL}.scad")
        gui.window = gui.find_window(rf"^{MODEL}\.scad", timeout=30)
        gui.place_main_window()
        # Enabled once OpenSCAD has parsed the file; "+" and "save preset" also
        # tell the file was found writable.
        gui.wait_for_pixels(
            "start", 20, preset=(PRESET_WHITE, "white"), add=(ADD_FACE, "face"), save=(SAVE_FACE, "face")
        )
        gui.screenshot("started")

        # 1. wave: the wheel walks the drop-down, whatever has the keyboard focus
        # (picking a set moves the focus off the drop-down, so Down works once).
        # Up to the top ("design default values"), then one notch per set.
        order = ["design default values", *original["parameterSets"]]
        gui.x("xdotool", "mousemove", "--sync", *map(str, PRESET))
        for _ in range(len(order)):
            gui.x("xdotool", "click", "4")
        for _ in range(order.index("wave")):
            time.sleep(0.3)
            gui.x("xdotool", "click", "5")
        time.sleep(0.5)
        gui.screenshot("wave")

        # 2. "+" and a name: a new set from the current values.
        gui.click(ADD)
        dialog = gui.find_window("^Create new set of parameter", timeout=10)
        gui.x("xdotool", "windowfocus", "--sync", dialog)
        gui.x("xdotool", "type", "--delay", "30", POSE)
        gui.screenshot("named")
        gui.x("xdotool", "key", "Return")
        added = wait_for_file(pose_file, lambda d: POSE in d.get("parameterSets", {}), f'"+" then {POSE!r}', gui)
        link_after_add = link.is_symlink()

        # 3. theta = 12 in the Joints group, then "save preset" on gui_pose.
        gui.click(JOINTS)
        gui.wait_for_pixels("Joints group open", 5, theta=(THETA_WHITE, "white"))
        gui.click(THETA)
        gui.x("xdotool", "key", "ctrl+a")
        gui.x("xdotool", "type", "--delay", "30", EDITED["theta"])
        gui.x("xdotool", "key", "Return")
        time.sleep(0.3)
        gui.screenshot("theta")
        gui.click(SAVE)
        saved = wait_for_file(
            pose_file, lambda d: joints_of(d, POSE)["theta"] == EDITED["theta"], '"save preset" with theta = 12', gui
        )
        gui.screenshot("saved")
        return {
            "root": root,
            "shipped": shipped,
            "original": original,
            "added": added,
            "saved": saved,
            "link_after_add": link_after_add,
            "link_after_save": link.is_symlink(),
            "link_target": os.readlink(link) if link.is_symlink() else None,
            "seconds": time.monotonic() - started,
            "work": work,
        }
    finally:
        gui.stop()


def test_the_page_saved_its_set_and_kept_the_file(round_trip):
    """The page's save: its set exactly, every shipped set and the animations as they were."""
    page, shipped = round_trip["original"], round_trip["shipped"]
    assert page["parameterSets"][PAGE_POSE] == PAGE_VALUES
    assert list(page["parameterSets"]) == [*shipped["parameterSets"], PAGE_POSE]
    assert {k: v for k, v in page["parameterSets"].items() if k != PAGE_POSE} == shipped["parameterSets"]
    assert page["animations"] == shipped["animations"]


def test_the_customizer_lists_applies_and_saves_presets(round_trip):
    added, saved = json.loads(round_trip["added"]), json.loads(round_trip["saved"])
    # The GUI wrote through scad/robot_arm.json into poses/robot_arm.json: the link is still a link.
    assert round_trip["link_after_add"] and round_trip["link_after_save"], (
        "the GUI replaced scad/robot_arm.json (a link) with a file"
    )
    assert round_trip["link_target"] == f"../poses/{MODEL}.json"
    # "+" copied the preset picked in the drop-down: wave was listed and applied.
    assert joints_of(added, POSE) == WAVE, round_trip["added"]
    # "save preset" wrote the edited spin box into the same set.
    assert joints_of(saved, POSE) == EDITED, round_trip["saved"]
    # The other poses are as they were, in their order, with the new one last.
    original = round_trip["original"]["parameterSets"]
    assert list(saved["parameterSets"]) == [*original, POSE]
    for name, body in original.items():
        assert saved["parameterSets"][name] == body, name
    # The kit's animations, a top-level key the GUI does not know, are kept as they were
    # (the GUI writes every number as a string; the kit's file holds strings already).
    assert saved["animations"] == round_trip["original"]["animations"], round_trip["saved"]
    assert round_trip["seconds"] < BUDGET


def test_the_kit_reads_and_exports_the_pose_the_gui_saved(round_trip, tmp_path):
    root = round_trip["root"]
    env = {**os.environ, "ARMATURE_ROOT": str(root)}

    def armature(*args: str, timeout: float) -> subprocess.CompletedProcess:
        return subprocess.run(
            [*ARMATURE, *args],
            cwd=root,
            env=env,
            capture_output=True,
            text=True,
            encoding="utf-8",
            errors="replace",
            stdin=subprocess.DEVNULL,
            timeout=timeout,
        )

    listed = armature("poses", MODEL, "--json", timeout=60)
    assert listed.returncode == 0, (
        f"armature poses {MODEL} refuses the file the GUI wrote:\n{listed.stderr}\nthe file:\n{round_trip['saved']}"
    )
    assert json.loads(listed.stdout)[POSE] == {k: float(v) for k, v in EDITED.items()}

    animations = armature("animations", MODEL, "--json", timeout=60)
    assert animations.returncode == 0, animations.stderr
    assert json.loads(animations.stdout) == json.loads(run_cli("animations", MODEL, "--json").stdout)

    out = tmp_path / "exports"
    done = armature("export", MODEL, POSE, "--out", str(out), timeout=120)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in out.iterdir()) == sorted(
        f"{MODEL}-{POSE}-{side}.{ext}" for side in ("openscad", "build123d") for ext in ("stl", "3mf")
    )
    assert all((out / name).stat().st_size > 0 for name in os.listdir(out))
