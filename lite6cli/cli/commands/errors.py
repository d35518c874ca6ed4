"""`lite6 errors [clear]`, `lite6 warnings clear`: codes with meanings and recovery hints."""

from __future__ import annotations

from typing import Any

import click

from ...app import values as A
from ...app.env import Environment
from ...app.output import emit, print_table
from ...protocol import codes
from ..options import check_option, json_option


def _errors_data(env: Environment) -> dict[str, Any]:
    arm = env.arm()
    err, warn = arm.codes()
    servo = arm.call("servo_dbmsg")["status_code_pairs"]
    joints = []
    for j in range(7):
        status, code = servo[2 * j], servo[2 * j + 1]
        if code or status not in (0, 1):
            c = codes.describe(codes.SERVO_ERRORS, code, "servo code")
            joints.append({"joint": j + 1, "status": status, "code": code, "meaning": c.meaning, "hint": c.hint})
    e, w = codes.error(err), codes.warning(warn)
    return {"error_code": err, "error": e.meaning, "error_hint": e.hint,
            "error_details": _details(env, arm.error_details(err)) if err else None,
            "warn_code": warn, "warning": w.meaning, "warning_hint": w.hint, "servo": joints}


def _details(env: Environment, d: dict[str, Any] | None) -> dict[str, Any] | None:
    """The controller's details of the error in user units, with a line saying them."""
    if d is None:
        return None
    unit, out = A.angle_unit(env.units), dict(d)
    out["unit"] = unit  # the unit of the values shown, set below where they are not angles

    def angle(v: float) -> float:
        return round(A.angle_from_wire(env.units, v), 3)

    if "joints" in d:  # 23, 38: every joint past its limit
        out["joints"] = [{"joint": j["joint"], "angle": angle(j["angle"])} for j in d["joints"]]
        said = ", ".join(f"J{j['joint']} at {j['angle']:g} {unit}" for j in out["joints"])
        text = f"{said} (past its {'hard ' if d['kind'] == 'joint-hard-limit' else ''}limit)"
    elif d["kind"] == "collision":
        text = (f"J{d['joint']}: torque {d['actual_torque']:.2f} N*m where {d['expected_torque']:.2f} "
                "N*m was expected")
        out["unit"] = "N*m"
    elif d["kind"] == "payload":
        out["angle"] = angle(d["angle"])
        text = f"J{d['joint']} at {out['angle']:g} {unit}"
    elif d["kind"] == "joint-speed":
        out["speed"] = angle(d["speed"])
        text = f"J{d['joint']} at {out['speed']:g} {unit}/s"
        out["unit"] = f"{unit}/s"
    elif d["kind"] == "tcp-speed":
        text = f"TCP at {d['speed']:.1f} mm/s, the limit {d['max_speed']:.1f} mm/s"
        out["unit"] = "mm/s"
    else:  # force-torque collision
        text = f"direction {d['direction']}: {d['actual']:.2f} beyond the threshold {d['threshold']:.2f}"
        out["unit"] = None  # N or N*m by direction; the controller does not say which
    out["text"] = text
    return out


def _render(env: Environment, d: dict[str, Any]) -> None:
    rows = [("error", d["error_code"], d["error"], d["error_hint"])]
    if d["error_details"]:
        rows.append(("error details", d["error_details"]["info_type"], d["error_details"]["text"], ""))
    rows.append(("warning", d["warn_code"], d["warning"], d["warning_hint"]))
    rows += [(f"joint {s['joint']} servo", s["code"], s["meaning"], s["hint"]) for s in d["servo"]]
    print_table(env, ("what", "code", "meaning", "what to do"), rows)


@click.group(invoke_without_command=True, epilog="\b\nExamples:\n  lite6 errors\n  lite6 --json errors\n"
             "  lite6 errors clear\n"
             "  lite6 errors list        # every code the controller can report")
@json_option
@click.pass_context
def command(ctx: click.Context) -> None:
    """The controller's current error and warning (and joint servo codes), with meaning and hint.

    For errors 23, 24, 31, 37, 38, 54 and 60 the controller's details follow: which joint or limit
    caused it (angles and speeds in degrees unless --radians)."""
    if ctx.invoked_subcommand is None:
        env: Environment = ctx.obj
        emit(env, _errors_data(env), _render)


def _cleared(env: Environment, register: str):
    """Send clean_err or clean_war, unchecked (the arm is in error or warning), and read the codes after."""
    arm = env.arm()
    arm.request(register)
    return (arm, *arm.codes())


def _check(env: Environment, what: str, index: int) -> None:
    """--check: the code now (error: index 0, warning: 1) against none; nothing is cleared."""
    from ...app.converge import emit_check

    emit_check(env, what, None if env.dry_run else env.arm().codes()[index], 0)


@command.command("clear", epilog="\b\nExample:\n  lite6 errors clear && lite6 enable")
@check_option
@json_option
@click.pass_obj
def clear(env: Environment, check: bool) -> None:
    """Clear the error (the arm then needs `lite6 enable`; `lite6 recover` does both)."""
    if check:
        return _check(env, "error code", 0)
    arm, err, _ = _cleared(env, "clean_err")
    emit(env, {"error_code": err, "state": arm.state()},
         lambda e, d: e.stdout.write(f"error cleared (now {d['error_code']}); state {d['state']}: "
                                     "run `lite6 enable` to move again\n"))


@command.command("list", epilog="\b\nExample:\n  lite6 errors list --kind warning")
@click.option("--kind", type=click.Choice(["error", "warning", "servo", "state", "mode"]), default=None)
@json_option
@click.pass_obj
def list_codes(env: Environment, kind: str | None) -> None:
    """Every code this tool knows, with meaning and hint (offline)."""
    tables = {"error": codes.ERRORS, "warning": codes.WARNINGS, "servo": codes.SERVO_ERRORS,
              "state": codes.STATES, "mode": codes.MODES}
    chosen = {kind: tables[kind]} if kind else tables
    data = [{"kind": k, "code": c.value, "name": c.name, "meaning": c.meaning, "hint": c.hint}
            for k, t in chosen.items() for c in t.values()]
    emit(env, data, lambda e, d: print_table(e, ("kind", "code", "name", "meaning", "hint"),
                                             [(x["kind"], x["code"], x["name"], x["meaning"], x["hint"]) for x in d]))


@click.group(epilog="\b\nExample:\n  lite6 warnings clear")
def warnings() -> None:
    """The controller's warning (warnings do not stop the arm)."""


@warnings.command("clear", epilog="\b\nExample:\n  lite6 warnings clear")
@check_option
@json_option
@click.pass_obj
def clear_warnings(env: Environment, check: bool) -> None:
    """Clear the warning."""
    if check:
        return _check(env, "warning code", 1)
    _, _, warn = _cleared(env, "clean_war")
    emit(env, {"warn_code": warn}, lambda e, d: e.stdout.write(f"warning cleared (now {d['warn_code']})\n"))
