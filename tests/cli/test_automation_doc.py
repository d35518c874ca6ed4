"""docs/AUTOMATION.md: its inventory is one lite6 reads, and every example in it runs (each arm
an in-process simulator, sim://NAME, with private state and fast motion)."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from lite6cli.app.inventory import load
from lite6cli.sim.store import serials_for

from ..helpers import ROOT, private_env, run_lite6

DOC = ROOT / "docs/AUTOMATION.md"


def inventory_block() -> str:
    return re.search(r"```yaml\n(.*?)```", DOC.read_text(), re.DOTALL).group(1)


def named_block(name: str) -> str:
    """The YAML block whose first line is `# NAME: ...` (the arm configuration, the Ansible files)."""
    return re.search(rf"```yaml\n(# {re.escape(name)}:.*?)```", DOC.read_text(), re.DOTALL).group(1)


def examples() -> list[str]:
    out, block = [], False
    for line in DOC.read_text().splitlines():
        if line.startswith("```"):
            block = not block
        elif block and line.strip().startswith("lite6 "):
            out.append(line.strip())
    return out


@pytest.fixture(scope="module")
def cell(tmp_path_factory) -> tuple[Path, dict[str, str]]:
    where = tmp_path_factory.mktemp("automation")
    (where / "lab.yaml").write_text(inventory_block())
    (where / "arm.yaml").write_text(named_block("arm.yaml"))
    (where / "recipes").symlink_to(ROOT / "recipes")
    return where, private_env(where, sim_speed=50)


def test_the_inventory_is_read_and_its_serial_is_the_simulators(cell) -> None:
    where, _env = cell
    inv = load(str(where / "lab.yaml"))
    assert [h.name for h in inv.select("@cell")] == ["left", "right"]
    assert inv.hosts["left"].serial == serials_for("left")[0]
    assert inv.hosts["right"].vars["lite6_payload"] == 0.5
    assert len(examples()) >= 8


@pytest.mark.parametrize("line", examples())
def test_example_runs(cell, line: str) -> None:
    where, env = cell
    # every example from enabled arms, whichever ran before it (under -n, on another worker)
    assert run_lite6(["-i", "lab.yaml", "-r", "@cell", "enable"], env, cwd=where).returncode == 0
    if re.match(r"lite6 job (wait|status|stop) ", line):  # §5: a job to look at, on this worker too
        started = run_lite6(["-i", "lab.yaml", "-r", "left", "run", "recipes/pick_and_place.yaml", "--detach"],
                            env, cwd=where)
        assert started.returncode == 0, started.stderr
    r = run_lite6(shlex.split(line)[1:], env, cwd=where)
    assert r.returncode == 0, (line, r.stdout[-2000:], r.stderr[-2000:])
    if "--detach" in line or line.startswith("lite6 job"):  # no job outlives the test
        running = run_lite6(["job", "list", "--running", "--ids"], env, cwd=where).stdout.split()
        assert not running or run_lite6(["job", "wait", *running, "--timeout", "120"], env, cwd=where).returncode == 0
    if "-r @cell" in line and "--json" not in line:
        assert "RECAP" in r.stdout and "left " in r.stdout and "right " in r.stdout

