from __future__ import annotations

import subprocess

import pytest

from ..helpers import private_env, run_lite6, serving
from ..standin import StandIn


@pytest.fixture
def lite6_env(tmp_path):
    """A private simulator state and config home; motion 50x faster than real time."""
    return private_env(tmp_path, sim_speed=50)


@pytest.fixture
def lite6(lite6_env):
    def run(*args: str, env: dict | None = None, timeout: float = 60) -> subprocess.CompletedProcess:
        return run_lite6(args, {**lite6_env, **(env or {})}, timeout=timeout)

    return run


@pytest.fixture
def standin():
    s = StandIn()
    yield s
    s.close()


@pytest.fixture
def served():
    with serving(50) as thread:
        yield thread
