"""The environment one shell line runs in: a fresh `Environment` that borrows the session's arm.

Each line gets its own Environment (so `--json` or `--radians` typed on one
line last for that line only), but `arm()` hands out the connection the
session holds, and `close()` at the end of the line leaves it open. A line
that asks for something the held connection is not (`-r OTHER`, `--dry-run`)
opens, and closes, its own.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..app.env import Environment

if TYPE_CHECKING:
    from ..client.arm import Arm
    from ..sim.embedded import EmbeddedSim
    from .session import ShellSession


class LineEnvironment(Environment):
    def __init__(self, *, shell: ShellSession | None = None, **fields: Any):
        super().__init__(**fields)
        self.shell = shell
        # (command path, parameters) of the command that asked for the arm: what the recorder writes down
        self.invoked: tuple[str, dict[str, Any]] | None = None
        self._own = False
        self._saved: tuple[Any, float] | None = None

    def arm(self) -> Arm:
        if self._arm is None:
            self._note_invocation()
            shell = self.shell
            if shell is None or not shell.can_share(self):
                self._own = True
                return super().arm()
            arm = shell.arm()
            self._saved = (arm.conn.tracer, arm.conn.timeout)
            if self.trace and arm.conn.tracer is None:
                from ..app.connect import trace_printer

                arm.conn.tracer = trace_printer(self)
            arm.conn.timeout = self.timeout
            arm.reset_flags()  # as for a one-off command: its own first request sets the baseline
            self._arm = arm
        return self._arm

    def shared_simulator(self, name: str) -> EmbeddedSim | None:
        sim = self.shell.held_simulator() if self.shell is not None else None
        return sim if sim is not None and sim.name == name else None

    def _note_invocation(self) -> None:
        import click

        ctx = click.get_current_context(silent=True)
        if ctx is not None:
            self.invoked = (ctx.command_path, dict(ctx.params))

    def close(self) -> None:
        if self._own:
            super().close()
            return
        if self._arm is not None and self._saved is not None:
            self._arm.conn.tracer, self._arm.conn.timeout = self._saved
        self._arm = None
