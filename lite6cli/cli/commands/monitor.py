"""`lite6 monitor`: a live rich dashboard of state, joints, pose and IO (Ctrl-C to leave)."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.pins import pin_bits
from ...app.values import angle_unit, joints_from_wire, pose_from_wire
from ...errors import ConnectionFailed, Lite6Error
from ...protocol import codes
from ...protocol.reports import decode_report
from ..options import number


def _tool(env: Environment) -> dict | None:
    try:
        return env.arm().tool_io()
    except ConnectionFailed:
        raise  # the control channel stopped answering: said, never taken for a missing end board
    except Lite6Error:  # a controller without an end board: the rest of the dashboard still shows
        return None


def _numbers(values) -> tuple[str, bool]:
    """Values in columns, seven characters each so six of them with the field names fit 80
    columns; one that is not a finite number shows as `-` (True: there was one)."""
    cells, bad = [], False
    for v in values:
        if v - v != 0.0:  # NaN or an infinity: no arm has it
            cells.append(f"{'-':>7}")
            bad = True
        else:
            cells.append(f"{v:7.2f}")
    return " ".join(cells), bad


def _table(env: Environment, rep, tool: dict | None = None, lost: str | None = None):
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
    joints, bad_joints = _numbers(joints_from_wire(env.units, rep.joints[:6]))
    pose, bad_pose = _numbers(pose_from_wire(env.units, rep.pose))
    t.add_row(f"joints ({unit})", joints)
    t.add_row(f"pose (mm, {unit})", pose)
    if bad_joints or bad_pose:
        t.add_row("[yellow]warning[/]", "[yellow]the report holds values that are not finite numbers "
                  "(shown as -)[/]")
    t.add_row("TCP speed", f"{rep.tcp_speed or 0:.1f} mm/s")
    t.add_row("commands queued", str(rep.cmdnum))
    if rep.tcp_offset is not None:
        t.add_row(f"TCP offset (mm, {unit})", _numbers(pose_from_wire(env.units, rep.tcp_offset))[0])
    if rep.tcp_load is not None:
        m, cx, cy, cz = rep.tcp_load[:4]
        t.add_row("payload", f"{m:.3f} kg at {cx:.1f}, {cy:.1f}, {cz:.1f} mm")
    if tool is not None:
        t.add_row("tool TI0 TI1 / TO0 TO1", f"{tool['inputs'][0]} {tool['inputs'][1]} / "
                  f"{tool['outputs'][0]} {tool['outputs'][1]}")
        state = tool["gripper"]
        t.add_row("gripper / vacuum", f"gripper {state} / suction {'on' if state == 'open' else 'off'}, "
                  f"object {'held' if tool['inputs'][0] else 'not held'}")
    if lost is not None:
        t.add_row("[bold red]control channel[/]", f"[bold red]not answering: {lost}[/]")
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
    lost: str | None = None
    try:
        with Live(console=console, refresh_per_second=rate, auto_refresh=False) as live:
            for frame in arm.reports("rich", count, interval=1.0 / rate):
                rep, tool = decode_report(frame), None
                if lost is None:
                    try:
                        tool = _tool(env)
                    except ConnectionFailed as exc:
                        # reports may flow on while the control channel is silent: say so on
                        # screen, and stop asking it (each ask would wait its timeout)
                        lost = str(exc)
                live.update(_table(env, rep, tool, lost), refresh=True)
                if lost is not None and count is not None:
                    raise ConnectionFailed(f"the control channel stopped answering: {lost}",
                                           hint="the report stream still flows; check the controller")
    except KeyboardInterrupt:
        pass  # leaving the dashboard moves nothing
