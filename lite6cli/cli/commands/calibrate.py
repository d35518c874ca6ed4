"""`lite6 calibrate tcp|user-frame capture|show|clear|compute` and `calibrate tcp orientation`:
teach poses one by one, let the controller compute (docs/PROTOCOL.md §6.16), apply the result."""

from __future__ import annotations

import sys

import click

from ...app import calibration as cal
from ...app import values as A
from ...app.env import Environment
from ...app.output import emit, format_value, print_table
from ...protocol import units as arm_units
from ..options import NUMBER, NUMBERS, json_option

# four poses with the tip of a 60 mm tool on (250, 0, 100), and a frame at (300, -100, 50)
TCP_POSES = ("--pose 250,0,160,180,0,0 --pose 250,20.52,156.38,160,0,0 --pose 270.52,0,156.38,180,20,0 "
             "--pose 231.55,1.38,157.08,170,-15,30")
FRAME_POSES = "--pose 300,-100,50,180,0,0 --pose 400,-100,50,180,0,0 --pose 300,50,50,180,0,0"
STEPS = {
    "tcp": ("\b\nSteps: with no TCP offset set, put the tool tip on a fixed point four times,\n"
            "the tool tilted differently each time (10 deg or more), running `capture` at each;\n"
            "then `compute --apply`. `orientation` then sets how the tool frame is turned."),
    "user-frame": ("\b\nSteps: with no world offset set, touch the new frame's origin, a point along its\n"
                   "+x axis and a point on its +y side, running `capture` at each; then `compute --apply`."),
}


@click.group(epilog="\b\nExamples:\n  lite6 calibrate tcp show\n  lite6 calibrate user-frame show\n"
             f"  lite6 calibrate tcp compute {TCP_POSES}")
def command() -> None:
    """TCP and user-frame calibration: capture poses, compute on the controller, apply.

    Teach with no TCP offset and no world offset set: the poses are then the flange's, in
    the base frame, as the controller's calibration expects. The result is shown, and set
    with --apply (or after a yes at the prompt on a terminal).
    """


def _rows(env: Environment, kind: str, poses) -> list[list]:
    return [[role, *[round(v, 3) for v in A.pose_from_wire(env.units, pose)]]
            for role, pose in zip(cal.ROLES[kind], poses)]


def _columns(env: Environment) -> list[str]:
    unit = A.angle_unit(env.units)
    return ["pose", "x mm", "y mm", "z mm", f"roll {unit}", f"pitch {unit}", f"yaw {unit}"]


def _isatty(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def _decide(env: Environment, apply: bool, question: str) -> bool:
    """--apply (or --yes) applies; otherwise ask, but only a person at a terminal."""
    if apply:
        return True
    if env.json or not env.stdout_isatty or not _isatty(sys.stdin):
        return False
    return click.confirm(question, default=False, err=True)


def _apply_options(fn):
    fn = click.option("--yes", "-y", "yes", is_flag=True, help="Apply without asking (same as --apply).")(fn)
    return click.option("--apply", "apply_", is_flag=True,
                        help="Set the result on the controller (asked on a terminal otherwise).")(fn)


def _group(kind: str, doc: str) -> click.Group:
    @command.group(kind, help=doc, epilog=STEPS[kind] + f"\n\n\b\nExamples:\n  lite6 calibrate {kind} clear && "
                   f"lite6 calibrate {kind} capture && lite6 calibrate {kind} show")
    def group() -> None:
        pass

    @group.command("capture", epilog=f"\b\nExample:\n  lite6 calibrate {kind} capture")
    @json_option
    @click.pass_obj
    def capture(env: Environment) -> None:
        """Add the arm's current pose to the capture file."""
        arm = env.arm()
        pose = arm.pose()
        if arm.dry_run:  # the pose read is a placeholder: keep it out of the capture file
            emit(env, {"kind": kind, "captured": None, "dry_run": True}, lambda e, d: e.stdout.write(
                "dry run: the frames above would read the pose; nothing was captured\n"))
            return
        warnings = cal.frame_warnings(arm)
        for w in warnings:
            env.warn(w)
        poses = cal.capture(env.environ, kind, pose)
        role = cal.ROLES[kind][len(poses) - 1]
        shown = [round(v, 3) for v in A.pose_from_wire(env.units, pose)]
        emit(env, {"kind": kind, "captured": len(poses), "of": cal.POINTS[kind], "role": role, "pose": shown,
                   "warnings": warnings},
             lambda e, d: e.stdout.write(f"captured {role} ({d['captured']} of {d['of']}): {format_value(shown)}\n"))

    @group.command("show", epilog=f"\b\nExample:\n  lite6 calibrate {kind} show")
    @json_option
    @click.pass_obj
    def show(env: Environment) -> None:
        """The poses captured so far."""
        poses = cal.captured(env.environ, kind)
        data = {"kind": kind, "need": cal.POINTS[kind], "path": cal.capture_path(env.environ, kind),
                "poses": [{"role": r[0], "pose": r[1:]} for r in _rows(env, kind, poses)]}

        def human(e: Environment, d) -> None:
            if poses:
                print_table(e, _columns(e), _rows(e, kind, poses))
            e.stdout.write(f"{len(poses)} of {d['need']} poses captured ({d['path']})\n")

        emit(env, data, human)

    @group.command("clear", epilog=f"\b\nExample:\n  lite6 calibrate {kind} clear")
    @json_option
    @click.pass_obj
    def clear(env: Environment) -> None:
        """Forget the captured poses."""
        count = cal.clear(env.environ, kind)
        emit(env, {"kind": kind, "cleared": count},
             lambda e, d: e.stdout.write(f"cleared {count} captured pose{'s' if count != 1 else ''}\n"))

    return group


tcp = _group("tcp", "The tool centre point: four poses with the tool tip on one fixed point.")
user_frame = _group("user-frame", "A user (world) frame: its origin, a point along +x, a point towards +y.")


def _pose_options(kind: str):
    def wrap(fn):
        fn = click.option("--from", "from_file", metavar="FILE", type=click.Path(dir_okay=False),
                          help="Read the poses from FILE (one X Y Z ROLL PITCH YAW per line).")(fn)
        return click.option("--pose", "poses", multiple=True, metavar="X,Y,Z,ROLL,PITCH,YAW",
                            help=f"A pose to use instead of the captured ones ({cal.POINTS[kind]} in all).")(fn)
    return wrap


def _not_applied(env: Environment, setting: str, values) -> str:
    return (f"not applied: `--apply`, or `lite6 {'--radians ' if env.radians else ''}set {setting} "
            + " ".join(format_value(round(v, 3) + 0.0) for v in values) + "`")


@tcp.command("compute", epilog=f"\b\nExamples:\n  lite6 calibrate tcp compute {TCP_POSES}\n"
             f"  lite6 calibrate tcp compute {TCP_POSES} --json")
@_pose_options("tcp")
@_apply_options
@json_option
@click.pass_obj
def tcp_compute(env: Environment, poses: tuple[str, ...], from_file: str | None, apply_: bool, yes: bool) -> None:
    """The TCP position offset from four poses (the controller's four-point method)."""
    chosen = cal.choose_poses("tcp", env.environ, env.units, poses, from_file)
    arm = env.arm()
    result = cal.tcp_offset(arm, chosen)
    xyz = [round(v, 3) for v in result["offset"]]
    tcp_now, _ = cal.current_offsets(arm)
    full = xyz + list(tcp_now[3:])  # the orientation offset stays as it is
    shown = [round(v, 4) for v in A.pose_from_wire(env.units, full)]
    applied = None
    if _decide(env, apply_ or yes, f"set the TCP offset to {format_value(shown)}?"):
        applied = [round(v, 4) for v in A.pose_from_wire(env.units, cal.apply(arm, "tcp", full))]
    data = {"offset": xyz, "point": [round(v, 3) for v in result["point"]], "spread": round(result["spread"], 4),
            "tcp_offset": shown, "applied": applied}

    def human(e: Environment, d) -> None:
        e.stdout.write(f"TCP offset: {format_value(d['offset'])} mm (x, y, z in the flange frame)\n"
                       f"tool tip at {format_value(d['point'])} mm; the four poses agree within "
                       f"{d['spread']:.3f} mm\n")
        e.stdout.write(f"applied: TCP offset {format_value(applied)}\n" if applied is not None
                       else _not_applied(e, "tcp-offset", shown) + "\n")

    emit(env, data, human)


def _rpy(env: Environment, values, name: str) -> list[float]:
    """Three angles as typed -> radians, each within the orientation range."""
    rng = arm_units.ORIENTATION_DEG if not env.radians else arm_units.ORIENTATION_DEG.scaled(arm_units.DEG, "rad")
    return [A.angle_to_wire(env.units, A.check(rng, f"{name} {axis}", v))
            for axis, v in zip(("ROLL", "PITCH", "YAW"), values)]


@tcp.command("orientation", context_settings=NUMBERS,
             epilog="\b\nExamples:\n  lite6 calibrate tcp orientation 180 0 0\n"
                    "  lite6 calibrate tcp orientation 180 0 90 --flange 180,0,45 --apply")
@click.argument("roll", type=NUMBER)
@click.argument("pitch", type=NUMBER)
@click.argument("yaw", type=NUMBER)
@click.option("--flange", metavar="ROLL,PITCH,YAW",
              help="The flange's orientation at the taught pose (default: the arm's now).")
@_apply_options
@json_option
@click.pass_obj
def tcp_orientation(env: Environment, roll: float, pitch: float, yaw: float, flange: str | None,
                    apply_: bool, yes: bool) -> None:
    """The TCP orientation offset: the tool is now at ROLL PITCH YAW in the base frame
    (e.g. 180 0 0: its z down, its x along the base's x)."""
    tool = _rpy(env, (roll, pitch, yaw), "tool")
    given = None
    if flange is not None:
        given = _rpy(env, cal.parse_numbers(flange, ("ROLL", "PITCH", "YAW"), "--flange"), "--flange")
    arm = env.arm()
    if given is None:
        given = arm.pose()[3:6]
        for w in cal.frame_warnings(arm):
            env.warn(w)
    rpy = cal.tcp_orientation(arm, given, tool)
    tcp_now, _ = cal.current_offsets(arm)
    full = list(tcp_now[:3]) + rpy  # the position offset stays as it is
    shown = [round(v, 4) for v in A.pose_from_wire(env.units, full)]
    applied = None
    if _decide(env, apply_ or yes, f"set the TCP offset to {format_value(shown)}?"):
        applied = [round(v, 4) for v in A.pose_from_wire(env.units, cal.apply(arm, "tcp", full))]
    unit = A.angle_unit(env.units)
    data = {"rpy": shown[3:], "unit": unit, "flange": [round(A.angle_from_wire(env.units, v), 4) for v in given],
            "tcp_offset": shown, "applied": applied}

    def human(e: Environment, d) -> None:
        e.stdout.write(f"TCP orientation offset: {format_value(d['rpy'])} {unit} (roll, pitch, yaw)\n")
        e.stdout.write(f"applied: TCP offset {format_value(applied)}\n" if applied is not None
                       else _not_applied(e, "tcp-offset", shown) + "\n")

    emit(env, data, human)


@user_frame.command("compute", epilog=f"\b\nExamples:\n  lite6 calibrate user-frame compute {FRAME_POSES}\n"
                    f"  lite6 calibrate user-frame compute {FRAME_POSES} --trust y --json")
@_pose_options("user-frame")
@click.option("--origin", metavar="X,Y,Z",
              help="The frame's origin in the base frame, mm, if not the first pose (one the arm cannot reach).")
@click.option("--trust", type=click.Choice(["x", "y"]), default="x", show_default=True,
              help="The taught axis kept exact; the other is made perpendicular to it.")
@_apply_options
@json_option
@click.pass_obj
def user_frame_compute(env: Environment, poses: tuple[str, ...], from_file: str | None, origin: str | None,
                       trust: str, apply_: bool, yes: bool) -> None:
    """The world offset from three poses: the origin, a point along +x, a point towards +y."""
    at = None
    if origin is not None:
        at = cal.parse_numbers(origin, "XYZ", "--origin")
        for n, v in zip("XYZ", at):
            A.check(arm_units.Range(-2000, 2000, "mm"), f"--origin {n}", v)
    chosen = cal.choose_poses("user-frame", env.environ, env.units, poses, from_file)
    arm = env.arm()
    offset = cal.user_frame(arm, chosen, trust_y=trust == "y", origin=at)
    shown = [round(v, 4) for v in A.pose_from_wire(env.units, offset)]
    applied = None
    if _decide(env, apply_ or yes, f"set the world offset to {format_value(shown)}?"):
        applied = [round(v, 4) for v in A.pose_from_wire(env.units, cal.apply(arm, "user-frame", offset))]
    data = {"world_offset": shown, "units": ["mm", A.angle_unit(env.units)], "trust": trust, "applied": applied}

    def human(e: Environment, d) -> None:
        e.stdout.write(f"world offset: {format_value(shown)} (x, y, z mm; roll, pitch, yaw "
                       f"{A.angle_unit(e.units)}: the base in the new frame)\n")
        e.stdout.write(f"applied: world offset {format_value(applied)}\n" if applied is not None
                       else _not_applied(e, "world-offset", shown) + "\n")

    emit(env, data, human)
