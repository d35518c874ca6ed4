"""`lite6 monitor` fits an 80-column terminal: each six-value row stays on one line."""

from __future__ import annotations

import re

from ..helpers import private_env
from ..inprocess import runner


def test_monitor_rows_fit_80_columns(tmp_path, monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")
    run = runner(private_env(tmp_path, sim_speed=200))
    assert run("enable")[0] == 0
    assert run("move", "joint", "-100", "10", "40", "-200", "30", "-300")[0] == 0  # wide numbers
    code, out, err = run("monitor", "--count", "1")
    assert code == 0, err
    lines = out.splitlines()
    assert lines and all(len(line) <= 80 for line in lines), "\n".join(lines)
    for field in ("joints (deg)", "pose (mm, deg)", "TCP offset (mm, deg)"):
        row = next(line for line in lines if field in line)
        assert len(re.findall(r"-?\d+\.\d\d", row)) == 6, row  # all six on the field's own line
