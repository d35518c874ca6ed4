"""The rest of the protocol as recipe actions: analog and triggered outputs, velocity moves, servo
streams from a CSV, trajectories, `set:` with every setting, logs that read the arm.

Each runs on a throwaway simulator (what it did is read from the simulated controller), is
refused with file:line:column before anything is sent, and is timed by the estimate and the
rehearsal alike.
"""

from __future__ import annotations

import math
import re

import pytest

from lite6cli.app.settings import SETTINGS
from lite6cli.protocol import toolio
from lite6cli.recipe.estimate import estimate
from lite6cli.recipe.model import RecipeInvalid
from lite6cli.recipe.runner import Options, Runner
from lite6cli.recipe.simcheck import check, connect, sleep, throwaway_sim, wait_motion
from lite6cli.recipe.validate import validate

from .test_control import Log


def run(write, text: str, inputs: int = 0, *, simulated: bool = False):
    """The recipe on a throwaway simulator, on its clock; (log, runner, sim)."""
    plan = validate(write("r.yaml", text))
    sim = throwaway_sim()
    sim.controller.s.io.controller_inputs = inputs
    log = Log()
    runner = Runner(connect(sim), plan, log, Options(simulated=simulated),
                    wait=lambda on_poll: wait_motion(sim, runner.arm, on_poll), clock=lambda: sim.now,
                    sleep=lambda seconds: sleep(sim, seconds))
    runner.run()
    return log, runner, sim

HOME = "    - move_joint: [0, 10, 40, 0, 30, 0]\n"


def steps(*lines: str) -> str:
    return "version: 1\nsteps:\n" + HOME + "".join(f"    - {line}\n" for line in lines)


def test_analog_outputs_now_and_at_a_position(write):
    _, _, sim = run(write, steps("analog: {controller: 0, volts: 2.5}",
                                 "analog: {controller: 1, volts: 7, at: [250, 0, 200], radius: 5}",
                                 "gpio: {controller: 3, value: 1, at: [250, 0, 200], radius: 5}",
                                 "log: armed", "move_line: [250, 0, 200, 180, 0, 0]"))
    io = sim.controller.s.io
    assert io.analog_out[0] == toolio.analog_to_raw(2.5)
    assert io.analog_out[1] == toolio.analog_to_raw(7) and io.controller_outputs & (1 << 3)


def test_an_output_at_a_position_waits_for_the_tcp_to_pass(write):
    _, _, sim = run(write, steps("gpio: {tool: 1, value: 1, at: [250, 0, 200], radius: 5}",
                                 "move_line: [250, 100, 200, 180, 0, 0]"))  # never within 5 mm
    assert not sim.controller.s.io.tool_outputs & 0b10


def test_a_delayed_output_switches_after_its_delay(write):
    log, _, sim = run(write, steps("gpio: {controller: 2, value: 1, delay: 1.5}",
                                   "log: 'now {controller_output(2)}'", "wait: 1",
                                   "log: 'after 1 s {controller_output(2)}'", "wait: 1",
                                   "log: 'after 2 s {controller_output(2)}'"))
    assert log.messages == ["now 0", "after 1 s 0", "after 2 s 1"]


def test_velocity_moves_for_their_duration_then_position_mode(write):
    _, runner, sim = run(write, steps("velocity: {joints: [10, 0, 0, 0, 0, 0], duration: 1}"))
    assert math.degrees(sim.joints[0]) == pytest.approx(10, abs=0.6)
    assert sim.controller.s.mode == 0
    _, _, sim = run(write, steps("move_line: [250, 0, 200, 180, 0, 0]",
                                 "velocity: {line: [0, 0, 20, 0, 0, 0], duration: 0.5}"))
    assert sim.tcp_pose()[2] == pytest.approx(210, abs=1.0) and sim.controller.s.mode == 0


def test_a_servo_stream_follows_the_csv_and_ends_in_position_mode(write):
    rows = "\n".join(f"{i * 0.05:g},10,40,0,30,0" for i in range(101))
    write("wave.csv", "j1,j2,j3,j4,j5,j6\n" + rows + "\n")
    log, runner, sim = run(write, steps("servo_stream: {file: wave.csv, rate: 100}"), simulated=True)
    assert math.degrees(sim.joints[0]) == pytest.approx(5.0, abs=0.05) and sim.controller.s.mode == 0


def test_a_servo_stream_that_does_not_start_where_the_arm_is_is_not_sent(write):
    write("far.csv", "30,10,40,0,30,0\n31,10,40,0,30,0\n")
    with pytest.raises(Exception, match="first row is 30.0 deg from where the arm is"):
        run(write, steps("servo_stream: far.csv"))


def test_a_trajectory_is_recorded_saved_and_played_back(write):
    log, _, sim = run(write, steps("traj: {record: on}", "move_joint: [20, 10, 40, 0, 30, 0]",
                                   "move_joint: [0, 10, 40, 0, 30, 0]", "traj: {record: off}",
                                   "traj: {save: t1}", "move_joint: [-20, 10, 40, 0, 30, 0]",
                                   "traj: {play: t1, times: 1, speed: 2}"))
    assert math.degrees(sim.joints[0]) == pytest.approx(0, abs=0.1)  # the recording ends at home
    assert sim.controller.s.mode == 0


def test_a_rehearsal_skips_a_trajectory_only_the_arm_has(write):
    result = check(validate(write("r.yaml", steps("traj: {play: on_the_arm.traj}"))))
    assert result.failure is None
    assert result.notes == ["r.yaml:4: the trajectory 'on_the_arm.traj' is on the controller, not on the "
                            "rehearsal's simulator: its playback was skipped (and not timed)"]


def test_set_takes_every_setting_of_the_table(write):
    values = {"tcp-offset": "[0, 0, 20, 0, 0, 0]", "tcp-load": "{mass: 0.2, center: [0, 0, 10]}",
              "collision-sensitivity": "3", "teach-sensitivity": "2", "tcp-jerk": "10000",
              "tcp-max-acc": "5000", "joint-jerk": "2000", "joint-max-acc": "500", "reduced-tcp-speed": "100",
              "reduced-joint-speed": "50", "tcp-boundary": "[500, -500, 500, -500, 600, -100]",
              "reduced-joint-ranges": "[-360, 360, -150, 150, -3, 300, -360, 360, -124, 124, -360, 360]",
              "gravity": "[0, 0, -1]", "mount": "[0, 0]", "world-offset": "[0, 0, 0, 0, 0, 0]",
              "tool-model": "[cylinder, 20, 50, 0, 0, 0]", "cmd-mat-history": "5", "fdb-mat-history": "12",
              "external-device-monitor": "[bio-gripper-g2, 25]", "tgpio-monitor": "[on, 50]",
              "linear-speed-limit-factor": "1.2", "controller-input-function": "[8, teach]",
              "controller-output-function": "[10, in-motion]"}
    settable = [n for n in SETTINGS if not SETTINGS[n].confirm]  # one that asks first (dh) is refused
    names = [n for n in settable if n not in values]  # the rest are on/off
    body = "\n".join(f"        {n.replace('-', '_')}: {values.get(n, 'off')}" for n in settable)
    plan = validate(write("r.yaml", f"version: 1\nsteps:\n  - set:\n{body}\n"))
    assert [s[0] for s in plan.steps[0].args["settings"]] == [n.replace("-", "_") for n in settable]
    assert names and all(SETTINGS[n].metavar == "on|off" for n in names)
    _, _, sim = run(write, f"version: 1\nsteps:\n  - set:\n{body}\n")
    kept = sim.controller.s.settings
    assert kept.collision_sensitivity == 3 and kept.teach_sensitivity == 2 and kept.tcp_load[0] == pytest.approx(0.2)


def test_estimates_and_the_rehearsal_time_the_new_actions(write):
    write("wave.csv", "".join(f"{i * 0.02:g},10,40,0,30,0\n" for i in range(51)))
    plan = validate(write("r.yaml", steps("velocity: {joints: [10, 0, 0, 0, 0, 0], duration: 1.5}",
                                          "move_joint: [0, 10, 40, 0, 30, 0]",
                                          "servo_stream: {file: wave.csv, rate: 50}",
                                          "analog: {controller: 0, volts: 1}", "traj: {record: off}")))
    seconds = estimate(plan.steps, [0.0] * 6)
    assert seconds[1] == 1.5 and seconds[3] == pytest.approx(51 / 50) and seconds[4] == seconds[5] == 0
    assert seconds[2] > 0  # back from where the velocity left J1
    result = check(plan)
    assert result.failure is None
    assert result.durations[1] == pytest.approx(1.5, abs=0.01)
    assert result.durations[3] == pytest.approx(51 / 50, abs=0.05)


def test_a_log_reads_the_arm_when_it_runs(write):
    log, _, _ = run(write, "version: 1\nvars: {n: 2}\nsteps:\n  - move_line: [250, 0, 200, 180, 0, 0]\n"
                    "  - log: 'z = {pose(3)} mm, n + 1 = {n + 1}, in {controller_input(2)}'\n", 0b100)
    assert log.messages == ["z = 200 mm, n + 1 = 3, in 1"]


BAD = [
    ("analog: {controller: 2, volts: 1}", "r.yaml:4:28: controller analog output = 2 is outside the allowed range 0 .. 1"),
    ("analog: {controller: 0, volts: 12}", "r.yaml:4:38: volts = 12 is outside the allowed range"),
    ("analog: {tool: 0, volts: 1}", "r.yaml:4:16: analog: the Lite 6's tool has analog inputs only"),
    ("analog: {controller: 0, volts: 1, delay: 2}", "r.yaml:4:41: delay: the controller delays digital outputs only"),
    ("gpio: {controller: 3, value: 1, delay: -1}", "r.yaml:4:46: delay = -1 must be at least 0 seconds"),
    ("gpio: {controller: 3, value: 1, delay: 1, at: [1, 2, 3]}", "r.yaml:4:49: delay and at are two different triggers"),
    ("gpio: {controller: 3, value: 1, at: [1, 2]}", "r.yaml:4:43: at: expected 3 numbers, got 2"),
    ("gpio: {controller: 3, value: 1, at: [900, 0, 0]}", "r.yaml:4:44: X = 900 is outside the allowed range"),
    ("gpio: {controller: 3, value: 1, radius: 3}", "r.yaml:4:39: radius belongs to at:"),
    ("velocity: {joints: [10, 0, 0, 0, 0, 0]}", "r.yaml:4:17: velocity needs 'duration'"),
    ("velocity: {joints: [500, 0, 0, 0, 0, 0], duration: 1}", "r.yaml:4:26: V1 = 500 is outside the allowed range 0 .. 180 deg/s"),
    ("velocity: {line: [2000, 0, 0, 0, 0, 0], duration: 1}", "r.yaml:4:24: VX VY VZ = 2000 is outside the allowed range"),
    ("velocity: {joints: [1, 0, 0, 0, 0, 0], duration: 0}", "r.yaml:4:56: duration = 0 must be more than 0 seconds"),
    ("velocity: {joints: [1, 0, 0, 0, 0, 0], tool: true, duration: 1}", "r.yaml:4:46: tool belongs to line:"),
    ("traj: {play: 'no/slash'}", "r.yaml:4:20: trajectory name 'no/slash' holds a path separator"),
    ("traj: {play: t, times: 0}", "r.yaml:4:30: times = 0 is outside the allowed range 1 .. 1000"),
    ("traj: {play: t, speed: 3}", "r.yaml:4:30: speed = 3 is not a playback speed factor (1, 2 or 4)"),
    ("traj: {save: t, times: 2}", "r.yaml:4:23: times belongs to play:"),
    ("traj: {save: t, load: t}", "r.yaml:4:13: traj does one of play: NAME, record: on|off, save: NAME, load: NAME"),
    ("servo_stream: missing.csv", "r.yaml:4:21: cannot read missing.csv"),
    ("servo_stream: bad.csv", "r.yaml:4:21: bad.csv:3: J2 = 200 is outside the allowed range"),
    ("servo_stream: {file: bad.csv, rate: 5000}", "r.yaml:4:43: rate = 5000 is outside the allowed range 1 .. 1000 Hz"),
    ("log: 'z = {pose(9)}'", None),  # a pin that does not exist is found when it runs: see below
    ("log: 'z = {poses(3)}'", "r.yaml:4:18: bad expression: calls are not allowed (poses(...))"),
]


@pytest.mark.parametrize("line,message", [b for b in BAD if b[1] is not None])
def test_bad_input_is_refused_with_its_place(write, line, message):
    write("bad.csv", "j1,j2,j3,j4,j5,j6\n0,10,40,0,30,0\n0,200,40,0,30,0\n")
    with pytest.raises(RecipeInvalid) as info:
        validate(write("r.yaml", steps(line)))
    found = [f"{p.mark}: {p.message}" for p in info.value.problems]
    assert len(found) == 1 and found[0].startswith(message), found


def test_a_bad_step_exits_2_before_anything_is_sent(write, cli):
    write("r.yaml", steps("velocity: {joints: [500, 0, 0, 0, 0, 0], duration: 1}"))
    # nothing listens there: a connection attempt would exit 3, not 2
    code, out, err = cli("-r", "tcp://127.0.0.1:21499", "run", "r.yaml")
    assert code == 2 and "r.yaml:4:26: V1 = 500 is outside the allowed range" in err
    code, out, err = cli("recipe", "check", "r.yaml")
    assert code == 2 and "r.yaml:4:26:" in err


def test_a_read_out_of_range_in_a_log_is_refused_at_validation(write):
    with pytest.raises(RecipeInvalid) as info:  # before anything is sent, as a condition's read is
        validate(write("r.yaml", steps("log: 'z = {pose(9)}'")))
    found = [f"{p.mark}: {p.message}" for p in info.value.problems]
    assert len(found) == 1 and re.match(r"r.yaml:4:\d+: bad expression: pose\(9\): expected 1 .. 6", found[0]), found
