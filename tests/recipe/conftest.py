from __future__ import annotations

import json
import subprocess
import textwrap
from pathlib import Path

import pytest

from ..helpers import private_env, run_lite6, serving
from ..inprocess import invoke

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
    return private_env(tmp_path, sim_speed=200)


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
        return run_lite6(args, recipe_env, input=input, timeout=timeout, cwd=ROOT)

    return run


@pytest.fixture
def served():
    """A simulator on loopback TCP, 100x faster than real time."""
    with serving(100) as thread:
        yield thread


@pytest.fixture
def slow_sim():
    """A simulator on loopback TCP at 5x real time: moves long enough to interrupt."""
    with serving(5) as thread:
        yield thread


def events(stdout: str) -> list[dict]:
    return [json.loads(line) for line in stdout.splitlines() if line.strip()]
