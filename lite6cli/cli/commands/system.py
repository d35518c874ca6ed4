"""`lite6 system ...`: reboot, shutdown, configuration and other system registers."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
from ...errors import BadInput
from ..options import json_option, number


@click.group(epilog="\b\nExamples:\n  lite6 system save-config\n  lite6 system reboot --yes")
def command() -> None:
    """Controller system functions."""


def _confirm(yes: bool, what: str) -> None:
    if not yes:
        raise BadInput(f"{what} needs --yes (nothing was sent)")


def _simple(name: str, register: str, doc: str, dangerous: bool = False, params=None, example: str = ""):
    typed = example or f"lite6 system {name}" + (" --yes" if dangerous else "")
    @command.command(name, help=doc, epilog=f"\b\nExample:\n  {typed}")
    @click.option("--yes", is_flag=True, help="Confirm (required for this command)." if dangerous else "Unused.")
    @json_option
    @click.pass_obj
    def run(env: Environment, yes: bool) -> None:
        if dangerous:
            _confirm(yes, name)
        env.arm().call(register, params)
        emit(env, {"done": name}, lambda e, d: e.stdout.write(f"{name}: done\n"))

    return run


_simple("reboot", "system_control", "Reboot the controller system.", True, {"value": 2})
_simple("shutdown", "system_control", "Shut the controller system down.", True, {"value": 1},
        example="lite6 system shutdown --yes --dry-run   # shows the frame, sends nothing")
_simple("save-config", "save_conf", "Save the current configuration persistently.")
_simple("clear-config", "clean_conf", "Restore the default configuration.", True)
_simple("reload-dynamics", "reload_dynamics", "Reload the dynamics (friction) parameters.")
_simple("counter-reset", "cnter_reset", "Reset the counter shown in the rich report.")
_simple("counter-plus", "cnter_plus", "Increment the counter shown in the rich report.")


IDEN_DEFAULT_MASS = 0.5  # kg: what the SDK's iden_tcp_load sends for an estimate of 0 (fw >= 1.9.100)


@command.command("identify-load", epilog="\b\nExample:\n  lite6 system identify-load --mass 0.3 --yes")
@click.option("--mass", type=number(0, 1.0), default=0.5, show_default=True,
              help="Estimated payload mass, kg (0: 0.5, as the SDK sends it).")
@click.option("--yes", is_flag=True, help="Confirm: the arm moves by itself for minutes.")
@json_option
@click.pass_obj
def identify_load(env: Environment, mass: float, yes: bool) -> None:
    """Payload identification (the arm moves; takes minutes on a real controller)."""
    _confirm(yes, "identify-load")
    mass = mass if mass > 0 else IDEN_DEFAULT_MASS
    r = env.arm().call("iden_load", {"type": 1, "estimated_mass": mass}, timeout=500)["result"]
    emit(env, {"mass": r[0], "center": list(r[1:4])},
         lambda e, d: e.stdout.write(f"mass {d['mass']:.3f} kg, centre {d['center']}\n"))


@command.command("identify-friction", epilog="\b\nExample:\n  lite6 system identify-friction --yes")
@click.option("--yes", is_flag=True, help="Confirm: the arm moves by itself.")
@json_option
@click.pass_obj
def identify_friction(env: Environment, yes: bool) -> None:
    """Joint friction identification (needs the arm's serial number; the arm moves)."""
    _confirm(yes, "identify-friction")
    arm = env.arm()
    sn = arm.info()["arm_sn"][:14].ljust(14, "0")
    result = arm.call("iden_fric", {"robot_sn": sn}, timeout=500)["result"]
    emit(env, {"result": result}, lambda e, d: e.stdout.write("friction identified\n" if result == 0
                                                              else f"failed ({result})\n"))


@command.command("feedback-check", epilog="\b\nExample:\n  lite6 system feedback-check")
@json_option
@click.pass_obj
def feedback_check(env: Environment) -> None:
    """Ask the controller to report once every queued task is done (FEEDBACK_CHECK)."""
    arm = env.arm()
    arm.call("set_feedback_type", {"mask": 2})
    arm.call("feedback_check")
    arm.call("set_feedback_type", {"mask": 0})
    emit(env, {"done": True}, lambda e, d: e.stdout.write("feedback check queued\n"))
