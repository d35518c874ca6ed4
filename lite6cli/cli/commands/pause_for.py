"""`lite6 pause-for SECONDS`: the controller's queued sleep instruction."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.waiting import finish
from ..options import motion_options, number


@click.command(epilog="\b\nExample:\n  lite6 move joint 30 0 60 0 60 0 --no-wait && lite6 pause-for 2 --no-wait")
@click.argument("seconds", type=number(min=0, max=3600))
@motion_options
@click.pass_obj
def command(env: Environment, seconds: float, wait: bool, wait_timeout: float | None) -> None:
    """Queue a pause of SECONDS in the motion buffer (later moves wait for it)."""
    env.arm().move("sleep_instt", {"seconds": seconds})
    finish(env, "pause-for", wait, wait_timeout, extra={"seconds": seconds})
