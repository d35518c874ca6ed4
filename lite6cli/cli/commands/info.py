"""`lite6 info`: what the controller says it is (and, with --versions, its boards' firmware)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit, print_table
from ..options import json_option


@click.command(epilog="\b\nExamples:\n  lite6 info\n  lite6 info --versions\n"
               "  lite6 -r tcp://192.168.1.50 --json info")
@click.option("--versions", is_flag=True,
              help="Also the firmware versions of each joint's servo, the tool board and the base board.")
@json_option
@click.pass_obj
def command(env: Environment, versions: bool) -> None:
    """Controller version, serial numbers and arm type."""
    arm = env.arm()
    info = arm.info()
    data = {
        "target": str(arm.target) if arm.target else None,
        "model": info["model"], "axis": info.get("axis"), "device_type": info.get("device_type"),
        "firmware": ".".join(map(str, info["firmware"])) if info.get("firmware") else None,
        "arm_sn": info["arm_sn"], "box_sn": info["box_sn"], "version": info["text"],
    }
    if versions:
        data["versions"] = arm.versions()

    def human(e: Environment, d: dict) -> None:
        rows = [(k, v) for k, v in d.items() if k != "versions"]
        rows += [(f"{part.replace('_', ' ')} firmware" if "board" in part else f"{part} servo firmware", v)
                 for part, v in d.get("versions", {}).items()]
        print_table(e, ("field", "value"), rows)

    emit(env, data, human)
