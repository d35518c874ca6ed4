"""Shell tests run in-process against the embedded simulator, with prompt-toolkit's pipe input."""

from __future__ import annotations

import io
import os
import threading
import time
from collections.abc import Callable

import pytest

from lite6cli.app.env import Environment
from lite6cli.repl.session import ShellSession

from ..cli.conftest import served  # noqa: F401  (a `lite6 sim serve` on a free loopback port)


class Shell:
    """A session with captured output, and ways to drive it."""

    def __init__(self, environ: dict[str, str], interactive: bool = False, **env_fields):
        self.env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=environ, **env_fields)
        self.session = ShellSession(self.env, interactive=interactive)

    @property
    def out(self) -> str:
        return self.env.stdout.getvalue()

    @property
    def err(self) -> str:
        return self.env.stderr.getvalue()

    def take(self) -> tuple[str, str]:
        """Output so far (and forget it)."""
        out, err = self.out, self.err
        for stream in (self.env.stdout, self.env.stderr):
            stream.seek(0)
            stream.truncate()
        return out, err

    def __call__(self, line: str) -> int:
        return self.session.execute(line)

    def interact(self, keys: str, *, later: list[tuple[float | Callable[[], bool], str]] = (),
                 status: bool = True, during: Callable[[], None] | None = None) -> int:
        """Type `keys` at the prompt, then each `later` chunk after its delay or once its condition
        holds (polled; a condition not met in 30 s fails the test); the shell's exit code."""
        from prompt_toolkit.input import create_pipe_input
        from prompt_toolkit.output import DummyOutput

        from lite6cli.repl.app import run_interactive

        self.session.interactive = True
        with create_pipe_input() as pipe:
            pipe.send_text(keys)

            unmet: list[str] = []

            def feed() -> None:
                for when, text in later:
                    if callable(when):
                        deadline = time.monotonic() + 30
                        while not when():
                            if time.monotonic() > deadline:
                                unmet.append(text)
                                break
                            time.sleep(0.005)
                    else:
                        time.sleep(when)
                    pipe.send_text(text)

            feeder = threading.Thread(target=feed, daemon=True)
            feeder.start()
            code = run_interactive(self.session, pt_input=pipe, pt_output=DummyOutput(), status=status)
            feeder.join(5)
        assert not unmet, f"the condition before {unmet[0]!r} never held"
        return code

    def close(self) -> None:
        self.session.close()


@pytest.fixture
def environ(tmp_path, monkeypatch) -> dict[str, str]:
    """A private state home (simulator, history, poses); motion 50x faster than real time."""
    for name in list(os.environ):
        if name.startswith("LITE6_"):
            monkeypatch.delenv(name)  # Click reads LITE6_ROBOT from the process environment
    return {"XDG_STATE_HOME": str(tmp_path / "state"), "XDG_CONFIG_HOME": str(tmp_path / "config"),
            "LITE6_SIM_SPEED": "50", "HOME": str(tmp_path),
            "LITE6_SIM_INPROCESS": "1"}  # the background simulator has its own tests (tests/sim/test_daemon.py)


@pytest.fixture
def shell(environ):
    s = Shell(environ)
    yield s
    s.close()
