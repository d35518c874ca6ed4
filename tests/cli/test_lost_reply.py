"""A request that may have started motion and got no readable reply is a link lost while the arm
may be moving (docs/DESIGN.md §3): it is stopped over a fresh connection, or the user is told it
may still be moving, with exit 3 — for every front end that sends motion."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from lite6cli.sim import faults

from ..helpers import ROOT, private_env, serving, when_sim

MOVE_LINE = ["move", "line", "250", "120", "200", "180", "0", "0", "--speed", "50"]


@pytest.fixture
def sim():
    with serving(5) as thread:
        yield thread


@pytest.fixture
def env(tmp_path: Path) -> dict[str, str]:
    return private_env(tmp_path)


def lite6(sim, env, *args: str, timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "lite6cli", "-r", sim.target, "--timeout", "1", *args],
                          env=env, cwd=ROOT, capture_output=True, text=True, timeout=timeout)


def ok(sim, env, *args: str) -> None:
    done = lite6(sim, env, *args)
    assert done.returncode == 0, done.stdout + done.stderr


def lose(sim, register: str, how: str = "silence") -> None:
    sim.call(lambda ctl: faults.inject(ctl, "lose-reply", register=register, how=how))


def moved_then_stopped(sim, moved: bool = True) -> bool:
    """The lost request was carried out (the arm left home) and the arm stands stopped."""
    state, joints, moving = sim.call(lambda ctl: (ctl.s.state, list(ctl.s.joints), ctl.current is not None))
    return state == 4 and not moving and (not moved or any(abs(q) > 1e-4 for q in joints))


def assert_stopped(done: subprocess.CompletedProcess, sim, register: str, moved: bool = True) -> None:
    err = done.stderr
    assert done.returncode == 3, done.stdout + err
    assert f"reply to {register}" in err and "the arm may have started moving" in err, err
    assert "the arm is stopped" in err and "Traceback" not in err, err
    assert moved_then_stopped(sim, moved)


@pytest.mark.parametrize("how", faults.LOSSES)
def test_move_line_without_a_readable_reply_is_stopped(sim, env, how):
    ok(sim, env, "enable")
    lose(sim, "move_line", how)
    assert_stopped(lite6(sim, env, *MOVE_LINE), sim, "move_line")


@pytest.mark.parametrize("how", ["silence", "tid"])
def test_move_joint_without_a_readable_reply_is_stopped(sim, env, how):
    ok(sim, env, "enable")
    lose(sim, "move_joint", how)
    assert_stopped(lite6(sim, env, "move", "joint", "60", "0", "0", "0", "0", "0", "--speed", "15"),
                   sim, "move_joint")


def test_servo_without_a_readable_reply_is_stopped(sim, env):
    ok(sim, env, "enable")
    ok(sim, env, "mode", "set", "servo")
    lose(sim, "move_servoj", "length")
    assert_stopped(lite6(sim, env, "servo", "joint", "10", "0", "20", "0", "20", "0"), sim, "move_servoj")


def test_velocity_without_a_readable_reply_is_stopped(sim, env):
    ok(sim, env, "enable")
    ok(sim, env, "mode", "set", "joint-velocity")
    lose(sim, "vc_set_jointv", "garbage")
    assert_stopped(lite6(sim, env, "velocity", "joint", "10", "0", "0", "0", "0", "0", "--duration", "5"),
                   sim, "vc_set_jointv")


def test_trajectory_playback_without_a_readable_reply_is_stopped(sim, env):
    ok(sim, env, "enable")
    ok(sim, env, "traj", "record", "start")
    ok(sim, env, "move", "joint", "40", "0", "0", "0", "0", "0", "--speed", "30")
    ok(sim, env, "traj", "record", "stop")
    ok(sim, env, "traj", "save", "lost.traj")
    ok(sim, env, "move", "joint", "0", "0", "0", "0", "0", "0", "--speed", "30")
    ok(sim, env, "traj", "load", "lost.traj")
    lose(sim, "play_traj")
    # a recording starts where the arm stood: the playback may not have left it yet
    assert_stopped(lite6(sim, env, "traj", "play"), sim, "play_traj", moved=False)


def test_a_gcode_line_without_a_readable_reply_is_stopped(sim, env, tmp_path):
    program = tmp_path / "square.gcode"
    program.write_text("G21\nG90\nG1 X250 Y120 Z200 F3000\n")
    lose(sim, "move_line", "tid")
    done = lite6(sim, env, "gcode", str(program))
    assert done.returncode == 3, done.stdout + done.stderr
    assert "square.gcode:3" in done.stderr and "the arm may have started moving" in done.stderr
    assert "the arm is stopped" in done.stderr and "Traceback" not in done.stderr
    assert moved_then_stopped(sim)


def test_a_recipe_step_without_a_readable_reply_is_stopped_with_a_checkpoint(sim, env, tmp_path):
    recipe = tmp_path / "lost.yaml"
    recipe.write_text("version: 1\nname: lost\nsteps:\n"
                      "  - move_line: {to: {pose: [250, 120, 200, 180, 0, 0]}, speed: 50}\n"
                      "  - move_line: {to: {pose: [250, 0, 200, 180, 0, 0]}, speed: 50}\n")
    checkpoint = tmp_path / "lost.checkpoint"
    lose(sim, "move_line", "silence")
    done = lite6(sim, env, "run", str(recipe), "--checkpoint", str(checkpoint))
    assert done.returncode == 3, done.stdout + done.stderr
    assert "step 1 of 2" in done.stderr and "the arm may have started moving" in done.stderr
    assert "the arm is stopped" in done.stderr and "Traceback" not in done.stderr
    assert checkpoint.exists()
    assert moved_then_stopped(sim)


def test_a_shell_line_without_a_readable_reply_is_stopped(sim, env):
    ok(sim, env, "enable")
    lose(sim, "move_line")
    done = subprocess.run([sys.executable, "-m", "lite6cli", "-r", sim.target, "--timeout", "1", "shell"],
                          input=" ".join(MOVE_LINE) + "\n", env=env, cwd=ROOT, capture_output=True,
                          text=True, timeout=60)
    assert "the arm may have started moving" in done.stderr and "the arm is stopped" in done.stderr, done.stderr
    assert moved_then_stopped(sim)


def test_the_warning_when_no_fresh_connection_can_be_made(sim, env):
    ok(sim, env, "enable")
    lose(sim, "move_line")
    # the request arrives and moves the arm; from then on the controller answers nobody
    watcher = when_sim(sim, lambda ctl: ctl.current is not None,
                       lambda: sim.call(lambda ctl: faults.inject(ctl, "silence")))
    done = lite6(sim, env, *MOVE_LINE)
    watcher.join(10)
    assert done.returncode == 3, done.stdout + done.stderr
    assert "the arm may have started moving" in done.stderr
    assert "could not be reached to stop it and may still be moving: check it now!" in done.stderr
    assert sim.call(lambda ctl: ctl.s.state) != 4  # nothing could stop it: the warning is true
