"""Shared fixtures. Tests run the real OpenSCAD and the real build123d, and
write only below pytest's ``tmp_path``."""

from __future__ import annotations

import copy
import fcntl
import hashlib
import json
import os
import pickle
import secrets
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from armature import models
from armature.hierarchy import poses

ROOT = Path(__file__).resolve().parents[1]

SEED = int(os.environ.get("ARMATURE_SEED") or secrets.randbits(32))
"""The seed of this run's random poses: fresh each run unless ``ARMATURE_SEED`` is set."""


def pytest_report_header(config):
    return f"random poses: ARMATURE_SEED={SEED} (set it to draw the same poses again)"


def animated_models() -> list[str]:
    """The models whose pose file has at least one animation, for parametrize:
    the animation tests run on these; a model without one gets one line at the
    end of the run (:func:`unanimated_line`), not a broken collection."""
    from armature.hierarchy import animation

    return [m for m in models.names() if animation.available(m)]


def first_animation(model: str) -> str:
    """The name of ``model``'s first animation (a model of :func:`animated_models`)."""
    from armature.hierarchy import animation

    return animation.available(model)[0]


def unanimated_line(model: str) -> str:
    """The suite's one line about a model without an animation."""
    return (
        f'{model}: no animation in poses/{model}.json ("animations"): the animation tests '
        "(glTF, OpenSCAD's $t, frames) leave it out"
    )


RUN_FOLDERS = ("ARMATURE_COMPARISONS", "ARMATURE_TEST_CACHE")
"""The run's folders its workers share (made by the controller, removed at its end)."""


def pytest_configure(config):
    """In the controlling process (not an xdist worker): hand the workers, which
    start after this, the run's seed, a folder for their comparisons and one
    kit cache for all of them (fresh ones, even where a pytest run by a test
    inherited its parent's)."""
    if hasattr(config, "workerinput"):  # an xdist worker: its controller set these
        return
    os.environ["ARMATURE_SEED"] = str(SEED)
    for name in RUN_FOLDERS:
        os.environ[name] = tempfile.mkdtemp(prefix=f"{name.lower().replace('_', '-')}-")


def pytest_unconfigure(config):
    if hasattr(config, "workerinput"):
        return
    for name in RUN_FOLDERS:
        if os.environ.get(name, "").startswith(tempfile.gettempdir()):
            shutil.rmtree(os.environ[name], ignore_errors=True)


SINGLE_WORKER = {"test_compare.py", "test_random_poses.py"}
"""Files whose tests xdist may spread over its workers one by one; every other
file keeps to one worker (`--dist loadgroup`), so its module fixtures (a GUI,
FreeCAD, an export) run once."""

SHARED_WORKER = {"test_kinematics.py": "test_urdf"}
"""Files that run in another file's worker, for a session fixture they share:
test_kinematics checks its solutions with Pinocchio on the URDFs test_urdf
writes (:func:`urdfs`; the humanoid's inertials alone take 10-40 s)."""


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.path.name not in SINGLE_WORKER:
            item.add_marker(pytest.mark.xdist_group(SHARED_WORKER.get(item.path.name, item.path.stem)))


class URDFs:
    """The kit's URDF of a model (``armature urdf``), written on first use, once a worker: ``urdfs(model)``
    is its ``.urdf``, all below :attr:`folder`."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self._made: dict[str, Path] = {}

    def __call__(self, model: str) -> Path:
        if model not in self._made:
            from armature.robots import urdf

            self._made[model] = urdf.write(model, self.folder)
        return self._made[model]


@pytest.fixture(scope="session")
def urdfs(tmp_path_factory) -> URDFs:
    """:class:`URDFs` below the session's temporary folder."""
    return URDFs(tmp_path_factory.mktemp("urdf"))


CHROMIUM_ARGS = [
    "--use-angle=swiftshader",  # WebGL2 in software: no GPU here
    "--enable-unsafe-swiftshader",
    # the machine's network is closed: no background fetches, updates, sync or QUIC
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-quic",
    "--no-first-run",
]
"""Debian's chromium as the page's tests run it, headless (docs/view.md); as root also ``--no-sandbox``."""


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    """pytest-playwright's launch of Debian's chromium (``make system`` installs it; Playwright downloads no
    browser of its own), or of ``$ARMATURE_CHROMIUM``: one browser a worker, for the session."""
    args = [*CHROMIUM_ARGS, *(["--no-sandbox"] if os.geteuid() == 0 else [])]
    executable = os.environ.get("ARMATURE_CHROMIUM") or tool("chromium")
    return {**browser_type_launch_args, "executable_path": executable, "args": args}


ARMATURE = [sys.executable, "-m", "armature"]
REPORTS = Path(os.environ.get("ARMATURE_REPORTS") or ROOT / "reports")
"""Where a failing comparison's report and pictures go (``reports/``, ignored by
git; ``make test`` writes its JUnit XML there too). The one place the suite
writes outside pytest's temporary folder, and only when a comparison fails."""


@pytest.fixture(scope="session", autouse=True)
def kit_cache(tmp_path_factory):
    """The kit's cache (engine probes, symbol meshes) for the whole run, for
    this process and the ones it starts: the run's one folder, which every
    xdist worker shares (an entry is made under its lock, so two at once make
    it once: a symbol's meshes are made once a run, not once a worker), else
    one below pytest's temporary folder."""
    shared = os.environ.get("ARMATURE_TEST_CACHE")
    folder = Path(shared) if shared else tmp_path_factory.mktemp("kit-cache")
    before = os.environ.get("ARMATURE_CACHE")
    os.environ["ARMATURE_CACHE"] = str(folder)
    yield folder
    if before is None:
        os.environ.pop("ARMATURE_CACHE", None)
    else:
        os.environ["ARMATURE_CACHE"] = before


WIDE = os.environ.get("ARMATURE_WIDE") == "1"
"""``ARMATURE_WIDE=1`` (``make test-wide``): each check that repeats one code path over many cases on
every case (:func:`format_models`: every model, not :data:`FORMAT_MODELS`; :func:`sampled_model_poses`:
every shipped pose, not one a model; FreeCAD reads every shipped pose's STEP, PrusaSlicer slices both
implementations' 3MFs, three random poses a model). ``make test`` runs a few of each so that it keeps under
five minutes (docs/make.md, "make test"); the comparison of every model in every pose is never cut."""

FORMAT_MODELS = ("robot_arm", "car", "humanoid", "traffic")
"""The models a per-model check of a file format, a reader or another engine runs on in ``make test``
(:func:`format_models`): the lecture's robot arm, car (formula joints: the wheels' spin) and humanoid
(curved parts meeting at seams, the deepest tree) and the traffic (a scene of instances). The tray, the
dearest model of all (15 parts of the humanoid's and the teapot's, every pose with seams), is compared in
every pose always and written by every format with ``ARMATURE_WIDE=1``."""


def format_models(names: list[str] | None = None) -> list[str]:
    """The models (of ``names``, default every model) a per-model check of a writer, a reader or an engine
    runs on: :data:`FORMAT_MODELS` in ``make test``, every one with ``ARMATURE_WIDE=1``. A writer is the same
    code for every model; each model's geometry is compared in every pose always (test_compare)."""
    every = list(names) if names is not None else list(models.names())
    return every if WIDE else [m for m in every if m in FORMAT_MODELS]


LARGE_POSES = {("crowd", "stadium")}
"""Poses too big for every per-pose test of the suite: the 1000-figure
stadium is held by tests/test_models_crowd.py (every figure's frames, one
joint of one figure off) and by ``make bench``; ``ARMATURE_LARGE=1`` puts it
in every per-pose test too."""


def model_poses() -> list[tuple[str, str]]:
    """Every (model, pose) of the kit's pose files, for parametrize (without
    :data:`LARGE_POSES` unless ``ARMATURE_LARGE=1``)."""
    large = os.environ.get("ARMATURE_LARGE") == "1"
    return [(m, p) for m in models.names() for p in poses.available(m) if large or (m, p) not in LARGE_POSES]


def sampled_model_poses() -> list[tuple[str, str]]:
    """(model, pose) for a check that runs an outside program once a pose (the GUI's opening view): every
    one of :func:`model_poses` with ``ARMATURE_WIDE=1``; in ``make test`` one a model, drawn by the run's
    :data:`SEED` (each run another; ``ARMATURE_SEED`` draws the same again)."""
    import random

    every = model_poses()
    if WIDE:
        return every
    drawn = []
    for model in models.names():
        shipped = [p for m, p in every if m == model]
        if shipped:
            drawn.append((model, random.Random(f"{SEED} {model}").choice(shipped)))
    return drawn


def ended(pid: int, within: float = 10) -> bool:
    """Whether process ``pid`` has ended (no longer there, or a zombie) within ``within`` seconds."""
    deadline = time.monotonic() + within
    while time.monotonic() < deadline:
        try:
            with open(f"/proc/{pid}/stat") as stat:
                if stat.read().rsplit(") ", 1)[1].startswith("Z"):
                    return True
        except FileNotFoundError:
            return True
        time.sleep(0.05)
    return False


def snapshot(folder: Path) -> dict[str, str]:
    """File name -> sha256 of everything in ``folder`` (hidden files too)."""
    if not folder.exists():
        return {}
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}


def cli_main(*argv: str) -> int:
    """``armature ARGV`` in this process (``cli.main``: the command's own code,
    without a new interpreter's imports; it gives back pytest's SIGTERM and
    SIGINT handlers and the engine, test_cli holds that), argparse's refusal
    (``SystemExit``) returned as its exit code."""
    from armature.cli import app

    try:
        return app.main(list(argv))
    except SystemExit as stop:
        assert isinstance(stop.code, int), stop.code
        return stop.code


def tool(name: str, package: str | None = None) -> str:
    """The path of a program the suite runs; missing, the test fails saying
    that ``make setup`` installs it (Debian's ``package``, default ``name``)."""
    path = shutil.which(name)
    assert path, f"{name} is missing: run `make setup` (it installs {package or name} with apt-get)"
    return path


def run_cli(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    """``python -m armature ARGS`` as a user would run it."""
    return subprocess.run(
        [*ARMATURE, *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        encoding="utf-8",
        stdin=subprocess.DEVNULL,
        timeout=600,
    )


@pytest.fixture
def pose_file(tmp_path):
    """Write a pose file: a dict is dumped as JSON, str and bytes are written as they are."""

    def write(content, name: str = "poses.json") -> Path:
        path = tmp_path / name
        if isinstance(content, dict):
            path.write_text(json.dumps(content))
        elif isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content)
        return path

    return write


@pytest.fixture
def exports_dir(tmp_path) -> Path:
    """An exports folder that already holds an earlier export, to show it survives."""
    out = tmp_path / "exports"
    out.mkdir()
    (out / "robot_arm-wave-openscad.stl").write_bytes(b"an earlier export")
    return out


def pose_set(**sets) -> dict:
    """A Customizer parameter-set document."""
    return {"fileFormatVersion": "1", "parameterSets": sets}


PRINT_POSE = {"traffic": "single", "crowd": "single"}
"""The pose of each model that the export tests write (default: its first)."""


def export_pose(model: str) -> str:
    wanted = PRINT_POSE.get(model)
    return wanted if wanted in poses.available(model) else poses.available(model)[0]


def suite_size(model: str) -> dict[str, float]:
    """The scene parameters ``model``'s module asks the suite's whole-file checks to take
    (its Model's ``suite_size``, docs/new-model.md), or nothing.

    Raises:
        AssertionError: a name that is not a parameter of the model's Scene tab.
    """
    from armature.hierarchy import joints

    size = dict(models.get(model).suite_size)
    scene = {p.name for p in joints.parameters(model) if p.tab == joints.SCENE_TAB}
    assert set(size) <= scene, (
        f"{model}: Model(suite_size=...): {sorted(set(size) - scene)} are not Scene parameters of {model}"
    )
    return size


def suite_poses(model: str) -> Path | None:
    """The pose file the suite's whole-file checks read for ``model``: ``None``
    (``poses/<model>.json`` itself) unless the model sets :func:`suite_size`;
    then a copy of it with those values in every parameter set, its
    animations as they are, written once a run below the run's folder."""
    size = suite_size(model)
    if not size:
        return None
    from armature import paths

    text = paths.pose_file(model).read_text(encoding="utf-8")
    key = hashlib.sha256(json.dumps([text, size], sort_keys=True).encode()).hexdigest()[:16]
    folder = Path(os.environ.get("ARMATURE_TEST_CACHE") or tempfile.gettempdir()) / "suite-poses" / key
    path = folder / f"{model}.json"  # named by its content: never stale
    if not path.exists():
        doc = json.loads(text)
        for values in doc["parameterSets"].values():
            values.update({k: f"{v:g}" for k, v in size.items()})
        folder.mkdir(parents=True, exist_ok=True)
        tmp = folder / f".{model}.{os.getpid()}.json"
        tmp.write_text(json.dumps(doc, indent=4), encoding="utf-8")
        tmp.replace(path)  # xdist's workers may write it at once: each a whole file
    return path


def suite_pose(model: str, pose_name: str) -> poses.Pose:
    """``pose_name`` of ``model`` as the suite's whole-file checks take it (:func:`suite_poses`)."""
    return poses.resolve(model, pose_name, suite_poses(model))


def suite_animation(model: str, name: str):
    """The animation ``name`` of ``model`` as the suite's whole-file checks take it (:func:`suite_poses`),
    its targets solved (armature.kinematics.animations, as every reader takes it)."""
    from armature.kinematics import animations

    return animations.resolve(model, name, suite_poses(model))


def suite_size_line(model: str) -> str:
    """The suite's one line about a model whose whole-file checks take another size."""
    size = ", ".join(f"{k} = {v:g}" for k, v in suite_size(model).items())
    return (
        f"{model}: the whole-file checks (exports, admesh, PrusaSlicer, colours, OpenSCAD's own render, glTF and "
        f"Blender, the animation's frames and $t file) take {size} (Model(suite_size=...), py/armature/models/{model}.py); "
        "every shipped pose and the random ones are compared at their own size"
    )


@pytest.fixture(scope="session")
def exported(tmp_path_factory):
    """Export one pose of a model once a run, at the suite's size
    (:func:`suite_poses`): {"<impl>.<ext>": path}. Read them,
    never change them: every xdist worker gets the same files, from the run's
    shared folder (``ARMATURE_TEST_CACHE``), the first to ask exporting while
    the others wait on its lock (test_export, test_printable, test_clean run on
    different workers: a model exported once, not once a worker)."""
    from armature.exports import export

    shared = os.environ.get("ARMATURE_TEST_CACHE")
    base = Path(shared) / "exports" if shared else tmp_path_factory.mktemp("exports")
    base.mkdir(parents=True, exist_ok=True)
    done: dict[str, dict[str, Path]] = {}

    def get(model: str) -> dict[str, Path]:
        if model not in done:
            out, finished = base / model, base / f"{model}.done"
            with open(base / f"{model}.lock", "w") as lock:
                fcntl.flock(lock, fcntl.LOCK_EX)
                if not finished.exists():
                    shutil.rmtree(out, ignore_errors=True)
                    (job,) = export.plan(export_pose(model), model, suite_poses(model))
                    export.export(job, out)
                    finished.touch()
            done[model] = {p.name.rsplit("-", 1)[1]: p for p in sorted(out.iterdir())}
        return done[model]

    return get


COMPARISONS: list = []
"""Every armature.comparison.figures.Report the suite made through ``record``, printed at the end."""


@pytest.fixture
def record():
    """Keep a comparison report for the summary CI prints after the tests
    (pickled into the run's folder: xdist's workers are other processes)."""

    def keep(report):
        COMPARISONS.append(report)
        folder = os.environ.get("ARMATURE_COMPARISONS")
        if folder:
            kept = copy.copy(report)
            kept.meshes = {}
            name = f"{time.time_ns()}-{os.environ.get('PYTEST_XDIST_WORKER', 'main')}-{len(COMPARISONS)}.pickle"
            Path(folder, name).write_bytes(pickle.dumps(kept))
        return report

    return keep


def _comparisons() -> list:
    """Every report recorded in this run, by any process, in the order made."""
    folder = os.environ.get("ARMATURE_COMPARISONS")
    if not folder or not Path(folder).is_dir():
        return list(COMPARISONS)
    files = sorted(Path(folder).glob("*.pickle"), key=lambda p: int(p.name.split("-")[0]))
    return [pickle.loads(p.read_bytes()) for p in files]


def pytest_terminal_summary(terminalreporter):
    """CI's mesh comparisons: per model and pose, the part nearest its
    tolerance (its largest surface distance) and the whole.

    Where ``GITHUB_STEP_SUMMARY`` names a file (GitHub Actions), the same
    table is appended to it as Markdown: the job's summary page shows it.
    """
    if hasattr(terminalreporter.config, "workerinput"):
        return
    for model in models.names():
        if model not in animated_models():
            terminalreporter.write_line(unanimated_line(model))
        if suite_size(model):
            terminalreporter.write_line(suite_size_line(model))
    comparisons = _comparisons()
    if not comparisons:
        return
    summary = os.environ.get("GITHUB_STEP_SUMMARY")
    if summary:
        from armature.comparison import report

        with open(summary, "a", encoding="utf-8") as f:
            f.write(report.summary_markdown(comparisons) + "\n")
    tr = terminalreporter
    width = max(len("model"), *(len(r.model) for r in comparisons)) + 1  # solar_system is 12 characters
    tr.section("mesh comparisons: OpenSCAD against build123d (largest surface distance / its tolerance, mm)")
    tr.write_line(
        f"{'model':<{width}}{'pose':<20}{'parts':>6}  {'worst part':<22}{'distance':>10}{'tolerance':>11}"
        f"  {'held by':<27}{'whole':>10}{'tolerance':>11}  result"
    )
    for r in comparisons:
        whole = r.whole.distance if r.whole is not None else None
        if r.parts:
            worst = max(r.parts, key=lambda p: p.distance.ratio)
            part = (
                f"{worst.name:<22}{worst.distance.value:>10.5f}{worst.distance.tolerance:>11.5f}"
                f"  {worst.distance.kind:<27}"
            )
        else:
            part = f"{'-':<22}{'-':>10}{'-':>11}  {'-':<27}"
        tr.write_line(
            f"{r.model:<{width}}{r.pose:<20}{len(r.parts):>6}  {part}"
            + (f"{whole.value:>10.5f}{whole.tolerance:>11.5f}" if whole else f"{'-':>10}{'-':>11}")
            + f"  {'PASS' if r.ok else 'FAIL'}"
        )


def scad_copy(tmp_path: Path, monkeypatch) -> Path:
    """scad/ of the checkout copied to ``tmp_path/scad``, and the kit in this
    process reading its models from there (``paths.SCAD_DIR``): a .scad-only
    edit compared in the worker, without an interpreter and build123d of its
    own (a copy's ``python -m armature`` cost 4 to 5 s before any comparison).
    An edit of py/ needs :func:`checkout_copy` and :func:`run_in_copy`."""
    from armature import paths

    folder = tmp_path / "scad"
    shutil.copytree(paths.SCAD_DIR, folder, symlinks=True, ignore=shutil.ignore_patterns("animations"))
    monkeypatch.setattr(paths, "SCAD_DIR", folder)
    return folder


def checkout_copy(tmp_path: Path, *extra: str) -> Path:
    """scad/, poses/ and py/ of the checkout (and ``extra`` folders) copied to ``tmp_path/checkout``: a place to
    edit one side. The kit finds it through ``ARMATURE_ROOT`` (:func:`run_in_copy`)."""
    root = tmp_path / "checkout"
    for name in ("scad", "poses", "py", *extra):
        shutil.copytree(
            ROOT / name,
            root / name,
            symlinks=True,
            ignore=shutil.ignore_patterns("__pycache__", "*.egg-info", "animations"),
        )
    return root


def edit_once(path: Path, old: str, new: str) -> None:
    """Replace ``old``, which must stand in ``path`` exactly once, by ``new``."""
    text = path.read_text(encoding="utf-8")
    assert text.count(old) == 1, f"{path}: {old!r} is not there once"
    path.write_text(text.replace(old, new), encoding="utf-8")


def run_in_copy(root: Path, *args: str, timeout: float = 600) -> subprocess.CompletedProcess:
    """``python ARGS`` run against the copy at ``root`` (its py/ imported, its scad/ and poses/ read)."""
    env = {**os.environ, "ARMATURE_ROOT": str(root), "PYTHONPATH": str(root / "py")}
    return subprocess.run(
        [sys.executable, *args],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        encoding="utf-8",
        stdin=subprocess.DEVNULL,
        timeout=timeout,
    )
