"""Feed-forward: each servo told where its joint should be, how fast it should move, and the torque it takes.

A position servo alone (:mod:`armature.robots.mjcf`: ``kp (q* - q) - kv q'``) chases a target it is never told
is moving: it trails a ramp by ``2 v / w``, and gravity bends it by ``torque / kp``. :class:`Controller` drives
each servo instead with the animation's planned trajectory at the step's time:

- the position ``q*`` (:meth:`armature.hierarchy.animation.Animation.pose_at`, the kit's own interpolation);
- its velocity ``v*`` and acceleration ``a*``: the exact derivatives of that interpolation, easing included
  (:meth:`~armature.hierarchy.animation.Animation.rate_at`), through the robot view's joint map
  (:meth:`armature.robots.robot.Robot.configuration`, linear: a follower moves at its multiplier times its
  master's rate);
- the torque of the motion ``tau*``: MuJoCo's inverse dynamics (``mj_inverse``) of the planned state
  ``(q*, v*, a*)`` with the constraints off (no contact, no limit reached inside a range, the driven joints
  following exactly), a follower's torque carried to its master's servo by its multiplier (virtual work).

The servo's force is then ``kp (q* - q) + kv (v* - v) + tau*``, within the same ``forcerange``: the target
handed to MuJoCo's position actuator is ``q* + (kv v* + tau*) / kp`` (its ``ctrlrange`` lifted while the
controller drives, the planned position itself held to the range). A model whose root is free (on the floor,
:mod:`armature.robots.floor`) gets the position and the velocity only: its inverse dynamics would need the
floor's contact forces, which the plan does not know.

Without feed-forward (``--no-feedforward``) each servo's target is ``q*`` alone, the kit's earlier servos.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from armature.hierarchy.animation import Animation
from armature.robots.robot import Robot


class Controller:
    """Sets every servo's control for a time of an animation (:mod:`armature.robots.feedforward`).

    Args:
        mj: the ``mujoco.MjModel`` (the kit's MJCF, fixed root or on the floor).
        data: its ``mujoco.MjData``, whose ``ctrl`` is set.
        view: the robot view it was written from.
        anim: the animation.
        feedforward: add the velocity and the inverse-dynamics torque (``False``: the position alone).
    """

    def __init__(self, mj: Any, data: Any, view: Robot, anim: Animation, feedforward: bool = True) -> None:
        import mujoco

        self.mj, self.data, self.view, self.anim, self.feedforward = mj, data, view, anim, feedforward
        self.servos = [mj.actuator(i).name for i in range(mj.nu)]
        self.kp = np.array([mj.actuator_gainprm[i, 0] for i in range(mj.nu)])
        self.kv = np.array([-mj.actuator_biasprm[i, 2] for i in range(mj.nu)])
        self.ranges = np.array(mj.actuator_ctrlrange)
        names = {mj.joint(i).name for i in range(mj.njnt)}
        free = any(mj.jnt_type[i] == mujoco.mjtJoint.mjJNT_FREE for i in range(mj.njnt))
        self.joints = [j.name for j in view.joints if j.moves and j.name in names]
        self.inverse = feedforward and not free
        self._scratch = mujoco.MjData(mj) if self.inverse else None
        # The robot view's joint map is linear (units, multipliers): its matrix, read from it one slider at a time.
        self.parameters = list(anim.parameters)
        rows = list(dict.fromkeys(self.servos + self.joints))
        zero = dict.fromkeys(self.parameters, 0.0)
        columns = [view.configuration({**zero, name: 1.0}) for name in self.parameters]
        self._map = np.array([[c.get(row, 0.0) for c in columns] for row in rows])
        self._servo_rows = [rows.index(s) for s in self.servos]
        self._joint_rows = [rows.index(j) for j in self.joints]
        self._qposadr = [int(mj.joint(j).qposadr[0]) for j in self.joints]
        self._dofadr = [int(mj.joint(j).dofadr[0]) for j in self.joints]
        # servo -> its own joint and the followers it drives, whose torque it carries: (servos, joints) multipliers
        self._carry = np.zeros((len(self.servos), len(self.joints)))
        for i, servo in enumerate(self.servos):
            for k, joint in enumerate(self.joints):
                j = view.joint(joint)
                self._carry[i, k] = 1.0 if joint == servo else (j.multiplier if j.master == servo else 0.0)
        self._saved_limits = np.array(mj.actuator_ctrllimited)

    def __enter__(self) -> Controller:
        """Lift the servos' ``ctrlrange`` while feed-forward drives (the planned position is still held to it)."""
        if self.feedforward:
            self.mj.actuator_ctrllimited[:] = 0
        return self

    def __exit__(self, *exc: object) -> None:
        self.mj.actuator_ctrllimited[:] = self._saved_limits

    def planned(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The planned position, velocity and acceleration at ``t``, SI units (radians, metres).

        Returns:
            Three (n,) float: the servos' joints and then the MJCF's other moving joints, in :attr:`rows` order.
        """
        anim, names = self.anim, self.parameters
        values = [anim.pose_at(t), anim.rate_at(t, 1), anim.rate_at(t, 2)]
        q, v, a = (self._map @ np.array([d[n] for n in names]) for d in values)
        return q, v, a

    def torques(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Each servo's inverse-dynamics torque (N m) or force (N) of the planned state (:meth:`planned`), in
        the servos' order.

        Raises:
            ValueError: a model whose root is free (no inverse dynamics without the floor's forces).
        """
        import mujoco

        if self._scratch is None:
            raise ValueError("a free root: the inverse dynamics would need the floor's contact forces")
        mj, scratch, rows = self.mj, self._scratch, self._joint_rows
        scratch.qpos[self._qposadr] = q[rows]
        scratch.qvel[self._dofadr] = v[rows]
        scratch.qacc[self._dofadr] = a[rows]
        saved = mj.opt.disableflags
        mj.opt.disableflags = saved | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
        try:
            mujoco.mj_inverse(mj, scratch)
        finally:
            mj.opt.disableflags = saved
        return self._carry @ scratch.qfrc_inverse[self._dofadr]

    def controls(self, t: float) -> np.ndarray:
        """Every servo's control at ``t`` (:mod:`armature.robots.feedforward`), in the servos' order."""
        q, v, a = self.planned(t)
        rows = self._servo_rows
        target = np.minimum(np.maximum(q[rows], self.ranges[:, 0]), self.ranges[:, 1])
        if not self.feedforward:
            return target
        push = self.kv * v[rows]
        if self.inverse:
            push = push + self.torques(q, v, a)
        return target + push / self.kp

    def apply(self, t: float) -> None:
        """Set the servos' controls for time ``t``."""
        self.data.ctrl[:] = self.controls(t)
