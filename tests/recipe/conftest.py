from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from lite6cli.sim.controller import Controller
from lite6cli.sim.server import ServerThread, SimServer

from ..cli.inprocess import invoke
from ..ports import free_control_port

ROOT = Path(__file__).resolve().parents[2]
RECIPES = ROOT / "recipes"


@pytest.fixture
def write(tmp_path, monkeypatch):
    """write("name.yaml", text) in a private working directory; file names in errors stay short."""
    monkeypatch.chdir(tmp_path)

    def put(name: str, text: str) -> Path:
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text).lstrip("\n"))
        return path

    return put


@pytest.fixture
def recipe_env(tmp_path):
    """Private simulator state and config; motion 200x faster than real time."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    env.update(XDG_STATE_HOME=str(tmp_path / "state"), XDG_CONFIG_HOME=str(tmp_path / "config"),
               LITE6_SIM_SPEED="200")
    return env


@pytest.fixture
def cli(recipe_env):
    """Run `lite6 ARGS` in-process; (exit code, stdout, stderr)."""
    def run(*args: str, env: dict | None = None) -> tuple[int, str, str]:
        result, e = invoke(list(args), {**recipe_env, **(env or {})})
        assert result.exception is None, result.exception
        return result.exit_code, e.stdout.getvalue(), e.stderr.getvalue()

    return run


@pytest.fixture
def lite6(recipe_env):
    def run(*args: str, input: str | None = None, timeout: float = 60) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "lite6cli", *args], capture_output=True, text=True,
                              env=recipe_env, input=input, timeout=timeout, cwd=ROOT)

    return run


def _served(speed: float):
    port = free_control_port()
    thread = ServerThread(SimServer(Controller(speed=speed), port=port)).start()
    thread.target = f"tcp://127.0.0.1:{port}"
    return thread


@pytest.fixture
def served():
    """A simulator on loopback TCP, 100x faster than real time."""
    thread = _served(100)
    yield thread
    thread.stop()


@pytest.fixture
def slow_sim():
    """A simulator on loopback TCP at 5x real time: moves long enough to interrupt."""
    thread = _served(5)
    yield thread
    thread.stop()


def events(stdout: str) -> list[dict]:
    return [json.loads(line) for line in stdout.splitlines() if line.strip()]
