"""What many test modules need: a private environment, `lite6` as a process, a served simulator."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from lite6cli import paths
from lite6cli.sim.server import ServerThread, served_simulator

from .ports import free_control_port

ROOT = Path(__file__).resolve().parent.parent


def private_env(tmp_path: Path | None = None, sim_speed: float | None = None,
                background: bool = False, idle: float = 20) -> dict[str, str]:
    """The process environment without LITE6_* settings; state and config under tmp_path.

    The default target is the in-process simulator (LITE6_SIM_INPROCESS=1): a background one
    per test would cost the suite minutes. `background=True` gives the real default, a
    background simulator that exits after `idle` seconds with no client (tests/sim/test_daemon.py;
    tests/conftest.py stops any left running).
    """
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    if tmp_path is not None:
        env.update(XDG_STATE_HOME=str(tmp_path / "state"), XDG_CONFIG_HOME=str(tmp_path / "config"))
    if background:
        env["LITE6_SIM_IDLE"] = f"{idle:g}"
    else:
        env["LITE6_SIM_INPROCESS"] = "1"
    if sim_speed is not None:
        env["LITE6_SIM_SPEED"] = f"{sim_speed:g}"
    return env


def run_lite6(args, env: dict[str, str], input: str | None = None, timeout: float = 60,
              cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "lite6cli", *args], capture_output=True, text=True,
                          env=env, input=input, timeout=timeout, cwd=cwd)


def serve(speed: float) -> ServerThread:
    """A simulator on free loopback ports; `.target` is its tcp:// target. Stop it with .stop()."""
    port = free_control_port()
    thread = ServerThread(served_simulator(port=port, speed=speed)).start()
    thread.target = f"tcp://127.0.0.1:{port}"
    return thread


@contextmanager
def serving(speed: float) -> Iterator[ServerThread]:
    """serve(speed) for the length of a with-block (a fixture's body), stopped whatever happens."""
    thread = serve(speed)
    try:
        yield thread
    finally:
        thread.stop()


def stop_simulators(base: Path) -> list[str]:
    """Stop (SIGTERM, then SIGKILL) every background simulator with a live record under `base`;
    their names and pids."""
    import time

    left = []
    for record_path in sorted(base.glob("**/lite6/sim/*.run")):
        record = paths.read_record(str(record_path))
        if record is None or not paths.process_alive(int(record["pid"])):
            continue
        pid = int(record["pid"])
        left.append(f"{record_path.stem} (pid {pid})")
        os.kill(pid, signal.SIGTERM)
        deadline = time.monotonic() + 5
        while paths.process_alive(pid) and time.monotonic() < deadline:
            time.sleep(0.02)
        if paths.process_alive(pid):
            os.kill(pid, signal.SIGKILL)
    return left


def every_command(root=None):
    """Every command of the Click tree (groups too, at any depth), the top-level one first."""
    import click

    if root is None:
        from lite6cli.cli.main import cli as root

    def walk(command, ctx):
        yield command
        if isinstance(command, click.Group):
            for name in command.list_commands(ctx):
                sub = command.get_command(ctx, name)
                if sub is not None:
                    yield from walk(sub, click.Context(sub, parent=ctx, info_name=name))

    yield from walk(root, click.Context(root, info_name="lite6"))


def when_sim(sim, condition, action, timeout: float = 20.0):
    """Run `action()` (in a thread) as soon as `condition(controller)` holds on the served
    simulator `sim`; the thread, to join."""
    import threading
    import time

    def watch():
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if sim.call(condition):
                action()
                return
            time.sleep(0.005)

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    return thread


def eventually(condition, timeout: float = 30.0, every: float = 0.05) -> bool:
    """Poll `condition()` until it holds (True) or `timeout` seconds pass (False): a wait on a
    condition, where a fixed sleep would be too short on a loaded machine and too long elsewhere."""
    import time

    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(every)
    return True
