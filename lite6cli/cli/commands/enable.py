"""`lite6 enable` / `lite6 disable`: motors on (and ready) or off."""

from __future__ import annotations

from collections.abc import Callable

import click

from ...app.env import Environment
from ...app.output import emit
from ..options import check_option, json_option


def _one_joint_or_all(epilog: str) -> Callable[[Callable[..., None]], click.Command]:
    def make(fn: Callable[..., None]) -> click.Command:
        option = click.option("--joint", type=click.IntRange(1, 6), help="Only this joint (1-6); default all.")
        return click.command(name=fn.__name__, epilog=epilog)(option(check_option(json_option(click.pass_obj(fn)))))
    return make


@_one_joint_or_all("\b\nExamples:\n  lite6 enable          # all joints, then state ready\n"
                   "  lite6 enable --joint 3")
def command(env: Environment, joint: int | None, check: bool) -> None:
    """Enable the motors and set state ready (0), so the arm accepts motion."""
    if check:
        return _check(env, joint, True)
    arm = env.arm()
    arm.enable(True, servo=joint or 8)
    if arm.dry_run:
        emit(env, {"enabled": joint or "all", "dry_run": True},
             lambda e, d: e.stdout.write(f"dry run: the frames above would enable the motors ({d['enabled']}) "
                                         "and set state ready; nothing was sent\n"))
        return
    emit(env, {"enabled": joint or "all", "state": arm.state()},
         lambda e, d: e.stdout.write(f"motors enabled ({d['enabled']}); state {d['state']}\n"))


@_one_joint_or_all("\b\nExample:\n  lite6 disable   # all joints: the arm is held by its brakes")
def disable(env: Environment, joint: int | None, check: bool) -> None:
    """Disable the motors (all joints, or one)."""
    if check:
        return _check(env, joint, False)
    arm = env.arm()
    arm.enable(False, servo=joint or 8)
    emit(env, {"disabled": joint or "all"},
         lambda e, d: e.stdout.write(f"motors disabled ({d['disabled']})\n"))


def _check(env: Environment, joint: int | None, on: bool) -> None:
    """--check: the motors' enable bits from the report (and, enabling, the state: ready)."""
    from ...app.converge import emit_check

    if env.dry_run:
        return emit_check(env, "motors", None, None)
    st = env.arm().status()
    bits = st.get("enable_bits")
    joints = [joint] if joint else list(range(1, 7))
    enabled = [bool(bits >> (j - 1) & 1) for j in joints] if bits is not None else None
    motors = "unknown" if enabled is None else "enabled" if all(enabled) else "disabled" if not any(enabled) \
        else "partly enabled"
    before = {"motors": motors, **({"ready": st["state"] in (0, 1, 2)} if on else {})}
    after = {"motors": "enabled" if on else "disabled", **({"ready": True} if on else {})}
    emit_check(env, f"motors ({joint or 'all'})", before, after)
