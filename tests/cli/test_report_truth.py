"""`monitor` and `report` say what is true: a control channel that stops answering is said and
ends a counted run with exit 3; a value that is not a finite number is shown as missing, with a
warning, never printed as a number."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

from lite6cli.sim import faults

from ..helpers import ROOT, private_env, serving, when_sim


@pytest.fixture
def sim():
    with serving(5) as thread:
        yield thread


def lite6(sim, tmp_path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "lite6cli", "-r", sim.target, "--timeout", "1", *args],
                          env=private_env(tmp_path), cwd=ROOT, capture_output=True, text=True, timeout=60)


def screen(text: str) -> str:
    """What the dashboard says, its table borders and line wraps taken out."""
    return " ".join("".join(" " if c in "│┃┏┓┗┛┡┩└┘┌┐━─┳┻╇╈┼┬┴" else c for c in text).split())


def nan_joint(sim) -> None:
    sim.call(lambda ctl: setattr(ctl.s, "joints", (math.nan, 0.0, 0.0, 0.0, 0.0, 0.0)))


def test_monitor_says_the_control_channel_stopped_answering_and_exits_3(sim, tmp_path):
    # once the dashboard reads reports, the control channel goes silent; the report streams go on
    watcher = when_sim(sim, lambda ctl: bool(sim.server.report_clients["rich"]),
                       lambda: sim.call(lambda ctl: faults.inject(ctl, "silence")))
    done = lite6(sim, tmp_path, "monitor", "--count", "5")
    watcher.join(10)
    assert done.returncode == 3, done.stdout + done.stderr
    assert "not answering" in screen(done.stdout)  # on screen
    assert "the control channel stopped answering" in done.stderr


def test_report_shows_a_non_finite_value_as_missing_with_a_warning(sim, tmp_path):
    nan_joint(sim)
    done = lite6(sim, tmp_path, "report", "--count", "2")
    assert done.returncode == 0, done.stderr
    assert "nan" not in done.stdout.lower() and "joints=-, 0, 0" in done.stdout
    assert done.stderr.count("not finite numbers in joints, pose") == 1  # once, not per report
    doc = json.loads(lite6(sim, tmp_path, "--json", "report").stdout)
    assert doc["joints"][0] is None and doc["pose"][0] is None


def test_monitor_shows_a_non_finite_value_as_missing(sim, tmp_path):
    nan_joint(sim)
    done = lite6(sim, tmp_path, "monitor", "--count", "1")
    assert done.returncode == 0, done.stderr
    assert "nan" not in done.stdout.lower()
    assert "not finite numbers (shown as -)" in screen(done.stdout)


def test_log_leaves_a_non_finite_value_empty_with_a_warning(sim, tmp_path):
    nan_joint(sim)
    out = tmp_path / "rows.csv"
    done = lite6(sim, tmp_path, "log", str(out), "--fields", "joints", "--duration", "0.3")
    assert done.returncode == 0, done.stderr
    header, first, *_ = out.read_text().splitlines()
    assert "nan" not in out.read_text().lower()
    assert first.split(",")[2:] == ["", "0.0", "0.0", "0.0", "0.0", "0.0"]
    assert "held values that are not finite numbers: left empty" in done.stderr
