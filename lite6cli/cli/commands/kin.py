"""`lite6 kin fk|ik|check-joints|check-pose|pose-offset`: kinematics answered by the controller."""

from __future__ import annotations

import click

from ...app import values as A
from ...app.env import Environment
from ...app.output import emit, format_value
from ...errors import EXIT_OTHER, ControllerError
from ..options import NUMBER, NUMBERS, json_option


@click.group(epilog="\b\nExamples:\n  lite6 kin fk 0 10 40 0 30 0\n  lite6 kin ik 250 0 200 180 0 0\n"
             "  lite6 kin check-pose 250 0 200 180 0 0   # exit 1 when not, naming the limit\n"
             "  lite6 kin pose-offset 250 0 200 180 0 0 250 0 100 180 0 90")
def command() -> None:
    """Forward and inverse kinematics and limit checks, asked of the controller."""


def _show(key: str, unit_note: str):
    return lambda e, d: e.stdout.write(f"{format_value(tuple(round(v, 4) for v in d[key]))}   ({unit_note})\n")


@command.command(context_settings=NUMBERS, epilog="\b\nExamples:\n  lite6 kin fk 0 10 40 0 30 0\n  lite6 --radians kin fk 0 0.2 0.5 0 0.3 0")
@click.argument("joints", nargs=6, type=NUMBER, metavar="J1 J2 J3 J4 J5 J6")
@json_option
@click.pass_obj
def fk(env: Environment, joints) -> None:
    """The TCP pose for a joint vector."""
    q = A.joints_to_wire(env.units, joints, relative=True)
    pose = A.pose_from_wire(env.units, env.arm().fk(q))
    emit(env, {"joints": list(joints), "pose": [round(v, 6) for v in pose]},
         _show("pose", f"mm, {A.angle_unit(env.units)}"))


@command.command(context_settings=NUMBERS, epilog="\b\nExamples:\n  lite6 kin ik 250 0 200 180 0 0\n  lite6 kin ik 250 0 200 180 0 0 --seed 0 10 40 0 30 0")
@click.argument("pose", nargs=6, type=NUMBER, metavar="X Y Z ROLL PITCH YAW")
@click.option("--seed", nargs=6, type=NUMBER, default=None, metavar="J1..J6",
              help="Reference joints: the branch nearest them is chosen (default: the current joints).")
@click.option("--no-limits", is_flag=True,
              help="Solve without the joint limits (the SDK's limited=False).")
@json_option
@click.pass_obj
def ik(env: Environment, pose, seed, no_limits) -> None:
    """Joint angles for a TCP pose (the solution nearest the current joints, within limits unless
    --no-limits)."""
    p = A.pose_to_wire(env.units, pose, absolute=False)
    ref = A.joints_to_wire(env.units, seed, relative=True) if seed else None
    q = env.arm().ik(p, ref, limited=not no_limits)
    if q is None:
        within = "" if no_limits else " within the joint limits"
        raise ControllerError(f"no IK solution{within} for that pose (warning 14)",
                              hint="choose a reachable pose; `lite6 kin check-pose` tells")
    emit(env, {"pose": list(pose), "joints": [round(v, 6) for v in A.joints_from_wire(env.units, q)]},
         _show("joints", A.angle_unit(env.units)))


@command.command("check-joints", context_settings=NUMBERS,
                 epilog="\b\nExample:\n  lite6 kin check-joints 0 10 40 0 30 0")
@click.argument("joints", nargs=6, type=NUMBER, metavar="J1 J2 J3 J4 J5 J6")
@json_option
@click.pass_obj
def check_joints(env: Environment, joints) -> int:
    """Whether a joint vector is within the joint limits (asked of the controller).

    Exits 1 when it is not (like `test`), naming each joint outside its limit.
    """
    arm = env.arm()
    q = A.joints_to_wire(env.units, joints, relative=True)
    out = arm.call("is_joint_limit", {"joints": (*q, 0.0)})["out_of_limit"]
    data: dict = {"joints": list(joints), "within_limits": not out}
    if out and not arm.dry_run:
        unit = A.angle_unit(env.units)
        shown = [(n, *(round(A.angle_from_wire(env.units, v), 4) for v in vals))
                 for n, *vals in arm.joints_outside(q)]
        data["outside"] = [{"joint": n, "value": v, "low": lo, "high": hi} for n, v, lo, hi in shown]
        data["limit"] = "; ".join(f"J{n} = {v:g} {unit} is outside {lo:g} .. {hi:g} {unit}"
                                  for n, v, lo, hi in shown) or "the controller did not say which joint"
    emit(env, data, lambda e, d: e.stdout.write(
        "within limits\n" if d["within_limits"] else f"OUTSIDE the joint limits: {d.get('limit', '?')}\n"))
    return 0 if data["within_limits"] or arm.dry_run else EXIT_OTHER


@command.command("check-pose", context_settings=NUMBERS,
                 epilog="\b\nExample:\n  lite6 kin check-pose 250 0 200 180 0 0   # exit 1 when not, naming the limit")
@click.argument("pose", nargs=6, type=NUMBER, metavar="X Y Z ROLL PITCH YAW")
@json_option
@click.pass_obj
def check_pose(env: Environment, pose) -> int:
    """Whether a TCP pose is reachable and inside the Cartesian limits.

    Exits 1 when it is not (like `test`), naming the limit.
    """
    arm = env.arm()
    p = A.pose_to_wire(env.units, pose, absolute=False)
    out = arm.call("is_tcp_limit", {"pose": tuple(p)})["out_of_limit"]
    data: dict = {"pose": list(pose), "reachable": not out}
    if out and not arm.dry_run:
        data["limit"] = arm.pose_outside(p) or "outside the controller's limits (it did not say which)"
    emit(env, data, lambda e, d: e.stdout.write(
        "reachable\n" if d["reachable"] else f"NOT reachable: {d.get('limit', '?')}\n"))
    return 0 if data["reachable"] or arm.dry_run else EXIT_OTHER


@command.command("pose-offset", context_settings=NUMBERS,
                 epilog="\b\nExamples:\n  lite6 kin pose-offset 250 0 200 180 0 0 250 0 100 180 0 90\n"
                        "  lite6 kin pose-offset 0 0 0 0 0 0 10 20 30 0 0 45 --axis-angle-out")
@click.argument("pose1", nargs=6, type=NUMBER, metavar="X1 Y1 Z1 ROLL1 PITCH1 YAW1")
@click.argument("pose2", nargs=6, type=NUMBER, metavar="X2 Y2 Z2 ROLL2 PITCH2 YAW2")
@click.option("--axis-angle-in", is_flag=True, help="The poses' orientations are axis-angle (rx ry rz), not roll pitch yaw.")
@click.option("--axis-angle-out", is_flag=True, help="Give the offset's orientation as axis-angle.")
@json_option
@click.pass_obj
def pose_offset(env: Environment, pose1, pose2, axis_angle_in: bool, axis_angle_out: bool) -> None:
    """The offset of POSE2 from POSE1, computed by the controller (CAL_POSE_OFFSET, 76, as the
    SDK's get_pose_offset): the position difference and POSE1's orientation turned into POSE2's."""
    p1, p2 = (A.pose_to_wire(env.units, p, absolute=False) for p in (pose1, pose2))
    params = {"pose1": tuple(p1), "pose2": tuple(p2), "orient_type_in": int(axis_angle_in),
              "orient_type_out": int(axis_angle_out)}
    offset = A.pose_from_wire(env.units, env.arm().call("cal_pose_offset", params)["offset"])
    emit(env, {"pose1": list(pose1), "pose2": list(pose2), "offset": [round(v, 6) for v in offset],
               "orientation": "axis-angle" if axis_angle_out else "rpy"},
         _show("offset", f"mm, {A.angle_unit(env.units)}"))
