"""`lite6 sim ...`: serve the simulator on TCP, reset or inspect the embedded one, inject faults."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click

from ...app.env import Environment
from ...app.output import emit, format_value, print_table
from ...app.simadmin import admin_call, admin_port, checked_name, sim_name
from ...app.values import MAX_SIM_SPEED
from ...errors import BadInput, ConnectionFailed
from ..options import NUMBER, json_option, number
from .sim_inputs import COMMANDS as INPUT_COMMANDS

FAULT_KINDS = ("estop", "collision", "servo", "drop", "delay", "silence", "clear")


@click.group(epilog="\b\nExamples:\n  lite6 sim serve --port 10502 --speed 10\n"
             "  lite6 sim status\n  lite6 sim fault estop --target tcp://127.0.0.1:10502\n"
             "  lite6 sim fault clear --target tcp://127.0.0.1:10502   # the button stays pressed until then")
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
@click.option("--name", help="Serve the default target's arm NAME (sim://NAME) on a free low port, "
              "where every command finds it.")
@click.option("--idle", type=number(0, 30 * 86400), default=None,
              help="With --name: exit after this many seconds with no client.")
@click.option("--ready-fd", type=int, hidden=True)  # the command that started it waits on this pipe
@json_option
@click.pass_obj
def serve(env: Environment, bind: str, port: int, speed: float | None, state_file: Path | None,
          name: str | None, idle: float | None, ready_fd: int | None) -> None:
    """Serve the simulator on TCP until interrupted (Ctrl-C)."""
    import asyncio
    import signal

    from ...sim.server import served_simulator

    if name is not None:
        from ...sim.daemon import serve_named

        if state_file is not None:
            raise BadInput("--name and --state cannot go together (NAME's state is its own file)")
        explicit = click.get_current_context().get_parameter_source("port").name == "COMMANDLINE"
        try:
            serve_named(sim_name(name), env.environ, speed=speed, idle=idle, bind=bind,
                        port=port if explicit else None, ready_fd=ready_fd,
                        say=lambda m: (env.stdout.write(m + "\n"), env.stdout.flush()))
        except ValueError as exc:
            raise BadInput(str(exc)) from None
        except (OSError, RuntimeError) as exc:
            raise ConnectionFailed(str(exc)) from None
        return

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


def _running_port(env: Environment, name: str) -> int | None:
    """The control port of NAME's background simulator if it runs and answers (app/simhost.py)."""
    from ...app.simhost import running

    record = running(name, env.environ)
    if record is None:
        return None
    try:
        admin_port(int(record["port"]), {"server": True})
    except ConnectionFailed:
        return None
    return int(record["port"])


@command.command(epilog="\b\nExample:\n  lite6 sim reset            # the default arm, running or not")
@click.argument("name", default="default")
@json_option
@click.pass_obj
def reset(env: Environment, name: str) -> None:
    """Restore a freshly powered-on arm (stopped, motors off, zero joints, default settings)."""
    from ...paths import lock_file, sim_file
    from ...sim.embedded import reset as do_reset

    name = checked_name(name)
    port = _running_port(env, name)
    if port is not None:  # the running simulator resets in place (and saves it)
        admin_port(port, {"reset": True})
        path = sim_file(env.environ, name, ".json")
    else:
        lock = lock_file(sim_file(env.environ, name, ".lock"), 15)  # no simulator starts meanwhile
        try:
            path = do_reset(name, env.environ)
        finally:
            if lock is not None:
                import os

                os.close(lock)
    emit(env, {"reset": name, "path": str(path), "running": port is not None},
         lambda e, d: e.stdout.write(f"simulator '{d['reset']}' reset ({d['path']})\n"))


def _running_simulators(env: Environment) -> list[dict[str, Any]]:
    """Every simulator with a live record in the state directory, as its admin port describes it."""
    import os

    from ...app.simhost import running
    from ...paths import state_dir

    folder = state_dir(env.environ, "sim")
    out = []
    names = sorted(f[:-4] for f in os.listdir(folder) if f.endswith(".run")) if os.path.isdir(folder) else []
    for name in names:
        record = running(name, env.environ)
        if record is None:
            continue
        entry: dict[str, Any] = {"name": name, "pid": int(record["pid"]), "port": int(record["port"])}
        try:
            info = admin_port(entry["port"], {"server": True})
            entry.update(uptime=round(info["uptime"], 1), clients=info["clients"], speed=info["speed"],
                         state=info["state"], mode=info["mode"], error_code=info["error_code"])
        except (ConnectionFailed, KeyError):
            entry.update(uptime=None, clients=None, speed=record.get("speed"), state=None, mode=None,
                         error_code=None)
        out.append(entry)
    return out


def _uptime(seconds: float | None) -> str:
    if seconds is None:
        return "?"
    m, s = divmod(int(seconds), 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


@command.command(epilog="\b\nExamples:\n  lite6 sim status           # the running simulators\n"
                 "  lite6 sim status default   # one arm: live if it runs, else as saved")
@click.argument("name", required=False)
@json_option
@click.pass_obj
def status(env: Environment, name: str | None) -> None:
    """List the running simulators, or show the arm NAME (state, mode, joints, settings)."""
    from ...protocol.codes import STATES

    if name is None:
        sims = _running_simulators(env)

        def render(e: Environment, d: dict[str, Any]) -> None:
            if not d["simulators"]:
                e.stdout.write("no simulator is running\n")
                return
            print_table(e, ("name", "pid", "port", "uptime", "clients", "state"),
                        [(x["name"], x["pid"], x["port"], _uptime(x["uptime"]), x["clients"],
                          "?" if x["state"] is None else f"{x['state']} {STATES[x['state']].name if x['state'] in STATES else ''}")
                         for x in d["simulators"]])

        emit(env, {"simulators": sims}, render)
        return
    from ...sim.embedded import open_state
    from ...sim.model import Controller
    from ...sim.store import state_path

    name = checked_name(name)
    path = state_path(name, env.environ)
    port = _running_port(env, name)
    warnings: list[str] = []
    stored = path.exists()
    if port is not None:
        live = admin_port(port, {"status": True})["status"]
        data: dict[str, Any] = {"name": name, "path": str(path), "stored": stored, "running": True,
                                "port": port, **live, "warnings": warnings}
    else:
        ctl = Controller(open_state(path, warnings.append))
        data = {"name": name, "path": str(path), "stored": stored, "running": False,
                **ctl.describe(), "warnings": warnings}
    emit(env, data, _render_status)


@command.command(epilog="\b\nExamples:\n  lite6 sim stop             # the default arm's simulator\n"
                 "  lite6 sim stop --all")
@click.argument("name", required=False)
@click.option("--all", "every", is_flag=True, help="Stop every running simulator.")
@json_option
@click.pass_obj
def stop(env: Environment, name: str | None, every: bool) -> None:
    """Stop a running simulator cleanly (it saves its arm); the next command starts it again."""
    import time

    from ...paths import process_alive

    if every and name:
        raise BadInput("give a NAME or --all, not both")
    names = [x["name"] for x in _running_simulators(env)] if every else [checked_name(name or "default")]
    stopped = []
    for n in names:
        port = _running_port(env, n)
        if port is None:
            continue
        from ...app.simhost import running

        record = running(n, env.environ) or {}
        admin_port(port, {"stop": True})
        deadline = time.monotonic() + 10
        while record and process_alive(int(record["pid"])) and time.monotonic() < deadline:
            time.sleep(0.02)
        stopped.append(n)
    emit(env, {"stopped": stopped}, lambda e, d: e.stdout.write(
        (f"stopped {', '.join(d['stopped'])}" if d["stopped"] else "no simulator was running") + "\n"))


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


@command.command(epilog="\b\nExamples:\n  lite6 sim fault collision --joint 3   # error 31; `lite6 recover` clears it\n  lite6 sim fault estop --target tcp://127.0.0.1:10502")
@click.argument("kind", type=click.Choice(FAULT_KINDS))
@click.option("--value", type=NUMBER, help="delay seconds (delay), servo error code (servo), or the torque "
              "above the expected one, N*m (collision, default 8).")
@click.option("--joint", type=click.IntRange(1, 6), help="Joint for a servo error or a collision (default 2).")
@click.option("--target", default="sim", show_default=True,
              help="sim, sim://NAME, or tcp://HOST:PORT of a running `lite6 sim serve`.")
@json_option
@click.pass_obj
def fault(env: Environment, kind: str, value: float | None, joint: int | None, target: str) -> None:
    """Inject a fault: estop, collision, servo error, dropped connection, delayed replies, silence."""
    reply = admin_call(env, target, {"fault": kind, "value": value, "joint": joint}, "sim fault")
    emit(env, {"fault": kind, "message": reply["message"]}, lambda e, d: e.stdout.write(d["message"] + "\n"))


for _cmd in INPUT_COMMANDS:  # `sim input|object|guide|script`: this verb's second file
    command.add_command(_cmd)
