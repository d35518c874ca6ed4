"""Where the default target's simulator runs: find it, or start it (docs/DESIGN.md §3).

`sim` / `sim://NAME` is a `lite6 sim serve --name NAME` on loopback (sim/daemon.py). Its
record NAME.run beside the state says its pid and port; a command reads it and connects (the
quick path: one file read). When there is none, or it names a process that is gone or does
not answer, the command takes NAME.lock (so that two first commands start one simulator),
looks again, and starts one detached (app/detach.py): its own session, stdin from /dev/null,
stdout and stderr to NAME.log, waiting on a pipe for its "ready PORT". A record left by a simulator
that did not exit cleanly means it crashed or was killed: the new one carries on from the
last saved state, with a warning.

Where no background process can be started, the caller falls back to the in-process
simulator with a warning; LITE6_SIM_INPROCESS=1 (or `sim_inprocess: true`) chooses it.
"""

from __future__ import annotations

import os
import sys

from .. import paths
from ..errors import ConnectionFailed

TYPE_CHECKING = False
if TYPE_CHECKING:
    from collections.abc import Callable, Mapping
    from typing import Any

INPROCESS_ENV = "LITE6_SIM_INPROCESS"
IDLE_ENV = "LITE6_SIM_IDLE"
SPEED_ENV = "LITE6_SIM_SPEED"
IDLE_DEFAULT = 300.0  # as sim/daemon.py's
START_TIMEOUT = 10.0  # seconds for a new simulator to say it listens
LOCK_WAIT = 15.0  # seconds to wait for another command that is starting one
MAX_LOG = 1 << 20  # a log past this size starts afresh
ANSWER_TIMEOUT = 1.0  # s a live simulator has to answer a request (a TCP connect proves nothing)
TERM_GRACE = 3.0  # s between SIGTERM and SIGKILL for a simulator that does not answer

_started: list[Any] = []  # the simulators this process started (reaped when they exit)


def in_process(environ: Mapping[str, str], config: Mapping[str, Any]) -> bool:
    """Is the in-process simulator asked for (LITE6_SIM_INPROCESS, else `sim_inprocess`)?"""
    raw = environ.get(INPROCESS_ENV)
    if raw is not None and raw.strip():
        return raw.strip().lower() in ("1", "true", "yes", "on")
    return bool(config.get("sim_inprocess"))


def idle_time(environ: Mapping[str, str], config: Mapping[str, Any]) -> float:
    """Seconds a started simulator waits with no client before it exits."""
    raw = environ.get(IDLE_ENV)
    if raw:
        try:
            value = float(raw)
        except ValueError:
            raise ConnectionFailed(f"{IDLE_ENV}={raw!r} is not a number of seconds") from None
    else:
        value = float(config.get("sim_idle", IDLE_DEFAULT))
    if not value >= 0:
        raise ConnectionFailed(f"{IDLE_ENV} must be 0 or more seconds")
    return value


def requested_speed(environ: Mapping[str, str], config: Mapping[str, Any]) -> float | None:
    """The time factor asked for (LITE6_SIM_SPEED, else `sim_speed`), None if neither says."""
    raw = environ.get(SPEED_ENV)
    if raw:
        try:
            return float(raw)
        except ValueError:
            return None  # the simulator refuses it with its own message
    value = config.get("sim_speed")
    return float(value) if value is not None else None


def running(name: str, environ: Mapping[str, str]) -> dict[str, float] | None:
    """The record of NAME's simulator if its process is alive (it may still not answer)."""
    record = paths.read_record(paths.sim_file(environ, name, ".run"))
    if record is None or not paths.process_alive(int(record["pid"])):
        return None
    return record


def existing_names(environ: Mapping[str, str]) -> list[str]:
    """The arms saved or running under the state folder (NAME.json, NAME.run)."""
    folder = paths.state_dir(environ, "sim")
    try:
        files = os.listdir(folder)
    except OSError:
        return []
    return sorted({f.rpartition(".")[0] for f in files if f.endswith((".json", ".run")) and not f.startswith(".")})


def check_new_name(name: str, environ: Mapping[str, str], warn: Callable[[str], None]) -> None:
    """`sim://NAME` for an arm neither saved nor running is a new, freshly powered-on arm: said
    on stderr with the names that exist, and refused (exit 2, nothing sent) when it looks like a
    typo of one of them (docs/DESIGN.md §3). `lite6 sim reset NAME` makes it without a word."""
    if name == "default" or any(os.path.exists(paths.sim_file(environ, name, ext)) for ext in (".json", ".run")):
        return
    import difflib

    from ..errors import BadInput

    names = existing_names(environ)
    listing = ", ".join(names) or "none yet"
    close = [n for n in names if n.lower() == name.lower()] or difflib.get_close_matches(name, names, 1, 0.75)
    if close:
        raise BadInput(f"sim://{name} would be a new arm, and {close[0]!r} exists: did you mean sim://{close[0]}? "
                       f"(existing: {listing})", hint=f"`lite6 sim reset {name}` makes a new arm {name!r}")
    warn(f"sim://{name} is a new arm (freshly powered on); existing: {listing}; "
         f"`lite6 sim reset {name}` makes one without this note")


def speed_of(name: str, environ: Mapping[str, str], config: Mapping[str, Any]) -> float:
    """The time factor simulator NAME moves at: a running one's own (its record), else the one a
    command would start it with (LITE6_SIM_SPEED, `sim_speed`, else real time)."""
    record = None if in_process(environ, config) else running(name, environ)
    if record is not None and record.get("speed"):
        return float(record["speed"])
    return requested_speed(environ, config) or 1.0


def check_speed(name: str, record: Mapping[str, float], environ: Mapping[str, str],
                config: Mapping[str, Any], warn: Callable[[str], None]) -> None:
    """A running simulator keeps its time factor: say so when this command asked for another."""
    wanted = requested_speed(environ, config)
    have = record.get("speed")
    if wanted is not None and have is not None and abs(wanted - have) > 1e-9 * max(1.0, have):
        warn(f"simulator {name!r} runs at speed {have:g}, not {wanted:g}; "
             f"`lite6 sim stop {name}` and the next command starts it at {wanted:g}")


def ensure(name: str, environ: Mapping[str, str], config: Mapping[str, Any],
           warn: Callable[[str], None]) -> int | None:
    """The control port of NAME's simulator, started if need be; None: it cannot be started here
    (the warning is given), the caller uses the in-process simulator."""
    lock = paths.lock_file(paths.sim_file(environ, name, ".lock"), LOCK_WAIT)
    if lock is None:
        raise ConnectionFailed(f"another command has been starting simulator {name!r} for "
                               f"{LOCK_WAIT:g} s; see {paths.sim_file(environ, name, '.log')}")
    try:
        record_path = paths.sim_file(environ, name, ".run")
        record = paths.read_record(record_path)
        if record is not None:
            pid, port = int(record["pid"]), int(record["port"])
            if paths.process_alive(pid) and answers(port):
                return port
            if paths.process_alive(pid):
                # alive but deaf (stopped, stuck, its port taken): it must not write the state
                # beside a new one
                log = paths.sim_file(environ, name, ".log")
                warn(f"simulator {name!r} (pid {pid}, port {port}) does not answer; see {log}; "
                     f"terminating it and restarting from its last saved state")
                if _is_simulator(pid) and not terminate(pid):
                    raise ConnectionFailed(f"simulator {name!r} (pid {pid}) does not answer and could not be "
                                           f"terminated; see {log}")
            else:
                warn(f"simulator {name!r} (pid {pid}) ended without a clean exit (crashed or killed); "
                     f"restarting it from its last saved state")
            try:
                os.unlink(record_path)
            except FileNotFoundError:
                pass
        return _start(name, environ, config, warn)
    finally:
        os.close(lock)


def answers(port: int, timeout: float = ANSWER_TIMEOUT) -> bool:
    """Does the simulator on `port` answer a request (GET_STATE) within `timeout`? The kernel
    accepts a connection for a stopped process, so only a reply shows it is alive."""
    from ..client.connection import Connection
    from ..client.transport import TcpTransport

    try:
        conn = Connection(TcpTransport("127.0.0.1", port, timeout), timeout)
    except ConnectionFailed:
        return False
    try:
        conn.request("get_state")
        return True
    except ConnectionFailed:
        return False
    finally:
        conn.close()


def _is_simulator(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as fh:
            argv = fh.read().split(b"\0")
    except OSError:
        return False
    return b"serve" in argv and b"--name" in argv and any(b"lite6" in a for a in argv)


def terminate(pid: int, grace: float = TERM_GRACE) -> bool:
    """SIGTERM (and SIGCONT, so that a stopped one can act on it and save), then SIGKILL after
    `grace` s; whether the process is gone."""
    import signal
    import time

    for sig in (signal.SIGTERM, signal.SIGCONT):
        try:
            os.kill(pid, sig)
        except OSError:
            return not paths.process_alive(pid)
    deadline = time.monotonic() + grace
    while paths.process_alive(pid) and time.monotonic() < deadline:
        time.sleep(0.02)
    if paths.process_alive(pid):
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
        deadline = time.monotonic() + grace
        while paths.process_alive(pid) and time.monotonic() < deadline:
            time.sleep(0.02)
    return not paths.process_alive(pid)


def command(name: str, environ: Mapping[str, str], config: Mapping[str, Any], ready_fd: int) -> list[str]:
    """The command line of NAME's background simulator: a process edge to `lite6 sim serve`
    (cli/commands/sim.py, sim/daemon.py), listed in docs/ARCHITECTURE.md §1."""
    argv = [sys.executable, "-m", "lite6cli", "sim", "serve", "--name", name,
            "--idle", f"{idle_time(environ, config):g}", "--ready-fd", str(ready_fd)]
    if SPEED_ENV not in environ and config.get("sim_speed") is not None:
        argv += ["--speed", f"{float(config['sim_speed']):g}"]
    return argv


def _start(name: str, environ: Mapping[str, str], config: Mapping[str, Any],
           warn: Callable[[str], None]) -> int | None:
    from .detach import spawn

    log_path = paths.sim_file(environ, name, ".log")
    read_end, write_end = os.pipe()
    try:
        big = os.path.exists(log_path) and os.path.getsize(log_path) > MAX_LOG
        log = paths.open_private(log_path, "wb" if big else "ab")
        try:
            proc = spawn(command(name, environ, config, write_end), log, log, environ,
                         pass_fds=(write_end,), drop=(INPROCESS_ENV,))
        finally:
            log.close()
            os.close(write_end)
    except OSError as exc:
        os.close(read_end)
        warn(f"cannot start a background simulator ({exc.strerror or exc}); "
             f"using an in-process one for this command")
        return None
    _started.append(proc)
    lines = _read_ready(read_end, START_TIMEOUT)
    port = None
    for line in lines:
        if line.startswith("warning: "):
            warn(line[len("warning: "):])
        elif line.startswith("ready "):
            port = int(line.split()[1])
    if port is None:
        if proc.poll() is None:
            proc.kill()
        proc.wait()
        warn(f"the background simulator did not start (see {log_path}); "
             f"using an in-process one for this command")
        return None
    return port


def _read_ready(fd: int, timeout: float) -> list[str]:
    """What the new simulator says on its pipe, up to its "ready PORT" line, its end or `timeout`."""
    from .fdread import read_until  # only when starting one: a quick read never gets here

    try:
        data = read_until(fd, lambda d: b"ready " in d and d.endswith(b"\n"), timeout)
    finally:
        os.close(fd)
    return data.decode(errors="replace").splitlines()


def reap() -> None:
    """Collect the exit status of simulators this process started that have since exited."""
    for proc in list(_started):
        if proc.poll() is not None:
            _started.remove(proc)
