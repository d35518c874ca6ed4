"""The one environment object every command receives (streams, terminal, output mode)."""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TextIO

TRUE_WORDS = ("1", "true", "yes", "on")


def env_flag(environ: Mapping[str, str], name: str) -> bool:
    return environ.get(name, "").strip().lower() in TRUE_WORDS


@dataclass
class Environment:
    stdout: TextIO = field(default_factory=lambda: sys.stdout)
    stderr: TextIO = field(default_factory=lambda: sys.stderr)
    environ: Mapping[str, str] = field(default_factory=lambda: os.environ)
    json: bool = False
    stdout_isatty: bool = False
    stderr_isatty: bool = False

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


def _isatty(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False
