"""The background simulator's log is rotated by size while it runs (sim/daemon.py MAX_LOG): one
older file kept, so the two together stay bounded however long it serves."""

from __future__ import annotations

import os
import time

from lite6cli import paths
from lite6cli.sim.daemon import MAX_LOG

from ..helpers import private_env, run_lite6, stop_simulators


def test_a_log_grown_past_the_limit_is_rotated_while_the_simulator_runs(tmp_path):
    env = private_env(tmp_path, background=True, idle=30)
    try:
        r = run_lite6(["state"], env)
        assert r.returncode == 0, r.stderr
        sim_dir = tmp_path / "state" / "lite6" / "sim"
        log = sim_dir / "default.log"
        record = paths.read_record(str(sim_dir / "default.run"))
        assert record is not None and paths.process_alive(int(record["pid"]))
        with open(log, "ab") as f:  # as if it had logged for weeks (appended as its own lines are)
            for _ in range(MAX_LOG // 1024 + 512):
                f.write(b"x" * 1023 + b"\n")
        old = log.with_name("default.log.1")
        deadline = time.monotonic() + 20
        while not old.exists():
            assert time.monotonic() < deadline, "the log was not rotated"
            time.sleep(0.05)
        assert old.stat().st_size > MAX_LOG
        assert log.stat().st_size < MAX_LOG // 4
        assert run_lite6(["sim", "stop", "default"], env).returncode == 0
        deadline = time.monotonic() + 20
        while paths.process_alive(int(record["pid"])):
            assert time.monotonic() < deadline
            time.sleep(0.05)
        assert "stopped; state saved" in log.read_text()  # it goes on writing in the fresh file
        assert os.stat(log).st_mode & 0o777 == 0o600
    finally:
        stop_simulators(tmp_path)
