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
from ...errors import BadInput, ConnectionFailed, Lite6Error
from ..options import NUMBER, json_option, number
from .sim_inputs import COMMANDS as INPUT_COMMANDS

FAULT_KINDS = ("estop", "collision", "servo", "drop", "delay", "silence", "lose-reply", "clear")  # sim/faults.py
LOSSES = ("silence", "garbage", "tid", "length")  # sim/faults.py LOSSES: how a lost reply is lost


@click.group(epilog="\b\nExamples:\n  lite6 sim serve --port 2602 --speed 10\n"
             "  lite6 sim status\n  lite6 sim fault estop --target tcp://127.0.0.1:2602\n"
             "  lite6 sim fault clear --target tcp://127.0.0.1:2602   # the button stays pressed until then")
def command() -> None:
    """The controller simulator: the default target of every command."""


class _Port(click.ParamType):
    """A control port, or `auto` (a free one whose shifted ports stay below the ephemeral range)."""

    name = "PORT|auto"

    def convert(self, value: Any, param: Any, ctx: Any) -> int | str:
        if isinstance(value, int) or value == "auto":
            return value
        try:
            port = int(value)
        except ValueError:
            self.fail(f"{value!r} is neither a port number nor 'auto'", param, ctx)
        if not 1 <= port <= 65535 - 30010 + 502:
            self.fail(f"{port} is not in the range 1<=x<={65535 - 30010 + 502}", param, ctx)
        return port


# --arms: control ports 10 apart never meet another arm's shifted ports (docs/PROTOCOL.md §1)
ARM_STEP = 10


@command.command(epilog="\b\nExample:\n  lite6 sim serve --port 2602   # reports on 32101-32103, admin 32110")
@click.option("--bind", default="127.0.0.1", show_default=True, help="Address to listen on.")
@click.option("--port", type=_Port(), default=502, show_default=True,
              help="Control port, or auto; report ports are 30001-30003 shifted by PORT-502, and all "
              "must stay below the kernel's ephemeral range.")
@click.option("--speed", type=number(min=0, max=MAX_SIM_SPEED, min_open=True), default=None,
              help="Simulated time factor (default LITE6_SIM_SPEED or 1).")
@click.option("--state", "state_file", type=click.Path(dir_okay=False, path_type=Path),
              help="Load the arm from this file and save it there on exit.")
@click.option("--name", help="Serve the default target's arm NAME (sim://NAME) on a free low port, "
              "where every command finds it.")
@click.option("--idle", type=number(0, 30 * 86400), default=None,
              help="With --name: exit after this many seconds with no client.")
@click.option("--arms", type=click.IntRange(1, 500), default=1, show_default=True, metavar="N",
              help="Serve N unnamed arms in this one process, on control ports PORT, PORT+10, ... "
              "(each with its own shifted ports and serial number).")
@click.option("--scene", "scene_file", type=click.Path(dir_okay=False), metavar="FILE",
              help="Keep-out volumes: a move reaching one stops with error 31 (see `lite6 scene --help`).")
@click.option("--ready-fd", type=int, hidden=True)  # the command that started it waits on this pipe
@json_option
@click.pass_obj
def serve(env: Environment, bind: str, port: int, speed: float | None, state_file: Path | None,
          name: str | None, idle: float | None, arms: int, scene_file: str | None,
          ready_fd: int | None) -> None:
    """Serve the simulator on TCP until interrupted (Ctrl-C)."""
    import asyncio
    import signal

    from ...sim.daemon import free_safe_port, unsafe_port_message
    from ...sim.server import served_simulator

    if port == "auto":
        try:
            port = free_safe_port(bind)
        except OSError as exc:
            raise ConnectionFailed(str(exc)) from None
    else:
        unsafe = unsafe_port_message(int(port) + ARM_STEP * (arms - 1))
        if unsafe is not None:
            raise BadInput(unsafe if arms == 1 else f"--arms {arms} from port {port}: {unsafe}")
    port = int(port)
    if arms > 1 and (name is not None or state_file is not None):
        raise BadInput("--arms serves unnamed arms: not with --name or --state")
    scene = None
    if scene_file is not None:
        from ...app.scene import load as load_scene

        scene = load_scene(scene_file)  # checked before anything listens
        if name is not None:
            raise BadInput("--scene goes with an explicit --port; give a named simulator its scene with "
                           f"`lite6 sim scene load FILE --target sim://{name}`")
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
        servers = [served_simulator(bind, port + ARM_STEP * k, state_file=state_file, speed=speed,
                                    environ=env.environ,
                                    warn=lambda m: env.stderr.write(f"lite6: warning: {m}\n"))
                   for k in range(arms)]
    except ValueError as exc:
        raise BadInput(str(exc)) from None
    for server in servers:
        server.set_scene(scene)

    async def main() -> None:
        for server in servers:
            try:
                await server.start()
            except OSError as exc:
                for started in servers[:servers.index(server)]:
                    await started.close()
                raise ConnectionFailed(f"cannot listen on {bind}:{server.port}: {exc.strerror or exc}") from None
        def stop_all() -> None:
            for server in servers:
                server.request_stop()

        loop = asyncio.get_running_loop()
        for sig in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(sig, stop_all)
        for server in servers:
            if env.json:
                env.stdout.write(json.dumps({"listening": {"host": bind, "port": server.port, **server.ports,
                                                           "speed": server.speed}}) + "\n")
            else:
                env.stdout.write(server.describe() + "\n")
        env.stdout.flush()
        await asyncio.gather(*(server.serve_until_stopped() for server in servers))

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
        entry: dict[str, Any] = {"name": name, "pid": int(record["pid"]), "port": int(record["port"]),
                                 "answering": True}
        try:
            info = admin_port(entry["port"], {"server": True}, timeout=1.0)
            entry.update(uptime=round(info["uptime"], 1), clients=info["clients"], speed=info["speed"],
                         state=info["state"], mode=info["mode"], error_code=info["error_code"])
        except (ConnectionFailed, KeyError):
            # alive by its pid, deaf to a request (stopped, stuck, or its port taken)
            entry.update(uptime=None, clients=None, speed=record.get("speed"), state=None, mode=None,
                         error_code=None, answering=False)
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
                          "not answering" if not x["answering"] else "?" if x["state"] is None
                          else f"{x['state']} {STATES[x['state']].name if x['state'] in STATES else ''}")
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
    """Stop a running simulator cleanly (it saves its arm); the next command starts it again.
    One that does not answer is terminated (SIGTERM, then SIGKILL); exit 1 if one cannot be."""
    import time

    from ...app.simhost import running, terminate
    from ...paths import process_alive, sim_file

    if every and name:
        raise BadInput("give a NAME or --all, not both")
    live = _running_simulators(env)
    names = [x["name"] for x in live] if every else [checked_name(name or "default")]
    if not every and name and names[0] not in {x["name"] for x in live}:
        _not_running(env, names[0], live)
    stopped, failed = [], []
    for n in names:
        record = running(n, env.environ)
        if record is None:
            continue
        pid = int(record["pid"])
        try:
            admin_port(int(record["port"]), {"stop": True}, timeout=1.0)
            deadline = time.monotonic() + 10
            while process_alive(pid) and time.monotonic() < deadline:
                time.sleep(0.02)
        except ConnectionFailed:
            env.warn(f"simulator {n!r} (pid {pid}) does not answer; see {sim_file(env.environ, n, '.log')}; "
                     "terminating it")
        if process_alive(pid) and not terminate(pid):
            failed.append(f"{n} (pid {pid})")
            continue
        stopped.append(n)
    emit(env, {"stopped": stopped, **({"failed": failed} if failed else {})}, lambda e, d: e.stdout.write(
        (f"stopped {', '.join(d['stopped'])}" if d["stopped"] else "no simulator was running") + "\n"))
    if failed:
        raise Lite6Error(f"could not stop {', '.join(failed)}", hint="check its process; `kill -9 PID`")


def _not_running(env: Environment, name: str, live: list[dict[str, Any]]) -> None:
    """`sim stop NAME` for a NAME that does not run: say which do (exit 2 for a name no arm has)."""
    from ...sim.store import state_path

    others = ", ".join(x["name"] for x in live) or "none"
    if not state_path(name, env.environ).exists():
        raise BadInput(f"no simulator is named {name!r} (running: {others})",
                       hint="`lite6 sim status` lists them")
    env.warn(f"simulator {name!r} is not running (running: {others})")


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


@command.command(epilog="\b\nExamples:\n  lite6 sim fault collision --joint 3   # error 31; `lite6 recover` clears it\n  lite6 sim fault estop --target tcp://127.0.0.1:2602")
@click.argument("kind", type=click.Choice(FAULT_KINDS))
@click.option("--value", type=NUMBER, help="delay seconds (delay), servo error code (servo), or the torque "
              "above the expected one, N*m (collision, default 8).")
@click.option("--joint", type=click.IntRange(1, 6), help="Joint for a servo error or a collision (default 2).")
@click.option("--register", "register", help="lose-reply: the register (name or number) whose next reply is lost.")
@click.option("--how", type=click.Choice(LOSSES), default="silence", show_default=True,
              help="lose-reply: no reply, garbage, a wrong transaction id or a bad length field.")
@click.option("--target", default="sim", show_default=True,
              help="sim, sim://NAME, or tcp://HOST:PORT of a running `lite6 sim serve`.")
@json_option
@click.pass_obj
def fault(env: Environment, kind: str, value: float | None, joint: int | None, register: str | None,
          how: str, target: str) -> None:
    """Inject a fault: estop, collision, servo error, dropped connection, delayed replies, silence,
    a lost reply to the next request of one register (carried out all the same)."""
    if kind == "lose-reply" and not register:
        raise BadInput("lose-reply needs --register NAME (e.g. --register move_line)")
    request: dict[str, Any] = {"fault": kind, "value": value, "joint": joint}
    if kind == "lose-reply":
        request.update(register=register, how=how)
    reply = admin_call(env, target, request, "sim fault")
    emit(env, {"fault": kind, "message": reply["message"]}, lambda e, d: e.stdout.write(d["message"] + "\n"))


@command.group("scene", epilog="\b\nExamples:\n  lite6 sim scene load recipes/data/cell_scene.yaml\n"
               "  lite6 sim scene clear")
def sim_scene() -> None:
    """Give a running simulator keep-out volumes (or take them away): it then stops a move that
    reaches one with error 31, whoever sent it (the vendor SDK, a PLC over Modbus-TCP). They stay
    while it runs; they are not saved with the arm."""


@sim_scene.command("load", epilog="\b\nExample:\n  lite6 sim scene load recipes/data/cell_scene.yaml")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--target", default="sim", show_default=True,
              help="sim, sim://NAME, or tcp://HOST:PORT of a running `lite6 sim serve`.")
@json_option
@click.pass_obj
def scene_load(env: Environment, file: str, target: str) -> None:
    """Load FILE's objects into the simulator (checked here first, with line and column)."""
    import yaml

    from ...app.scene import load as load_scene

    scene = load_scene(file)
    with open(file, encoding="utf-8") as f:
        data = yaml.safe_load(f)
    reply = admin_call(env, target, {"scene": data}, "sim scene load")
    emit(env, {"scene": reply.get("scene", []), "margin": reply.get("margin")},
         lambda e, d: e.stdout.write(f"the simulator keeps clear of {len(scene.objects)} object(s) "
                                     f"({', '.join(d['scene'])}) by {d['margin']:g} mm\n"))


@sim_scene.command("clear", epilog="\b\nExample:\n  lite6 sim scene clear")
@click.option("--target", default="sim", show_default=True,
              help="sim, sim://NAME, or tcp://HOST:PORT of a running `lite6 sim serve`.")
@json_option
@click.pass_obj
def scene_clear(env: Environment, target: str) -> None:
    """Take the simulator's keep-out volumes away."""
    admin_call(env, target, {"scene": None}, "sim scene clear")
    emit(env, {"scene": []}, lambda e, d: e.stdout.write("the simulator has no keep-out volumes\n"))


for _cmd in INPUT_COMMANDS:  # `sim input|object|guide|script`: this verb's second file
    command.add_command(_cmd)
