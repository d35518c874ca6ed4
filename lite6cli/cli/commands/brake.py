"""`lite6 brake release|engage JOINT|all`: SET_BRAKE (18), as the SDK's set_servo_detach sends it."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
from ..options import check_option, confirm, json_option

ALL = 8  # SET_BRAKE's servo id for every joint (docs/PROTOCOL.md §6.2)


class JointOrAll(click.ParamType):
    name = "JOINT|all"

    def convert(self, value, param, ctx):
        text = str(value).strip().lower()
        if text == "all":
            return ALL
        if text.upper().startswith("J"):
            text = text[1:]
        if text.isdigit() and 1 <= int(text) <= 6:
            return int(text)
        self.fail(f"{value!r} is not a joint: 1-6 (or J1-J6), or 'all'", param, ctx)


JOINT = JointOrAll()


def _named(servo: int) -> str:
    return "all joints" if servo == ALL else f"J{servo}"


def _confirm(env: Environment, servo: int, yes: bool) -> None:
    """Releasing a brake lets the joint fall: ask on a terminal, refuse without one unless --yes."""
    confirm(env, yes, f"releasing the brake of {_named(servo)} lets it fall under gravity",
            "support the arm. Release?")


def _check(env: Environment, servo: int, released: bool) -> None:
    """--check: each joint's brake bit now (the normal report, docs/PROTOCOL.md §7.3) against what
    this would make it; nothing written, nothing asked."""
    from ...app.converge import emit_check

    joints = range(1, 7) if servo == ALL else (servo,)
    word = "released" if released else "engaged"

    def read() -> dict:
        bits = env.arm().status()["brake_bits"] or 0
        return {f"J{j}": "released" if bits >> (j - 1) & 1 else "engaged" for j in joints}

    emit_check(env, f"brake of {_named(servo)}", None if env.dry_run else read(), {f"J{j}": word for j in joints})


def _set(env: Environment, servo: int, released: bool) -> None:
    """SET_BRAKE: 1 releases, 0 engages (docs/PROTOCOL.md §6.2)."""
    arm = env.arm()
    arm.call("set_brake", {"servo_id": servo, "value": 1 if released else 0})
    joint = "all" if servo == ALL else servo
    if arm.dry_run:
        verb = "release" if released else "engage"
        emit(env, {"brake": verb, "joint": joint, "dry_run": True}, lambda e, d: e.stdout.write(
            f"dry run: the frame above would {verb} the brake of {_named(servo)}; nothing was sent\n"))
        return
    after = "free; `lite6 enable` holds it again" if released else "held; `lite6 enable` to move again"
    emit(env, {"brake": "released" if released else "engaged", "joint": joint},
         lambda e, d: e.stdout.write(f"brake {d['brake']}: {_named(servo)} {after}\n"))


@click.group(epilog="\b\nExamples:\n  lite6 brake release 6 --yes   # J6 turns freely by hand\n"
             "  lite6 brake engage 6          # held by its brake again\n"
             "  lite6 brake release all --yes # every joint falls: support the arm")
def command() -> None:
    """Release or engage the joints' brakes (per-joint state: `lite6 status`)."""


@command.command("release", epilog="\b\nExamples:\n  lite6 brake release 6 --yes\n"
                 "  lite6 brake release 6 --check   # would it change? nothing sent, nothing asked")
@click.argument("joint", type=JOINT)
@click.option("--yes", "-y", is_flag=True, help="Do not ask (required without a terminal).")
@check_option
@json_option
@click.pass_obj
def release(env: Environment, joint: int, yes: bool, check: bool) -> None:
    """Release the brake of JOINT (1-6) or all: the motor lets go and the joint moves freely.

    As the SDK's set_servo_detach: SET_BRAKE with value 1. The arm stops first, as on any
    brake change; `lite6 enable` (or `brake engage`) holds the joint again.
    """
    if check:
        return _check(env, joint, released=True)
    _confirm(env, joint, yes)
    _set(env, joint, released=True)


@command.command("engage", epilog="\b\nExamples:\n  lite6 brake engage all\n  lite6 brake engage all --check")
@click.argument("joint", type=JOINT)
@check_option
@json_option
@click.pass_obj
def engage(env: Environment, joint: int, check: bool) -> None:
    """Engage the brake of JOINT (1-6) or all: SET_BRAKE with value 0 (the motor is off meanwhile).

    The SDK's set_servo_attach re-enables the motor instead (MOTION_EN, then state 0): that is
    `lite6 enable --joint N`.
    """
    if check:
        return _check(env, joint, released=False)
    _set(env, joint, released=False)
