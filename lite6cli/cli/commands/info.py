"""`lite6 info`: what the controller says it is."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit, print_table
from ..options import json_option


@click.command(epilog="\b\nExample:\n  lite6 info\n  lite6 -r tcp://192.168.1.50 --json info")
@json_option
@click.pass_obj
def command(env: Environment) -> None:
    """Controller version, serial numbers and arm type."""
    arm = env.arm()
    info = arm.info()
    data = {
        "target": str(arm.target) if arm.target else None,
        "model": info["model"], "axis": info.get("axis"), "device_type": info.get("device_type"),
        "firmware": ".".join(map(str, info["firmware"])) if info.get("firmware") else None,
        "arm_sn": info["arm_sn"], "box_sn": info["box_sn"], "version": info["text"],
    }
    emit(env, data, lambda e, d: print_table(e, ("field", "value"), [(k, v) for k, v in d.items()]))
