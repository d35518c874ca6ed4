"""docs/API.md (and README.md): every Python block runs on the simulator; its exit-code table is lite6.EXIT_CODES."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest

import lite6cli as lite6

from ..helpers import ROOT, private_env

API = ROOT / "docs/API.md"
BLOCK = re.compile(r"^```python\n(.*?)^```", re.M | re.S)


def blocks() -> list[str]:
    """The Python blocks of docs/API.md, then README.md's."""
    return BLOCK.findall(API.read_text()) + BLOCK.findall((ROOT / "README.md").read_text())


def test_blocks_found():
    assert len(blocks()) >= 8


@pytest.mark.parametrize("index", range(len(blocks())))
def test_block_runs(index, tmp_path):
    script = tmp_path / "block.py"
    script.write_text(blocks()[index])
    (tmp_path / "recipes").symlink_to(ROOT / "recipes")
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, cwd=tmp_path,
                         env=private_env(tmp_path, sim_speed=100), timeout=180)
    assert out.returncode == 0, out.stdout + out.stderr


def test_the_exit_code_table_is_exit_codes():
    rows = re.findall(r"^\| `lite6\.(\w+)` \| (\d+) \|", API.read_text(), re.M)
    assert {getattr(lite6, name): int(code) for name, code in rows} == lite6.EXIT_CODES


def test_readme_links_the_api():
    assert "docs/API.md" in (ROOT / "README.md").read_text()
