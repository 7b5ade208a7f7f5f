"""Armature reach benchmark: the solver's time against Pinocchio's own damped-least-squares loop; prints a table, never asserts.

    python bench/reach.py [--targets 50] [--seed 0] [--urdf DIR]

The targets are those of tests/test_kinematics.py's first check: for the
robot arm's gripper and each of the humanoid's limbs, the tip's place in
``--targets`` random poses of the chain's joints inside their sliders (so
each is reachable), every solve starting from the model's first pose. For
each chain and in all:

- ``kit``: :func:`armature.kinematics.solver.solve` (Levenberg-Marquardt on the
  tree's chain, the sliders as bounds, restarts where a start falls short),
  wall-clock per target, median and 95th percentile, and how many reached
  (within :data:`armature.kinematics.solver.TOLERANCE`);
- ``pinocchio``: Pinocchio's example loop (its ``examples/inverse-kinematics-3d.py``:
  ``v = -J' (J J' + damp I)^-1 e``, ``q = integrate(q, v DT)``, DT = 0.1,
  damp = 1e-12, at most 1000 steps) on the kit's URDF, the same start and
  targets, the tip a frame of its own; stopped at the kit's tolerance (1e-3
  mm) and, in the last columns, at the example's own ``eps`` (1e-4 m = 0.1 mm).
  Its loop knows no joint limits: ``outside`` counts answers past a slider.

Give alongside it the reading of the fixed CPU loop the brief names (it is
printed first).
"""

from __future__ import annotations

import argparse
import math
import random
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

from bench import cpu_loop  # noqa: E402

CHAINS = (
    ("robot_arm", "gripper"),
    ("humanoid", "left_lower_arm"),
    ("humanoid", "right_lower_arm"),
    ("humanoid", "left_lower_leg"),
    ("humanoid", "right_lower_leg"),
)


def targets(model: str, node: str, count: int, rng: random.Random) -> list[np.ndarray]:
    """The tip's world place in ``count`` random poses of the node's chain, inside the sliders."""
    from armature import models
    from armature.hierarchy import joints, poses
    from armature.hierarchy.tree import world_matrices_recursive
    from armature.kinematics import chain

    start = poses.resolve(model, poses.available(model)[0])
    names = chain.of(model, node, start).names
    sliders = {p.name: p for p in joints.joints(model)}
    tip = np.array(chain.tip(model, node))
    out = []
    for _ in range(count):
        pose = {**start, **{n: rng.uniform(*sliders[n].slider[:2]) for n in names}}
        world = world_matrices_recursive(models.get(model).build(pose))[node]
        out.append(world[:3, :3] @ tip + world[:3, 3])
    return out


class PinocchioLoop:
    """Pinocchio's example damped-least-squares loop on one chain of the kit's URDF."""

    def __init__(self, urdf: Path, model: str, node: str) -> None:
        import pinocchio

        from armature.hierarchy import joints, poses
        from armature.kinematics import chain

        self.pin = pinocchio
        self.model = pinocchio.buildModelFromUrdf(str(urdf))
        parent = self.model.frames[self.model.getFrameId(node)]
        tip = pinocchio.SE3(np.eye(3), np.array(chain.tip(model, node)) / 1000)
        self.frame = self.model.addFrame(
            pinocchio.Frame(
                "tip",
                parent.parentJoint,
                self.model.getFrameId(node),
                parent.placement * tip,
                pinocchio.FrameType.OP_FRAME,
            )
        )
        self.data = self.model.createData()
        start = poses.resolve(model, poses.available(model)[0])
        self.q0 = pinocchio.neutral(self.model)
        from armature import models

        for n in models.get(model).build(start).walk():
            for j in n.joints:
                self.q0[self.model.joints[self.model.getJointId(j.name)].idx_q] = math.radians(j.value)
        self.limits = [
            (
                self.model.joints[self.model.getJointId(p.name)].idx_q,
                math.radians(p.slider[0]),
                math.radians(p.slider[1]),
            )
            for p in joints.joints(model)
        ]

    def solve(self, target_mm: np.ndarray, eps: float) -> tuple[bool, int, bool]:
        """(converged, steps, outside a slider) of the example's loop to ``target_mm`` within ``eps`` metres."""
        pin, m, d = self.pin, self.model, self.data
        goal = target_mm / 1000
        q = self.q0.copy()
        damp, dt = 1e-12, 1e-1
        for it in range(1000):
            pin.forwardKinematics(m, d, q)
            pin.updateFramePlacement(m, d, self.frame)
            err = d.oMf[self.frame].translation - goal
            if np.linalg.norm(err) < eps:
                outside = any(not lo - 1e-9 <= q[i] <= hi + 1e-9 for i, lo, hi in self.limits)
                return True, it, outside
            jac = pin.computeFrameJacobian(m, d, q, self.frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3, :]
            v = -jac.T.dot(np.linalg.solve(jac.dot(jac.T) + damp * np.eye(3), err))
            q = pin.integrate(m, q, v * dt)
        return False, 1000, False


def timed(fn, *args) -> tuple[float, object]:
    start = time.perf_counter()
    out = fn(*args)
    return time.perf_counter() - start, out


def summary(seconds: list[float]) -> tuple[float, float]:
    ms = sorted(1000 * s for s in seconds)
    return statistics.median(ms), ms[min(len(ms) - 1, math.ceil(0.95 * len(ms)) - 1)]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--targets", type=int, default=50, help="targets a chain (50)")
    parser.add_argument("--seed", default="0", help="the random poses' seed (0)")
    parser.add_argument("--urdf", type=Path, default=None, help="a folder of `armature urdf` output to reuse")
    args = parser.parse_args()
    print(f"CPU loop (the brief's, 2-3.5 s quiet): {cpu_loop():.2f} s")

    from armature.hierarchy import poses
    from armature.kinematics import solver
    from armature.robots import urdf

    with tempfile.TemporaryDirectory(prefix="armature-bench-reach-") as work:
        folder = args.urdf or Path(work)
        files = {m: folder / m / f"{m}.urdf" for m in {m for m, _ in CHAINS}}
        for model, path in files.items():
            if not path.exists():
                urdf.write(model, folder)
        head = (
            f"{'chain':<26}{'kit med':>9}{'p95':>8}{'steps':>7}{'ok':>5}   "
            f"{'pin med':>9}{'p95':>8}{'steps':>7}{'ok':>5}{'outside':>8}   {'pin 0.1mm med':>14}{'ok':>5}"
        )
        print(f"\n{'':<26}{'the kit (ms)':^29}   {'Pinocchio, to 1e-3 mm (ms)':^37}   {'to its eps':^19}")
        print(head)
        every: dict[str, list[float]] = {"kit": [], "pin": [], "pin_eps": [], "kit_steps": [], "pin_steps": []}
        counts = {"kit_ok": 0, "pin_ok": 0, "outside": 0, "pin_eps_ok": 0}
        for model, node in CHAINS:
            rng = random.Random(f"{args.seed}-{model}-{node}")
            goals = targets(model, node, args.targets, rng)
            start = poses.resolve(model, poses.available(model)[0])
            solver.solve(model, node, goals[0], start)  # the chain made and kept, as a server's second drag finds it
            loop = PinocchioLoop(files[model], model, node)
            kit, kit_steps, kit_ok = [], [], 0
            pin, pin_steps, pin_ok, outside = [], [], 0, 0
            pin_eps, pin_eps_ok = [], 0
            for goal in goals:
                seconds, solution = timed(solver.solve, model, node, goal, start)
                kit.append(seconds)
                kit_steps.append(solution.iterations)
                kit_ok += solution.residual <= solver.TOLERANCE
                seconds, (ok, steps, past) = timed(loop.solve, goal, solver.TOLERANCE / 1000)
                pin.append(seconds)
                pin_steps.append(steps)
                pin_ok += ok
                outside += past
                seconds, (ok, _, _) = timed(loop.solve, goal, 1e-4)
                pin_eps.append(seconds)
                pin_eps_ok += ok
            every["kit"] += kit
            every["pin"] += pin
            every["pin_eps"] += pin_eps
            every["kit_steps"] += kit_steps
            every["pin_steps"] += pin_steps
            for key, value in (
                ("kit_ok", kit_ok),
                ("pin_ok", pin_ok),
                ("outside", outside),
                ("pin_eps_ok", pin_eps_ok),
            ):
                counts[key] += value
            print(
                f"{model + ' ' + node:<26}{summary(kit)[0]:>9.2f}{summary(kit)[1]:>8.2f}{statistics.median(kit_steps):>7g}"
                f"{kit_ok:>5}   {summary(pin)[0]:>9.2f}{summary(pin)[1]:>8.2f}{statistics.median(pin_steps):>7g}"
                f"{pin_ok:>5}{outside:>8}   {summary(pin_eps)[0]:>14.2f}{pin_eps_ok:>5}"
            )
        n = len(every["kit"])
        print(
            f"{f'all {n}':<26}{summary(every['kit'])[0]:>9.2f}{summary(every['kit'])[1]:>8.2f}"
            f"{statistics.median(every['kit_steps']):>7g}{counts['kit_ok']:>5}   "
            f"{summary(every['pin'])[0]:>9.2f}{summary(every['pin'])[1]:>8.2f}{statistics.median(every['pin_steps']):>7g}"
            f"{counts['pin_ok']:>5}{counts['outside']:>8}   {summary(every['pin_eps'])[0]:>14.2f}{counts['pin_eps_ok']:>5}"
        )
    print(f"\nCPU loop after: {cpu_loop():.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
