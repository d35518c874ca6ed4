"""A named simulator serving in the background: what the default target `sim` / `sim://NAME` is.

`lite6 sim serve --name NAME` runs one (app/simhost.py starts it detached for the first
command that needs it). It serves the arm saved in $XDG_STATE_HOME/lite6/sim/NAME.json on
a free loopback port, writes NAME.run (pid, port, start time, speed, idle time) once it
listens and removes it when it exits, saves the state atomically every SAVE_INTERVAL while
it changes and on exit, and exits after `idle` seconds with no client and no motion
(docs/DESIGN.md §3).

Ports: the protocol's shift (docs/PROTOCOL.md §1) puts the report ports 29499-29501 and the
admin port 29508 above the control port, so the control port is chosen below
(ephemeral range start - 29508), about 1025-3259 on Linux: all five ports then stay out of the
range the kernel hands to outgoing connections, where TIME_WAIT sockets could hold them.
"""

from __future__ import annotations

import asyncio
import os
import signal
import stat
import sys
import time
import zlib
from collections.abc import Callable, Iterator, Mapping

from .. import paths
from ..protocol.names import name_problem
from ..protocol.ports import ADMIN_PORT, CONTROL_PORT
from .embedded import EmbeddedSim
from .server import SimServer
from .store import StateWriter

IDLE_DEFAULT = 300.0  # seconds with no client before a background simulator exits
SAVE_INTERVAL = 0.25  # seconds between checks for a changed state to save
DEFAULT_PORT = 2502  # the control port `default` tries first: reports on 32001-32003, admin 32010
LOWEST_PORT = 1025
MAX_LOG = 1 << 20  # NAME.log past this while it runs moves to NAME.log.1 (one kept): 2 MiB at most
_SPAN = max(ADMIN_PORT, 30003) - CONTROL_PORT  # the highest shifted port is this far above


EPHEMERAL_RANGE = "/proc/sys/net/ipv4/ip_local_port_range"


def ephemeral_range(path: str = EPHEMERAL_RANGE) -> tuple[int, int]:
    """The ports the kernel may pick for outgoing connections (32768-60999 if unknown)."""
    try:
        with open(path) as fh:
            low, high = fh.read().split()[:2]
            return int(low), int(high)
    except (OSError, ValueError):
        return 32768, 60999


def ephemeral_start(path: str = EPHEMERAL_RANGE) -> int:
    """The first port the kernel may pick for outgoing connections (32768 if unknown)."""
    return ephemeral_range(path)[0]


def unsafe_port_message(port: int, option: str = "--port") -> str | None:
    """Why control port `port` is unsafe (one of its ports in the ephemeral range, where an
    outgoing connection or its TIME_WAIT socket can hold it), with the highest safe one; or None."""
    from ..protocol.ports import highest_safe_port, port_in_range

    low, high = ephemeral_range()
    hit = port_in_range(port, low, high)
    if hit is None:
        return None
    what, inside = hit
    safe = highest_safe_port(low)
    which = "its control port" if what == "control" else f"its {what} port {inside}"
    best = f"the highest safe {option} is {safe}, or {option} auto" if safe >= LOWEST_PORT else f"{option} auto"
    return (f"{option} {port} puts {which} in the kernel's ephemeral range {low}-{high} ({EPHEMERAL_RANGE}), "
            f"where outgoing connections take ports: {best}")


def candidate_ports(name: str, ephemeral: int | None = None) -> Iterator[int]:
    """Control ports to try for NAME, each with all its shifted ports below the ephemeral range:
    a fixed first choice per name (DEFAULT_PORT for `default`), then every 16th port onward."""
    high = (ephemeral or ephemeral_start()) - 1 - _SPAN
    if high < LOWEST_PORT:  # an unusual kernel setting: no such port exists; take any high one
        yield from range(40000, 65535 - _SPAN, 16)
        return
    span = high - LOWEST_PORT + 1
    first = DEFAULT_PORT if name == "default" else LOWEST_PORT + zlib.crc32(name.encode()) % span
    first = min(max(first, LOWEST_PORT), high)
    # 16 apart: the port sets of two candidates never overlap (they span 10 ports above 29499)
    for k in range(span // 16):
        yield LOWEST_PORT + (first - LOWEST_PORT + 16 * k) % span


def free_safe_port(bind: str = "127.0.0.1") -> int:
    """`sim serve --port auto`: the first control port below the ephemeral range whose whole port
    set can be bound now (another process may still take one before the server does)."""
    import socket

    from ..protocol.ports import shifted

    def free(port: int) -> bool:
        with socket.socket() as s:
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            try:
                s.bind((bind, port))
            except OSError:
                return False
        return True

    for port in candidate_ports(f"serve-{os.getpid()}"):
        if all(free(p) for p in (port, *shifted(port).values())):
            return port
    raise OSError("no free loopback port set below the ephemeral range")


class Keeper:
    """Saves the state while it changes, and stops the server when idle or asked to."""

    def __init__(self, server: SimServer, sim: EmbeddedSim, name: str, environ: Mapping[str, str],
                 idle: float | None):
        self.server, self.sim, self.name, self.idle = server, sim, name, idle
        self.record = paths.sim_file(environ, name, ".run")
        self.lock_path = paths.sim_file(environ, name, ".lock")
        self.log_path = paths.sim_file(environ, name, ".log")
        self.lock_fd: int | None = None
        self._writer = StateWriter()  # the sample lists compared and written once per change
        self._saved = self._snapshot()
        self._writing = False
        self._stopping = False

    def _snapshot(self) -> dict:
        d = self._writer.signature(self.sim.controller.s)
        d.pop("sim_time")  # it moves on even when nothing else does
        return d

    async def run(self) -> None:
        loop = asyncio.get_running_loop()
        while not self._stopping:
            await asyncio.sleep(SAVE_INTERVAL)
            rotate_log(self.log_path)
            ctl = self.server.controller
            ctl.advance()
            snap = self._snapshot()
            if snap != self._saved and not self._writing:
                self._saved, self._writing = snap, True
                text = self._writer.text(ctl.s)
                try:  # written off the loop: an fsync must not hold up the report streams
                    await loop.run_in_executor(None, paths.write_atomically, self.sim.path, text)
                except OSError as exc:
                    print(f"lite6: warning: cannot save {self.sim.path}: {exc}", flush=True)
                finally:
                    self._writing = False
            if self.server.clients() or not ctl._idle():
                self.server.last_client = time.monotonic()
            elif self.idle is not None and time.monotonic() - self.server.last_client >= self.idle:
                # a command starting a simulator holds the lock: it is about to connect, stay
                fd = paths.lock_file(self.lock_path, 0)
                if fd is not None:
                    print(f"lite6: simulator {self.name!r} idle for {self.idle:g} s; exiting", flush=True)
                    self.lock_fd = fd
                    self._stop_now()

    def stop(self) -> None:
        """Asked to stop (`lite6 sim stop`, a signal): under the lock, so that no command starting
        a simulator meanwhile sees this one half gone."""
        if self._stopping:
            return
        self._stopping = True
        asyncio.get_running_loop().create_task(self._stop_locked())

    async def _stop_locked(self) -> None:
        for _ in range(300):  # a command holds the lock for at most the start of a simulator
            self.lock_fd = paths.lock_file(self.lock_path, 0)
            if self.lock_fd is not None:
                break
            await asyncio.sleep(0.01)
        self._stop_now()

    def _stop_now(self) -> None:
        self._stopping = True
        self.server.request_stop()

    def finish(self) -> None:
        """After the server closed (state saved): remove the record if it is ours, release the lock."""
        if (paths.read_record(self.record) or {}).get("pid") == os.getpid():
            try:
                os.unlink(self.record)
            except FileNotFoundError:
                pass
        if self.lock_fd is not None:
            os.close(self.lock_fd)


def serve_named(name: str, environ: Mapping[str, str], *, speed: float | None = None,
                idle: float | None = None, bind: str = "127.0.0.1", port: int | None = None,
                ready_fd: int | None = None, say: Callable[[str], None] = print) -> None:
    """Serve the arm NAME until stopped or idle. `ready_fd`: a pipe from the command that started
    this one, told "warning: ..." lines and then "ready PORT" once the record is written (a
    foreground run checks itself, under the lock, that NAME is not served already)."""
    problem = name_problem(name)
    if problem is not None:  # before any file of it (lock, log, record) is made
        raise ValueError(f"bad simulator name {name!r}: it {problem}")
    warnings: list[str] = []
    record = paths.sim_file(environ, name, ".run")
    lock = None
    if ready_fd is None:
        lock = paths.lock_file(paths.sim_file(environ, name, ".lock"), 15)
        if lock is None:
            raise RuntimeError(f"another command is starting simulator {name!r}")
        other = paths.read_record(record)
        if other is not None and paths.process_alive(int(other["pid"])):
            os.close(lock)
            raise RuntimeError(f"simulator {name!r} already runs (pid {int(other['pid'])}, "
                               f"port {int(other['port'])}); `lite6 sim stop {name}` first")
    sim = EmbeddedSim(name, speed=speed, environ=environ, warn=warnings.append)
    ctl = sim.controller
    if ctl.s.state == 1:  # saved while moving: the motion ended with the process that ran it
        ctl.s.state = 2
    for w in warnings:
        say(f"lite6: warning: {w}")

    async def main() -> None:
        server = None
        for candidate in ([port] if port else candidate_ports(name)):
            attempt = SimServer(ctl, bind, candidate, on_stop=lambda _c: sim.save())
            try:
                await attempt.start()
            except OSError as exc:
                ctl.listeners.remove(attempt._on_change)
                if port:
                    raise OSError(f"cannot listen on {bind}:{port}: {exc.strerror or exc}") from None
                continue
            server = attempt
            break
        if server is None:
            raise OSError("no free loopback port set below the ephemeral range")
        keeper = Keeper(server, sim, name, environ, idle)
        server.stop_requested = keeper.stop
        loop = asyncio.get_running_loop()
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
            loop.add_signal_handler(sig, keeper.stop)
        paths.write_atomically(record, paths.format_record({
            "pid": os.getpid(), "port": server.port, "started": round(server.started, 3),
            "speed": server.speed, "idle": idle if idle is not None else 0,
            "token": server.admin_token or ""}))
        if lock is not None:
            os.close(lock)
        say(server.describe() + f" as simulator {name!r}")
        if ready_fd is not None:
            _tell(ready_fd, "".join(f"warning: {w}\n" for w in warnings) + f"ready {server.port}\n")
        task = loop.create_task(keeper.run())
        try:
            await server.serve_until_stopped()
        finally:
            task.cancel()
            keeper.finish()
            say(f"lite6: simulator {name!r} stopped; state saved in {sim.path}")

    try:
        asyncio.run(main())
    finally:
        if ready_fd is not None:
            try:
                os.close(ready_fd)
            except OSError:
                pass


def rotate_log(path: str, limit: int = MAX_LOG) -> bool:
    """When this process's stderr is the file at `path` (app/simhost.py opens NAME.log so) and it
    has grown past `limit`: move it to PATH.1 (replacing the one before) and write on in a fresh
    PATH (0600), stdout too if it went there. True when it rotated."""
    try:
        err, disk = os.fstat(2), os.stat(path)
    except OSError:
        return False
    if not stat.S_ISREG(err.st_mode) or (err.st_dev, err.st_ino) != (disk.st_dev, disk.st_ino) \
            or err.st_size <= limit:
        return False
    try:
        out = os.fstat(1)
        also_out = (out.st_dev, out.st_ino) == (err.st_dev, err.st_ino)
    except OSError:
        also_out = False
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    try:
        os.replace(path, path + ".1")
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o600)
    except OSError:
        return False
    os.dup2(fd, 2)
    if also_out:
        os.dup2(fd, 1)
    os.close(fd)
    return True


def _tell(fd: int, text: str) -> None:
    try:
        os.write(fd, text.encode())
        os.close(fd)
    except OSError:  # the command that started this one is gone; serve anyway
        pass
