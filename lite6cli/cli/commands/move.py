"""`lite6 move joint|line|home|circle|arc`: motion, validated before sending, waited by default."""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import click

from ...app import moves as M
from ...app import values as A
from ...app.env import Environment
from ...app.motion_checks import circle_end, circle_point
from ...app.output import emit, format_value
from ...app.waiting import finish, wait_for_motion
from ...client.arm import MOTION_TYPES, Arm
from ...errors import EXIT_OTHER, BadInput
from ...protocol import codes, units
from ..options import NUMBER, NUMBERS, confirm, motion_options, number, within

# only_check_type (the SDK's set_only_check_type, docs/PROTOCOL.md §6.3): 1 judges the move from
# where the arm stands; 2 and 3 from the controller's planned (intermediate) state, which the check
# then moves on, 2 restoring it to the arm's actual state afterwards and 3 keeping it
CHECK_TYPES = {"arm": 1, "plan": 2, "plan-keep": 3}


def check_option(fn):
    @functools.wraps(fn)
    def with_check(*args, check_only: bool, check_from: str | None, **kwargs):
        # the move functions take check_only as 0 (move), 1, 2 or 3: True is 1
        return fn(*args, check_only=CHECK_TYPES[check_from] if check_from else check_only, **kwargs)

    with_check = click.option(
        "--check-from", type=click.Choice(list(CHECK_TYPES)), default=None,
        help="A check-only move judged from: arm (where the arm is, as --check-only), plan (the "
             "controller's planned state, then restored: check type 2), plan-keep (the planned state, "
             "kept for the next check: type 3).")(with_check)
    return click.option("--check-only", is_flag=True,
                        help="Ask the controller whether it can make this move from where the arm is, and "
                             "rehearse its whole path on a throwaway simulator; move nothing (exit 1 "
                             "when either says no, naming where the path stops).")(with_check)


def yes_option(fn):
    return click.option("-y", "--yes", is_flag=True,
                        help="Do not ask about a target within 1 mm of the base's origin (typed in metres?).")(fn)


def not_metres(env: Environment, yes: bool, values) -> bool:
    """Whether the user means a target the shared check (app/values) takes for one typed in
    metres: on a terminal, ask; True lets the move's own check pass it (near_origin_ok)."""
    try:
        A.check_not_metres(values)
        return False
    except A.TooSmall as exc:
        read = not (yes or env.dry_run)
        if read and _user_frame_set(env):
            return True  # near the origin of a user frame (calibrate user-frame) is a real place
        try:
            confirm(env, yes, str(exc), "move there anyway?")
        except BadInput as refused:  # true to what happened: the arm was read, nothing moved
            raise BadInput(str(refused).replace("(nothing was sent)", "(nothing moved; the arm was only read)")
                           if read else str(refused)) from None
        return True


def _user_frame_set(env: Environment) -> bool:
    from ...protocol.reports import decode_report

    frame = env.arm().report_once("rich")  # the report port: no request is sent
    offset = decode_report(frame).world_offset if frame else None
    return offset is not None and any(abs(v) > 1e-9 for v in offset[:6])


def ask_first(env: Environment, check_only: bool, wait: bool, wait_timeout: float | None) -> None:
    """Before a check-only move, let queued motion end (unless --no-wait), as the SDK does: the
    controller judges the move from where the arm stands (docs/PROTOCOL.md §6.3)."""
    if check_only and wait:
        wait_for_motion(env, env.arm(), timeout=wait_timeout)


def checked(env: Environment, what: str, reply: dict[str, Any], send: Callable[[Arm], Any]) -> int:
    """A check-only move's answer: 0 it can, 1 it cannot. Both the controller's answer (where the
    move ends) and a rehearsal of the whole path (app/rehearse.py: `send` is the same request,
    made on a throwaway simulated arm) must say yes; the first that says no is named."""
    arm = env.arm()
    result = reply.get("check_result", 0) if not arm.dry_run else 0
    data: dict[str, Any] = {"command": what, "check_only": True, "can_move": result == 0,
                            "check_result": result}
    if result:
        c = codes.error(result)
        data.update(error=c.name, meaning=c.meaning)
    elif not arm.dry_run:
        from ...app.rehearse import path_fails

        failed = path_fails(arm, send)
        data["path_rehearsed"] = True
        if failed is not None:
            at = [round(v, 3) for v in A.pose_from_wire(env.units, failed["pose"])]
            data.update(can_move=False, error=failed["name"], path_error=failed["error"], meaning=failed["message"],
                        stops_at=at, travelled_mm=round(failed["travelled"], 1))

    def human(e: Environment, d: dict[str, Any]) -> None:
        if d["can_move"]:
            path = ", and its whole path runs on a rehearsal" if d.get("path_rehearsed") else ""
            e.stdout.write(f"{what}: the controller can make this move{path} (nothing moved)\n")
        elif d["check_result"]:
            e.stdout.write(f"{what}: the controller cannot make this move: error {d['check_result']} "
                           f"({d['error']}): {d['meaning']} (nothing moved)\n")
        else:
            xyz = format_value(tuple(d["stops_at"][:3]))
            e.stdout.write(f"{what}: the controller accepts where it ends, but the path stops on the way: "
                           f"at X, Y, Z = {xyz} mm ({d['travelled_mm']:g} mm from the start): "
                           f"{d['meaning']} (rehearsed; nothing moved)\n")

    emit(env, data, human)
    return 0 if data["can_move"] else EXIT_OTHER


@click.group(epilog="\b\nExamples:\n  lite6 move joint 30 0 60 0 60 0 --speed 30\n"
             "  lite6 move line 250 0 200 180 0 0 --speed 100\n  lite6 move line 0 0 20 0 0 0 --relative\n"
             "  lite6 move home")
def command() -> None:
    """Motion commands (angles in degrees unless --radians; waits for the end unless --no-wait)."""


@command.command(context_settings=NUMBERS, epilog="\b\nExamples:\n  lite6 move joint 30 0 60 0 60 0\n"
                 "  lite6 move joint 10 0 0 0 0 0 --relative --speed 20\n"
                 "  lite6 --radians move joint 0.5 0 1 0 1 0\n"
                 "  lite6 move joint --joint 3 45     # J3 to 45, the others stay where they are")
@click.argument("joints", nargs=-1, type=NUMBER, metavar="J1 J2 J3 J4 J5 J6 | --joint N ANGLE")
@click.option("--joint", "only", type=click.IntRange(1, 6), metavar="N",
              help="Move joint N (1-6) only: one angle (an offset with --relative); the other joints "
                   "are read from the arm and sent as they are (the SDK's set_servo_angle(servo_id=N)); "
                   "refused while the arm moves.")
@click.option("--speed", type=within(units.JOINT_SPEED_DEG), help="Joint speed, deg/s (default 20).")
@click.option("--acc", type=within(units.JOINT_ACC_DEG), help="Joint acceleration, deg/s^2 (default 500).")
@click.option("--radius", type=NUMBER, help="Blend radius in mm (queued moves flow into the next).")
@click.option("--relative", is_flag=True, help="Angles are offsets from the current joints.")
@check_option
@motion_options
@click.pass_obj
def joint(env: Environment, joints, only, speed, acc, radius, relative, check_only, wait, wait_timeout) -> int | None:
    """Joint-space move: every joint starts and arrives together."""
    want = 1 if only is not None else 6
    if len(joints) != want:
        raise click.UsageError(f"--joint {only} takes 1 angle, got {len(joints)}" if only is not None else
                               f"J1 J2 J3 J4 J5 J6 takes 6 values, got {len(joints)} "
                               "(one joint: --joint N ANGLE)")
    move = M.joint_move(env.units, joints, speed, acc, radius, relative=relative, joint=only)
    arm = env.arm()
    ask_first(env, check_only, wait, wait_timeout)
    M.resolve(arm, move)
    if arm.dry_run and only is not None and not relative:  # nothing was read: say what the zeros are
        env.stderr.write(f"dry run: the joints other than J{only} are read from the arm when it runs; "
                         "a dry run reads nothing, so they show as 0\n")

    def send(on: Arm, check: bool = False):
        return M.send(on, move, check_only=check)

    reply = send(arm, check_only)
    if check_only:
        return checked(env, "move joint", reply, send)
    target = None if relative else move.target
    finish(env, "move joint", wait, wait_timeout, target_joints=target)
    return None


@command.command(context_settings=NUMBERS, epilog="\b\nExamples:\n  lite6 move line 250 0 200 180 0 0 --speed 100\n"
                 "  lite6 move line 0 0 -30 0 0 0 --tool      # 30 mm along the tool's z\n"
                 "  lite6 move line 250 0 200 3.1416 0 0 --axis-angle --radians\n"
                 "  lite6 move line 250 0 150 180 0 0 --check-only   # can it? nothing moves\n"
                 "  lite6 move line 250 50 200 180 0 0 --motion-type joint")
@click.argument("pose", nargs=6, type=NUMBER, metavar="X Y Z ROLL PITCH YAW")
@click.option("--speed", type=within(units.TCP_SPEED), help="TCP speed, mm/s (default 100).")
@click.option("--acc", type=within(units.TCP_ACC), help="TCP acceleration, mm/s^2 (default 2000).")
@click.option("--radius", type=NUMBER, help="Blend radius in mm.")
@click.option("--relative", is_flag=True, help="Offsets from the current pose (base frame).")
@click.option("--tool", is_flag=True, help="Offsets in the tool frame.")
@click.option("--axis-angle", is_flag=True, help="Orientation as an axis-angle vector (rx ry rz).")
@click.option("--motion-type", type=click.Choice(list(MOTION_TYPES)), default="linear", show_default=True,
              help="linear: a straight line; linear-else-joint: a joint-space move to the pose where no line "
                   "reaches it; joint: a joint-space move to the pose (the SDK's motion_type 0, 1, 2).")
@check_option
@yes_option
@motion_options
@click.pass_obj
def line(env: Environment, pose, speed, acc, radius, relative, tool, axis_angle, motion_type, check_only, yes,
         wait, wait_timeout) -> int | None:
    """Straight-line move of the TCP."""
    near_origin_ok = not (relative or tool) and not_metres(env, yes, pose)
    move = M.line_move(env.units, pose, speed, acc, radius, relative=relative, tool=tool, axis_angle=axis_angle,
                       motion_type=MOTION_TYPES[motion_type], near_origin_ok=near_origin_ok)
    arm = env.arm()
    ask_first(env, check_only, wait, wait_timeout)
    M.resolve(arm, move)  # where it ends, from where the arm is

    def send(on: Arm, check: bool = False):
        return M.send(on, move, check_only=check)

    reply = send(arm, check_only)
    if check_only:
        return checked(env, "move line", reply, send)
    target = None if relative or tool or axis_angle else move.target
    finish(env, "move line", wait, wait_timeout, target_pose=target)
    return None


@command.command(context_settings=NUMBERS, epilog="\b\nExample:\n  lite6 move home --speed 30")
@click.option("--speed", type=within(units.JOINT_SPEED_DEG), help="Joint speed, deg/s (default 20).")
@click.option("--acc", type=within(units.JOINT_ACC_DEG), help="Joint acceleration, deg/s^2 (default 500).")
@check_option
@motion_options
@click.pass_obj
def home(env: Environment, speed, acc, check_only, wait, wait_timeout) -> int | None:
    """Move every joint to zero."""
    v, a = A.joint_speed(env.units, speed), A.joint_acc(env.units, acc)
    ask_first(env, check_only, wait, wait_timeout)
    def send(on: Arm, check: bool = False):
        return on.move_home(v, a, check_only=check)

    reply = send(env.arm(), check_only)
    if check_only:
        return checked(env, "move home", reply, send)
    finish(env, "move home", wait, wait_timeout, target_joints=[0.0] * 6)
    return None


def _circle(env, pose1, pose2, speed, acc, percent, check_only, yes, wait, wait_timeout, what,
            tool: bool = False, axis_angle: bool = False) -> int | None:
    ok1 = not tool and not_metres(env, yes, pose1)
    ok2 = not tool and not_metres(env, yes, pose2)
    p1 = A.pose_to_wire(env.units, pose1, absolute=not tool, axis_angle=axis_angle, near_origin_ok=ok1)
    p2 = A.pose_to_wire(env.units, pose2, absolute=not tool, axis_angle=axis_angle, near_origin_ok=ok2)
    v, a = A.tcp_speed(speed), A.tcp_acc(acc)
    arm = env.arm()
    ask_first(env, check_only, wait, wait_timeout)
    if not arm.dry_run:  # the whole path, from where the arm is, in the base frame
        start = arm.pose()
        circle_end(start, *(circle_point(start, p, tool) for p in (p1, p2)), percent)
    if percent is None:  # an arc: from here through POSE1, ending at POSE2
        percent = arm.arc_percent(p1, p2)
    def send(on: Arm, check: bool | int = False):
        return on.move_circle(p1, p2, v, a, percent, check_only=check, tool=tool, axis_angle=axis_angle)

    reply = send(arm, check_only)
    if check_only:
        return checked(env, what, reply, send)
    finish(env, what, wait, wait_timeout, extra={"percent": percent})
    return None


@command.command(context_settings=NUMBERS, epilog="\b\nExamples:\n  lite6 move circle 250 50 200 180 0 0  250 0 250 180 0 0 --percent 100\n"
                 "  lite6 move circle 0 20 20 0 0 0  0 40 0 0 0 0 --tool --percent 50\n"
                 "  lite6 move circle 250 50 200 3.1416 0 0  250 0 250 3.1416 0 0 --axis-angle --radians")
@click.argument("pose1", nargs=6, type=NUMBER, metavar="X1 Y1 Z1 R1 P1 W1")
@click.argument("pose2", nargs=6, type=NUMBER, metavar="X2 Y2 Z2 R2 P2 W2")
@click.option("--percent", type=number(min=0.1, max=1000), default=100.0, show_default=True,
              help="How much of the full circle to travel.")
@click.option("--speed", type=within(units.TCP_SPEED), help="TCP speed, mm/s (default 100).")
@click.option("--acc", type=within(units.TCP_ACC), help="TCP acceleration, mm/s^2 (default 2000).")
@click.option("--tool", is_flag=True, help="POSE1 and POSE2 in the tool frame, from where the arm is "
                                           "(the SDK's is_tool_coord).")
@click.option("--axis-angle", is_flag=True, help="Orientations as axis-angle vectors (rx ry rz).")
@check_option
@yes_option
@motion_options
@click.pass_obj
def circle(env, pose1, pose2, percent, speed, acc, tool, axis_angle, check_only, yes, wait,
           wait_timeout) -> int | None:
    """Circle through the current position, POSE1 and POSE2 (a percentage of the full circle)."""
    return _circle(env, pose1, pose2, speed, acc, percent, check_only, yes, wait, wait_timeout, "move circle",
                   tool=tool, axis_angle=axis_angle)


@command.command(context_settings=NUMBERS, epilog="\b\nExample:\n  lite6 move arc 250 50 200 180 0 0  250 100 150 180 0 0")
@click.argument("via", nargs=6, type=NUMBER, metavar="X1 Y1 Z1 R1 P1 W1")
@click.argument("end", nargs=6, type=NUMBER, metavar="X2 Y2 Z2 R2 P2 W2")
@click.option("--speed", type=within(units.TCP_SPEED), help="TCP speed, mm/s (default 100).")
@click.option("--acc", type=within(units.TCP_ACC), help="TCP acceleration, mm/s^2 (default 2000).")
@check_option
@yes_option
@motion_options
@click.pass_obj
def arc(env, via, end, speed, acc, check_only, yes, wait, wait_timeout) -> int | None:
    """Arc from the current position through VIA, ending at END."""
    return _circle(env, via, end, speed, acc, None, check_only, yes, wait, wait_timeout, "move arc")




@command.command(context_settings=NUMBERS, epilog="\b\nExamples:\n"
                 "  lite6 move lines 250 0 200 180 0 0  250 80 200 180 0 0  200 80 250 180 0 0 --radius 10\n"
                 "  lite6 move lines 250 0 200 180 0 0  250 80 200 180 0 0 --times 3 --repeat-pause 0.5\n"
                 "  lite6 move lines 250 0 200 180 0 0  250 80 200 180 0 0 --radius 0 --radius 5 --no-calibrate")
@click.argument("poses", nargs=-1, type=NUMBER, metavar="X Y Z ROLL PITCH YAW [X Y Z ROLL PITCH YAW ...]")
@click.option("--radius", type=NUMBER, multiple=True,
              help="Blend radius in mm: once for every pose, or once per pose in order (default 0: the "
                   "lines meet without blending; the first line of the calibration has none).")
@click.option("--times", type=click.IntRange(min=0), default=1, show_default=True,
              help="Rounds through the poses; 0 repeats until stopped (Ctrl-C stops the arm).")
@click.option("--first-pause", type=number(min=0, max=3600), default=0.1, show_default=True, metavar="SECONDS",
              help="A queued pause before the first round.")
@click.option("--repeat-pause", type=number(min=0, max=3600), default=0.0, show_default=True, metavar="SECONDS",
              help="A queued pause after each round.")
@click.option("--calibrate/--no-calibrate", default=True, show_default=True,
              help="First reach pose 1 by a line and wait, then start each round from the joints read there "
                   "(a joint move at 50 deg/s).")
@click.option("--speed", type=within(units.TCP_SPEED), help="TCP speed, mm/s (default 100).")
@click.option("--acc", type=within(units.TCP_ACC), help="TCP acceleration, mm/s^2 (default 2000).")
@yes_option
@motion_options
@click.pass_obj
def lines(env: Environment, poses, radius, times, first_pause, repeat_pause, calibrate, speed, acc, yes,
          wait, wait_timeout) -> None:
    """Lines through a list of poses, blended, in rounds (the SDK's move_arc_lines).

    Every pose is checked (workspace, keep-out scene) before anything is sent."""
    if len(poses) % 6:
        raise BadInput(f"poses are six numbers each (X Y Z ROLL PITCH YAW): got {len(poses)} numbers")
    typed = [poses[i:i + 6] for i in range(0, len(poses), 6)]
    for pose in typed:
        not_metres(env, yes, pose)
    plan = M.lines_move(env.units, typed, radius, speed, acc, times=times, first_pause=first_pause,
                        repeat_pause=repeat_pause, calibrate=calibrate)
    arm = env.arm()
    M.check_lines(arm, plan, env.scene())

    def wait_for(leave: int) -> None:
        wait_for_motion(env, arm, timeout=wait_timeout, leave=leave)

    rounds = M.send_lines(arm, plan, wait_for)
    finish(env, "move lines", wait, wait_timeout, target_pose=plan.poses[-1],
           extra={"poses": len(plan.poses), "rounds": rounds})
