"""`lite6 sim ...`: serve the simulator on TCP, reset or inspect the embedded one, inject faults."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click

from ...app.env import Environment
from ...app.output import emit, format_value, print_table
from ...app.values import MAX_SIM_SPEED
from ...errors import BadInput, ConnectionFailed, Lite6Error
from ..options import NUMBER, json_option, number

FAULT_KINDS = ("estop", "collision", "servo", "drop", "delay", "silence", "clear")


@click.group(epilog="\b\nExamples:\n  lite6 sim serve --port 10502 --speed 10\n"
             "  lite6 sim status\n  lite6 sim fault estop --target tcp://127.0.0.1:10502")
def command() -> None:
    """The controller simulator: the default target of every command."""


@command.command(epilog="\b\nExample:\n  lite6 sim serve --port 10502   # reports on 40001-40003")
@click.option("--bind", default="127.0.0.1", show_default=True, help="Address to listen on.")
@click.option("--port", type=click.IntRange(1, 65535 - 30010 + 502), default=502, show_default=True,
              help="Control port; report ports are 30001-30003 shifted by PORT-502.")
@click.option("--speed", type=number(min=0, max=MAX_SIM_SPEED, min_open=True), default=None,
              help="Simulated time factor (default LITE6_SIM_SPEED or 1).")
@click.option("--state", "state_file", type=click.Path(dir_okay=False, path_type=Path),
              help="Load the arm from this file and save it there on exit.")
@json_option
@click.pass_obj
def serve(env: Environment, bind: str, port: int, speed: float | None, state_file: Path | None) -> None:
    """Serve the simulator on TCP until interrupted (Ctrl-C)."""
    import asyncio
    import signal

    from ...sim.server import served_simulator

    try:
        server = served_simulator(bind, port, state_file=state_file, speed=speed, environ=env.environ,
                                  warn=lambda m: env.stderr.write(f"lite6: warning: {m}\n"))
    except ValueError as exc:
        raise BadInput(str(exc)) from None

    async def main() -> None:
        try:
            await server.start()
        except OSError as exc:
            raise ConnectionFailed(f"cannot listen on {bind}:{port}: {exc.strerror or exc}") from None
        loop = asyncio.get_running_loop()
        for sig in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(sig, server.request_stop)
        if env.json:
            env.stdout.write(json.dumps({"listening": {"host": bind, "port": port, **server.ports,
                                                       "speed": server.speed}}) + "\n")
        else:
            env.stdout.write(server.describe() + "\n")
        env.stdout.flush()
        await server.serve_until_stopped()

    asyncio.run(main())


def _target_name(target: str) -> str:
    if target == "sim":
        return "default"
    if target.startswith("sim://"):
        return target[len("sim://"):] or "default"
    return target


@command.command()
@click.argument("name", default="default")
@json_option
@click.pass_obj
def reset(env: Environment, name: str) -> None:
    """Restore a freshly powered-on arm (stopped, motors off, zero joints, default settings)."""
    from ...sim.embedded import reset as do_reset

    try:
        path = do_reset(_target_name(name), env.environ)
    except ValueError as exc:
        raise BadInput(str(exc)) from None
    emit(env, {"reset": _target_name(name), "path": str(path)},
         lambda e, d: e.stdout.write(f"simulator '{d['reset']}' reset ({d['path']})\n"))


@command.command()
@click.argument("name", default="default")
@json_option
@click.pass_obj
def status(env: Environment, name: str) -> None:
    """Show what the embedded simulator NAME has stored (state, mode, joints, settings)."""
    from ...sim.embedded import open_state
    from ...sim.model import Controller
    from ...sim.store import state_path

    try:
        path = state_path(_target_name(name), env.environ)
    except ValueError as exc:
        raise BadInput(str(exc)) from None
    warnings: list[str] = []
    stored = path.exists()
    ctl = Controller(open_state(path, warnings.append))
    data: dict[str, Any] = {"name": _target_name(name), "path": str(path), "stored": stored,
                            **ctl.describe(), "tcp_offset": list(ctl.s.settings.tcp_offset),
                            "warnings": warnings}
    emit(env, data, _render_status)


def _render_status(env: Environment, d: dict[str, Any]) -> None:
    import math

    rows = [
        ("simulator", f"{d['name']} ({d['path']}{'' if d['stored'] else ', not saved yet'})"),
        ("state", f"{d['state']} {d['state_name']}"),
        ("mode", f"{d['mode']} {d['mode_name']}"),
        ("error / warning", f"{d['error_code']} / {d['warn_code']}"),
        ("joints (deg)", format_value(tuple(round(math.degrees(j), 3) for j in d["joints"]))),
        ("pose (mm, deg)", format_value(tuple(round(v, 3) for v in (*d["pose"][:3],
                                                                      *map(math.degrees, d["pose"][3:]))))),
        ("motors enabled", f"0x{d['enabled']:02X}"),
        ("simulated time", f"{d['sim_time']:.3f} s"),
    ]
    print_table(env, ("field", "value"), rows)
    for w in d["warnings"]:
        env.stderr.write(f"lite6: warning: {w}\n")


@command.command()
@click.argument("kind", type=click.Choice(FAULT_KINDS))
@click.option("--value", type=NUMBER, help="delay seconds (delay) or servo error code (servo).")
@click.option("--joint", type=click.IntRange(1, 6), help="Joint for a servo error.")
@click.option("--target", default="sim", show_default=True,
              help="sim, sim://NAME, or tcp://HOST:PORT of a running `lite6 sim serve`.")
@json_option
@click.pass_obj
def fault(env: Environment, kind: str, value: float | None, joint: int | None, target: str) -> None:
    """Inject a fault: estop, collision, servo error, dropped connection, delayed replies, silence."""
    if target.startswith("tcp://"):
        reply = _admin(target, {"fault": kind, "value": value, "joint": joint})
        if not reply.get("ok"):
            raise Lite6Error(reply.get("error", "the simulator refused"))
        message = reply["message"]
    else:
        from ...sim.embedded import EmbeddedSim
        from ...sim.faults import inject

        if kind in ("drop", "delay", "silence"):
            raise BadInput(f"'{kind}' needs a served simulator (--target tcp://HOST:PORT)")
        name = _target_name(target)
        held = env.shared_simulator(name)
        if held is not None:  # the shell's own simulator: fault it in place
            message = inject(held.controller, kind, value, joint)
        else:
            sim = EmbeddedSim(name, environ=env.environ)
            message = inject(sim.controller, kind, value, joint)
            sim.close()
    emit(env, {"fault": kind, "message": message}, lambda e, d: e.stdout.write(d["message"] + "\n"))


def _admin(target: str, request: dict[str, Any]) -> dict[str, Any]:
    from ...protocol.ports import shifted
    from ...sim.admin_client import admin_request

    host, _, port_text = target[len("tcp://"):].rpartition(":")
    if not host or not port_text.isdigit():
        raise BadInput(f"target {target!r} needs tcp://HOST:PORT")
    try:
        return admin_request(host, int(port_text), request)
    except OSError as exc:
        raise ConnectionFailed(f"no simulator admin port at {host}:{shifted(int(port_text))['admin']}: {exc}") from None
