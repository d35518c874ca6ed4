"""How long each step should take, from the trapezoid profiles the controller plans with.

A quick forward model (docs/KINEMATICS.md §7): it follows the predicted joints
through the plan, times joint moves with `JointMove`, lines with `LineMove`
and arcs with a `Trapezoid` along the arc. It is what `lite6 run` shows as
the remaining time; `lite6 recipe check` times steps on a simulator instead.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from .. import kinematics as kin
from ..protocol.units import JOINT_MAX_ACC
from . import vocab, vocabulary  # noqa: F401  (importing vocab registers every action)
from .model import Op


class Predictor:
    """The arm as the plan leaves it: joints and TCP offset."""

    def __init__(self, joints: Sequence[float], tcp_offset: Sequence[float] = (0.0,) * 6):
        self.q = list(joints)
        self.offset = list(tcp_offset)

    def pose(self) -> list[float]:
        return list(kin.fk(self.q, self.offset))

    def target_pose(self, t: dict[str, Any]) -> list[float]:
        pose = list(t["pose"]) if "pose" in t else list(kin.fk(t["joints"], self.offset))
        if "offset" in t:
            pose = [p + o for p, o in zip(pose, t["offset"])]
        return pose

    def ik(self, pose: Sequence[float]) -> list[float] | None:
        q = kin.ik(pose, reference=self.q, tcp_offset=self.offset)
        return None if q is None else list(q)

    def joint_move(self, goal: Sequence[float] | None, speed: float, acc: float) -> float:
        if goal is None:
            return 0.0
        d = kin.JointMove(self.q, goal, min(speed, kin.MAX_JOINT_SPEED), min(acc, JOINT_MAX_ACC)).duration
        self.q = list(goal)
        return d

    def line(self, goal: Sequence[float], speed: float, acc: float) -> float:
        d = kin.LineMove(self.pose(), goal, speed, acc).duration
        self.q = self.ik(goal) or self.q
        return d

    def arc(self, p1: Sequence[float], p2: Sequence[float], percent: float | None, speed: float,
            acc: float) -> float:
        start = self.pose()
        circle = kin.circle_through(start[:3], p1[:3], p2[:3])
        if circle is None:
            return 0.0
        radius = circle.radius
        if percent is None:
            percent = circle.angle_of(p2[:3]) / (2 * math.pi) * 100.0
        if abs(percent / 100.0 - round(percent / 100.0)) > 1e-6:  # ends away from the start
            self.q = self.ik(p2) or self.q
        length = percent / 100.0 * 2 * math.pi * radius
        return kin.Trapezoid(length, min(speed, kin.MAX_TCP_SPEED), acc).duration

    def step(self, op: Op, scale: float) -> float:
        """Seconds for one step (each action's own estimate, in recipe/vocab/); the model follows it."""
        return vocabulary.get(op.action).estimate(self, op, scale)


def estimate(steps: Sequence[Op], joints: Sequence[float], setup: Sequence[Op] = (),
             scale: float = 1.0) -> list[float]:
    """Seconds for each step, starting from `joints` (radians) after the setup."""
    model = Predictor(joints)
    for op in setup:
        model.step(op, scale)
    out = []
    for op in steps:
        try:
            out.append(model.step(op, scale))
        except (ValueError, ArithmeticError):
            out.append(0.0)
    return out
