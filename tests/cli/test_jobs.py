"""Detached runs: `run RECIPE --detach` and `lite6 job list|status|wait|stop` (docs/AUTOMATION.md
§5). The job outlives the command that started it, in a session of its own; `status` says its
step while it runs; `wait` exits with its exit code; `stop` stops the arm (read back from the
simulator) and leaves a checkpoint that --resume continues from. No job process outlives a test."""

from __future__ import annotations

import json
import math
import os
import signal
import stat
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from lite6cli import paths

from ..helpers import eventually, private_env, run_lite6, serve
from . import test_fleet
from .test_fleet import lite6_json

cell = test_fleet.cell  # the fixture: three served arms a, b, c in group `cell`

# four steps of 1 s each in real time: joint 1 to 10, 20, 30 and 40 degrees
TURNS = "version: 1\nname: Four turns\nunits: {angles: deg}\nsteps:\n" + "".join(
    f"  - move_joint: {{to: [{10 * k}, 0, 0, 0, 0, 0], speed: 10}}\n" for k in range(1, 5))


def joint1(sim) -> float:
    return math.degrees(sim.call(lambda ctl: ctl.s.joints[0]))


def job_pids(state: Path) -> list[int]:
    pids = []
    for record in state.glob("lite6/jobs/*/job.json"):
        pid = json.loads(record.read_text()).get("pid")
        if isinstance(pid, int) and paths.process_alive(pid):
            pids.append(pid)
    return pids


@pytest.fixture
def arm(tmp_path: Path) -> Iterator[tuple[object, dict[str, str], Path]]:
    """One served arm in real time, enabled; the environment; the recipe. Any job still running
    at the end is stopped (and the test fails for it)."""
    sim = serve(speed=1)
    env = private_env(tmp_path)
    recipe = tmp_path / "turns.yaml"
    recipe.write_text(TURNS)
    try:
        assert run_lite6(["-r", sim.target, "enable"], env).returncode == 0
        yield sim, env, recipe
        left = job_pids(tmp_path / "state")
        assert not left, f"job processes left running: {left}"
    finally:
        for pid in job_pids(tmp_path / "state"):
            os.kill(pid, signal.SIGTERM)
            eventually(lambda pid=pid: not paths.process_alive(pid), 20)
        sim.stop()


def detach(env: dict[str, str], *args: str) -> dict:
    out = run_lite6(["--json", *args, "--detach"], env)
    assert out.returncode == 0, out.stdout + out.stderr
    return json.loads(out.stdout)


def test_a_detached_run_outlives_its_caller_says_its_step_and_is_waited_for(arm, tmp_path: Path) -> None:
    sim, env, recipe = arm
    started = detach(env, "-r", sim.target, "run", str(recipe))
    job, pid = started["job"], started["pid"]
    # the command that started it has returned (run_lite6 waited for it); the job goes on, detached
    assert lite6_json(env, "job", "status", job)["status"] == "running"
    assert os.getsid(pid) == pid  # a session of its own: no terminal of the caller's reaches it
    assert os.readlink(f"/proc/{pid}/fd/0") == os.devnull
    folder = tmp_path / "state" / "lite6" / "jobs" / job
    assert os.readlink(f"/proc/{pid}/fd/1") == str(folder / "events.jsonl")
    assert os.readlink(f"/proc/{pid}/fd/2") == str(folder / "log")
    assert eventually(lambda: joint1(sim) > 12, 30)  # in its second step
    doc = lite6_json(env, "job", "status", job[:4])  # a beginning that names one job is enough
    assert doc["status"] == "running" and doc["of"] == 4 and doc["step"] >= 2 and doc["exit"] is None
    assert [j["job"] for j in lite6_json(env, "job", "list")["jobs"]] == [job]
    waited = run_lite6(["--json", "job", "wait", job], env)
    assert waited.returncode == 0, waited.stdout + waited.stderr
    doc = json.loads(waited.stdout)
    assert doc["status"] == "finished" and doc["exit"] == 0 and doc["step"] == doc["of"] == 4
    assert doc["result"]["steps_run"] == 4 and joint1(sim) == pytest.approx(40, abs=0.01)
    assert not paths.process_alive(pid)
    # its files are the user's only
    assert stat.S_IMODE(folder.stat().st_mode) == 0o700 and stat.S_IMODE(folder.parent.stat().st_mode) == 0o700
    for name in ("job.json", "events.jsonl", "log", "result.json"):
        assert stat.S_IMODE((folder / name).stat().st_mode) == 0o600, name


def test_job_stop_stops_the_arm_and_keeps_the_checkpoint(arm) -> None:
    sim, env, recipe = arm
    job = detach(env, "-r", sim.target, "run", str(recipe))["job"]
    assert eventually(lambda: sim.call(lambda c: c.s.state) == 1 and joint1(sim) > 2, 30)
    out = run_lite6(["--json", "job", "stop", job], env)
    assert out.returncode == 0, out.stdout + out.stderr
    doc = json.loads(out.stdout)
    assert doc["signalled"] and doc["status"] == "stopped" and doc["exit"] == 143 and doc["arm_stopped"] is True
    assert "ended by SIGTERM; the arm is stopped" in doc["message"] and "--resume" in doc["hint"]
    assert sim.call(lambda c: c.s.state) == 4  # stopped, read on the simulator
    where = joint1(sim)
    assert where < 39
    time.sleep(0.2)
    assert joint1(sim) == where  # and standing still
    saved = json.loads(Path(doc["checkpoint"]).read_text())
    assert saved["next_step"] == doc["step"]
    # wait on a stopped job: its exit code; stop again: nothing to stop
    assert run_lite6(["job", "wait", job], env).returncode == 143
    again = run_lite6(["job", "stop", job], env)
    assert again.returncode == 0 and "already ended (stopped)" in again.stdout
    # the checkpoint continues it, here detached again
    assert run_lite6(["-r", sim.target, "enable"], env).returncode == 0
    resumed = detach(env, "-r", sim.target, "run", str(recipe), "--resume")["job"]
    assert run_lite6(["job", "wait", resumed], env).returncode == 0
    assert lite6_json(env, "job", "status", resumed)["result"]["start_at"] == saved["next_step"]
    assert joint1(sim) == pytest.approx(40, abs=0.01)


def test_wait_timeout_and_a_killed_job(arm) -> None:
    sim, env, recipe = arm
    job = detach(env, "-r", sim.target, "run", str(recipe))
    out = run_lite6(["--json", "job", "wait", job["job"], "--timeout", "0.2"], env)
    assert out.returncode == 3 and json.loads(out.stdout)["timed_out"] is True
    assert "still running" in out.stderr and lite6_json(env, "job", "status", job["job"])["status"] == "running"
    os.kill(job["pid"], signal.SIGKILL)  # gone without a word: failed, and said so
    assert eventually(lambda: not paths.process_alive(job["pid"]), 20)
    doc = lite6_json(env, "job", "status", job["job"])
    assert doc["status"] == "failed" and doc["exit"] is None and "without a result" in doc["message"]
    assert run_lite6(["job", "wait", job["job"]], env).returncode == 1
    assert run_lite6(["-r", sim.target, "state", "set", "stop"], env).returncode == 0  # what the killed job left moving


def test_bad_input_starts_no_job(arm, tmp_path: Path) -> None:
    sim, env, recipe = arm
    bad = tmp_path / "bad.yaml"
    bad.write_text(TURNS.replace("move_joint", "move_jont", 1))
    for args in (["run", str(bad), "--detach"], ["run", str(tmp_path / "none.yaml"), "--detach"],
                 ["run", str(recipe), "--detach", "--step"], ["run", str(recipe), "--detach", "--resume"]):
        out = run_lite6(["-r", sim.target, *args], env)
        assert out.returncode == 2, (args, out.stderr)
    assert lite6_json(env, "job", "list") == {"jobs": []}
    out = run_lite6(["job", "status", "nope"], env)
    assert out.returncode == 2 and "no job 'nope'" in out.stderr
    assert sim.call(lambda c: c.s.state) != 1  # nothing moved


def test_detach_on_a_group_starts_a_job_per_arm(cell, tmp_path: Path) -> None:
    sims, env = cell
    recipe = tmp_path / "turns.yaml"
    recipe.write_text(TURNS)
    assert lite6_json(env, "-r", "@cell", "enable")["exit"] == 0
    doc = lite6_json(env, "-r", "@cell", "run", str(recipe), "--detach")
    jobs = {a["name"]: a["result"]["job"] for a in doc["arms"]}
    assert len(set(jobs.values())) == 3 and [a["result"]["robot"] for a in doc["arms"]] == ["a", "b", "c"]
    try:
        waited = run_lite6(["--json", "job", "wait", *jobs.values()], env)
        assert waited.returncode == 0, waited.stdout + waited.stderr
        assert [d["status"] for d in json.loads(waited.stdout)["jobs"]] == ["finished"] * 3
    finally:
        for pid in job_pids(tmp_path / "state"):
            os.kill(pid, signal.SIGTERM)
    for sim in sims:
        assert joint1(sim) == pytest.approx(40, abs=0.01)
