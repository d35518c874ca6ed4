"""`lite6 status`: everything a user checks first."""

from __future__ import annotations

from typing import Any

import click

from ...protocol import codes
from ..args import angle_unit, joints_from_wire, pose_from_wire
from ..env import Environment
from ..options import json_option
from ..output import emit, format_value, print_table


def status_data(env: Environment) -> dict[str, Any]:
    arm = env.arm()
    st = arm.status()
    return {
        "target": str(arm.target) if arm.target else None,
        "state": st["state"], "state_name": codes.STATES.get(st["state"], codes.STATES[4]).name,
        "mode": st["mode"], "mode_name": codes.MODES[st["mode"]].name if st["mode"] in codes.MODES else "?",
        "error_code": st["error_code"], "error": codes.error(st["error_code"]).meaning,
        "warn_code": st["warn_code"], "warning": codes.warning(st["warn_code"]).meaning,
        "joints": [round(v, 6) for v in joints_from_wire(env, st["joints"])],
        "pose": [round(v, 6) for v in pose_from_wire(env, st["pose"])],
        "cmdnum": st["cmdnum"], "units": {"angles": angle_unit(env), "lengths": "mm"},
    }


def render(env: Environment, d: dict[str, Any]) -> None:
    unit = d["units"]["angles"]
    err = f"{d['error_code']} ({d['error']})" if d["error_code"] else "none"
    warn = f"{d['warn_code']} ({d['warning']})" if d["warn_code"] else "none"
    rows = [
        ("target", d["target"]),
        ("state", f"{d['state']} {d['state_name']}"),
        ("mode", f"{d['mode']} {d['mode_name']}"),
        ("error", err), ("warning", warn),
        (f"joints ({unit})", format_value(tuple(round(v, 3) for v in d["joints"]))),
        (f"pose (mm, {unit})", format_value(tuple(round(v, 3) for v in d["pose"]))),
        ("commands queued", d["cmdnum"]),
    ]
    print_table(env, ("field", "value"), rows)
    if d["error_code"]:
        env.stderr.write(f"hint: {codes.error(d['error_code']).hint}; then `lite6 recover`\n")


@click.command(epilog="\b\nExamples:\n  lite6 status\n  lite6 --json status | jq .joints")
@json_option
@click.pass_obj
def command(env: Environment) -> None:
    """State, mode, error and warning codes with their meaning, joints, pose, command count."""
    emit(env, status_data(env), render)
