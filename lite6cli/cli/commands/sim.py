"""`lite6 sim ...`: serve the simulator on TCP, reset or inspect the embedded one, inject faults."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click

from ...app.env import Environment
from ...app.output import emit, format_value, print_table
from ...errors import BadInput, ConnectionFailed, ControllerError
from ..options import json_option

FAULT_KINDS = ("estop", "collision", "servo", "drop", "delay", "silence", "clear")


@click.group(epilog="\b\nExamples:\n  lite6 sim serve --port 10502 --speed 10\n"
             "  lite6 sim status\n  lite6 sim fault estop --target tcp://127.0.0.1:10502")
def command() -> None:
    """The controller simulator: the default target of every command."""


@command.command(epilog="\b\nExample:\n  lite6 sim serve --port 10502   # reports on 40001-40003")
@click.option("--bind", default="127.0.0.1", show_default=True, help="Address to listen on.")
@click.option("--port", type=click.IntRange(1, 65535 - 30010 + 502), default=502, show_default=True,
              help="Control port; report ports are 30001-30003 shifted by PORT-502.")
@click.option("--speed", type=click.FloatRange(min=0, min_open=True), default=None,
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
@click.option("--value", type=float, help="delay seconds (delay) or servo error code (servo).")
@click.option("--joint", type=click.IntRange(1, 6), help="Joint for a servo error.")
@click.option("--target", default="sim", show_default=True,
              help="sim, sim://NAME, or tcp://HOST:PORT of a running `lite6 sim serve`.")
@json_option
@click.pass_obj
def fault(env: Environment, kind: str, value: float | None, joint: int | None, target: str) -> None:
    """Inject a fault: estop, collision, servo error, dropped connection, delayed replies, silence."""
    target = normal_target(target)
    if kind in ("drop", "delay", "silence") and not target.startswith("tcp://"):
        raise BadInput(f"'{kind}' needs a served simulator (--target tcp://HOST:PORT)")
    reply = admin_call(env, target, {"fault": kind, "value": value, "joint": joint}, "sim fault")
    emit(env, {"fault": kind, "message": reply["message"]}, lambda e, d: e.stdout.write(d["message"] + "\n"))


# requests that need the simulator's clock to keep running after the command returns
TIMED = ("after", "script")


def admin_call(env: Environment, target: str | None, request: dict[str, Any], verb: str) -> dict[str, Any]:
    """One admin request (sim/admin.py) to the simulator behind `target`; its reply.

    The one place that maps a target to a simulator's admin channel: `tcp://HOST:PORT` is a
    served simulator's admin port (a controller without one is refused: it is no simulator);
    `sim` / `sim://NAME` is the shell's simulator when it holds one, else the saved embedded
    arm (opened, changed, saved). None is the command's target (-r, LITE6_ROBOT, config).
    A request the simulator refuses raises ControllerError.
    """
    if target is None:
        from ...client.targets import resolve_target

        target = str(resolve_target(env.robot, env.environ, env.config))
    target = normal_target(target)
    if target.startswith("tcp://"):
        reply = _admin(target, request, verb)
    else:
        reply = _embedded_admin(env, _target_name(target), request, verb)
    if not reply.get("ok"):
        raise ControllerError(f"the simulator refused: {reply.get('error', 'no reason given')}")
    return reply


def normal_target(target: str) -> str:
    """`sim`, `sim://NAME`, `tcp://HOST:PORT` or a bare HOST[:PORT], written out in full."""
    from ...client.targets import parse_target

    return str(parse_target(target))


def _embedded_admin(env: Environment, name: str, request: dict[str, Any], verb: str) -> dict[str, Any]:
    from ...sim.admin import handle
    from ...sim.embedded import EmbeddedSim

    held = env.shared_simulator(name)
    if held is not None:  # the shell's own simulator: change it in place
        return _answer(handle, held.controller, request)
    if any(k in request for k in TIMED):
        raise BadInput(f"`{verb}` with a time needs a running simulator whose clock goes on: "
                       "`lite6 sim serve --port P`, then --target tcp://127.0.0.1:P")
    try:
        sim = EmbeddedSim(name, environ=env.environ)
    except ValueError as exc:
        raise BadInput(str(exc)) from None
    try:
        return _answer(handle, sim.controller, request)
    finally:
        sim.close()


def _answer(handle, ctl, request: dict[str, Any]) -> dict[str, Any]:
    try:
        return handle(ctl, request)
    except (ValueError, TypeError) as exc:
        return {"ok": False, "error": str(exc)}


def _admin(target: str, request: dict[str, Any], verb: str = "sim") -> dict[str, Any]:
    import socket

    from ...protocol.ports import shifted
    from ...sim.admin_client import admin_request

    host, _, port_text = target[len("tcp://"):].rpartition(":")
    if not host or not port_text.isdigit():
        raise BadInput(f"target {target!r} needs tcp://HOST:PORT")
    port = int(port_text)
    admin_port = shifted(port)["admin"]
    try:
        return admin_request(host, port, request)
    except (OSError, OverflowError, ValueError) as exc:
        why = exc
    try:  # is it a controller without an admin port (a real arm), or is nothing there at all?
        socket.create_connection((host, port), timeout=1.0).close()
    except OSError:
        raise ConnectionFailed(f"nothing answers at {host}:{port}: {why}",
                               hint="start one with `lite6 sim serve --port PORT`") from None
    raise BadInput(f"{target} is not a lite6 simulator (no admin port answers at {host}:{admin_port}); "
                   f"`{verb}` works only on a simulator, never on a real arm") from None


from .sim_inputs import COMMANDS as _INPUT_COMMANDS  # noqa: E402  (they use admin_call above)

for _cmd in _INPUT_COMMANDS:
    command.add_command(_cmd)
