"""Animations whose keyframes name targets: each keyframe solved, each line between two followed frame by frame.

:func:`resolve` is what every reader of animations takes (``armature
animations``, the glTF, the GIFs, the GUI's ``$t`` files, ``simulate``, the
frames the comparison checks): the animation of
:func:`armature.hierarchy.animation.resolve`, with

- each keyframe's pose (:attr:`~armature.hierarchy.animation.Animation.solved`):
  a pose keyframe's named pose; a target keyframe's solve
  (:func:`armature.kinematics.solver.solve`), started from its own ``"pose"``
  where it names one, else from the keyframe before's pose (the first from
  the pose file's first pose), keeping that pose's other joints;
- each run of two target keyframes of one node a :class:`Line`
  (:attr:`~armature.hierarchy.animation.Animation.between`): the target moves
  on the straight line from one keyframe's target to the next's, at the
  earlier keyframe's easing, and every frame is solved there, so the path is
  the line, not a blend of joint angles. The line is followed from its start:
  :data:`SAMPLES` points along it, each solved from the one before (the joints
  move continuously; a redundant chain keeps to one family of solutions), and
  a frame between two of them is solved from the earlier, so the pose at a
  time depends on that time alone. The later keyframe's pose is where the line
  ends. Two such keyframes hold one point, level, facing and kept joints.

Between a pose keyframe and a target keyframe (or two targets of different
nodes) the joints blend as in any animation. A target no start reaches, a
line that leaves the reach and two target keyframes of one node that hold
different things are refused in one line naming the file, the animation and
the keyframe.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from armature import paths
from armature.errors import Refused
from armature.hierarchy import animation, joints, poses
from armature.hierarchy.animation import Animation, AnimationError
from armature.hierarchy.poses import Pose
from armature.hierarchy.targets import Reach, Vector
from armature.kinematics import solver

SAMPLES = 32
"""Points a line is followed through, from its start (each solved from the one before)."""

RATE_STEP = 1e-2
"""The step in the line's fraction of :meth:`Line.rate`'s central differences."""


@dataclass(frozen=True, eq=False)
class Line:
    """A target moving on the straight line between two keyframes, every pose solved.

    Attributes:
        model: the model.
        node: the node whose point follows the line.
        start: the target at the line's start, (x, y, z) mm.
        end: the target at its end.
        options: what each solve holds (its point, axis, kept joints), from the line's pose alone.
        samples: the poses at :data:`SAMPLES` + 1 evenly spaced points of the line, the start's first.
        moving: the parameters that change along the line.
    """

    model: str
    node: str
    start: Vector
    end: Vector
    options: solver.Options
    samples: tuple[Pose, ...]
    moving: tuple[str, ...]
    _solved: dict[float, Pose] = field(default_factory=dict, repr=False)

    def target(self, e: float) -> np.ndarray:
        """(3,) float: the target at the fraction ``e`` of the way."""
        a, b = np.array(self.start), np.array(self.end)
        return a + (b - a) * e

    def pose(self, e: float) -> Pose:
        """The solved pose at the fraction ``e`` of the way, from the sample before it.

        Raises:
            armature.kinematics.solver.Unreachable: the line leaves the reach
                between two samples (:func:`solved` checked every sample).
        """
        if e in self._solved:
            return dict(self._solved[e])
        j = min(max(int(e * SAMPLES), 0), SAMPLES - 1)
        pose = solver.solve(self.model, self.node, self.target(e), self.samples[j], self.options).pose
        if len(self._solved) > 4096:
            self._solved.clear()
        self._solved[e] = pose
        return dict(pose)

    def rate(self, e: float, order: int) -> Pose:
        """The derivative of :meth:`pose` in ``e``, by central differences :data:`RATE_STEP` apart (the solved
        values are rounded to 1e-6: a closer step would differentiate the rounding)."""
        h = RATE_STEP
        before, after = self.pose(e - h), self.pose(e + h)
        if order == 1:
            return {n: (after[n] - before[n]) / (2 * h) for n in after}
        here = self.pose(e)
        return {n: (after[n] - 2 * here[n] + before[n]) / (h * h) for n in after}


def _options(reach: Reach, restarts: int) -> solver.Options:
    return solver.Options(reach.point, reach.level, reach.facing, reach.keep, restarts=restarts)


def _first_pose(model: str, path: Path) -> Pose:
    names = poses.available(model, path)
    if names:
        return poses.resolve(model, names[0], path)
    return {p.name: p.default for p in joints.parameters(model)}


def _where(exc: Refused, where: str) -> Refused:
    exc.args = (f"{where}: {exc}",)
    return exc


def _line(anim: Animation, i: int, start_pose: Pose) -> Line:
    """The line from keyframe ``i`` (from 0) to the next, followed from ``start_pose``."""
    a, b = anim.keyframes[i].reach, anim.keyframes[i + 1].reach
    assert a is not None and b is not None
    options = _options(a, restarts=0)
    line = Line(anim.model, a.node, a.to, b.to, options, (start_pose,), ())  # samples and moving follow
    samples = [start_pose]
    for j in range(1, SAMPLES + 1):
        target = line.target(j / SAMPLES)
        try:
            samples.append(solver.solve(anim.model, a.node, target, samples[-1], options).pose)
        except solver.Unreachable as exc:
            raise AnimationError(
                anim.path,
                f"the line from {a.label} to {b.label} leaves the reach at {solver.xyz(target)} "
                f"(the nearest point the chain reaches there is {exc.distance:.3f} mm away)",
                anim.name,
                i + 2,
            ) from None
        except solver.CannotHold as exc:
            raise AnimationError(
                anim.path,
                f"the line from {a.label} to {b.label} cannot be held at {solver.xyz(target)} "
                f"({exc.tilt:.3g} degrees off)",
                anim.name,
                i + 2,
            ) from None
    moving = tuple(n for n in samples[0] if len({s[n] for s in samples}) > 1)
    return Line(anim.model, a.node, a.to, b.to, options, tuple(samples), moving)


def _same_line(a: Reach, b: Reach) -> bool:
    return (a.point, a.level, a.facing, a.keep) == (b.point, b.level, b.facing, b.keep)


def solved(anim: Animation) -> Animation:
    """``anim`` with every target solved (itself where it names none).

    Raises:
        AnimationError: two target keyframes of one node that hold different
            things, or one of a line that names a pose; a line that leaves
            the reach.
        armature.errors.Refused: a target keyframe refused by the solver
            (unreachable, not held, an unknown node or joint), its message
            led by the file, the animation and the keyframe.
    """
    if not anim.names_targets:
        return anim
    keys = anim.keyframes
    solved_poses: list[Pose] = []
    between: dict[int, Line] = {}
    for i, key in enumerate(keys):
        before = keys[i - 1].reach if i else None
        if key.reach is not None and before is not None and before.node == key.reach.node:
            if not _same_line(before, key.reach):
                raise AnimationError(
                    anim.path,
                    f"continues the line of {key.reach.node} from keyframe {i}, but holds another point, "
                    "level, facing or kept joints (a line holds one)",
                    anim.name,
                    i + 1,
                )
            if key.pose:
                raise AnimationError(
                    anim.path,
                    f"continues the line of {key.reach.node} from keyframe {i}: its pose is where the line "
                    'ends, so it takes no "pose"',
                    anim.name,
                    i + 1,
                )
            between[i - 1] = _line(anim, i - 1, solved_poses[-1])
            solved_poses.append(between[i - 1].samples[-1])
            continue
        if key.reach is None:
            solved_poses.append(anim.poses[key.pose])
            continue
        if key.pose:
            start = anim.poses[key.pose]
        else:
            start = solved_poses[-1] if solved_poses else _first_pose(anim.model, anim.path)
        try:
            solution = solver.solve(
                anim.model, key.reach.node, key.reach.to, start, _options(key.reach, solver.Options.restarts)
            )
        except Refused as exc:
            raise _where(exc, f"{anim.path}: animation {anim.name!r}: keyframe {i + 1}") from None
        solved_poses.append(solution.pose)
    return dataclasses.replace(anim, solved=tuple(solved_poses), between=between)


def resolve(model: str, name: str, path: Path | str | None = None) -> Animation:
    """The animation ``name`` of ``model``, checked and its targets solved: what every reader plays.

    Args:
        model: the model.
        name: the animation.
        path: the pose file; default ``poses/<model>.json``.

    Raises:
        AnimationError: as :func:`armature.hierarchy.animation.resolve`, and :func:`solved`'s refusals.
        armature.errors.Refused: a target the solver refuses.
    """
    return solved(animation.resolve(model, name, path))


def resolve_all(model: str, path: Path | str | None = None) -> dict[str, Animation]:
    """Every animation of ``model``'s pose file (or ``path``), each checked and solved; the first refusal raises."""
    path = Path(path) if path is not None else paths.pose_file(model)
    return {name: solved(anim) for name, anim in animation.resolve_all(model, path).items()}
