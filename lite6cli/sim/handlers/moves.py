"""Motion registers: lines, joints, arcs, home, sleep, relative, servo streaming, velocity."""

from __future__ import annotations

import math

import numpy as np

from ... import kinematics as kin
from .. import motion
from ..dispatch import Fault, Refused, Warn, handles

POSITION_MODES = (0, 6, 7)


def _accept(ctl, modes: tuple[int, ...]) -> None:
    """Refuse (0x10, discarded) unless the arm is ready and in one of `modes`."""
    if not ctl.ready:
        raise Refused("not ready: enable the arm and set state 0")
    if ctl.s.mode not in modes:
        raise Refused(f"mode {ctl.s.mode} does not take this command")


def _queue(ctl, task, call) -> None:
    if ctl.s.mode in (6, 7):  # online planning: a new target replaces the current one
        ctl.clear_motion()
    task.origin = call.origin
    ctl.enqueue(task)


def _keep(target, current):
    """+inf in a target means "keep this axis" (fw >= 2.4.101)."""
    return [c if math.isinf(t) else t for t, c in zip(target, current)]


def _orientation_rpy(pose, axis_angle: bool):
    if not axis_angle:
        return list(pose)
    return [*pose[:3], *kin.axis_angle_to_rpy(*pose[3:6])]


def _line_resolver(ctl, pose, coord: int, axis_angle: bool):
    """Base-frame goal from the start pose (base frame) for an absolute or tool-frame target."""
    pose = list(pose)

    def resolve(start_base):
        if coord == 1:  # tool frame: the target is a displacement of the current tool frame
            T = kin.pose_to_matrix(start_base) @ kin.pose_to_matrix(_orientation_rpy(
                [0.0 if math.isinf(v) else v for v in pose], axis_angle))
            return list(kin.matrix_to_pose(T))
        start_user = ctl.to_user(start_base)
        user = _orientation_rpy(_keep(pose, start_user) if not axis_angle else pose, axis_angle)
        return ctl.to_base(user)

    return resolve


def _check_now(ctl, resolve, only_check: int) -> int:
    """The error a line's goal raises (0 none, 21 no IK within the joint limits). A check-only
    move (only_check_type > 0) is judged from where the arm stands, even behind queued motion,
    and answers this code as its check result (docs/PROTOCOL.md §6.3); a real one behind queued
    motion is judged when it begins."""
    if not only_check and (ctl.current is not None or ctl.queue):
        return 0
    goal = resolve(ctl.tcp_pose_base())
    return 0 if ctl.ik_base(goal) is not None else 21


def _line(ctl, call, pose, speed, acc, radius, coord=0, axis_angle=False, only_check=0,
          motion_type=0):
    _accept(ctl, POSITION_MODES)
    resolve = _line_resolver(ctl, pose, coord, bool(axis_angle))
    unreachable = _check_now(ctl, resolve, only_check)
    if only_check:
        return {"check_result": unreachable}
    if unreachable:
        raise Fault(21, "target pose has no IK solution within the joint limits")
    _queue(ctl, motion.LineTask(resolve, speed, acc, radius=radius, register=call.register,
                                joint_space=motion_type == 2), call)
    return None


def _with_count(ctl, extra):
    out = {"cmd_count": min(ctl.cmdnum, 0xFFFF)}
    if extra:
        out.update(extra)
    return out


@handles("move_line")
def move_line(ctl, p, call):
    extra = _line(ctl, call, p["pose"], p["speed"], p["acc"], p.get("radius", -1.0),
                  p.get("coord", 0), p.get("is_axis_angle", 0), p.get("only_check_type", 0),
                  p.get("motion_type", 0))
    return _with_count(ctl, extra)


@handles("move_lineb")
def move_lineb(ctl, p, call):
    return _with_count(ctl, _line(ctl, call, p["pose"], p["speed"], p["acc"], p["radius"],
                                  only_check=p.get("only_check_type", 0),
                                  motion_type=p.get("motion_type", 0)))


@handles("move_line_tool")
def move_line_tool(ctl, p, call):
    return _with_count(ctl, _line(ctl, call, p["pose"], p["speed"], p["acc"], -1.0, coord=1,
                                  only_check=p.get("only_check_type", 0),
                                  motion_type=p.get("motion_type", 0)))


@handles("move_line_aa")
def move_line_aa(ctl, p, call):
    if p["relative"]:
        extra = _relative(ctl, call, list(p["pose_aa"]) + [0.0], p["speed"], p["acc"], -1.0,
                          joint=False, axis_angle=True, only_check=p.get("only_check_type", 0))
    else:
        extra = _line(ctl, call, p["pose_aa"], p["speed"], p["acc"], -1.0, p["coord"], True,
                      p.get("only_check_type", 0), p.get("motion_type", 0))
    return _with_count(ctl, extra)


def _joint(ctl, call, joints, speed, acc, radius=-1.0, relative=False, only_check=0):
    _accept(ctl, (0, 6))
    current = ctl.joints
    goal = [float(j) for j in joints[:6]]
    if not relative:
        goal = _keep(goal, current)
    task = motion.JointTask(goal, speed, acc, radius=radius, relative=relative, register=call.register)
    if only_check or (not ctl.current and not ctl.queue):
        try:
            motion.check_joint_limits(ctl, task.target_from(current))
        except Fault as f:
            if only_check:
                return {"check_result": f.code}
            raise
    if only_check:
        return {"check_result": 0}
    _queue(ctl, task, call)
    return None


@handles("move_joint")
def move_joint(ctl, p, call):
    return _with_count(ctl, _joint(ctl, call, p["joints"], p["speed"], p["acc"],
                                   only_check=p.get("only_check_type", 0)))


@handles("move_jointb")
def move_jointb(ctl, p, call):
    return _with_count(ctl, _joint(ctl, call, p["joints"], p["speed"], p["acc"], p["radius"],
                                   only_check=p.get("only_check_type", 0)))


@handles("move_home")
def move_home(ctl, p, call):
    return _with_count(ctl, _joint(ctl, call, [0.0] * 6, p["speed"], p["acc"],
                                   only_check=p.get("only_check_type", 0)))


@handles("sleep_instt")
def sleep_instt(ctl, p, call):
    _accept(ctl, POSITION_MODES)
    _queue(ctl, motion.SleepTask(p["seconds"]), call)
    return _with_count(ctl, None)


@handles("move_circle")
def move_circle(ctl, p, call):
    _accept(ctl, POSITION_MODES)
    axis_angle = bool(p.get("is_axis_angle", 0))
    coord = p.get("coord", 0)
    if coord not in (0, 1):
        raise Warn(12, "coord is 0 (base) or 1 (tool)")
    # both points from where the arm is: in the base (user) frame, or displacements of the tool frame
    start = ctl.tcp_pose_base()
    pose1 = _line_resolver(ctl, p["pose1"], coord, axis_angle)(start)
    pose2 = _line_resolver(ctl, p["pose2"], coord, axis_angle)(start)
    for pose in (pose1, pose2):
        if ctl.ik_base(pose) is None:
            if p.get("only_check_type", 0):
                return _with_count(ctl, {"check_result": 21})
            raise Fault(21, "arc point has no IK solution")
    if p.get("only_check_type", 0):
        return _with_count(ctl, {"check_result": 0})
    _queue(ctl, motion.CircleTask(pose1, pose2, p["speed"], p["acc"], p["percent"]), call)
    return _with_count(ctl, None)


def _relative(ctl, call, delta, speed, acc, radius, joint: bool, axis_angle: bool, only_check=0):
    if joint:
        return _joint(ctl, call, delta[:6], speed, acc, radius, relative=True, only_check=only_check)
    _accept(ctl, POSITION_MODES)
    d = list(delta[:6])

    def resolve(start_base):
        start = ctl.to_user(start_base)
        pos = [a + b for a, b in zip(start[:3], d[:3])]
        if axis_angle:
            R = kin.axis_angle_to_matrix(*d[3:6]) @ kin.rpy_to_matrix(*start[3:6])
            rpy = list(kin.matrix_to_rpy(R))
        else:
            rpy = [a + b for a, b in zip(start[3:6], d[3:6])]
        return ctl.to_base(pos + rpy)

    unreachable = _check_now(ctl, resolve, only_check)
    if only_check:
        return {"check_result": unreachable}
    if unreachable:
        raise Fault(21, "relative target has no IK solution")
    _queue(ctl, motion.LineTask(resolve, speed, acc, radius=radius, register=call.register), call)
    return None


@handles("move_relative")
def move_relative(ctl, p, call):
    return _with_count(ctl, _relative(ctl, call, p["delta"], p["speed"], p["acc"], p["radius"],
                                      bool(p["is_joint_motion"]), bool(p["is_axis_angle"]),
                                      p.get("only_check_type", 0)))


# -- servo mode (1): streamed targets ---------------------------------------------------

def _servo_target(ctl, joints) -> None:
    _accept(ctl, (1,))
    goal = [float(j) for j in joints[:6]]
    motion.check_joint_limits(ctl, goal)
    ctl.servo_target = goal
    ctl.changed()


def _servo_pose(ctl, goal_base) -> None:
    """A Cartesian servo target: the joints that reach it become the target."""
    q = ctl.ik_base(goal_base) if all(math.isfinite(v) for v in goal_base) else None
    if q is None:
        raise Fault(21, "servo target has no IK solution")
    _servo_target(ctl, q)


@handles("move_servoj")
def move_servoj(ctl, p, call):
    _servo_target(ctl, p["joints"])


@handles("move_servo_cart")
def move_servo_cart(ctl, p, call):
    _accept(ctl, (1,))
    pose = list(p["pose"])
    if p["coord"]:  # tool frame: relative to the current TCP
        T = kin.pose_to_matrix(ctl.tcp_pose_base()) @ kin.pose_to_matrix(pose)
        goal = list(kin.matrix_to_pose(T))
    else:
        goal = ctl.to_base(pose)
    _servo_pose(ctl, goal)


@handles("move_servo_cart_aa")
def move_servo_cart_aa(ctl, p, call):
    _accept(ctl, (1,))
    pose = [*p["pose_aa"][:3], *kin.axis_angle_to_rpy(*p["pose_aa"][3:6])]
    tool = bool(p["tool_coord"])  # i32 from the Python SDK, fp32 from the C++ one: non-zero = tool
    base = ctl.tcp_pose_base()
    if p["relative"] or tool:
        T0 = kin.pose_to_matrix(base)
        dT = kin.pose_to_matrix(pose)
        with np.errstate(all="ignore"):  # +inf ("keep this axis") makes NaN: no IK solution below
            if tool:
                T = T0 @ dT
            else:
                T = T0.copy()
                T[:3, 3] += dT[:3, 3]
                T[:3, :3] = dT[:3, :3] @ T0[:3, :3]
            goal = list(kin.matrix_to_pose(T))
    else:
        goal = ctl.to_base(pose)
    _servo_pose(ctl, goal)


# -- velocity modes (4, 5) ----------------------------------------------------------------

def _duration_end(ctl, duration) -> float:
    return ctl.now + duration if duration is not None and duration > 0 else -1.0


@handles("vc_set_jointv")
def vc_set_jointv(ctl, p, call):
    _accept(ctl, (4,))
    if p.get("sync", 1) not in (0, 1):  # is_sync: 1 joints together, 0 each on its own
        raise Warn(12, "sync is 1 (joints together) or 0 (each on its own)")
    v = [float(x) for x in p["joint_speeds"][:6]]
    if any(abs(x) > ctl.max_joint_speed() * 1.0001 for x in v):
        raise motion.speed_fault("joint velocity above the limit", v)
    ctl.velocity_command = ("joint", v, _duration_end(ctl, p.get("duration")), 0)
    ctl.changed()


@handles("vc_set_cartv")
def vc_set_cartv(ctl, p, call):
    _accept(ctl, (5,))
    v = [float(x) for x in p["speeds"][:6]]
    if math.sqrt(sum(x * x for x in v[:3])) > ctl.max_tcp_speed() * 1.0001:
        raise Fault(24, "TCP velocity above the limit")
    if p["coord"] not in (0, 1):
        raise Warn(12, "coord is 0 (base) or 1 (tool)")
    ctl.velocity_command = ("cart", v, _duration_end(ctl, p.get("duration")), p["coord"])
    ctl.changed()
