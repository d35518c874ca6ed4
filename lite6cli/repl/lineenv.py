"""The environment one shell line runs in: a fresh `Environment` that borrows the session's arm.

Each line gets its own Environment (so `--json`, `--radians`, `--timeout`,
`--trace`, `-v` or `--dry-run` typed on one line last for that line only), but
`arm()` hands out the connection the session holds, and `close()` at the end of
the line leaves it open. A `--dry-run` line opens (and closes) its own, which
connects to nothing.

The target is the session's and no line can change it: `-r/--robot` naming
another arm is refused, and LITE6_ROBOT (which Click reads again for every
line) is ignored, so every line drives the arm the prompt names.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..app.env import Environment
from ..errors import BadInput

if TYPE_CHECKING:
    from ..client.arm import Arm
    from .session import ShellSession


class LineEnvironment(Environment):
    arm_outlives_command = True  # the shell holds its arm between lines

    def __init__(self, *, shell: ShellSession | None = None, **fields: Any):
        super().__init__(**fields)
        self.shell = shell
        if shell is not None:
            self.cycle_key = shell.cycle_key_name  # `run` names it on its progress line
        # (command path, parameters) of the command that asked for the arm: what the recorder writes down
        self.invoked: tuple[str, dict[str, Any]] | None = None
        self._own = False
        self._saved: tuple[Any, float] | None = None

    def apply_options(self, robot: str | None = None, radians: bool | None = None,
                      timeout: float | None = None, trace: bool = False, dry_run: bool = False,
                      verbose: int = 0, scene: str | None = None) -> None:
        shell = self.shell
        if shell is not None:
            if _typed("robot") and robot is not None and not shell.link.is_own_target(robot):
                raise BadInput(f"-r/--robot cannot change the target inside the shell "
                               f"(it runs on {shell.link.describe_target()})",
                               f"leave the shell and start `lite6 -r {robot} shell` for that arm")
            robot = shell.base.robot
            scene = scene or shell.base.scene_option  # `lite6 --scene F shell`: every line's scene
        super().apply_options(robot, radians, timeout, trace, dry_run, verbose, scene)

    def arm(self) -> Arm:
        if self._arm is None:
            self._note_invocation()
            shell = self.shell
            if shell is None or not shell.link.can_share(self):
                self._own = True
                return super().arm()
            arm = shell.link.arm()
            self._saved = (arm.conn.tracer, arm.conn.timeout)
            if self.trace and arm.conn.tracer is None:
                from ..app.connect import trace_printer

                arm.conn.tracer = trace_printer(self)
            arm.conn.timeout = self.timeout
            arm.reset_flags()  # as for a one-off command: its own first request sets the baseline
            self.name_command(arm)
            self._arm = arm
        return self._arm

    def reconnect(self) -> Arm:
        """A new connection: for the shell's shared arm, the shell reconnects (and says so)."""
        if self._own or self.shell is None or self._arm is None:
            return super().reconnect()
        self.shell.link.mark_lost("the connection failed during a command")
        self._arm = None
        return self.arm()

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


def _typed(name: str) -> bool:
    """Was the global option `name` typed on the line (not taken from its environment variable)?"""
    import click
    from click.core import ParameterSource

    ctx = click.get_current_context(silent=True)
    return ctx is not None and ctx.get_parameter_source(name) is ParameterSource.COMMANDLINE
