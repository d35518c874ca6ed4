"""The shell session: every line run through the Click tree, on one connection (repl/link.py).

A line is the same command as on the command line without `lite6`; it runs
through `lite6cli.cli.main.run`, so parsing, errors and exit codes are the
one-off command's. Whatever happens in a line (bad quoting, an unknown
command, a controller error, a bug) is printed and the session carries on.
"""

from __future__ import annotations

import contextlib
import shlex
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any

from ..app.env import Environment
from ..app.output import print_error
from ..errors import EXIT_CONNECTION, EXIT_INTERRUPTED, EXIT_OTHER, EXIT_USAGE, Lite6Error
from .lineenv import LineEnvironment
from .link import Link
from .paths import poses_path
from .poses import PoseStore

if TYPE_CHECKING:
    from ..client.arm import Arm
    from .recorder import Recorder

EXIT_WORDS = ("exit", "quit")
# the line's environ must not override what the session decided (`:units`, `--timeout` on `shell`)
_SESSION_VARS = ("LITE6_RADIANS", "LITE6_TIMEOUT", "LITE6_JSON")


class ExitShell(Exception):
    def __init__(self, code: int = 0):
        super().__init__(code)
        self.code = code


class ShellSession:
    def __init__(self, env: Environment, *, interactive: bool = False):
        self.base = env
        self.stdout, self.stderr = env.stdout, env.stderr
        self.interactive = interactive
        self.json = env.json
        self.radians = env.radians
        self.dry_run = env.dry_run
        self.poses = PoseStore(poses_path(env.environ), env.warn)
        self.recorder: Recorder | None = None
        self.trajectories: set[str] = set()
        self.notify: Callable[[str], None] = self.say  # the app replaces it while a prompt is shown
        self.running: Callable[[], contextlib.AbstractContextManager[Any]] = contextlib.nullcontext
        self.link = Link(env, lambda message: self.notify(message))
        self.stop_key_name = "F2"
        self.cycle_key_name: str | None = None  # a recipe's stop at the end of its cycle (a terminal only)

    # -- messages --------------------------------------------------------------------------
    def say(self, message: str) -> None:
        """Progress and notices: stderr, like every command's."""
        self.stderr.write(message + "\n")
        self.stderr.flush()

    def error(self, message: str, hint: str | None = None, kind: str = "error") -> None:
        print_error(self.line_env(), kind, message, hint)

    # -- the connection (repl/link.py) ---------------------------------------------------------
    def connect(self) -> Arm | None:
        """Open the session's connection now (at start); a failure is printed, not fatal."""
        try:
            return self.link.arm()
        except Lite6Error as exc:
            self.error(str(exc), "the shell starts anyway; each command tries to connect again", exc.kind)
            return None

    def close(self) -> None:
        if self.recorder is not None:
            from .recorder import finish_recording

            try:
                finish_recording(self, reason="the shell ended")
            except Lite6Error as exc:
                self.error(str(exc), "the recording is lost", exc.kind)
        self.link.close(self.error)

    # -- lines -----------------------------------------------------------------------------------
    def line_env(self) -> LineEnvironment:
        base = self.base
        environ = {k: v for k, v in base.environ.items() if k not in _SESSION_VARS}
        config = {**base.config, "radians": self.radians, "json": self.json, "timeout": base.timeout}
        return LineEnvironment(stdout=self.stdout, stderr=self.stderr, environ=environ, json=self.json,
                               stdout_isatty=base.stdout_isatty and self.interactive,
                               stderr_isatty=base.stderr_isatty and self.interactive,
                               radians=self.radians, timeout=base.timeout, _config=config, shell=self)

    def execute(self, line: str) -> int:
        """Run one line (a tree command or a :meta-command); the exit code it would have had."""
        text = line.strip()
        if not text or text.startswith("#"):
            return 0
        if text.startswith(":"):
            from .meta import run_meta

            return run_meta(self, text)
        try:
            args = shlex.split(text, comments=True)
        except ValueError as exc:
            self.error(f"bad quoting: {exc}", "close the quote, or escape it with a backslash", "usage")
            return EXIT_USAGE
        if args and args[0] == "lite6":  # pasted from a terminal
            args = args[1:]
        if not args:
            return 0
        if args[0] in EXIT_WORDS:
            raise ExitShell(_exit_code(args))
        if args[0] in ("help", "?"):
            if len(args) == 1:
                from .meta import run_meta

                return run_meta(self, ":help")
            args = [*args[1:], "--help"]
        return self.run_tree(args)

    def run_tree(self, args: list[str], *,
                 record: bool | Callable[[LineEnvironment], None] = True) -> int:
        """Dispatch through the Click tree with the one-off command's error handling."""
        from ..cli.main import run

        env = self.line_env()
        if self.link.lost is not None:
            with contextlib.suppress(Lite6Error):
                self.link.arm()  # reconnect first, with its message; if that fails the command says why
        with self.running():
            try:
                code = run(list(args), env)
            except Exception as exc:  # a bug in a command must not end the session
                print_error(env, "internal", f"internal error: {type(exc).__name__}: {exc}",
                            "this is a bug in lite6; the shell carries on")
                code = EXIT_OTHER
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else EXIT_OTHER
        if code == 0:
            self._remember(env)
            if callable(record):
                record(env)
            elif record and self.recorder is not None:
                self.recorder.note(self, env)
        elif code == EXIT_CONNECTION:
            self.link.check()
        elif code == EXIT_INTERRUPTED:
            self.link.stop_if_moving()
        elif code > 128:  # SIGTERM, SIGHUP, a closed stdout: the shell ends as a one-off command would
            self.link.stop_if_moving()
            raise ExitShell(code)
        return code

    def _remember(self, env: LineEnvironment) -> None:
        if env.invoked and env.invoked[0] in ("lite6 traj save", "lite6 traj load"):
            self.trajectories.add(str(env.invoked[1].get("name")))

    def where(self) -> tuple[list[float], list[float]]:
        """Current joints (deg) and pose (mm, deg) of the held arm."""
        import math

        arm = self.link.arm()
        joints = [math.degrees(v) for v in arm.joints()]
        p = arm.pose()
        return joints, [*p[:3], *(math.degrees(v) for v in p[3:])]

    def trajectory_names(self) -> list[str]:
        return sorted(self.trajectories)

    @contextlib.contextmanager
    def recording_paused(self) -> Iterator[None]:
        rec, self.recorder = self.recorder, None
        try:
            yield
        finally:
            if self.recorder is None:
                self.recorder = rec


def _exit_code(args: list[str]) -> int:
    if len(args) > 1 and args[1].lstrip("-").isdigit():
        return int(args[1]) & 0xFF
    return 0
