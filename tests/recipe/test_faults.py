"""Faults mid-recipe: each stops the arm (seen on the simulator), reports the step, and --resume finishes."""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import threading
import time

import pytest

from lite6cli.recipe.checkpoint import default_path
from lite6cli.sim import faults
from lite6cli.sim.clock import SimClock

from ..helpers import when_sim
from .conftest import ROOT, events

FAULTY = """
    version: 1
    poses:
      a: {joints: [0, 10, 40, 0, 30, 0]}
      b: {joints: [60, 10, 40, 0, 30, 0]}
    steps:
      - move_joint: {to: a, speed: 120}
      - move_joint: {to: b, speed: 15}
      - move_joint: {to: a, speed: 120}
      - gripper: open
    """
B_J1 = math.radians(60)


def moving_to_b(ctl) -> bool:
    task = ctl.current
    return task is not None and abs(getattr(task, "goal", [0])[0] - B_J1) < 1e-6 and task.elapsed > 0.3


def when_moving_to_b(sim, action) -> threading.Thread:
    """Run `action` as soon as step 2 is well under way on the simulator."""
    return when_sim(sim, moving_to_b, action)


def run_faulty(write, cli, sim, fault: str):
    """Run FAULTY with `fault` injected during step 2: its path, exit code, stdout, stderr."""
    path = write("faulty.yaml", FAULTY)
    watcher = when_moving_to_b(sim, lambda: sim.call(lambda ctl: faults.inject(ctl, fault)))
    code, out, err = cli("--json", "-r", sim.target, "run", "faulty.yaml")
    watcher.join(5)
    return path, code, out, err


def assert_stopped_mid_move(sim) -> None:
    state, cmdnum, j1 = sim.call(lambda ctl: (ctl.s.state, ctl.cmdnum, ctl.s.joints[0]))
    assert state == 4 and cmdnum == 0
    assert 0.05 < j1 < B_J1 - 0.05  # stopped on the way, not at either end
    time.sleep(0.05)
    assert sim.call(lambda ctl: ctl.s.joints[0]) == j1  # and it stays there


def resume_fast(sim, cli) -> list[dict]:
    sim.call(lambda ctl: setattr(ctl, "clock", SimClock(100, start=ctl.tick_time)))
    code, out, err = cli("--json", "-r", sim.target, "run", "faulty.yaml", "--resume")
    assert code == 0, out + err
    assert sim.call(lambda ctl: ctl.s.joints[0]) == pytest.approx(0.0, abs=1e-6)
    return [e["step"] for e in events(out) if e.get("event") == "step"]


def checkpoint_step(recipe_env, path, sim=None) -> int:
    """The next step of the recipe's checkpoint on `sim` (None: the default simulator)."""
    from lite6cli.recipe.checkpoint import default_path

    return json.loads(default_path(path, recipe_env, sim and sim.target).read_text())["next_step"]


def test_controller_error_mid_recipe(write, cli, slow_sim, recipe_env):
    path, code, out, err = run_faulty(write, cli, slow_sim, "collision")
    assert code == 4, out + err
    evs = events(out)
    stopped = next(e for e in evs if e.get("event") == "stopped")
    assert (stopped["step"], stopped["line"], stopped["arm_stopped"]) == (2, 7, True)
    assert "error 31" in stopped["reason"]
    assert evs[-1]["error"]["message"].startswith("step 2 of 4 (faulty.yaml:7, move_joint b): ")
    assert "`lite6 recover`" in evs[-1]["error"]["hint"] and "--resume" in evs[-1]["error"]["hint"]
    assert slow_sim.call(lambda ctl: ctl.s.error_code) == 31
    assert_stopped_mid_move(slow_sim)
    assert checkpoint_step(recipe_env, path, slow_sim) == 2
    # the run refuses an arm in error; after the documented recovery it resumes
    code, _, err = cli("-r", slow_sim.target, "run", "faulty.yaml", "--resume")
    assert code == 4 and "the arm is not ready: controller error 31" in err
    assert cli("-r", slow_sim.target, "recover")[0] == 0
    assert resume_fast(slow_sim, cli) == [2, 3, 4]


def test_dropped_connection_mid_recipe(write, cli, slow_sim, recipe_env):
    path, code, out, err = run_faulty(write, cli, slow_sim, "drop")
    assert code == 3, out + err
    stopped = next(e for e in events(out) if e.get("event") == "stopped")
    assert (stopped["step"], stopped["arm_stopped"]) == (2, True)  # stopped over a new connection
    assert "closed the connection" in stopped["reason"]
    assert_stopped_mid_move(slow_sim)
    assert checkpoint_step(recipe_env, path, slow_sim) == 2
    assert resume_fast(slow_sim, cli) == [2, 3, 4]


UNREACHABLE = """
    version: 1
    poses:
      a: {joints: [0, 10, 40, 0, 30, 0]}
    steps:
      - move_joint: a
      - move_line: [250, 0, 200, 180, 0, 0]
      - move_line: [430, 0, 600, 180, 0, 0]
      - move_joint: a
    """


def test_an_unreachable_target_is_named_by_check_and_stops_the_run(write, cli, recipe_env):
    path = write("far.yaml", UNREACHABLE)
    code, _, err = cli("recipe", "check", "far.yaml")
    assert code == 4
    assert err.startswith("lite6: error: step 3 of 4 (far.yaml:7, move_line [430, 0, 600, 180, 0, 0]) fails on "
                          "the simulator: move_line: controller error 21 (kinematics)")
    code, out, err = cli("--json", "run", "far.yaml")
    assert code == 4
    assert [e["step"] for e in events(out) if e.get("event") == "step"] == [1, 2]
    assert checkpoint_step(recipe_env, path) == 3
    _, out, _ = cli("--json", "status")
    assert json.loads(out)["state"] == 4


@pytest.mark.parametrize("steps,step,needle", [
    ("  - move_joint: [0, 0, 0, 0, 100, 0]\n  - move_joint: {to: [0, 0, 0, 0, 100, 0], relative: true}\n",
     2, "the move would end with J5 = 200.0 deg, outside the allowed range -124 .. 124 deg; nothing was sent"),
    ("  - set: {tcp_boundary: [300, -300, 300, -300, 500, 0], fence: on}\n"
     "  - move_line: [250, 0, 200, 180, 0, 0]\n  - move_line: [350, 0, 200, 180, 0, 0]\n", 3, "controller error 35"),
    ("  - move_line: [250, 0, 200, 180, 0, 0]\n  - move_arc: {via: [260, 0, 200, 180, 0, 0], "
     "to: [270, 0, 200, 180, 0, 0]}\n", 2, "on one line: no arc passes through them"),
])
def test_check_catches_limits_and_boundaries(write, cli, steps, step, needle):
    write("r.yaml", "version: 1\nsteps:\n" + steps)
    code, _, err = cli("recipe", "check", "r.yaml")
    assert code == 4
    assert f"step {step} of " in err and needle in err, err


@pytest.mark.parametrize("signum, reason", [(signal.SIGINT, "interrupted (Ctrl-C)"),
                                            (signal.SIGTERM, "ended by SIGTERM"), (signal.SIGHUP, "ended by SIGHUP")])
def test_a_signal_mid_recipe_stops_checkpoints_and_resumes(write, cli, slow_sim, recipe_env, signum, reason):
    """Ctrl-C, and what does the same: kill, timeout, systemctl stop (SIGTERM), a closed terminal (SIGHUP)."""
    path = write("faulty.yaml", FAULTY)
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "--json", "-r", slow_sim.target, "run", str(path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=recipe_env, cwd=ROOT)
    watcher = when_moving_to_b(slow_sim, lambda: proc.send_signal(signum))
    out, err = proc.communicate(timeout=30)
    watcher.join(5)
    assert proc.returncode == 128 + signum, out + err
    stopped = next(e for e in events(out) if e.get("event") == "stopped")
    assert (stopped["step"], stopped["reason"], stopped["arm_stopped"]) == (2, reason, True)
    assert events(out)[-1]["error"]["kind"] == "interrupted"
    assert_stopped_mid_move(slow_sim)
    assert checkpoint_step(recipe_env, path, slow_sim) == 2
    assert resume_fast(slow_sim, cli) == [2, 3, 4]


def test_a_closed_stdout_mid_recipe_stops_the_arm(write, cli, slow_sim, recipe_env):
    """`lite6 --json run ... | head -1`: the reader leaves; the next event (step 2 done) stops the arm (141)."""
    path = write("faulty.yaml", FAULTY)
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "--json", "-r", slow_sim.target, "run", str(path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=recipe_env, cwd=ROOT)
    watcher = when_moving_to_b(slow_sim, proc.stdout.close)
    err = proc.stderr.read()
    proc.wait(30)
    watcher.join(5)
    assert proc.returncode == 128 + signal.SIGPIPE, err
    assert "Traceback" not in err and err.startswith("lite6: error: step 3 of 4")  # told on stderr
    assert "stdout closed (SIGPIPE); the arm is stopped" in err
    state, j1 = slow_sim.call(lambda ctl: (ctl.s.state, ctl.s.joints[0]))
    assert state == 4 and j1 == pytest.approx(B_J1, abs=1e-6)  # step 2 ended, step 3 never started
    assert checkpoint_step(recipe_env, path, slow_sim) == 3
    assert resume_fast(slow_sim, cli) == [3, 4]


IN_LOOP = """
    version: 1
    vars: {parts: 0}
    poses:
      a: {joints: [0, 10, 40, 0, 30, 0]}
    procedures:
      pick:
        params: [slot]
        steps:
          - move_joint: {to: ["{slot * 30}", 10, 40, 0, 30, 0], speed: 15}
          - count: parts
          - move_joint: {to: a, speed: 120}
    on_error:
      - gpio: {controller: 0, value: 1}
    steps:
      - repeat:
          until: parts >= 3
          max: 5
          as: i
          steps:
            - call: {procedure: pick, vars: {slot: "{i}"}}
      - log: "parts {parts}"
    """


def test_an_error_in_a_procedure_in_a_loop_runs_on_error_and_resumes_exactly(write, cli, slow_sim, recipe_env):
    """The second iteration's first move collides: stop first, on_error, checkpoint; --resume finishes."""
    path = write("faulty.yaml", IN_LOOP)

    def second_pick(ctl) -> bool:
        task = ctl.current
        return task is not None and abs(getattr(task, "goal", [0])[0] - math.radians(30)) < 1e-6 \
            and task.elapsed > 0.3

    watcher = when_sim(slow_sim, second_pick, lambda: slow_sim.call(lambda ctl: faults.inject(ctl, "collision")))
    code, out, err = cli("--json", "-r", slow_sim.target, "run", "faulty.yaml")
    watcher.join(5)
    assert code == 4, out + err
    evs = events(out)
    stopped = next(e for e in evs if e.get("event") == "stopped")
    assert (stopped["step"], stopped["line"], stopped["arm_stopped"]) == (1, 9, True)
    assert "at faulty:15 > repeat 2 > faulty:20 > pick:9" in evs[-1]["error"]["message"]
    state, j1, lamp = slow_sim.call(lambda ctl: (ctl.s.state, ctl.s.joints[0], ctl.s.io.controller_outputs & 1))
    assert state == 4 and 0.01 < j1 < math.radians(30) - 0.01  # stopped on the way
    assert lamp == 1  # on_error ran, after the stop
    kinds = [e.get("event") for e in evs]
    assert kinds.index("stopped") < kinds.index("handler")
    assert next(e for e in evs if e.get("event") == "handler")["label"] == "gpio controller 0 = 1"
    data = json.loads(default_path(path, recipe_env, slow_sim.target).read_text())
    assert data["path"] == "faulty:15 > repeat 2 > faulty:20 > pick:9"
    assert data["vars"]["faulty.yaml:parts"] == 1 and data["next_step"] == 1
    done_before = [e["step"] for e in evs if e.get("event") == "step"]
    assert done_before == [1, 2]  # the first pick: both moves
    assert cli("-r", slow_sim.target, "recover")[0] == 0
    slow_sim.call(lambda ctl: setattr(ctl, "clock", SimClock(100, start=ctl.tick_time)))
    code, out, err = cli("--json", "-r", slow_sim.target, "run", "faulty.yaml", "--resume")
    assert code == 0, out + err
    evs = events(out)
    assert [e["step"] for e in evs if e.get("event") == "step"] == [1, 2, 1, 2, 3]  # picks 2 and 3, the log
    assert evs[-2]["message"] == "parts 3"
    assert slow_sim.call(lambda ctl: ctl.s.joints[0]) == pytest.approx(0.0, abs=1e-6)
    assert not default_path(path, recipe_env, slow_sim.target).exists()
