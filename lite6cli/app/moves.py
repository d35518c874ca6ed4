"""Joint and line moves, checked and sent: the one implementation behind `lite6 move` and the
Python API (docs/API.md). The values are checked before anything is sent (app/values.py), a
relative or tool-frame target is resolved against the arm's pose now and checked against the
workspace (app/motion_checks.py), and how long the move should take is estimated, so that a
wait has a finite default (docs/API.md §8).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from ..errors import BadInput
from ..records import Record
from . import values as A
from .motion_checks import check_joints_end, check_relative, check_relative_joints

TYPE_CHECKING = False
if TYPE_CHECKING:
    from typing import Any

    from ..client.arm import Arm
    from .values import Units


class Move(Record):
    """A move whose values passed the checks, in wire units (rad, mm); nothing sent yet."""

    __slots__ = ("kind", "target", "speed", "acc", "radius", "relative", "tool", "axis_angle", "motion_type",
                 "joint")

    def __init__(self, kind: str, target: list[float], speed: float, acc: float, radius: float,
                 relative: bool = False, tool: bool = False, axis_angle: bool = False, motion_type: int = 0,
                 joint: int | None = None):
        self.kind = kind  # "joint" or "line"
        self.target = target
        self.speed = speed
        self.acc = acc
        self.radius = radius
        self.relative = relative
        self.tool = tool
        self.axis_angle = axis_angle
        self.motion_type = motion_type  # a line: 0 linear, 1 linear else joint, 2 joint (client/arm.py)
        # a joint move of one joint (1-6), the SDK's set_servo_angle(servo_id=N, angle=X): absolute,
        # the other joints are filled in from where the arm is when resolve() reads them; relative,
        # they are 0 (the SDK's own fill-ins)
        self.joint = joint


def joint_move(units: Units, joints: Sequence[float], speed: float | None = None, acc: float | None = None,
               radius: float | None = None, *, relative: bool = False, joint: int | None = None) -> Move:
    """Six joint angles as typed (degrees unless `units` says radians), checked; nothing sent. With
    `joint` N (1-6): one angle, for that joint only (the others stay where the arm is; resolve())."""
    if joint is not None:
        if isinstance(joint, bool) or not isinstance(joint, int) or not 1 <= joint <= 6:
            raise BadInput(f"--joint = {joint!r} must be a joint number, 1 to 6")
        if len(joints) != 1:
            raise BadInput(f"--joint {joint} takes one angle, got {len(joints)}")
        six = [0.0] * 6  # placeholders inside every joint's range: only J{joint}'s value is checked
        six[joint - 1] = joints[0]
        q = A.joints_to_wire(units, six, relative=relative)
    else:
        q = A.joints_to_wire(units, joints, relative=relative)
    return Move("joint", q, A.joint_speed(units, speed), A.joint_acc(units, acc), A.radius(radius),
                relative=relative, joint=joint)


def line_move(units: Units, pose: Sequence[float], speed: float | None = None, acc: float | None = None,
              radius: float | None = None, *, relative: bool = False, tool: bool = False,
              axis_angle: bool = False, motion_type: int = 0, near_origin_ok: bool = False) -> Move:
    """A TCP pose (mm and angles as typed), or an offset (`relative`: base frame, `tool`: tool
    frame), checked; nothing sent. An absolute pose within a millimetre of the base's origin looks
    typed in metres and is refused (values.TooSmall) unless `near_origin_ok`."""
    if relative and tool:
        raise BadInput("--relative and --tool are two different frames: choose one")
    p = A.pose_to_wire(units, pose, absolute=not (relative or tool), axis_angle=axis_angle,
                       near_origin_ok=near_origin_ok)
    return Move("line", p, A.tcp_speed(speed), A.tcp_acc(acc), A.radius(radius), relative=relative,
                tool=tool, axis_angle=axis_angle, motion_type=motion_type)


def resolve(arm: Arm, move: Move) -> list[float] | None:
    """Where a relative or tool-frame move ends, from where the arm is now, checked against the
    joint limits or the workspace (BadInput: nothing sent); the absolute target as it is; None
    where it cannot be known (a dry run). A one-joint absolute move (Move.joint) reads the arm's
    joints and takes them for the other five: its target is then all six."""
    if move.joint is not None and not move.relative:
        # the others are where the arm is, which is where it stays only when nothing is queued
        # (the SDK's are where its last commanded move ends): while it moves, refuse
        state = arm.request("get_state").params.get("state", 0)
        queued = arm.request("get_cmdnum").params.get("cmdnum", 0)
        if state == 1 or queued > 0:
            raise BadInput(f"--joint {move.joint}: the arm is moving ({queued} motion command(s) queued), so "
                           "where the other joints will be is not known: wait for it, or give all six "
                           "angles (nothing moved; the arm was only read)")
        ends = arm.joints()
        ends[move.joint - 1] = move.target[move.joint - 1]
        move.target, move.joint = check_joints_end(ends), None
        return move.target
    if not (move.relative or move.tool):
        return move.target
    if arm.dry_run:
        return None
    if move.kind == "joint":
        return check_relative_joints(arm.joints(), move.target)
    return check_relative(arm.pose(), move.target, tool=move.tool)


def send(arm: Arm, move: Move, check_only: bool | int = False) -> dict[str, Any]:
    """Send a checked move (resolve() it first); the controller's reply."""
    if move.kind == "joint":
        if move.relative:
            return arm.move_relative(move.target, move.speed, move.acc, move.radius, joint=True,
                                     check_only=check_only)
        return arm.move_joint(move.target, move.speed, move.acc, move.radius, check_only=check_only)
    if move.relative:
        return arm.move_relative(move.target, move.speed, move.acc, move.radius, axis_angle=move.axis_angle,
                                 check_only=check_only, motion_type=move.motion_type)
    return arm.move_line(move.target, move.speed, move.acc, move.radius, tool=move.tool,
                         axis_angle=move.axis_angle, check_only=check_only, motion_type=move.motion_type)


def expected_seconds(move: Move, start: Sequence[float] | None, end: Sequence[float] | None) -> float:
    """How long the move should take at its speed and acceleration (a trapezoid over its longest
    axis); for a line, the rotation counts at the default joint speed. Unknown ends: 0."""
    if start is None or end is None:
        return 0.0
    if move.kind == "joint":
        span = max(abs(a - b) for a, b in zip(start[:6], end[:6]))
    else:
        span = math.dist(start[:3], end[:3])
    t = span / move.speed + move.speed / move.acc
    if move.kind == "line":
        turn = max(abs(math.remainder(a - b, 2 * math.pi)) for a, b in zip(start[3:6], end[3:6]))
        t = max(t, turn / math.radians(A.arm_units.DEFAULT_JOINT_SPEED_DEG))
    return t


def default_timeout(seconds: float) -> float:
    """The finite wait a move gets unless told otherwise: three times its expected length and
    10 s more (the controller's own planning, a loaded machine); docs/API.md §8."""
    return 3.0 * seconds + 10.0


# -- a list of poses, the SDK's move_arc_lines ---------------------------------------------------
# The SDK's order (docs/COVERAGE.md, move_arc_lines): with its automatic calibration the first pose
# is reached by a line (its radius, or none) and waited for, and the joints there read; a first
# pause is queued; each round then returns to those joints by a joint move at 50 deg/s and the
# default joint acceleration, and runs a line to every pose, blended with the pose's radius (0
# where none is given); a repeat pause follows each round. `times` 0 repeats until stopped.

RETURN_SPEED_DEG = 50.0  # the SDK's joint speed back to the first pose's joints
PAUSE = A.arm_units.Range(0.0, 3600.0, "s")


class Lines(Record):
    """A list of poses whose values passed the checks, in wire units (rad, mm); nothing sent yet."""

    __slots__ = ("poses", "radii", "first_radius", "speed", "acc", "times", "first_pause", "repeat_pause",
                 "calibrate")

    def __init__(self, poses: list[list[float]], radii: list[float], first_radius: float, speed: float,
                 acc: float, times: int, first_pause: float, repeat_pause: float, calibrate: bool):
        self.poses = poses
        self.radii = radii  # each pose's blend radius in the rounds (0: none given)
        self.first_radius = first_radius  # the calibration line's (-1: none given)
        self.speed = speed
        self.acc = acc
        self.times = times  # rounds; 0: until stopped
        self.first_pause = first_pause
        self.repeat_pause = repeat_pause
        self.calibrate = calibrate


def lines_move(units: Units, poses: Sequence[Sequence[float]], radii: Sequence[float] = (),
               speed: float | None = None, acc: float | None = None, *, times: int = 1,
               first_pause: float = 0.1, repeat_pause: float = 0.0, calibrate: bool = True) -> Lines:
    """Absolute TCP poses (mm and angles as typed), one blend radius for all or one per pose, and
    the SDK's repeats and pauses, every value checked; nothing sent."""
    if not poses:
        raise BadInput("move lines needs at least one pose (X Y Z ROLL PITCH YAW)")
    wire = []
    for n, pose in enumerate(poses, 1):
        try:
            wire.append(A.pose_to_wire(units, pose))
        except BadInput as exc:
            raise BadInput(f"pose {n} of {len(poses)}: {exc} (nothing was sent)") from None
    if len(radii) not in (0, 1, len(poses)):
        raise BadInput(f"--radius given {len(radii)} times for {len(poses)} poses: give it once (every "
                       "pose) or once per pose")
    checked = [A.radius(r) for r in radii]
    each = checked * len(poses) if len(checked) == 1 else checked
    if isinstance(times, bool) or not isinstance(times, int) or times < 0:
        raise BadInput(f"--times = {times!r} must be a whole number, 0 (until stopped) or more")
    return Lines(wire, each or [0.0] * len(poses), each[0] if each else -1.0, A.tcp_speed(speed),
                 A.tcp_acc(acc), times, A.check(PAUSE, "--first-pause", A._finite("--first-pause", first_pause)),
                 A.check(PAUSE, "--repeat-pause", A._finite("--repeat-pause", repeat_pause)), bool(calibrate))


def _lines_requests(lines: Lines) -> list[tuple[str, dict[str, Any]]]:
    """The motion a Lines makes, as (register, parameters) in the keep-out check's terms: the
    calibration line, then two rounds (every later round starts where the second does). A joint
    move without joints returns to where the calibration line ends."""
    line = [("move_line", {"pose": tuple(p)}) for p in lines.poses]
    back = [("move_joint", {"joints": None})] if lines.calibrate else []
    rounds = 1 if lines.times == 1 else 2
    return (line[:1] if lines.calibrate else []) + (back + line) * rounds


def check_lines(arm: Arm, lines: Lines, scene: Any) -> None:
    """Every segment of every round against the keep-out scene, from where the arm is, before
    anything is sent (BadInput naming the contact; app/scene.py)."""
    if arm.dry_run or scene is None or not scene.objects:
        return
    from .scene import check_requests

    check_requests(scene, arm, _lines_requests(lines), "move lines")


def send_lines(arm: Arm, lines: Lines, wait: Callable[[int], None]) -> int:
    """Send a checked Lines the SDK's way (check_lines first); `wait(n)` waits until at most n
    commands are queued: the calibration line's end, and room for the next round. The rounds
    sent. A refusal once motion is queued stops the arm before it is raised."""
    from ..errors import Lite6Error

    joint_acc = math.radians(A.arm_units.DEFAULT_JOINT_ACC_DEG)
    rounds = 0
    try:
        angles = None
        if lines.calibrate:
            arm.move_line(lines.poses[0], lines.speed, lines.acc, lines.first_radius)
            wait(0)
            angles = arm.joints()
        if lines.first_pause > 0:
            arm.move("sleep_instt", {"seconds": lines.first_pause})
        while lines.times == 0 or rounds < lines.times:
            if rounds:  # at most about one round queued ahead: the queue is finite
                wait(len(lines.poses) + 2)
            if angles is not None:
                arm.move_joint(angles, math.radians(RETURN_SPEED_DEG), joint_acc)
            for pose, radius in zip(lines.poses, lines.radii):
                arm.move_line(pose, lines.speed, lines.acc, radius)
            rounds += 1
            if lines.repeat_pause > 0:
                arm.move("sleep_instt", {"seconds": lines.repeat_pause})
    except Lite6Error:
        if arm.motion_sent:  # docs/DESIGN.md §3: a command that ends while the arm moves stops it
            from .stop import stop_arm

            stop_arm(arm, None)
        raise
    return rounds
