"""`lite6 log` on a served simulator: the stream's rate, timestamps, units, a recipe's end, Ctrl-C."""

from __future__ import annotations

import csv
import json
import signal
import subprocess
import sys
import time

import pytest

from lite6cli.app.reportlog import read_log, split_title

from ..helpers import ROOT, private_env, run_lite6, serving

RECIPE = str(ROOT / "recipes/pick_and_place.yaml")


@pytest.fixture(scope="module")
def server():
    with serving(20) as thread:
        yield thread


def _rows(path):
    with open(path, newline="") as f:
        table = list(csv.reader(f))
    return table[0], table[1:]


def test_rows_come_at_the_streams_rate_with_increasing_stamps_and_units(server, tmp_path):
    out = tmp_path / "arm.csv"
    r = run_lite6(["-r", server.target, "log", str(out), "--duration", "3"], private_env(tmp_path))
    assert r.returncode == 0, r.stderr
    header, rows = _rows(out)
    assert [split_title(h) for h in header[:6]] == [("t", "s"), ("wall", "ISO 8601"), ("state", ""),
                                                    ("mode", ""), ("j1", "deg"), ("j2", "deg")]
    assert ("x", "mm") in [split_title(h) for h in header] and ("yaw", "deg") in [split_title(h) for h in header]
    t = [float(row[0]) for row in rows]
    assert all(b > a for a, b in zip(t, t[1:]))
    walls = [row[1] for row in rows]
    assert walls == sorted(walls) and "T" in walls[0]
    rate = (len(t) - 1) / (t[-1] - t[0])
    assert rate == pytest.approx(100, rel=0.02)  # the develop stream: 100 Hz
    assert t[-1] >= 3.0 and all(len(row) == len(header) for row in rows)
    assert f"{len(rows)} rows" in r.stderr and "rows/s" in r.stderr


def test_fields_rate_and_json_lines(server, tmp_path):
    out = tmp_path / "arm.jsonl"
    r = run_lite6(["-r", server.target, "log", str(out), "--fields", "joints,tcp_speed,io,payload",
                   "--rate", "2", "--duration", "2.2"], private_env(tmp_path))
    assert r.returncode == 0, r.stderr
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert lines[0]["stream"] == "rich" and lines[0]["units"]["tcp_speed"] == ["mm/s"]
    rows = lines[1:]
    assert set(rows[0]) == {"t", "wall", "joints", "tcp_speed", "io", "payload"}
    gaps = [b["t"] - a["t"] for a, b in zip(rows, rows[1:])]
    assert 4 <= len(rows) <= 6 and all(0.3 < g < 0.7 for g in gaps)  # 2 rows/s from the 5 Hz stream
    log = read_log(str(out))
    assert log.units["j1"] == "deg" and len(log) == len(rows)
    r = run_lite6(["-r", server.target, "log", "-", "--fields", "nope"], private_env(tmp_path))
    assert r.returncode == 2 and "unknown field nope" in r.stderr
    r = run_lite6(["-r", server.target, "log", "-", "--fields", "tcp_speed", "--stream", "develop"],
                  private_env(tmp_path))
    assert r.returncode == 2 and "does not carry tcp_speed" in r.stderr


def test_a_log_beside_a_recipe_ends_where_the_recipe_did_and_ctrl_c_leaves_a_whole_file(server, tmp_path):
    env = private_env(tmp_path)
    out = tmp_path / "beside.csv"
    logger = subprocess.Popen([sys.executable, "-m", "lite6cli", "-r", server.target, "log", str(out)],
                              env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(1.0)
        run = run_lite6(["-r", server.target, "--json", "run", RECIPE], env)
        assert run.returncode == 0, run.stderr
        end = json.loads(run.stdout.splitlines()[-1])
        time.sleep(0.3)
        logger.send_signal(signal.SIGINT)
        _, err = logger.communicate(timeout=10)
    finally:
        if logger.poll() is None:
            logger.kill()
    assert logger.returncode == 0 and "rows/s" in err
    text = out.read_text()
    assert text.endswith("\n")  # no torn last row
    header, rows = _rows(out)
    assert all(len(row) == len(header) for row in rows) and len(rows) > 100
    last = dict(zip([split_title(h)[0] for h in header], rows[-1]))
    assert [float(last[k]) for k in ("x", "y", "z")] == pytest.approx(end["pose"][:3], abs=0.01)
    assert [float(last[f"j{i}"]) for i in range(1, 7)] == pytest.approx(end["joints"], abs=0.01)
    moved = {round(float(dict(zip([split_title(h)[0] for h in header], row))["y"])) for row in rows}
    assert min(moved) < -50 and max(moved) > 50  # it saw the arm go to the pick and the place


def test_run_log_records_the_run_to_its_end(server, tmp_path):
    out = tmp_path / "run.csv"
    r = run_lite6(["-r", server.target, "--json", "run", RECIPE, "--log", str(out)], private_env(tmp_path))
    assert r.returncode == 0, r.stderr
    end = json.loads(r.stdout.splitlines()[-1])
    header, rows = _rows(out)
    last = dict(zip([split_title(h)[0] for h in header], rows[-1]))
    assert [float(last[k]) for k in ("x", "y", "z")] == pytest.approx(end["pose"][:3], abs=0.01)
    assert "log: " in r.stderr and str(out) in r.stderr


def test_report_json_and_trace_carry_timestamps(server, tmp_path):
    env = private_env(tmp_path)
    r = run_lite6(["-r", server.target, "--json", "report", "--stream", "develop", "--count", "3"], env)
    docs = [json.loads(x) for x in r.stdout.splitlines()]
    assert [d["t"] for d in docs] == sorted(d["t"] for d in docs) and docs[0]["t"] < docs[1]["t"]
    assert all("T" in d["wall"] for d in docs)
    r = run_lite6(["-r", server.target, "--trace", "get", "joints"], env)
    frames = [ln for ln in r.stderr.splitlines() if ln.startswith(("->", "<-"))]
    assert frames and all(" @" in ln and ln.rstrip().endswith("s") for ln in frames)


def test_plot_draws_a_log(server, tmp_path):
    out = tmp_path / "run.csv"
    r = run_lite6(["-r", server.target, "run", RECIPE, "--log", str(out), "--log-fields", "joints,pose,io"],
                  private_env(tmp_path))
    assert r.returncode == 0, r.stderr
    pic = tmp_path / "log.png"
    r = run_lite6(["plot", str(out), "-o", str(pic)], private_env(tmp_path))
    assert r.returncode == 0, r.stderr
    assert pic.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and "joints" in r.stdout
    both = tmp_path / "both.svg"
    r = run_lite6(["--json", "recipe", "plot", RECIPE, "--log", str(out), "-o", str(both)], private_env(tmp_path))
    assert r.returncode == 0, r.stderr
    assert "logged" in both.read_text()  # the legend names the logged path beside the planned one


def _motor_rows(server, environ, out):
    r = run_lite6(["-r", server.target, "log", str(out), "--fields", "motors,counter", "--duration", "0.5"], environ)
    assert r.returncode == 0, r.stderr
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert lines[0]["stream"] == "rich" and lines[0]["units"]["motors"] == ["bits", "bits"]
    assert lines[1:] and all(isinstance(row["counter"], int) for row in lines[1:])
    return lines[1:]


def test_the_motors_and_counter_fields_follow_the_enable_bits(server, tmp_path):
    # what the SDK's register_mtable_mtbrake_changed_callback and register_count_changed_callback report
    environ = private_env(tmp_path)
    try:
        assert run_lite6(["-r", server.target, "disable"], environ).returncode == 0
        assert all(row["motors"][0] & 0x3F == 0 for row in _motor_rows(server, environ, tmp_path / "off.jsonl"))
        assert run_lite6(["-r", server.target, "enable"], environ).returncode == 0
        assert all(row["motors"][0] & 0x3F == 0x3F for row in _motor_rows(server, environ, tmp_path / "on.jsonl"))
    finally:
        run_lite6(["-r", server.target, "enable"], environ)
