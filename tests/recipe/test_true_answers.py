"""What a recipe says is true: messages read the values the run reached, every read of the arm
is checked before anything is sent, one error per fault, and `recipe check` counts what it ran."""

from __future__ import annotations

import json

import pytest

from ..inprocess import sent_registers


def test_stop_message_reads_the_count_when_it_runs(write, cli):
    path = write("stop.yaml", """
        version: 1
        vars: {parts: 0}
        steps:
          - repeat:
              times: 3
              steps:
                - count: parts
          - stop: {message: "done after {parts} parts"}
        """)
    code, out, err = cli("run", str(path))
    assert code == 0, err
    assert "done after 3 parts" in out + err
    code, out, err = cli("--json", "run", str(path))
    end = [json.loads(line) for line in out.splitlines() if line.strip()][-1]
    assert end["stopped"] == "done after 3 parts", end


def test_bare_stop_message_reads_the_value_too(write, cli):
    path = write("stop.yaml", """
        version: 1
        vars: {n: 0}
        steps:
          - set_var: {n: 7}
          - stop: "n is {n}"
        """)
    code, out, err = cli("run", str(path))
    assert code == 0 and "n is 7" in out + err, out + err


def test_error_line_names_the_step_with_its_run_time_values(write, cli):
    # reachable as numbers, refused by the controller's kinematics: the step was sent with X = 430
    path = write("far.yaml", """
        version: 1
        vars: {a: 0}
        steps:
          - set_var: {a: 430}
          - move_line: ["{a}", 0, 500, 180, 0, 0]
        """)
    code, out, err = cli("run", str(path))
    assert code == 4, err
    assert "move_line [430, 0, 500, 180, 0, 0]" in err, err
    assert "move_line [0, 0, 500" not in err, err


@pytest.mark.parametrize("read, message", [
    ("joint(7)", "joint(7): expected 1 .. 6"),
    ("pose(7)", "pose(7): expected 1 .. 6"),
    ("joint(0)", "joint(0): expected 1 .. 6"),
    ("analog_input(3)", "analog_input(3): expected 0 .. 1"),
    ("tool_analog(2)", "tool_analog(2): expected 0 .. 1"),
    ("pose(-1)", "pose(-1): expected 1 .. 6"),
    ("joint(k + 5)", "joint(7): expected 1 .. 6"),  # a value known before the run
    ("controller_input(99)", "controller_input(99): the pins are 0 .. 15"),
])
def test_every_read_is_checked_at_validation_nothing_sent(write, cli, read, message):
    path = write("reads.yaml", f"""
        version: 1
        vars: {{k: 2}}
        steps:
          - move_joint: [0, 10, 40, 0, 30, 0]
          - if: {{cond: "{read} > 0", then: [{{wait: 0.1}}]}}
        """)
    code, out, err = cli("--trace", "run", str(path))
    assert code == 2, err
    assert f"reads.yaml:5:17: bad expression: {message}" in err, err
    assert sent_registers(err) == [], err  # refused before connecting


def test_read_of_a_run_time_value_is_left_to_the_run(write, cli):
    path = write("reads.yaml", """
        version: 1
        vars: {k: 9}
        steps:
          - set_var: {k: 3}
          - if: {cond: "joint(k) > 1000", then: [{wait: 0.1}]}
        """)
    code, out, err = cli("run", str(path))
    assert code == 0, err


def test_unattended_while_without_max_is_one_error_not_two(write, cli):
    path = write("brk.yaml", """
        version: 1
        unattended: true
        steps:
          - while:
              cond: "controller_input(1) == 0"
              steps:
                - wait: 0.1
                - break
          - forever:
              - continue
        """)
    code, out, err = cli("recipe", "check", str(path))
    assert code == 2, err
    assert "(2 problems)" in err, err
    assert "outside a loop" not in err, err
    assert err.count("needs max: N") == 2, err


def test_check_counts_the_iterations_it_rehearsed(write, cli):
    path = write("cap.yaml", """
        version: 1
        vars: {n: 0}
        steps:
          - repeat:
              until: "n > 100"
              max: 50
              steps:
                - count: n
                - move_joint: [0, 10, 40, 0, 30, 0]
        """)
    code, out, err = cli("--json", "recipe", "check", str(path))
    assert code == 0, err
    d = json.loads(out)
    assert d["loops"] == {"cap.yaml:4 repeat": 3}, d
    assert d["steps"][0]["runs"] == 3, d
    assert "taken 3 times" in d["notes"][0], d
    code, out, err = cli("recipe", "check", str(path))
    assert "repeat: taken 3 times" in out and "taken 4" not in out, out
    assert "summed over all its runs" in out, out


def test_check_marks_a_branch_not_taken(write, cli):
    path = write("br.yaml", """
        version: 1
        steps:
          - if:
              cond: "controller_input(2) == 1"
              then: [{move_joint: [0, 20, 40, 0, 30, 0]}]
              else: [{wait: 0.5}]
        """)
    code, out, err = cli("recipe", "check", str(path))
    assert code == 0, err
    line = next(row for row in out.splitlines() if row.startswith("1 "))
    assert "not taken" in line and "0.00 s" not in line, out
    code, out, err = cli("--json", "recipe", "check", str(path))
    assert [s["runs"] for s in json.loads(out)["steps"]] == [0, 1]


def test_run_says_its_estimate_counts_a_condition_loop_once(write, cli):
    path = write("f.yaml", """
        version: 1
        vars: {n: 0}
        steps:
          - forever:
              - count: n
              - wait: 0.1
              - if: {cond: "n >= 3", then: [break]}
        """)
    code, out, err = cli("run", str(path))
    assert code == 0, err
    assert "running f (f.yaml): 1 step, about 0.1 s for one pass through each loop on a condition" in err, err


def test_a_read_in_log_text_is_checked_at_validation(write, cli):
    path = write("lg.yaml", """
        version: 1
        steps:
          - log: "j = {joint(7)}"
        """)
    code, out, err = cli("run", str(path))
    assert code == 2 and "lg.yaml:3:16: bad expression: joint(7): expected 1 .. 6" in err, err


def test_check_says_how_long_at_the_simulator_speed_in_force(write, cli):
    path = write("m.yaml", """
        version: 1
        steps:
          - move_joint: [0, 10, 40, 0, 30, 0]
        """)
    code, out, err = cli("--json", "recipe", "check", str(path))
    assert code == 0, err
    d = json.loads(out)
    assert d["target_speed"] == 200 and d["target_seconds"] == pytest.approx(d["total"] / 200, abs=1e-3), d
    code, out, err = cli("recipe", "check", str(path))
    assert "at the simulator's speed (200x, LITE6_SIM_SPEED)" in out, out
