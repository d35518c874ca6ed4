"""The default target as users meet it: one background simulator per name, shared by every
process, in real time (docs/DESIGN.md §3). Each test stops what it started."""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from lite6cli import paths
from lite6cli.app.env import Environment
from lite6cli.repl.session import ShellSession
from lite6cli.sim.daemon import candidate_ports, ephemeral_start
from lite6cli.sim.store import SimState, load_state, save_state

from ..helpers import ROOT, eventually, private_env, run_lite6, stop_simulators


@pytest.fixture
def bg(tmp_path):
    """Run `lite6` on the real default target (a background simulator), real time unless told."""
    base = private_env(tmp_path, background=True, idle=30)

    def run(*args: str, env: dict | None = None, timeout: float = 60) -> subprocess.CompletedProcess:
        return run_lite6(args, {**base, **(env or {})}, timeout=timeout)

    run.env = base
    run.dir = tmp_path / "state" / "lite6" / "sim"
    yield run
    stop_simulators(tmp_path)


def record(bg, name: str = "default") -> dict | None:
    return paths.read_record(str(bg.dir / f"{name}.run"))


def jdoc(r: subprocess.CompletedProcess):
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def co(bg, pin: int) -> int:
    return jdoc(bg("--json", "gpio", "controller", "get"))["outputs"][pin]


def test_the_first_command_starts_it_and_every_later_one_shares_it(bg):
    assert bg("gpio", "controller", "set", "5", "1").returncode == 0
    first = record(bg)
    assert first is not None and paths.process_alive(first["pid"])
    assert co(bg, 5) == 1
    assert record(bg)["pid"] == first["pid"]  # the same process answered
    sims = jdoc(bg("--json", "sim", "status"))["simulators"]
    assert [(s["name"], s["pid"], s["port"]) for s in sims] == [("default", first["pid"], first["port"])]
    assert sims[0]["state"] == 4 and sims[0]["clients"] == 0 and sims[0]["uptime"] >= 0
    # its ports stay below the kernel's ephemeral range (docs/DESIGN.md §3)
    from lite6cli.protocol.ports import shifted

    assert max(shifted(int(first["port"])).values()) < ephemeral_start()


def test_concurrent_commands_both_land(bg):
    bg("enable")
    move = subprocess.Popen([sys.executable, "-m", "lite6cli", "move", "joint", "20", "0", "0", "0", "0", "0",
                             "--speed", "20"], env=bg.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert eventually(lambda: jdoc(bg("--json", "status"))["state"] == 1 or move.poll() is not None)
    assert bg("gpio", "controller", "set", "5", "1").returncode == 0
    assert move.wait(30) == 0
    move.stdout.close()
    move.stderr.close()
    assert co(bg, 5) == 1  # not lost to the move's process
    assert jdoc(bg("--json", "get", "joints"))["joints"][0] == pytest.approx(20, abs=0.01)


def test_a_move_runs_on_between_commands_and_stops_short(bg):
    bg("enable")
    # slow (18 s to the goal): each command below is a process, seconds apart on a loaded machine
    assert bg("move", "joint", "90", "0", "0", "0", "0", "0", "--speed", "5", "--no-wait").returncode == 0
    # seen moving by another process
    assert eventually(lambda: jdoc(bg("--json", "get", "joints"))["joints"][0] > 1)
    assert jdoc(bg("--json", "status"))["state"] == 1
    assert bg("state", "set", "stop").returncode == 0
    assert eventually(lambda: jdoc(bg("--json", "status"))["state"] == 4)
    j1 = jdoc(bg("--json", "get", "joints"))["joints"][0]
    assert 1 < j1 < 85  # stopped short of 90
    time.sleep(0.3)
    assert jdoc(bg("--json", "get", "joints"))["joints"][0] == pytest.approx(j1, abs=1e-6)


def test_an_at_position_trigger_fires_between_commands(bg):
    bg("enable")
    pose = jdoc(bg("--json", "get", "position"))
    # CO2 goes high when the TCP passes the pose of the 30° target: armed before the move is sent
    # (a trigger sent behind queued motion is armed when the queue reaches it, docs/PROTOCOL.md §6.10)
    xyz = [str(v) for v in jdoc(bg("--json", "kin", "fk", "30", "0", "0", "0", "0", "0"))["pose"][:3]]
    assert pose["position"] != [float(v) for v in xyz]
    assert bg("gpio", "controller", "at-position", "2", "1", *xyz, "--radius", "5").returncode == 0
    # slow (10 s of motion): the output must still be low after the commands in between
    assert bg("move", "joint", "30", "0", "0", "0", "0", "0", "--speed", "3", "--no-wait").returncode == 0
    assert co(bg, 2) == 0  # not yet there
    assert eventually(lambda: co(bg, 2) == 1, 60, every=0.5)  # fired in the simulator between commands


def test_the_shell_sees_a_move_made_by_a_one_off_command(bg):
    env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=bg.env)
    session = ShellSession(env)
    try:
        assert session.execute("enable") == 0
        assert bg("move", "joint", "15", "0", "0", "0", "0", "0", "--speed", "60").returncode == 0
        env.stdout.seek(0)
        env.stdout.truncate()
        assert session.execute("--json get joints") == 0
        assert json.loads(env.stdout.getvalue())["joints"][0] == pytest.approx(15, abs=0.01)
    finally:
        session.close()


def test_two_simultaneous_first_commands_start_one_simulator(bg):
    procs = [subprocess.Popen([sys.executable, "-m", "lite6cli", "get", "joints"], env=bg.env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE) for _ in range(3)]
    for p in procs:
        out, err = p.communicate(timeout=30)
        assert p.returncode == 0, err
    log = (bg.dir / "default.log").read_text()
    assert log.count("listening on") == 1
    assert len(jdoc(bg("--json", "sim", "status"))["simulators"]) == 1


def test_a_killed_simulator_loses_nothing_saved_and_restarts_with_a_warning(bg):
    assert bg("gpio", "controller", "set", "3", "1").returncode == 0
    time.sleep(0.6)  # past the save interval (sim/daemon.py SAVE_INTERVAL)
    pid = record(bg)["pid"]
    os.kill(pid, signal.SIGKILL)
    while paths.process_alive(pid):
        time.sleep(0.01)
    r = bg("--json", "gpio", "controller", "get")
    assert r.returncode == 0 and "without a clean exit" in r.stderr and "restarting" in r.stderr
    assert json.loads(r.stdout)["outputs"][3] == 1
    assert record(bg)["pid"] != pid


def test_a_stale_record_is_replaced(bg):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    bg.dir.mkdir(parents=True)
    (bg.dir / "default.run").write_text(paths.format_record({"pid": dead.pid, "port": 1999, "started": 1.0}))
    r = bg("get", "joints")
    assert r.returncode == 0 and "restarting" in r.stderr
    assert record(bg)["pid"] != dead.pid and paths.process_alive(record(bg)["pid"])


def test_idle_exit_saves_and_removes_the_record(bg):
    r = bg("gpio", "controller", "set", "4", "1", env={"LITE6_SIM_IDLE": "0.5"})
    assert r.returncode == 0
    pid = record(bg)["pid"]
    deadline = time.monotonic() + 10
    while paths.process_alive(pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not paths.process_alive(pid) and record(bg) is None
    assert load_state(bg.dir / "default.json").io.controller_outputs & (1 << 4)
    assert "idle" in (bg.dir / "default.log").read_text()


def test_sim_stop_by_name_and_all(bg):
    assert bg("-r", "sim://left", "get", "joints").returncode == 0
    assert bg("-r", "sim://right", "get", "joints").returncode == 0
    names = {s["name"] for s in jdoc(bg("--json", "sim", "status"))["simulators"]}
    assert names == {"left", "right"}
    left = record(bg, "left")["pid"]
    assert jdoc(bg("--json", "sim", "stop", "left")) == {"stopped": ["left"]}
    assert not paths.process_alive(left) and record(bg, "left") is None
    assert jdoc(bg("--json", "sim", "stop", "--all")) == {"stopped": ["right"]}
    assert jdoc(bg("--json", "sim", "status")) == {"simulators": []}
    assert "no simulator was running" in bg("sim", "stop").stdout


def test_sim_reset_running_and_not(bg):
    bg("enable")
    assert jdoc(bg("--json", "sim", "reset"))["running"] is True
    assert jdoc(bg("--json", "status"))["state"] == 4  # reset in place: motors off, stopped
    time.sleep(0.6)
    bg("sim", "stop")
    save_state(SimState(joints=(0.2, 0, 0, 0, 0, 0)), bg.dir / "default.json")
    assert jdoc(bg("--json", "sim", "reset"))["running"] is False
    assert load_state(bg.dir / "default.json") == SimState()
    assert record(bg) is None  # a reset of a stopped arm starts nothing


def test_sim_fault_reaches_the_running_simulator(bg):
    bg("enable")
    assert bg("sim", "fault", "estop").returncode == 0
    assert jdoc(bg("--json", "errors"))["error_code"] == 1
    assert bg("sim", "fault", "clear").returncode == 0


def test_an_invalid_state_file_is_set_aside_with_a_warning(bg):
    bg.dir.mkdir(parents=True)
    (bg.dir / "default.json").write_text('{"joints": "abc"}')
    (bg.dir / ".default.json.x1y2.tmp").write_text("{")
    os.utime(bg.dir / ".default.json.x1y2.tmp", (1, 1))
    r = bg("get", "joints")
    assert r.returncode == 0 and "joints" in r.stderr and "set aside" in r.stderr
    assert r.stdout.strip() == "0, 0, 0, 0, 0, 0"
    assert list(bg.dir.glob("default.json.bad-*")) and not list(bg.dir.glob("*.tmp"))


def test_a_different_speed_keeps_the_running_one_and_says_so(bg):
    assert bg("get", "joints", env={"LITE6_SIM_SPEED": "5"}).returncode == 0
    r = bg("get", "joints", env={"LITE6_SIM_SPEED": "20"})
    assert r.returncode == 0 and "runs at speed 5, not 20" in r.stderr
    assert "runs at speed" not in bg("get", "joints", env={"LITE6_SIM_SPEED": "5"}).stderr


def test_where_none_can_start_the_command_runs_in_process_with_one_warning(bg):
    bg.dir.mkdir(parents=True)
    (bg.dir / "default.log").mkdir()  # the simulator's log cannot be opened: no process starts
    r = bg("get", "joints")
    assert r.returncode == 0 and r.stdout.strip() == "0, 0, 0, 0, 0, 0"
    assert r.stderr.count("\n") == 1 and "in-process" in r.stderr
    assert record(bg) is None


def test_in_process_when_asked_starts_nothing(bg):
    r = bg("get", "joints", env={"LITE6_SIM_INPROCESS": "1"})
    assert r.returncode == 0 and r.stderr == "" and record(bg) is None


def test_the_quick_start_returns_although_the_simulator_lives_on(bg, tmp_path):
    """stdout a pipe: the command returns and the pipe reaches EOF (the simulator holds none)."""
    env = {**bg.env, "LITE6_SIM_SPEED": "50", "PYTHONPATH": str(ROOT)}  # run from elsewhere
    for args in (["run", str(ROOT / "recipes" / "pick_and_place.yaml")], ["status"]):
        started = time.monotonic()
        proc = subprocess.Popen([sys.executable, "-m", "lite6cli", *args], env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, cwd=tmp_path)
        out, _ = proc.communicate(timeout=60)  # returns only at EOF on both pipes
        assert proc.returncode == 0 and out and time.monotonic() - started < 30
    assert paths.process_alive(record(bg)["pid"])


def test_ports_below_the_ephemeral_range():
    ports = list(candidate_ports("default", 32768))
    assert ports[0] == 2502 and all(1025 <= p and p + 29508 < 32768 for p in ports)
    assert len(set(ports)) == len(ports) > 100
    other = list(candidate_ports("left", 32768))
    assert other[0] != 2502 and all(p + 29508 < 32768 for p in other)
