"""The one environment object every command receives: streams, terminal, options, the arm."""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, TextIO

if TYPE_CHECKING:
    from ..client.arm import Arm

TRUE_WORDS = ("1", "true", "yes", "on")
DEFAULT_TIMEOUT = 3.0


def env_flag(environ: Mapping[str, str], name: str) -> bool:
    return environ.get(name, "").strip().lower() in TRUE_WORDS


@dataclass
class Environment:
    """Streams, terminal facts and global options of one command run."""

    stdout: TextIO = field(default_factory=lambda: sys.stdout)
    stderr: TextIO = field(default_factory=lambda: sys.stderr)
    environ: Mapping[str, str] = field(default_factory=lambda: os.environ)
    json: bool = False
    stdout_isatty: bool = False
    stderr_isatty: bool = False
    robot: str | None = None
    radians: bool = False
    timeout: float = DEFAULT_TIMEOUT
    trace: bool = False
    dry_run: bool = False
    verbose: int = 0
    _config: dict[str, Any] | None = None
    _arm: Arm | None = None

    @classmethod
    def from_os(cls, argv: list[str] | None = None) -> Environment:
        env = cls()
        env.stdout_isatty = _isatty(env.stdout)
        env.stderr_isatty = _isatty(env.stderr)
        args = sys.argv[1:] if argv is None else argv
        # known before parsing, so that even usage errors come out as JSON
        env.json = env_flag(env.environ, "LITE6_JSON") or "--json" in args
        return env

    @property
    def color(self) -> bool:
        """Pretty (rich) output: only on a terminal, and never when NO_COLOR is set."""
        return self.stdout_isatty and "NO_COLOR" not in self.environ and not self.json

    @property
    def config(self) -> dict[str, Any]:
        if self._config is None:
            from .config import load_config

            self._config = load_config(self.environ, self.warn)
        return self._config

    def warn(self, message: str) -> None:
        self.stderr.write(f"lite6: warning: {message}\n")

    def info(self, message: str) -> None:
        """Progress and logs: stderr, never stdout."""
        self.stderr.write(message + "\n")

    def arm(self) -> Arm:
        """The connected arm (opened on first use, closed when the command ends)."""
        if self._arm is None:
            from .session import open_arm

            self._arm = open_arm(self)
        return self._arm

    def shared_simulator(self, name: str) -> Any:
        """An embedded simulator already held open under `name` (the shell's), else None."""
        return None

    def close(self) -> None:
        if self._arm is not None:
            arm, self._arm = self._arm, None
            arm.conn.close()


def _isatty(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False
