"""The keep-out check of servo targets (docs/DESIGN.md §3; their paths, docs/KINEMATICS.md §8 streams).

A stream whose targets are all known (`servo stream`, a recipe's `servo_stream`) is checked whole
before its first target is sent, and its targets are then let through as they come; a target of
an open stream (`servo joint|line|line-aa`, the API's servo stream) is checked on the way from the
one before, or from where the arm is for the first. app/scene.py's SceneGuard hands these here.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Sequence
from typing import Any

from ..errors import BadInput

SERVO = ("move_servoj", "move_servo_cart", "move_servo_cart_aa")
# a servo target this long after the last one starts a stream afresh, from where the arm is (the
# shell keeps one guard across lines; the arm may have been moved by hand in between)
STREAM_GAP = 0.5  # s


class _Stream:
    """A servo stream under way: the offsets read at its first target, the joints (rad) its last
    target asked for, and the targets (as joints) already checked with the whole stream."""

    def __init__(self, tcp: list[float], world: list[float], joints: list[float]) -> None:
        self.tcp, self.world, self.joints = tcp, world, joints
        self.at = time.monotonic()  # when its last target came
        # ((register, the six numbers it sends), the joints they reach), in the order they will come
        self.checked: deque[tuple[tuple[str, list[float]], list[float]]] = deque()


def _sent(register: str, params: dict[str, Any]) -> list[float] | None:
    """The six numbers a servo request sends, as a checked stream holds them (a pose in the base
    or user frame only: a tool-frame or relative one depends on where the arm is)."""
    if register == "move_servoj":
        return [float(v) for v in params["joints"][:6]]
    if register == "move_servo_cart" and not params.get("coord"):
        return [float(v) for v in params["pose"][:6]]
    return None


def _same(a: Sequence[float], b: Sequence[float]) -> bool:
    return all(abs(x - y) < 1e-9 for x, y in zip(a, b))


def _servo_goal(stream: _Stream, register: str, params: dict[str, Any]) -> list[float]:
    """A Cartesian servo target in the base frame (mm, rad), as the controller reads it: the user
    frame, the tool frame of the last target, or relative to it (docs/PROTOCOL.md §15)."""
    from ..kinematics import keepout

    here = keepout.pose_of(stream.joints, stream.tcp)
    if register == "move_servo_cart":
        pose = [float(v) for v in params["pose"][:6]]
        return keepout.tool_frame_end(here, pose) if params.get("coord") else keepout.to_base(pose, stream.world)
    pose = keepout.rpy_pose(params["pose_aa"][:6], True)
    if params.get("tool_coord"):
        return keepout.tool_frame_end(here, pose)
    if params.get("relative"):  # moved by the offset in the base frame, turned by its rotation
        turned = keepout.tool_frame_end([0, 0, 0, *pose[3:]], [0, 0, 0, *here[3:]])
        return [here[0] + pose[0], here[1] + pose[1], here[2] + pose[2], *turned[3:]]
    return keepout.to_base(pose, stream.world)


def _servo_target(stream: _Stream, register: str, params: dict[str, Any]) -> list[float] | None:
    """The joints (rad) a servo request asks for, or None where the IK has no answer."""
    if register == "move_servoj":
        return [float(v) for v in params["joints"][:6]]
    from ..kinematics import sweeps

    rows = sweeps.servo_ik(stream.joints, [_servo_goal(stream, register, params)], stream.tcp)
    return None if rows is None else [float(v) for v in rows[-1]]


def _servo_rows(stream: _Stream, kind: str, targets: list[list[float]]) -> Any:
    """[where the arm is, each target as joints]: a pose stream through the IK, each seeded with
    the one before (the controller follows a pose target as the joints that reach it)."""
    import numpy as np

    from ..kinematics import keepout, sweeps

    if kind == "joints":
        return np.asarray([stream.joints, *[t[:6] for t in targets]], dtype=float)
    return sweeps.servo_ik(stream.joints, [keepout.to_base(t, stream.world) for t in targets], stream.tcp)


def _target_of(rows: Any, dense_rows: int, tcp: Sequence[float]) -> int:
    """Which target (1-based) of a stream the densified path's first `dense_rows` rows reach into."""
    from ..kinematics import keepout

    lo, hi = 1, len(rows) - 1
    while lo < hi:  # the fewest targets whose densified path is at least that long
        mid = (lo + hi) // 2
        if len(keepout.densify(rows[:mid + 1], tcp)) >= dense_rows:
            hi = mid
        else:
            lo = mid + 1
    return lo


class ServoCheck:
    """The servo stream under way (None: none), as the guard sees its requests one by one."""

    def __init__(self) -> None:
        self._stream: _Stream | None = None

    def reset(self) -> None:
        """Any other motion request ends a stream."""
        self._stream = None

    def __call__(self, arm: Any, scene: Any, register: str, params: dict[str, Any]) -> None:
        """A servo target, checked on the way from the last one (from where the arm is, for the
        first); or a whole stream before its first target is sent ("servo_stream")."""
        from ..kinematics import keepout, sweeps

        now = time.monotonic()
        if register == "servo_stream" or self._stream is None or now - self._stream.at > STREAM_GAP:
            from .calibration import current_offsets

            tcp, world = current_offsets(arm)
            self._stream = _Stream(tcp, world, [float(v) for v in arm.joints()[:6]])
        stream = self._stream
        stream.at = now
        if register == "servo_stream":
            targets = [list(t) for t in params["targets"]]
            rows = _servo_rows(stream, params["kind"], targets)
            if rows is None:
                return  # a pose the IK cannot reach: the controller refuses it (its own check)
            path = keepout.densify(rows, stream.tcp)
            found = keepout.first_contact_dense(scene, path, stream.tcp)
            if found is not None:
                index = _target_of(rows, found[0] + 2, stream.tcp)
                raise BadInput(f"the servo stream (target {index} of {len(targets)}): {found[1].describe()}; "
                               "nothing was sent")
            register = "move_servoj" if params["kind"] == "joints" else "move_servo_cart"
            stream.checked = deque(((register, [float(v) for v in t[:6]]), [float(v) for v in q])
                                   for t, q in zip(targets, rows[1:]))
            return
        sent = _sent(register, params)
        if stream.checked and sent is not None and stream.checked[0][0][0] == register \
                and _same(stream.checked[0][0][1], sent):
            stream.joints = stream.checked.popleft()[1]  # checked with the whole stream
            return
        stream.checked.clear()
        target = _servo_target(stream, register, params)
        if target is None:
            self._stream = None  # no IK answer: the controller refuses it; start afresh after
            return
        path = sweeps.servo_joints(stream.joints, [target], stream.tcp)
        hit = keepout.first_contact(scene, path, stream.tcp)
        if hit is not None:
            raise BadInput(f"the servo target ({register.replace('_', ' ')}): {hit.describe()}; this target "
                           "was not sent (the arm stays at the one before)")
        stream.joints = target
