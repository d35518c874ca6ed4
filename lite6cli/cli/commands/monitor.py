"""`lite6 monitor`: a live rich dashboard of state, joints, pose and IO (Ctrl-C to leave)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.pins import pin_bits
from ...app.values import angle_unit, joints_from_wire, pose_from_wire
from ...errors import Lite6Error
from ...protocol import codes
from ...protocol.reports import decode_report
from ..options import number


def _tool(env: Environment) -> dict | None:
    try:
        return env.arm().tool_io()
    except Lite6Error:  # a controller without an end board: the rest of the dashboard still shows
        return None


def _six(values) -> str:
    """Six numbers in 47 characters: with the field names the table fits 80 columns."""
    return " ".join(f"{v:7.2f}" for v in values)


def _table(env: Environment, rep, tool: dict | None = None):
    from rich.table import Table

    unit = angle_unit(env.units)
    t = Table(title=f"lite6 monitor  {env.arm().target}", title_justify="left")
    t.add_column("field")
    t.add_column("value")
    state = codes.STATES.get(rep.state, codes.STATES[4])
    mode = codes.MODES.get(rep.mode)
    t.add_row("state", f"{rep.state} {state.name}")
    t.add_row("mode", f"{rep.mode} {mode.name if mode else '?'}")
    err = rep.error_code or 0
    t.add_row("error", f"[bold red]{err} {codes.error(err).meaning}[/]" if err else "none")
    warn = rep.warn_code or 0
    t.add_row("warning", f"[yellow]{warn} {codes.warning(warn).meaning}[/]" if warn else "none")
    t.add_row(f"joints ({unit})", _six(joints_from_wire(env.units, rep.joints[:6])))
    t.add_row(f"pose (mm, {unit})", _six(pose_from_wire(env.units, rep.pose)))
    t.add_row("TCP speed", f"{rep.tcp_speed or 0:.1f} mm/s")
    t.add_row("commands queued", str(rep.cmdnum))
    if rep.tcp_offset is not None:
        t.add_row(f"TCP offset (mm, {unit})", _six(pose_from_wire(env.units, rep.tcp_offset)))
    if rep.tcp_load is not None:
        m, cx, cy, cz = rep.tcp_load[:4]
        t.add_row("payload", f"{m:.3f} kg at {cx:.1f}, {cy:.1f}, {cz:.1f} mm")
    if tool is not None:
        t.add_row("tool TI0 TI1 / TO0 TO1", f"{tool['inputs'][0]} {tool['inputs'][1]} / "
                  f"{tool['outputs'][0]} {tool['outputs'][1]}")
        state = tool["gripper"]
        t.add_row("gripper / vacuum", f"gripper {state} / suction {'on' if state == 'open' else 'off'}, "
                  f"object {'held' if tool['inputs'][0] else 'not held'}")
    if rep.do_configurable is not None:
        t.add_row("controller inputs 0-15", pin_bits(rep.di_configurable))
        t.add_row("controller outputs 0-15", pin_bits(rep.do_configurable))
    return t


@click.command(epilog="\b\nExample:\n  lite6 monitor --rate 5")
@click.option("--rate", type=number(0.5, 30), default=5.0, show_default=True, help="Refreshes per second.")
@click.option("--count", type=click.IntRange(min=1), default=None, help="Stop after this many refreshes.")
@click.pass_obj
def command(env: Environment, rate: float, count: int | None) -> None:
    """A live dashboard of state, mode, errors, joints, pose, speed, TCP offset, payload, tool IO,
    the gripper/vacuum and controller IO (bit 0 first, as `gpio controller get`)."""
    from rich.console import Console
    from rich.live import Live

    console = Console(file=env.stdout, force_terminal=env.stdout_isatty, no_color="NO_COLOR" in env.environ)
    arm = env.arm()
    try:
        with Live(console=console, refresh_per_second=rate, auto_refresh=False) as live:
            for frame in arm.reports("rich", count, interval=1.0 / rate):
                live.update(_table(env, decode_report(frame), _tool(env)), refresh=True)
    except KeyboardInterrupt:
        pass  # leaving the dashboard moves nothing
