"""Layering and start-up contracts: the codec is pure, `--help` stays light, CI runs README's command."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("numpy", "rich", "click", "prompt_toolkit", "yaml", "socket")


def imported_modules(code: str) -> set[str]:
    r = subprocess.run([sys.executable, "-X", "importtime", "-c", code], capture_output=True, text=True,
                       cwd=ROOT, timeout=60)
    assert r.returncode == 0, r.stderr
    names = set()
    for line in r.stderr.splitlines():
        m = re.match(r"import time:\s+\d+ \|\s+\d+ \|(\s*)(\S+)", line)
        if m:
            names.add(m.group(2).split(".")[0])
    return names


def test_protocol_imports_nothing_heavy():
    mods = imported_modules("import lite6cli.protocol, lite6cli.protocol.describe")
    assert "lite6cli" in mods  # the measurement works
    assert not mods & set(HEAVY), mods & set(HEAVY)


def startup_modules(*args: str) -> set[str]:
    code = f"import sys; sys.argv=['lite6', *{list(args)!r}]; from lite6cli.cli import main; main()"
    r = subprocess.run([sys.executable, "-X", "importtime", "-c", code], capture_output=True, text=True,
                       cwd=ROOT, timeout=60)
    assert r.returncode == 0
    return {m.group(1).split(".")[0] for m in re.finditer(r"\|\s*([\w.]+)\s*$", r.stderr, re.M)}


def test_help_imports_click_but_nothing_heavy():
    mods = startup_modules("--help")
    assert "click" in mods
    assert not mods & {"numpy", "rich", "prompt_toolkit", "yaml"}


def test_version_does_not_even_import_click():
    mods = startup_modules("--version")
    assert "lite6cli" in mods and "click" not in mods


def _readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    section = re.search(r"#+\s*Quick start.*?\n(.*?)(?=\n#+\s|\Z)", text, re.S | re.I).group(1)
    blocks = re.findall(r"```[a-z]*\n(.*?)```", section, re.S)
    return [ln.strip() for b in blocks for ln in b.splitlines() if ln.strip() and not ln.startswith("#")]


def test_readme_quick_start_is_two_commands_and_ci_runs_the_second():
    cmds = _readme_commands()
    assert len(cmds) == 2
    assert "pytest" in cmds[1]
    ci = [ln.strip() for ln in (ROOT / ".ci" / "run").read_text().splitlines()
          if ln.strip() and not ln.lstrip().startswith("#")]
    assert cmds[1] in ci
