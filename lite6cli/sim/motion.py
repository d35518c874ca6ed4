"""Queued motion tasks and the streaming/velocity modes, stepped once per control tick.

Every task works in the base frame with the TCP offset applied; the register
handlers convert from the user's frame before queueing. Tasks evaluate their
closed-form profiles (kinematics.JointMove / LineMove) at the task's own
elapsed time, on the shared tick grid, so a move ends where and when the
trapezoid formulas say, at any time scale.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import kinematics as kin
from ..kinematics import batch as kin_batch
from ..protocol import errorinfo
from .dispatch import Fault

if TYPE_CHECKING:
    from .model import Controller

TICK = 0.004  # s: the control period (250 Hz)
PLAYBACK_MODE = 11
STEP_SLACK = 1.5  # a tick's joint change may exceed max speed x TICK by this factor before error 24


# feedback types (register 254's mask bits, docs/PROTOCOL.md §5.4)
MOTION_START, MOTION_FINISH, NON_MOTION_TRIGGERED, OTHER_START, OTHER_FINISH = 1, 2, 4, 32, 64


class Task:
    register = 0
    start_kind, finish_kind = MOTION_START, MOTION_FINISH  # the feedback types it sends
    discard_kind: int | None = None  # the type of its "discarded" feedback (None: finish_kind's)
    consumes_tick = True  # False: instantaneous (IO, settings); the next task starts in the same tick

    def __init__(self, origin: Any = None):
        self.origin = origin
        self.elapsed = 0.0

    def begin(self, ctl: Controller) -> None:
        pass

    def step(self, ctl: Controller) -> bool:
        return True

    def planned_end(self, joints: list[float]) -> list[float]:
        """Joints at the end of this task if it starts from `joints` (for queue planning)."""
        return joints

    def ahead(self, ctl: Controller, most: int) -> tuple[list[float], np.ndarray] | None:
        """The task's next ticks (at most `most`) computed at once, as `step` would run them one by
        one: (elapsed after each, joints after each). Only ticks that end nothing and fault
        nothing are given; the one that does is left to `step`. None: only `step` knows."""
        return None


def _path_ahead(move, elapsed: float, most: int) -> tuple[list[float], np.ndarray] | None:
    """A move's next ticks before the one that ends it (at most `most`): the task's elapsed time
    after each (the same sums as `self.elapsed += TICK`) and the path fraction there."""
    if move is None or move.profile.distance == 0.0:
        return None
    until = move.duration - 1e-12
    times = []
    for _ in range(most):
        elapsed += TICK
        if elapsed >= until:
            break
        times.append(elapsed)
    return (times, kin_batch.positions(move.profile, np.array(times))) if times else None


class JointTask(Task):
    register = 23

    def __init__(self, goal, speed: float, acc: float, origin=None, radius: float = -1.0,
                 relative: bool = False, register: int = 23):
        super().__init__(origin)
        self.goal = [float(x) for x in goal[:6]]
        self.speed, self.acc, self.radius, self.relative = speed, acc, radius, relative
        self.register = register
        self.move: kin.JointMove | None = None

    def target_from(self, start) -> list[float]:
        return [a + b for a, b in zip(start, self.goal)] if self.relative else list(self.goal)

    def planned_end(self, joints):
        return self.target_from(joints)

    def begin(self, ctl):
        goal = self.target_from(ctl.joints)
        check_joint_limits(ctl, goal)
        vmax = min(self.speed, ctl.max_joint_speed()) if self.speed > 0 else ctl.max_joint_speed()
        amax = self.acc if self.acc > 0 else kin.MAX_JOINT_ACC
        self.move = kin.JointMove(ctl.joints, goal, vmax, min(amax, ctl.s.settings.joint_maxacc or amax))

    def step(self, ctl):
        self.elapsed += TICK
        assert self.move is not None
        ctl.set_joints(self.move.at(self.elapsed))
        return self.elapsed >= self.move.duration - 1e-12

    def ahead(self, ctl, most):
        plan = _path_ahead(self.move, self.elapsed, most)
        if plan is None:
            return None
        times, s = plan
        return times, self.move.start[None, :] + self.move.delta[None, :] * s[:, None]


class LineTask(Task):
    """A straight TCP line; `resolve` gives the base-frame goal from the start pose."""

    register = 21

    def __init__(self, resolve: Callable[[list[float]], list[float]], speed: float, acc: float,
                 origin=None, radius: float = -1.0, register: int = 21, joint_space: bool = False):
        super().__init__(origin)
        self.resolve = resolve
        self.speed, self.acc, self.radius = speed, acc, radius
        self.register = register
        self.joint_space = joint_space  # motion_type 2: reach the pose by a joint move
        self.move: kin.LineMove | None = None
        self.goal_pose: list[float] | None = None
        self.inner: JointTask | None = None

    def planned_end(self, joints):
        goal = self.resolve(list(kin.fk(joints)))
        return joints if goal is None else goal

    def begin(self, ctl):
        start = ctl.tcp_pose_base()
        goal = self.resolve(start)
        self.goal_pose = goal
        q_goal = ctl.ik_base(goal)
        if q_goal is None:
            raise Fault(21, "target has no IK solution within the joint limits")
        if self.joint_space:
            self.inner = JointTask(q_goal, kin.MAX_JOINT_SPEED * min(1.0, self.speed / 500.0 + 0.1),
                                   kin.MAX_JOINT_ACC)
            self.inner.begin(ctl)
            return
        speed = self.speed if self.speed > 0 else 100.0
        acc = self.acc if self.acc > 0 else 2000.0
        acc = min(acc, ctl.s.settings.tcp_maxacc or acc)
        self.move = kin.LineMove(start, goal, speed, acc, max_speed=ctl.max_tcp_speed(),
                                 max_ang_speed=ctl.max_joint_speed())

    def step(self, ctl):
        if self.inner is not None:
            return self.inner.step(ctl)
        assert self.move is not None
        self.elapsed += TICK
        s = self.move.fraction(self.elapsed)
        q_prev = ctl.joints
        line, offset = self.move.line, ctl.s.settings.tcp_offset
        q = line.ik_at(s, q_prev, offset, ctl.joint_limits())
        if q is None or _jump(ctl, q, q_prev):
            _at_limit(ctl, line.ik_at(s, q_prev, offset, None), q_prev, "line")
            if q is None:
                raise Fault(21, "no IK solution along the line")
            raise speed_fault("joint speed limit exceeded along the line (singularity)", _step_speeds(q, q_prev))
        ctl.set_joints(q)
        done = self.elapsed >= self.move.duration - 1e-12
        if not done and self.radius > 0 and self._may_blend(ctl):
            remaining = (1.0 - s) * self.move.line.length
            done = remaining <= self.radius
        return done

    def ahead(self, ctl, most):
        if self.inner is not None:
            return self.inner.ahead(ctl, most)
        move, plan = self.move, _path_ahead(self.move, self.elapsed, most)
        if plan is None:
            return None
        times, s = plan
        if self.radius > 0 and self._may_blend(ctl):  # the tick that comes within the radius ends it
            near = (1.0 - s) * move.line.length <= self.radius
            if near.any():
                s = s[:int(np.argmax(near))]
                if not len(s):
                    return None
        start = ctl.joints
        q = kin_batch.ik_path(*kin_batch.line_frames(move.line, s), start, ctl.s.settings.tcp_offset,
                              ctl.joint_limits())
        if len(q):  # up to the first tick too fast for the joints (step raises the fault)
            fast = _too_fast(ctl, np.abs(np.diff(q, axis=0, prepend=[start])).max(axis=1))
            if fast.any():
                q = q[:int(np.argmax(fast))]
        return times[:len(q)], q

    def _may_blend(self, ctl) -> bool:
        """Blend into the next queued line: leave this one `radius` mm before its end."""
        return bool(ctl.queue) and isinstance(ctl.queue[0], LineTask)


class CircleTask(Task):
    """An arc from the current pose through pose1 towards pose2, `percent` of the full circle."""

    register = 27

    def __init__(self, pose1, pose2, speed, acc, percent, origin=None):
        super().__init__(origin)
        self.pose1, self.pose2 = list(pose1), list(pose2)
        self.speed, self.acc, self.percent = speed, acc, percent
        self.plan: tuple | None = None

    def planned_end(self, joints):
        return joints  # the end depends on the arc; validated when it begins

    def begin(self, ctl):
        start = ctl.tcp_pose_base()
        circle = kin.circle_through(start[:3], self.pose1[:3], self.pose2[:3])
        if circle is None:
            raise Fault(32, "the three arc points are collinear")
        a2 = circle.angle_of(self.pose2[:3])
        total = (self.percent / 100.0) * 2 * math.pi if self.percent > 0 else a2
        speed = min(self.speed if self.speed > 0 else 100.0, ctl.max_tcp_speed())
        acc = self.acc if self.acc > 0 else 2000.0
        profile = kin.Trapezoid(total * circle.radius, speed, acc)
        rot = kin.CartesianLine(start, self.pose2)
        self.plan = (circle, a2, profile, rot)

    def pose_at(self, travelled: float) -> list[float]:
        circle, a2, profile, rot = self.plan  # type: ignore[misc]
        ang = travelled / circle.radius
        orient = rot.pose_at(min(1.0, ang / a2) if a2 > 0 else 1.0)[3:]
        return [*circle.point(ang), *orient.tolist()]

    def step(self, ctl):
        self.elapsed += TICK
        profile = self.plan[2]  # type: ignore[index]
        pose = self.pose_at(profile.position(self.elapsed))
        q = ctl.ik_base(pose)
        if q is None or _jump(ctl, q, ctl.joints):
            _at_limit(ctl, kin.ik(pose, reference=ctl.joints, tcp_offset=ctl.s.settings.tcp_offset, limits=None),
                      ctl.joints, "arc")
            if q is None:
                raise Fault(21, "no IK solution along the arc")
            raise speed_fault("joint speed limit exceeded along the arc", _step_speeds(q, ctl.joints))
        ctl.set_joints(q)
        return self.elapsed >= profile.duration - 1e-12


class SleepTask(Task):
    register = 26

    def __init__(self, seconds: float, origin=None):
        super().__init__(origin)
        self.seconds = max(0.0, seconds)

    def step(self, ctl):
        self.elapsed += TICK
        return self.elapsed >= self.seconds - 1e-12


class CallTask(Task):
    """Something queued with the motion that takes no time (FEEDBACK_CHECK: a motion finish)."""

    consumes_tick = False

    def __init__(self, fn: Callable[[Controller], None], register: int, origin=None):
        super().__init__(origin)
        self.fn, self.register = fn, register

    def step(self, ctl):
        self.fn(ctl)
        return True


class NonMotionTask(CallTask):
    """A non-motion command queued with the motion (synced IO, payload, counters, a position
    trigger's arming): the SDKs document one feedback for it, type 4 when it is triggered, and
    no start or finish (set_feedback_type; docs/PROTOCOL.md §5.4)."""

    start_kind, finish_kind = 0, NON_MOTION_TRIGGERED
    discard_kind = 0  # dropped before it ran: never triggered, so no feedback


def after_queued_motion(ctl: Controller, call, fn: Callable[[Controller], None], queued: bool = True,
                        triggered: bool = True) -> None:
    """Run `fn` behind the motion already queued (at once when nothing is queued, or not `queued`);
    not `triggered`: running it sends no feedback (a position trigger's arming: it answers when it fires)."""
    if queued and (ctl.current is not None or ctl.queue):
        task = NonMotionTask(fn, call.register, call.origin)
        if not triggered:
            task.finish_kind = 0
        ctl.enqueue(task)
    else:
        fn(ctl)
        if queued and triggered:  # a queued command with nothing before it: triggered at once
            task = NonMotionTask(fn, call.register, call.origin)
            ctl.feedback(task, task.finish_kind, 0)


class PlaybackTask(Task):
    """Replays recorded joint samples (one per tick) at an integer speed factor."""

    register = 64
    # a playback is an "other command" to the SDKs: they wait for type 64 at its end
    start_kind, finish_kind = OTHER_START, OTHER_FINISH

    def __init__(self, samples: list[list[float]], times: int, factor: int, origin=None):
        super().__init__(origin)
        self.samples, self.factor = samples, max(1, factor)
        self.total = len(samples) * max(1, times)
        self.index = 0
        self.approach: JointTask | None = None

    def begin(self, ctl):
        # mode 11 from the start of a playback until a client sets another (docs/PROTOCOL.md §15.13)
        ctl.s.mode = PLAYBACK_MODE
        ctl.changed()
        if self.samples:
            self.approach = JointTask(self.samples[0], kin.MAX_JOINT_SPEED / 4, kin.MAX_JOINT_ACC / 2)
            self.approach.begin(ctl)

    def step(self, ctl):
        if self.approach is not None:
            if self.approach.step(ctl):
                self.approach = None
            return False
        if self.index >= self.total:
            return True
        self.index = min(self.total, self.index + self.factor)
        ctl.set_joints(self.samples[(self.index - 1) % len(self.samples)])
        return self.index >= self.total


def limit_fault(message: str, angles: dict[int, float]) -> Fault:
    """Error 23 naming the joints past their limits and their angles (details 103, §6.12)."""
    return Fault(23, message, (103, errorinfo.encode(103, *errorinfo.joint_angles(angles))))


def speed_fault(message: str, speeds) -> Fault:
    """Error 24 naming the fastest joint and its speed in rad/s (details 104, §6.12)."""
    fastest = [abs(v) for v in speeds]
    i = fastest.index(max(fastest))
    return Fault(24, message, (104, errorinfo.encode(104, i + 1, fastest[i])))


def _step_speeds(q, q_prev) -> list[float]:
    return [(a - b) / TICK for a, b in zip(q, q_prev)]


def _jump(ctl: Controller, q, q_prev) -> bool:
    """Would going from q_prev to q in one tick exceed the joint speed limit?"""
    return _too_fast(ctl, max(abs(a - b) for a, b in zip(q, q_prev)))


def _too_fast(ctl: Controller, largest_step):
    """Is a tick's largest joint change (or each of an array of them) over the joint speed limit?"""
    return largest_step > ctl.max_joint_speed() * TICK * STEP_SLACK


def _at_limit(ctl: Controller, free, q_prev, what: str) -> None:
    """A path that leaves the limited solutions: if the unlimited solution goes on smoothly,
    a joint has reached its limit (error 23), as when J6 turns past 360 deg, not a
    speed excess (24) or an unreachable pose (21)."""
    if free is None or _jump(ctl, free, q_prev):
        return
    for i, (q, (lo, hi)) in enumerate(zip(free, ctl.joint_limits())):
        if not lo - 1e-6 <= q <= hi + 1e-6:
            raise limit_fault(f"J{i + 1} reached its limit ({math.degrees(q):.1f} deg) along the {what}",
                              {i + 1: q})


def check_joint_limits(ctl: Controller, joints) -> None:
    outside = {i + 1: q for i, (q, (lo, hi)) in enumerate(zip(joints, ctl.joint_limits()))
               if not lo - 1e-6 <= q <= hi + 1e-6}
    if outside:
        j, q = next(iter(outside.items()))
        raise limit_fault(f"J{j} target {math.degrees(q):.1f} deg outside its limit", outside)


def follow_servo_target(ctl: Controller) -> None:
    """Mode 1: move towards the latest streamed target, at most the joint speed limit per tick."""
    target = ctl.servo_target
    if target is None:
        return
    step = ctl.max_joint_speed() * TICK
    q = ctl.joints
    new = [a + max(-step, min(step, t - a)) for a, t in zip(q, target)]
    ctl.set_joints(new)
    if new == list(target):
        ctl.servo_target = None
        if ctl.s.state == 1:
            ctl.set_state(2)
    elif ctl.s.state != 1:
        ctl.set_state(1)


def follow_velocity(ctl: Controller) -> None:
    """Modes 4 and 5: integrate the commanded joint or Cartesian velocity until its duration ends."""
    cmd = ctl.velocity_command
    if cmd is None:
        return
    kind, v, until, coord = cmd
    if until >= 0 and ctl.now > until:
        ctl.velocity_command = None
        ctl.set_state(2)
        return
    if not any(v):
        ctl.set_state(2)
        return
    ctl.set_state(1)
    if kind == "joint":
        vmax = ctl.max_joint_speed()
        q = [a + max(-vmax, min(vmax, w)) * TICK for a, w in zip(ctl.joints, v)]
        check_joint_limits(ctl, q)
        ctl.set_joints(q)
        return
    T = kin.fk_matrix(ctl.joints, ctl.s.settings.tcp_offset)
    lin = np.array(v[:3]) * TICK
    ang = np.array(v[3:6]) * TICK
    dR = kin.axis_angle_to_matrix(*ang)
    if coord == 1:  # tool frame
        T[:3, 3] += T[:3, :3] @ lin
        T[:3, :3] = T[:3, :3] @ dR
    else:
        T[:3, 3] += lin
        T[:3, :3] = dR @ T[:3, :3]
    q = ctl.ik_base(kin.matrix_to_pose(T))
    if q is None:
        raise Fault(21, "velocity command left the reachable workspace")
    ctl.set_joints(q)


def check_scene(ctl: Controller) -> None:
    """Keep-out volumes (docs/KINEMATICS.md §8): a simulator given a scene stops a move whose
    links or tool reach an object, as a real arm stops on the current a collision causes. The
    arm is tested again once it may have moved the sampling step since the last test (a tick is
    usually far less), so a fast simulator is not slowed by a test every tick."""
    scene = ctl.scene
    if scene is None or not scene.objects or ctl.s.state != 1:
        return
    from ..kinematics import keepout

    joints = ctl.s.joints
    tcp = ctl.s.settings.tcp_offset
    last = ctl.scene_checked_at
    if last is not None and keepout.moved_at_most(last, joints, tcp) < keepout.STEP_MM:
        return
    ctl.scene_checked_at = tuple(joints)
    hit = keepout.first_contact(scene, np.array([joints]), tcp)
    if hit is not None:
        ctl.last_contact = hit
        raise Fault(31, f"collision: {hit.describe()}")


def check_safety(ctl: Controller) -> None:
    """The fence: with the safety boundary on, the TCP must stay inside the reduced box."""
    st = ctl.s.settings
    if not st.fence_on or ctl.s.state != 1:
        return
    x, y, z = ctl.tcp_pose()[:3]
    xmax, xmin, ymax, ymin, zmax, zmin = st.reduced_boundary
    if not (xmin <= x <= xmax and ymin <= y <= ymax and zmin <= z <= zmax):
        raise Fault(35, "safety boundary reached")
