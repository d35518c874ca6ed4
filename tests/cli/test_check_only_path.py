"""--check-only answers for the whole move: the controller's answer on where it ends, and a
rehearsal of its path (app/rehearse.py) naming where and why it would stop."""

from __future__ import annotations

import json

import pytest

from ..helpers import private_env
from ..inprocess import runner


@pytest.fixture
def lite6(tmp_path):
    run = runner(private_env(tmp_path, sim_speed=200))
    assert run("enable")[0] == 0
    assert run("move", "line", "250", "0", "200", "180", "0", "0")[0] == 0
    return run


# from (250, 0, 200) the end (-50, 0, 100) is reachable, but the straight line towards the base
# axis needs J3 below its -3.5 deg limit on the way
CROSSES_J3 = ("move", "line", "-50", "0", "100", "180", "0", "0")


def test_check_only_names_the_point_and_the_limit_on_the_path(lite6):
    code, out, err = lite6(*CROSSES_J3, "--check-only")
    assert code == 1, out + err
    assert "the path stops on the way" in out and "J3 reached its -3.5 deg limit" in out, out
    assert "at X, Y, Z = " in out and "(rehearsed; nothing moved)" in out, out
    assert lite6("get", "position")[1].startswith("250, 0, 200"), "the check moved the arm"


def test_check_only_json_says_where_it_stops(lite6):
    code, out, err = lite6("--json", *CROSSES_J3, "--check-only")
    assert code == 1, err
    d = json.loads(out)
    assert d["can_move"] is False and d["check_result"] == 0 and d["path_error"] == 23, d
    x, y, z = d["stops_at"][:3]
    assert 0 < x < 250 and abs(y) < 1e-6 and 100 < z < 200, d  # partway along the line
    assert 0 < d["travelled_mm"] < 316, d  # less than the whole line (about 316 mm)


def test_the_real_move_stops_where_the_check_said(lite6):
    _, out, _ = lite6("--json", *CROSSES_J3, "--check-only")
    said = json.loads(out)["stops_at"]
    code, _, err = lite6(*CROSSES_J3)
    assert code == 4 and "error 23" in err, err
    now = [float(v) for v in lite6("get", "position")[1].split(",")]
    assert all(abs(a - b) < 2.0 for a, b in zip(now[:3], said[:3])), (now, said)


def test_a_move_whose_path_runs_says_so(lite6):
    code, out, err = lite6("move", "line", "250", "0", "150", "180", "0", "0", "--check-only")
    assert code == 0, err
    assert "its whole path runs on a rehearsal (nothing moved)" in out, out
    code, out, err = lite6("move", "line", "0", "0", "-30", "0", "0", "0", "--relative", "--check-only")
    assert code == 0, err
