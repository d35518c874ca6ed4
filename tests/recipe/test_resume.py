"""Resume after every fault halfway through a step: the run ends where the recipe does, never past it.

A relative step is resolved when it starts; the checkpoint carries its absolute target, so the
resumed run finishes that step instead of running its whole offset again from where the arm
stopped. After a lost connection (a drop, silence, a stall) the checkpoint says the step may have
finished, and the resumed run decides from the arm's pose.
"""

from __future__ import annotations

import json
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

GOAL = (250.0, 40.0, 200.0)  # where both recipes end
RELATIVE = """
    version: 1
    steps:
      - move_joint: {pose: [250, 0, 200, 180, 0, 0]}
      - move_line: {to: [0, 40, 0, 0, 0, 0], relative: true, speed: 10}
      - gripper: open
    """
ABSOLUTE = RELATIVE.replace("{to: [0, 40, 0, 0, 0, 0], relative: true, speed: 10}",
                            "{to: [250, 40, 200, 180, 0, 0], speed: 10}")
FORMS = {"relative": (RELATIVE, 83), "absolute": (ABSOLUTE, 21)}  # the recipe, step 2's register
FAST = {"LITE6_TIMEOUT": "1"}  # silence and stalls are noticed within a second


def when_halfway(sim, register: int, action) -> threading.Thread:
    """Run `action` once step 2 (a 4 s line on the simulator's clock) is well under way."""
    def halfway(ctl) -> bool:
        task = ctl.current
        return task is not None and getattr(task, "register", None) == register and task.elapsed > 1.5

    return when_sim(sim, halfway, action)


def tcp(sim) -> list[float]:
    return sim.call(lambda ctl: list(ctl.tcp_pose()))


def checkpoint(env, path, sim) -> dict:
    """The recipe's checkpoint on `sim` (checkpoints are kept per arm)."""
    return json.loads(default_path(path, env, sim.target).read_text())


def stopped_short(sim) -> None:
    """The arm stands still between the start of step 2 (y = 0) and its end (y = 40)."""
    y = tcp(sim)[1]
    assert 5 < y < 35, y
    time.sleep(0.05)
    assert tcp(sim)[1] == y


def settle(sim) -> None:
    """Wait (on a fast clock) until the simulator has no motion left."""
    sim.call(lambda ctl: setattr(ctl, "clock", SimClock(100, start=ctl.tick_time)))
    deadline = time.monotonic() + 10
    while sim.call(lambda ctl: ctl.current is not None or bool(ctl.queue)) and time.monotonic() < deadline:
        time.sleep(0.02)


def resume_and_check(sim, cli) -> tuple[list[int], str]:
    """--resume on a fast clock; the arm ends at the recipe's end within 0.1 mm."""
    settle(sim)
    code, out, err = cli("--json", "-r", sim.target, "run", "r.yaml", "--resume")
    assert code == 0, out + err
    pose = tcp(sim)
    assert pose[:3] == pytest.approx(GOAL, abs=0.1)
    assert abs(abs(pose[3]) - 3.14159265) < 1e-3 and pose[4:] == pytest.approx([0, 0], abs=1e-3)
    return [e["step"] for e in events(out) if e.get("event") == "step"], err


def recover(sim, cli) -> None:
    sim.call(lambda ctl: faults.inject(ctl, "clear"))  # releases a pressed e-stop
    assert cli("-r", sim.target, "recover")[0] == 0


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("fault,code", [("estop", 4), ("collision", 4), ("drop", 3)])
def test_a_fault_halfway_then_resume_ends_at_the_recipes_end(write, cli, slow_sim, recipe_env, form, fault, code):
    text, register = FORMS[form]
    path = write("r.yaml", text)
    watcher = when_halfway(slow_sim, register, lambda: slow_sim.call(lambda ctl: faults.inject(ctl, fault)))
    got, out, err = cli("--json", "-r", slow_sim.target, "run", "r.yaml")
    watcher.join(5)
    assert got == code, out + err
    stopped_short(slow_sim)
    saved = checkpoint(recipe_env, path, slow_sim)
    assert saved["next_step"] == 2
    assert saved["target"]["pose"][:3] == pytest.approx(GOAL, abs=1e-3)  # resolved when step 2 started
    assert saved["finished"] == ("unknown" if fault == "drop" else "no")
    if code == 4:
        recover(slow_sim, cli)
    steps, _ = resume_and_check(slow_sim, cli)
    assert steps == [2, 3]


@pytest.mark.parametrize("form", FORMS)
def test_silence_halfway_the_step_finished_meanwhile_and_resume_does_not_repeat_it(
        write, cli, slow_sim, recipe_env, form):
    """The controller stops answering; the stop cannot be confirmed and the arm finishes the step."""
    text, register = FORMS[form]
    path = write("r.yaml", text)
    watcher = when_halfway(slow_sim, register, lambda: slow_sim.call(lambda ctl: faults.inject(ctl, "silence")))
    got, out, err = cli("--json", "-r", slow_sim.target, "run", "r.yaml", env=FAST)
    watcher.join(5)
    assert got == 3, out + err
    assert next(e for e in events(out) if e.get("event") == "stopped")["arm_stopped"] is False
    saved = checkpoint(recipe_env, path, slow_sim)
    assert (saved["next_step"], saved["finished"]) == (2, "unknown")
    slow_sim.call(lambda ctl: faults.inject(ctl, "clear"))
    steps, err = resume_and_check(slow_sim, cli)
    assert steps == [3]  # step 2 is not run again: the arm was at its target
    assert "step 2 had reached its target before the run stopped: continuing with step 3" in err


@pytest.mark.parametrize("form", FORMS)
def test_a_stall_halfway_then_resume_ends_at_the_recipes_end(write, cli, slow_sim, recipe_env, form):
    """Replies 5 s late: the client gives up after 1 s; where the arm is decides the resume."""
    text, register = FORMS[form]
    path = write("r.yaml", text)
    watcher = when_halfway(slow_sim, register, lambda: slow_sim.call(lambda ctl: faults.inject(ctl, "delay", 5)))
    got, out, err = cli("--json", "-r", slow_sim.target, "run", "r.yaml", env=FAST)
    watcher.join(5)
    assert got == 3, out + err
    saved = checkpoint(recipe_env, path, slow_sim)
    assert (saved["next_step"], saved["finished"]) == (2, "unknown")
    assert saved["target"]["pose"][:3] == pytest.approx(GOAL, abs=1e-3)
    slow_sim.call(lambda ctl: faults.inject(ctl, "clear"))
    time.sleep(0.5)  # replies still owed to the client that gave up
    if slow_sim.call(lambda ctl: ctl.s.error_code):
        recover(slow_sim, cli)
    steps, _ = resume_and_check(slow_sim, cli)
    assert steps[-1] == 3 and steps in ([2, 3], [3])


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_halfway_then_resume_ends_at_the_recipes_end(write, cli, slow_sim, recipe_env, form, signum):
    text, register = FORMS[form]
    path = write("r.yaml", text)
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "--json", "-r", slow_sim.target, "run", str(path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=recipe_env, cwd=ROOT)
    watcher = when_halfway(slow_sim, register, lambda: proc.send_signal(signum))
    out, err = proc.communicate(timeout=30)
    watcher.join(5)
    assert proc.returncode == 128 + signum, out + err
    stopped_short(slow_sim)
    saved = checkpoint(recipe_env, path, slow_sim)
    assert (saved["next_step"], saved["finished"]) == (2, "no")
    steps, _ = resume_and_check(slow_sim, cli)
    assert steps == [2, 3]


def test_a_relative_joint_step_resumes_to_its_joint_target(write, cli, slow_sim, recipe_env):
    write("r.yaml", """
        version: 1
        steps:
          - move_joint: [0, 10, 40, 0, 30, 0]
          - move_joint: {to: [60, 0, 0, 0, 0, 0], relative: true, speed: 15}
        """)
    watcher = when_halfway(slow_sim, 83, lambda: slow_sim.call(lambda ctl: faults.inject(ctl, "collision")))
    assert cli("-r", slow_sim.target, "run", "r.yaml")[0] == 4
    watcher.join(5)
    j1 = slow_sim.call(lambda ctl: ctl.s.joints[0])
    assert 0.1 < j1 < 0.95
    recover(slow_sim, cli)
    settle(slow_sim)
    assert cli("-r", slow_sim.target, "run", "r.yaml", "--resume")[0] == 0
    assert slow_sim.call(lambda ctl: ctl.s.joints[0]) == pytest.approx(1.0471976, abs=1e-4)  # 60 deg, not more


def test_a_tool_frame_step_resumes_to_its_target(write, cli, slow_sim, recipe_env):
    write("r.yaml", """
        version: 1
        steps:
          - move_joint: {pose: [250, 0, 200, 180, 0, 0]}
          - move_line: {to: [0, -40, 0, 0, 0, 0], tool: true, speed: 10}
        """)  # roll 180: the tool's -y is the base's +y
    watcher = when_halfway(slow_sim, 21, lambda: slow_sim.call(lambda ctl: faults.inject(ctl, "estop")))
    assert cli("-r", slow_sim.target, "run", "r.yaml")[0] == 4
    watcher.join(5)
    stopped_short(slow_sim)
    recover(slow_sim, cli)
    steps, _ = resume_and_check(slow_sim, cli)
    assert steps == [2]


def test_an_arc_stopped_partway_is_refused_with_the_way_on(write, cli, slow_sim, recipe_env):
    path = write("r.yaml", """
        version: 1
        steps:
          - move_joint: {pose: [250, 0, 200, 180, 0, 0]}
          - move_arc: {via: [280, 30, 200, 180, 0, 0], to: [310, 0, 200, 180, 0, 0], speed: 10}
        """)
    watcher = when_halfway(slow_sim, 27, lambda: slow_sim.call(lambda ctl: faults.inject(ctl, "collision")))
    assert cli("-r", slow_sim.target, "run", "r.yaml")[0] == 4
    watcher.join(5)
    assert checkpoint(recipe_env, path, slow_sim)["target"]["arc_start"][:3] == pytest.approx([250, 0, 200], abs=1e-3)
    recover(slow_sim, cli)
    before = tcp(slow_sim)
    code, _, err = cli("-r", slow_sim.target, "run", "r.yaml", "--resume")
    assert code == 1, err
    assert "step 2 (r.yaml:4, move_arc via" in err and "stopped partway along its arc" in err
    assert "(250.0, 0.0, 200.0 mm)" in err and "--start-at 3" in err
    assert tcp(slow_sim) == pytest.approx(before, abs=1e-6)  # nothing moved
    assert default_path(path, recipe_env, slow_sim.target).exists()  # the checkpoint stays


def test_a_checkpoint_that_cannot_be_written_is_reported_with_the_stops_reason(write, cli, slow_sim, tmp_path):
    write("r.yaml", RELATIVE)
    (tmp_path / "afile").write_text("")
    watcher = when_halfway(slow_sim, 83, lambda: slow_sim.call(lambda ctl: faults.inject(ctl, "collision")))
    code, out, err = cli("-r", slow_sim.target, "run", "r.yaml", "--checkpoint", "afile/cp.json")
    watcher.join(5)
    assert code == 4, err
    assert "Traceback" not in err
    assert "step 2 of 3 (r.yaml:4, move_line by [0, 40, 0, 0, 0, 0]): " in err and "error 31" in err
    assert "the checkpoint could not be written (afile is not a directory)" in err
    assert "--start-at 2` runs step 2 again (its whole offset again, from where the arm is)" in err


def test_a_full_disk_is_reported_with_the_stops_reason(write, cli, slow_sim, monkeypatch):
    import errno

    from lite6cli.recipe import checkpoint as cp

    def full(path, data):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(cp, "write", full)
    write("r.yaml", ABSOLUTE)
    watcher = when_halfway(slow_sim, 21, lambda: slow_sim.call(lambda ctl: faults.inject(ctl, "estop")))
    code, out, err = cli("-r", slow_sim.target, "run", "r.yaml")
    watcher.join(5)
    assert code == 4 and "Traceback" not in err
    assert "error 1" in err and "could not be written" in err and "No space left on device" in err


IN_A_LOOP = """
    version: 1
    vars: {rounds: 0}
    steps:
      - move_joint: {pose: [250, 0, 200, 180, 0, 0]}
      - repeat:
          until: rounds >= 2
          max: 5
          steps:
            - move_line: {to: [0, 20, 0, 0, 0, 0], relative: true, speed: 5}
            - count: rounds
      - gripper: open
    """


def test_a_relative_step_in_a_loop_resumes_at_the_target_it_had(write, cli, slow_sim, recipe_env):
    """A fault in the loop's second round: the checkpoint keeps pc, vars, path and the step's target."""
    path = write("r.yaml", IN_A_LOOP)

    watcher = when_sim(slow_sim, lambda ctl: ctl.tcp_pose()[1] > 28,  # halfway along round 2 (y 20 -> 40)
                       lambda: slow_sim.call(lambda ctl: faults.inject(ctl, "collision")), timeout=30)
    got, out, err = cli("--json", "-r", slow_sim.target, "run", "r.yaml")
    watcher.join(5)
    assert got == 4, out + err
    y = tcp(slow_sim)[1]
    assert 28 < y < 39, y
    saved = checkpoint(recipe_env, path, slow_sim)
    assert saved["next_step"] == 2 and saved["finished"] == "no"
    assert saved["target"]["pose"][:3] == pytest.approx(GOAL, abs=1e-3)  # where round 2 was going
    assert isinstance(saved["pc"], int) and saved["vars"]["r.yaml:rounds"] == 1
    assert saved["path"] == "r:5 > repeat 2 > r:9"
    recover(slow_sim, cli)
    steps, _ = resume_and_check(slow_sim, cli)  # not 20 mm more from where it stopped: y ends at 40
    assert steps == [2, 3]  # `count` is not a step
