"""Shell completion: scripts generated from the tree (drift-tested) and live completion results."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from lite6cli.cli.commands.completion import SHELLS, script

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("shell", sorted(SHELLS))
def test_committed_scripts_match_the_generator(shell):
    committed = (ROOT / "completions" / SHELLS[shell]).read_text()
    assert committed == script(shell), "regenerate: python -m lite6cli.cli.commands.completion completions"


@pytest.mark.parametrize("shell", sorted(SHELLS))
def test_completion_command_prints_the_script(shell):
    r = subprocess.run([sys.executable, "-m", "lite6cli", "completion", shell], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout == script(shell)


def complete(words: str) -> list[str]:
    """What bash completion gets back for the partial command line `words`."""
    parts = words.split(" ")
    env = {**os.environ, "_LITE6_COMPLETE": "bash_complete", "COMP_WORDS": words, "COMP_CWORD": str(len(parts) - 1)}
    r = subprocess.run([sys.executable, "-m", "lite6cli"], capture_output=True, text=True, env=env, timeout=30)
    return [line.split(",", 1)[1] for line in r.stdout.splitlines() if "," in line]


def test_completes_subcommands():
    assert {"move", "mode", "monitor"} <= set(complete("lite6 mo"))


def test_completes_nested_subcommands_and_choices():
    assert set(complete("lite6 move ")) >= {"joint", "line", "home", "circle", "arc"}
    assert set(complete("lite6 mode set ")) == {"position", "servo", "teach", "joint-velocity",
                                                "cartesian-velocity", "joint-online", "cartesian-online"}
    assert set(complete("lite6 state set ")) == {"ready", "pause", "stop", "decelerate"}


def test_completes_options():
    assert {"--speed", "--acc", "--radius", "--relative", "--tool", "--axis-angle"} <= set(complete("lite6 move line --"))


def test_completes_register_names():
    got = set(complete("lite6 registers move_"))
    assert {"move_line", "move_joint", "move_home", "move_circle"} <= got
    assert "move_servoj" in set(complete("lite6 proto move_s"))
