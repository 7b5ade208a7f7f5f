"""The solver: the joint values that put a point of a node on a target, within the Customizer's ranges.

:func:`solve` is the one entry (the command line's ``armature reach``, an
animation's target keyframes and a server's drag all call it): a model, a
node, a target, the pose to start from and :class:`Options` in; a
:class:`Solution` (the whole pose, the point reached, how far it is from the
target) out, or one of the :class:`armature.errors.Refused` below.

The method is Levenberg-Marquardt, damped least squares whose damping adapts
each step, on the node's chain (:mod:`armature.kinematics.chain`: the tree's
own factors, its analytic Jacobian ``w x (p - o)``):

- the step ``d`` solves ``(J'J + lambda diag(J'J)) d = J'e``, ``e`` the error
  (target minus point, and ``ORIENTATION_WEIGHT`` times the error of a held
  axis). A step that lowers the error is taken and ``lambda`` shrinks
  (Gauss-Newton: a few steps near the answer); one that does not is
  retried with a larger ``lambda`` (gradient descent: safe far from it and
  where the chain is stretched straight, where ``J`` loses rank). The
  ``diag(J'J)`` scaling makes the steps independent of the units (degrees,
  millimetres).
- the sliders' ranges are hard bounds: every step is projected into the box
  (clipped), and a joint at a bound that the error pushes further out is
  held for that step (an active set), so the others still move.
- a start that ends on a bound or in a local minimum short of the target is
  followed by others (the middle of the ranges, then quasi-random points of
  them, always the same): the first to reach wins, so a reachable target is
  found from the start pose's side where it can be.
- the answer is rounded to :data:`DECIMALS` decimals (what a pose file
  holds) and measured again there: the residual is the written pose's.

Refusals, one line each: :class:`Unreachable` (no start reaches the target:
the nearest point found and its distance), :class:`CannotHold` (the point
is reached but not with the node level or facing as asked), the chain's
:class:`armature.kinematics.chain.NoJoint`, ``UnknownNode``, ``UnknownJoint``, and
:class:`armature.hierarchy.targets.TargetError` for a value that is not a number.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from armature.errors import Refused
from armature.hierarchy import targets
from armature.hierarchy.poses import Pose
from armature.hierarchy.targets import Vector
from armature.kinematics import chain as chains
from armature.kinematics.chain import Chain

TOLERANCE = 1e-3
"""mm: a target is reached when the point is this close to it."""

ANGLE_TOLERANCE = 1e-3
"""degrees: an axis is held (level, facing) when it is this close to its goal."""

ORIENTATION_WEIGHT = 100.0
"""mm per unit of a held axis's error: a degree off weighs as 1.7 mm."""

DECIMALS = 6
"""The decimals of a solved joint value (1e-6 degree moves a point 250 mm out by 4e-6 mm)."""

_STOP = 1e-7  # mm (and ORIENTATION_WEIGHT * radians): a start stops improving below this
_STALL = 1e-6  # a step that lowers the squared error by less than this share of it: a local minimum
_DAMPING = 1e-2  # lambda at a start


class Unreachable(Refused):
    """A target no start reaches.

    Attributes:
        nearest: the nearest point found, (x, y, z) mm.
        distance: its distance from the target, mm.
        pose: the pose that reaches it.
    """

    def __init__(self, message: str, nearest: Vector, distance: float, pose: Pose) -> None:
        super().__init__(message)
        self.nearest, self.distance, self.pose = nearest, distance, pose


class CannotHold(Refused):
    """A target the point reaches, but not with the node's axis where it was asked.

    Attributes:
        tilt: degrees between the axis and its goal at the best pose found.
        pose: that pose.
    """

    def __init__(self, message: str, tilt: float, pose: Pose) -> None:
        super().__init__(message)
        self.tilt, self.pose = tilt, pose


@dataclass(frozen=True)
class Options:
    """What a solve holds besides the target.

    Attributes:
        point: the node's point that should reach the target, in its frame;
            ``None`` for its named tip (the model's ``tips``), else its origin.
        level: keep the node's Z axis pointing up.
        facing: the direction the node's X axis should point to (any length).
        keep: joints that stay as they are in the start pose.
        restarts: starts tried after the start pose, when it does not reach
            (0: follow the start pose alone, as an animation's line does).
        iterations: the most steps from one start.
    """

    point: Sequence[float] | None = None
    level: bool = False
    facing: Sequence[float] | None = None
    keep: Sequence[str] = ()
    restarts: int = 64
    iterations: int = 100


@dataclass(frozen=True)
class Solution:
    """A solved pose.

    Attributes:
        pose: the whole pose: the start pose with the chain's joints solved.
        node: the node.
        point: where the node's point is at ``pose``, (x, y, z) mm.
        target: the target.
        residual: the distance from ``point`` to ``target``, mm.
        tilt: degrees between a held axis and its goal (the larger of two), ``None`` when none is held.
        changed: the joints whose value differs from the start pose's.
        iterations: the steps taken, over every start.
        starts: the starts tried.
    """

    pose: Pose
    node: str
    point: Vector
    target: Vector
    residual: float
    tilt: float | None
    changed: tuple[str, ...]
    iterations: int
    starts: int

    def as_dict(self) -> dict[str, Any]:
        """The solution as JSON-ready data."""
        return {
            "node": self.node,
            "target": list(self.target),
            "point": list(self.point),
            "residual": self.residual,
            "tilt": self.tilt,
            "pose": dict(self.pose),
            "changed": list(self.changed),
            "iterations": self.iterations,
            "starts": self.starts,
        }


Q = list[float]
"""The chain's parameters, in :attr:`armature.kinematics.chain.Chain.names` order."""


@dataclass(frozen=True, eq=False)
class _Problem:
    chain: Chain
    point: Vector  # in the node's frame
    target: Vector  # world
    goals: tuple[tuple[int, Vector], ...]  # (axis column: 0 X, 2 Z; its unit goal in the world)

    def error(self, q: Q) -> tuple[list[float], list[list[float]], Vector]:
        """(e, J, the world point): the weighted error and its Jacobian at ``q``."""
        p, directions, jac = self.chain.measure(q, self.point, [c for c, _ in self.goals])
        e = [self.target[i] - p[i] for i in range(3)]
        for (_, goal), d in zip(self.goals, directions):
            e += [ORIENTATION_WEIGHT * (goal[i] - d[i]) for i in range(3)]
        for row in jac[3:]:
            row[:] = [ORIENTATION_WEIGHT * v for v in row]
        return e, jac, p

    def miss(self, q: Q) -> tuple[Vector, float, float | None]:
        """(the world point; its distance from the target, mm; the larger angle between a held axis and its
        goal, degrees, ``None`` with none held)."""
        p, directions, _ = self.chain.measure(q, self.point, [c for c, _ in self.goals])
        distance = math.dist(p, self.target)
        if not self.goals:
            return p, distance, None
        cosines = (sum(a * b for a, b in zip(d, g)) for d, (_, g) in zip(directions, self.goals))
        return p, distance, max(math.degrees(math.acos(min(1.0, max(-1.0, c)))) for c in cosines)


def _clip(q: Sequence[float], lo: Sequence[float], hi: Sequence[float]) -> Q:
    return [min(max(v, a), b) for v, a, b in zip(q, lo, hi)]


def _solve_linear(a: list[list[float]], b: list[float]) -> list[float]:
    """``x`` with ``a x = b`` for a small symmetric positive definite ``a`` (Cholesky, in place of numpy's
    solve: a 6 x 6 system costs less than numpy's call)."""
    n = len(b)
    low = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1):
            s = a[i][j] - sum(low[i][k] * low[j][k] for k in range(j))
            low[i][j] = math.sqrt(max(s, 1e-300)) if i == j else s / low[j][j]
    y = [0.0] * n
    for i in range(n):
        y[i] = (b[i] - sum(low[i][k] * y[k] for k in range(i))) / low[i][i]
    x = [0.0] * n
    for i in reversed(range(n)):
        x[i] = (y[i] - sum(low[k][i] * x[k] for k in range(i + 1, n))) / low[i][i]
    return x


def _descend(problem: _Problem, q: Q, iterations: int) -> tuple[Q, float, int]:
    """Levenberg-Marquardt from ``q``, projected into the sliders' box: (q, |e|, steps).

    Stops at the target (|e| below ``_STOP``), at a local minimum (a step
    that lowers the squared error by less than ``_STALL`` of it, or no step
    that lowers it at all) or after ``iterations`` steps.
    """
    lo, hi = problem.chain.lower, problem.chain.upper
    n = len(lo)
    q = _clip(q, lo, hi)
    e, jac, _ = problem.error(q)
    cost = sum(v * v for v in e)
    damping = _DAMPING
    steps = 0
    while steps < iterations and cost > _STOP * _STOP:
        g = [sum(row[k] * v for row, v in zip(jac, e)) for k in range(n)]  # the way down: -1/2 the gradient
        free = [k for k in range(n) if not ((q[k] <= lo[k] and g[k] < 0) or (q[k] >= hi[k] and g[k] > 0))]
        if not free:  # every joint at a bound the error pushes it past
            break
        a = [[sum(row[i] * row[j] for row in jac) for j in free] for i in free]
        floor = 1e-12 * (1.0 + sum(a[i][i] for i in range(len(free))))
        steps += 1
        while True:
            damped = [
                [v + (damping * (a[i][i] + floor) if i == j else 0.0) for j, v in enumerate(r)] for i, r in enumerate(a)
            ]
            d = _solve_linear(damped, [g[k] for k in free])
            trial = list(q)
            for k, v in zip(free, d):
                trial[k] += v
            trial = _clip(trial, lo, hi)
            e2, jac2, _ = problem.error(trial)
            cost2 = sum(v * v for v in e2)
            if cost2 < cost:
                break
            damping *= 4.0
            if damping > 1e6:
                return q, math.sqrt(cost), steps
        stalled = cost - cost2 < _STALL * cost
        q, e, jac, cost = trial, e2, jac2, cost2
        damping = max(damping / 3.0, 1e-9)
        if stalled and cost > _STOP * _STOP:
            break
    return q, math.sqrt(cost), steps


def _starts(chain: Chain, q0: Q, restarts: int) -> list[Q]:
    """The start pose, then the middle of the box and quasi-random points in it (a Halton sequence)."""
    out = [_clip(q0, chain.lower, chain.upper)]
    primes = (2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53)
    for i in range(restarts):
        u = [0.5 if i == 0 else _halton(i, primes[k % len(primes)]) for k in range(len(q0))]
        out.append([a + f * (b - a) for f, a, b in zip(u, chain.lower, chain.upper)])
    return out


def _halton(i: int, base: int) -> float:
    f, r = 1.0, 0.0
    while i > 0:
        f /= base
        r += f * (i % base)
        i //= base
    return r


def _search(problem: _Problem, q0: Q, options: Options) -> tuple[Q, int, int]:
    """The best of the starts (the first that reaches): (q, steps, starts tried)."""
    best, best_cost, total = q0, math.inf, 0
    starts = _starts(problem.chain, q0, options.restarts)
    for n, start in enumerate(starts, start=1):
        q, cost, steps = _descend(problem, start, options.iterations)
        total += steps
        if cost < best_cost:
            best, best_cost = q, cost
        if _reached(problem, q):
            return q, total, n
    return best, total, len(starts)


def _rounded(chain: Chain, q: Q) -> Q:
    return _clip([round(v, DECIMALS) for v in q], chain.lower, chain.upper)


def _reached(problem: _Problem, q: Q) -> bool:
    _, distance, tilt = problem.miss(_rounded(problem.chain, q))
    return distance <= TOLERANCE and (tilt is None or tilt <= ANGLE_TOLERANCE)


def xyz(v: np.ndarray | Sequence[float]) -> str:
    """A point as a refusal names it: ``(223.464, 0, 57.788)``, to the micron."""

    def one(c: float) -> str:
        text = f"{float(c):.3f}".rstrip("0").rstrip(".")
        return "0" if text in ("-0", "") else text

    return "(" + ", ".join(one(c) for c in v) + ")"


def solve(
    model: str,
    node: str,
    target: Sequence[float] | np.ndarray,
    start: Mapping[str, float],
    options: Options | None = None,
) -> Solution:
    """The pose that puts ``node``'s point on ``target``, moving only the joints above the node.

    Args:
        model: the model.
        node: the node (``gripper``, ``left_lower_arm``).
        target: (x, y, z) mm, in the world frame.
        start: the pose to start from, every parameter of the model (a
            checked one: :func:`armature.hierarchy.poses.resolve`); the joints
            the solve does not move keep its values.
        options: the point, the axis held, the kept joints (:class:`Options`).

    Returns:
        The solution, its residual at most :data:`TOLERANCE` mm (and its
        tilt at most :data:`ANGLE_TOLERANCE` degrees where an axis is held).

    Raises:
        Unreachable: no start reaches the target (the message gives the
            nearest point found and its distance).
        CannotHold: the target is reached, but not level or facing as asked.
        armature.kinematics.chain.NoJoint: no joint moves the node.
        armature.kinematics.chain.UnknownNode: no such node.
        armature.kinematics.chain.UnknownJoint: a kept joint that is no joint.
        armature.hierarchy.targets.TargetError: a target, point or direction that is not three numbers.
    """
    options = options or Options()
    goal = _finite(target, "target")
    ch = chains.of(model, node, start, tuple(options.keep))
    point = options.point if options.point is not None else chains.tip(model, node)
    local = _finite(point, "--point") if point is not None else (0.0, 0.0, 0.0)
    goals: list[tuple[int, Vector]] = []
    if options.level:
        goals.append((2, (0.0, 0.0, 1.0)))
    if options.facing is not None:
        goals.append((0, targets.direction(_finite(options.facing, "--facing"))))
    problem = _Problem(ch, local, goal, tuple(goals))
    q0 = ch.values(start)
    q, steps, tried = _search(problem, q0, options)
    if not _reached(problem, q):
        _refuse(problem, q, start, options)
    q = _rounded(ch, q)
    p, distance, tilt = problem.miss(q)
    changed = tuple(n for n, a, b in zip(ch.names, q0, q) if abs(a - b) > 10.0**-DECIMALS / 2)
    return Solution(ch.pose(start, q), node, p, goal, distance, tilt, changed, steps, tried)


def _finite(v: Sequence[float] | np.ndarray, key: str) -> Vector:
    try:
        x, y, z = (float(c) for c in v)
    except (TypeError, ValueError):
        raise targets.TargetError(
            "is not three numbers x, y, z", key, list(v) if not isinstance(v, str) else v
        ) from None
    if not all(math.isfinite(c) for c in (x, y, z)):
        raise targets.TargetError("is not three finite numbers", key, [x, y, z])
    return (x, y, z)


def _refuse(problem: _Problem, q: Q, start: Mapping[str, float], options: Options) -> None:
    """Raise the refusal of a search that did not reach: :class:`CannotHold` where the point alone reaches."""
    ch = problem.chain
    where = f"{ch.model}: {ch.node} to {xyz(problem.target)}"
    if problem.goals:
        alone = _Problem(ch, problem.point, problem.target, ())
        q_point, _, _ = _search(alone, q, options)
        if _reached(alone, q_point):
            held = " and ".join(("level" if c == 2 else f"facing {xyz(g)}") for c, g in problem.goals)
            tilt = problem.miss(_rounded(ch, q))[2] or 0.0
            raise CannotHold(
                f"{where}: the chain cannot hold it {held} there (the nearest pose found is {tilt:.3g} degrees off)",
                tilt,
                ch.pose(start, _rounded(ch, q)),
            )
        q = q_point
        problem = alone
    q = _rounded(ch, q)
    p, distance, _ = problem.miss(q)
    raise Unreachable(
        f"{where}: out of reach; the nearest reachable point is {xyz(p)}, {distance:.3f} mm away",
        p,
        distance,
        ch.pose(start, q),
    )
