"""The solar system: one joint, day, turns everything by its period.

From the meshes: a moon's OpenSCAD mesh where OpenSCAD puts it on day d and
on day d + its period lies, vertex for vertex, where it lay relative to its
planet's orbit frame (the frame at the planet's centre its moons hang from,
read back from OpenSCAD's own tree), and half a period later it does not; the
same for build123d's mesh placed by the Python tree. The bodies never
meet over a year. One moon's period off in a copy of the Python twin alone
fails ``armature compare`` on that moon alone.
"""

import itertools
import json

import numpy as np
import pytest

from armature import models
from armature.comparison import compare
from armature.exports import symbols
from armature.hierarchy import poses
from armature.hierarchy.tree import world_matrices_recursive
from armature.scad import csg

from conftest import checkout_copy, edit_once, run_in_copy

MODEL = "solar_system"
MOONS = {"phobos": "mars", "titan": "saturn"}
"""Two moons, each with its planet: one of the planet with two, and the ringed planet's."""
DAY = 40.0
"""The day the periods are counted from (any day, with a period's room before the year's end)."""


def _period(moon: str) -> float:
    return float(getattr(models.module(MODEL), f"{moon.upper()}_ORBIT")[3])


def _symbol(moon: str) -> str:
    return models.get(MODEL).build({"day": 0.0}).find(moon).symbol


def _placed(vertices: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """(n, 3) vertices moved by the (4, 4) ``matrix``."""
    return (np.c_[vertices, np.ones(len(vertices))] @ matrix.T)[:, :3]


def _relative(vertices: np.ndarray, frame: np.ndarray) -> np.ndarray:
    """(n, 3) world vertices in the frame of the (4, 4) world matrix ``frame``."""
    return _placed(vertices, np.linalg.inv(frame))


def _apart(a: np.ndarray, b: np.ndarray) -> float:
    """The farthest any vertex moved between two placings of one mesh (mm), vertex by vertex: a half turn of
    a symmetric moon, which brings its vertex set onto itself, still counts."""
    return float(np.linalg.norm(a - b, axis=1).max())


@pytest.fixture(scope="module")
def openscad_moons():
    """day -> moon -> (OpenSCAD's mesh of the moon where OpenSCAD puts it, in its planet's orbit frame; the
    placement tolerance there). The mesh is the symbol's render placed by OpenSCAD's world matrix, read back from
    its tree (OpenSCAD's own render of the part: tests/test_symbols.py), the planet's frame OpenSCAD's matrix too.
    One evaluation of the tree a day."""
    days = sorted({d for moon in MOONS for d in (DAY, DAY + _period(moon), DAY + _period(moon) / 2)})
    meshes = {moon: np.asarray(symbols.openscad_mesh(MODEL, _symbol(moon)).vertices) for moon in MOONS}
    out: dict[float, dict[str, tuple[np.ndarray, float]]] = {}
    for day in days:
        frames = csg.node_frames(MODEL, poses.validate(MODEL, "probe", {"day": day}, "test"))
        out[day] = {}
        for moon, planet in MOONS.items():
            world = _placed(meshes[moon], frames[moon].matrix)
            out[day][moon] = (_relative(world, frames[f"{planet}_orbit"].matrix), _tolerance(world))
    return out


def _tolerance(world: np.ndarray) -> float:
    """The comparison's placement tolerance (mm) for vertices at ``world``, twice: the moon's matrix and its
    planet's each hold OpenSCAD's 6 printed digits (0.002 mm and 1e-5 of the distance from the origin)."""
    return 2 * compare.placement_tolerance(world)


def _build123d_moon(moon: str, planet: str, day: float) -> tuple[np.ndarray, float]:
    """build123d's mesh of the moon placed by the Python tree, in its planet's orbit frame; its tolerance."""
    root = models.get(MODEL).build({"day": day})
    world = world_matrices_recursive(root)
    placed = _placed(np.asarray(symbols.build123d_mesh(MODEL, _symbol(moon), root).vertices), world[moon])
    return _relative(placed, world[f"{planet}_orbit"]), _tolerance(placed)


@pytest.mark.parametrize("moon", list(MOONS))
def test_a_moon_is_back_after_its_period_and_not_after_half(openscad_moons, moon):
    """Back within the placement tolerance after one period (both implementations); half a period takes it across
    its orbit, more than 100 tolerances away."""
    period, planet = _period(moon), MOONS[moon]
    sides = {
        "OpenSCAD": {d: openscad_moons[d][moon] for d in (DAY, DAY + period, DAY + period / 2)},
        "build123d": {d: _build123d_moon(moon, planet, d) for d in (DAY, DAY + period, DAY + period / 2)},
    }
    for side, at in sides.items():
        start, tolerance = at[DAY]
        back, across = _apart(at[DAY + period][0], start), _apart(at[DAY + period / 2][0], start)
        assert back <= tolerance, f"{side}: {moon} is {back:.5f} mm off after its period (tolerance {tolerance:.5f})"
        assert across > 100 * tolerance, f"{side}: {moon} is only {across:.5f} mm away after half its period"


def _shells(m) -> dict[str, list[tuple[str, float, float]]]:
    """Per centre, the shells about it that its bodies sweep (name, nearest, farthest, mm): a body turning about a
    centre stays at its orbit's radius from it, so its sphere stays in ``radius -+ its reach`` whatever the day."""

    def shell(name, orbit, reach):
        return (name, orbit[2] - reach, orbit[2] + reach)

    earth = max(m.EARTH[0], m.MOON_ORBIT[2] + m.MOON[0])
    mars = max(m.MARS[0], m.PHOBOS_ORBIT[2] + m.PHOBOS[0], m.DEIMOS_ORBIT[2] + m.DEIMOS[0])
    saturn = max(m.SATURN[0], m.SATURN_RING[0], m.TITAN_ORBIT[2] + m.TITAN[0])
    return {
        "sun": [
            ("sun", 0, m.SUN[0]),
            shell("earth", m.EARTH_ORBIT, earth),
            shell("mars", m.MARS_ORBIT, mars),
            shell("saturn", m.SATURN_ORBIT, saturn),
        ],
        "earth": [("earth", 0, m.EARTH[0]), shell("moon", m.MOON_ORBIT, m.MOON[0])],
        "mars": [
            ("mars", 0, m.MARS[0]),
            shell("phobos", m.PHOBOS_ORBIT, m.PHOBOS[0]),
            shell("deimos", m.DEIMOS_ORBIT, m.DEIMOS[0]),
        ],
        "saturn": [
            ("saturn", 0, m.SATURN[0]),
            ("saturn_ring", m.SATURN_RING[1], m.SATURN_RING[0]),
            shell("titan", m.TITAN_ORBIT, m.TITAN[0]),
        ],
    }


def test_the_bodies_never_meet():
    """About each centre the shells its bodies sweep are apart, 0.5 mm at least, on every day: no two bodies meet
    (the whole is its parts side by side, and the animation shows no body through another)."""
    shells = _shells(models.module(MODEL))
    for centre, around in shells.items():
        for (a, _, a_far), (b, b_near, _) in itertools.pairwise(around):
            assert b_near - a_far >= 0.5, f"about {centre}: {a} reaches {a_far} mm, {b} comes to {b_near} mm"
    drawn = {n.name for n in models.get(MODEL).build({"day": 0.0}).walk() if n.drawn}
    assert drawn == {name for around in shells.values() for name, _, _ in around}


def test_one_moons_period_off_in_the_python_alone_fails_on_that_moon(tmp_path):
    """phobos's period 20 -> 21 days in a copy of the Python twin alone: on day 90 it is 77 degrees round its orbit
    from where OpenSCAD puts it, and the comparison fails on phobos, every other part passing. (The whole, which
    holds phobos, is left out: it fails with it.)"""
    root = checkout_copy(tmp_path)
    edit_once(
        root / "py" / "armature" / "models" / "solar_system.py",
        "PHOBOS_ORBIT = (12, 0, 8.5, 20)",
        "PHOBOS_ORBIT = (12, 0, 8.5, 21)",
    )
    proc = run_in_copy(root, "-m", "armature", "compare", MODEL, "day90", "--whole", "none", "--json")
    assert proc.returncode == 1, proc.stdout[-2000:] + proc.stderr[-2000:]
    (report,) = json.loads(proc.stdout)
    assert report["failed"] == ["phobos"], report["failed"]
    assert len(report["parts"]) == 9
