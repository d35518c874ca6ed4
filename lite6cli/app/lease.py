"""A lease per arm on this host: one lite6 process moves an arm at a time (docs/AUTOMATION.md §3).

A command that moves the arm takes an exclusive flock on a 0600 file under the state folder,
`leases/<serial or target>.lease`, before its first motion request, and holds it until its
connection closes (the shell: until it exits). A second mover is refused (exit 1) with the
holder's pid and command, or waits `--wait-lease SECONDS` for it. Reading never takes it.
Two arms are told apart by serial when the inventory gives one, else by target.
"""

from __future__ import annotations

import os

from ..errors import Lite6Error

TYPE_CHECKING = False
if TYPE_CHECKING:
    from collections.abc import Callable

    from ..client.arm import Arm
    from .env import Environment


class LeaseHeld(Lite6Error):
    kind = "lease"


def lease_path(environ, key: str) -> str:
    from ..paths import state_dir

    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in key).lstrip(".") or "arm"
    return os.path.join(state_dir(environ, "leases"), f"{safe}.lease")


def holder(path: str) -> str:
    """Who holds the lease, as its holder wrote it: "pid N: COMMAND"."""
    try:
        with open(path, encoding="utf-8") as f:
            pid, _, command = f.read().partition("\n")
    except OSError:
        return "another process"
    return f"pid {pid.strip() or '?'}: {command.strip() or '?'}"


def take(environ, key: str, wait: float, command: str) -> int:
    """The lease's descriptor (close it to release), or LeaseHeld naming its holder."""
    import sys

    from ..paths import lock_file

    path = lease_path(environ, key)
    fd = lock_file(path, wait)
    if fd is None:
        raise LeaseHeld(f"{key} is being moved by another lite6 process ({holder(path)}): nothing was sent",
                        hint="wait for it, or give --wait-lease SECONDS")
    os.ftruncate(fd, 0)
    os.lseek(fd, 0, 0)
    os.write(fd, f"{os.getpid()}\n{command or ' '.join(['lite6', *sys.argv[1:]])}\n".encode())
    return fd


def lease_guard(env: Environment, arm: Arm, serial: str | None) -> Callable[[], None]:
    """Called before each motion request: takes the arm's lease on the first, and releases it
    when the connection closes."""
    key = serial or str(arm.target)
    held: list[int] = []

    def before_motion() -> None:
        if held:
            return
        held.append(take(env.environ, key, env.wait_lease, arm.command and f"lite6 {arm.command}" or ""))
        close = arm.conn.close

        def close_and_release() -> None:
            try:
                close()
            finally:
                while held:
                    os.close(held.pop())

        arm.conn.close = close_and_release  # type: ignore[method-assign]

    return before_motion
