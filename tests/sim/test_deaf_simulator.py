"""Liveness by the protocol (docs/DESIGN.md §3): a background simulator whose process lives but
answers nothing (SIGSTOP) is reported, terminated and restarted from its last save; `sim status`
marks it, `sim stop` stops it; `sim stop NAME` for a name that does not run names those that do."""

from __future__ import annotations

import json
import os
import signal

import pytest

from lite6cli import paths

from ..helpers import private_env, run_lite6, stop_simulators


@pytest.fixture
def bg(tmp_path):
    base = private_env(tmp_path, background=True, idle=30)

    def run(*args: str):
        return run_lite6(args, base, timeout=90)

    run.dir = tmp_path / "state" / "lite6" / "sim"
    yield run
    for record_path in run.dir.glob("*.run"):  # a stopped one cannot act on SIGTERM
        record = paths.read_record(str(record_path))
        if record is not None and paths.process_alive(int(record["pid"])):
            os.kill(int(record["pid"]), signal.SIGCONT)
    stop_simulators(tmp_path)


def pid_of(bg, name: str = "default") -> int:
    record = paths.read_record(str(bg.dir / f"{name}.run"))
    assert record is not None
    return int(record["pid"])


def test_a_stopped_simulator_is_detected_restarted_and_stopped(bg):
    assert bg("gpio", "controller", "set", "5", "1").returncode == 0
    deaf = pid_of(bg)
    os.kill(deaf, signal.SIGSTOP)
    status = bg("--json", "sim", "status")
    assert status.returncode == 0, status.stderr
    [entry] = json.loads(status.stdout)["simulators"]
    assert entry["pid"] == deaf and entry["answering"] is False
    assert "not answering" in bg("sim", "status").stdout

    done = bg("--json", "gpio", "controller", "get")  # the next command restarts it
    assert done.returncode == 0, done.stderr
    assert f"(pid {deaf}, port" in done.stderr and "does not answer" in done.stderr
    assert str(bg.dir / "default.log") in done.stderr and "restarting from its last saved state" in done.stderr
    assert json.loads(done.stdout)["outputs"][5] == 1  # the saved arm carried on
    assert not paths.process_alive(deaf)
    fresh = pid_of(bg)
    assert fresh != deaf

    os.kill(fresh, signal.SIGSTOP)
    stopped = bg("sim", "stop", "--all")
    assert stopped.returncode == 0, stopped.stderr
    assert "stopped default" in stopped.stdout and f"(pid {fresh}) does not answer" in stopped.stderr
    assert not paths.process_alive(fresh)


def test_sim_stop_of_an_unknown_name_names_those_running(bg):
    assert bg("status").returncode == 0  # starts `default`
    done = bg("sim", "stop", "nosuch")
    assert done.returncode == 2, done.stdout + done.stderr
    assert "no simulator is named 'nosuch' (running: default)" in done.stderr
    assert paths.process_alive(pid_of(bg))  # and the one that runs is left alone


def test_a_client_whose_simulator_was_stopped_says_so_and_starts_none(bg, tmp_path):
    import subprocess
    import sys
    import time

    from lite6cli.sim.admin_client import admin_request

    from ..helpers import ROOT

    assert bg("enable").returncode == 0
    port = int(paths.read_record(str(bg.dir / "default.run"))["port"])
    env = private_env(tmp_path, background=True, idle=30)
    mover = subprocess.Popen([sys.executable, "-m", "lite6cli", "move", "joint", "90", "0", "0", "0", "0", "0",
                              "--speed", "10"], env=env, cwd=ROOT, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 30
        while admin_request("127.0.0.1", port, {"status": True})["status"]["state"] != 1:
            assert time.monotonic() < deadline and mover.poll() is None, mover.stderr
        stopped = bg("sim", "stop")
        assert stopped.returncode == 0 and "stopped default" in stopped.stdout, stopped.stderr
        out, err = mover.communicate(timeout=60)
    finally:
        if mover.poll() is None:
            mover.kill()
            mover.wait()
    assert mover.returncode == 3, out + err
    assert "simulator 'default' was stopped meanwhile" in err and "not starting another" in err, err
    assert not (bg.dir / "default.run").exists()  # nothing was started to finish its work
