from __future__ import annotations

import os
import subprocess
import sys

import pytest

from lite6cli.sim.controller import Controller
from lite6cli.sim.server import ServerThread, SimServer

from ..ports import free_control_port
from .standin import StandIn


@pytest.fixture
def lite6_env(tmp_path):
    """A private simulator state and config home; motion 50x faster than real time."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    env.update(XDG_STATE_HOME=str(tmp_path / "state"), XDG_CONFIG_HOME=str(tmp_path / "config"),
               LITE6_SIM_SPEED="50")
    return env


@pytest.fixture
def lite6(lite6_env):
    def run(*args: str, env: dict | None = None, timeout: float = 60) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "lite6cli", *args], capture_output=True, text=True,
                              env={**lite6_env, **(env or {})}, timeout=timeout)

    return run


@pytest.fixture
def standin():
    s = StandIn()
    yield s
    s.close()


@pytest.fixture
def served():
    port = free_control_port()
    thread = ServerThread(SimServer(Controller(speed=50), port=port)).start()
    thread.target = f"tcp://127.0.0.1:{port}"
    yield thread
    thread.stop()
