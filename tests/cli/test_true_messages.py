"""Messages say what is true: which command failed and why, units as labelled, dry runs as dry runs."""

from __future__ import annotations

import json

import pytest

from ..helpers import private_env
from ..inprocess import runner


@pytest.fixture
def lite6(tmp_path):
    """`lite6 ARGS` in-process on a private embedded simulator: (exit code, stdout, stderr)."""
    run = runner(private_env(tmp_path, sim_speed=200))
    assert run("enable")[0] == 0
    return run


def doc(lite6, *args):
    code, out, err = lite6("--json", *args)
    assert code == 0, err
    return json.loads(out)


# -- an error from before the command, and the command's own name -------------------------------
@pytest.mark.parametrize("args,typed", [
    (("gripper", "open"), "gripper open"),
    (("kin", "fk", "0", "0", "0", "0", "0", "0"), "kin fk"),
    (("move", "line", "250", "0", "200", "180", "0", "0"), "move line"),
])
def test_a_leftover_error_is_reported_as_one_from_before_the_command(lite6, args, typed):
    assert lite6("sim", "fault", "collision")[0] == 0
    code, _, err = lite6(*args)
    assert code == 4
    assert err.startswith(f"lite6: error: {typed}: the arm has been in error 31 (collision) since before this "
                          "command; `lite6 recover` clears it\n"), err
    for register in ("tgpio_w16b", "get_fk", "move_line"):
        assert register not in err
    assert lite6("recover")[0] == 0
    assert lite6(*args)[0] == 0


def test_an_error_that_arises_during_the_command_is_not_called_a_leftover(lite6):
    code, _, err = lite6("move", "joint", "0", "20", "40", "0", "20", "350")
    assert code == 0, err
    code, _, err = lite6("move", "line", "0", "0", "0", "0", "0", "-30", "--relative", "--speed", "5")
    assert code == 4
    assert "since before this command" not in err


def test_j6_wound_to_its_limit_by_a_line_is_named(lite6):
    assert lite6("move", "joint", "0", "20", "40", "0", "20", "350")[0] == 0
    code, _, err = lite6("move", "line", "0", "0", "0", "0", "0", "-30", "--relative", "--speed", "5")
    assert code == 4
    assert "as J6 reached its +360 deg limit: a straight line cannot turn it further, whatever the speed" in err
    assert "turn J6 back with a joint move" in err and "reduce speed" not in err


def test_error_24_with_j6_at_its_limit_is_not_called_a_speed_problem():
    """The firmware reports a line that winds J6 to +-360 deg as error 24 (speed)."""
    import math

    from lite6cli.client.arm import Arm

    class AtLimit(Arm):
        def joints(self):
            return [0.0, 0.3, 0.8, 0.0, 0.4, -2 * math.pi + 0.001]

    message, hint = AtLimit(None).describe_codes(24, 0)
    assert message == ("controller error 24 (speed limit) as J6 reached its -360 deg limit: a straight line "
                       "cannot turn it further, whatever the speed")
    assert hint.startswith("turn J6 back with a joint move") and "reduce speed" not in hint

    class Free(Arm):
        def joints(self):
            return [0.0, 0.3, 0.8, 0.0, 0.4, 1.0]

    assert "reduce speed" in Free(None).describe_codes(24, 0)[1]


def test_a_real_speed_error_still_says_reduce_speed(lite6):
    from lite6cli.client.arm import describe_error

    message, hint = describe_error(24, 0)
    assert "speed exceeds limit" in message and "reduce speed" in hint


# -- checks exit non-zero and name the limit -----------------------------------------------------
def test_check_pose_fails_with_exit_1_naming_the_limit(lite6):
    code, out, _ = lite6("kin", "check-pose", "420", "0", "-100", "180", "0", "0")
    assert (code, out) == (1, "NOT reachable: no IK solution within the joint limits (out of reach)\n")
    code, out, _ = lite6("kin", "check-pose", "250", "0", "200", "180", "0", "0")
    assert (code, out) == (0, "reachable\n")


def test_check_pose_names_the_boundary_it_is_outside(lite6):
    assert lite6("set", "tcp-boundary", "300", "-300", "300", "-300", "500", "0")[0] == 0
    assert lite6("set", "fence", "on")[0] == 0
    code, out, _ = lite6("--json", "kin", "check-pose", "250", "0", "-10", "180", "0", "0")
    assert code == 1
    assert json.loads(out)["limit"] == "z = -10 mm is outside the TCP boundary 0 .. 500 mm"


def test_check_joints_fails_with_exit_1_naming_each_joint(lite6):
    code, out, _ = lite6("kin", "check-joints", "0", "200", "0", "0", "400", "0")
    assert code == 1
    assert out == ("OUTSIDE the joint limits: J2 = 200 deg is outside -150 .. 150 deg; "
                   "J5 = 400 deg is outside -124 .. 124 deg\n")
    code, out, _ = lite6("--json", "--radians", "kin", "check-joints", "0", "0", "0", "0", "3", "0")
    assert code == 1
    assert json.loads(out)["outside"] == [{"joint": 5, "value": 3.0, "low": pytest.approx(-2.1642, abs=1e-4),
                                           "high": pytest.approx(2.1642, abs=1e-4)}]
    assert lite6("kin", "check-joints", "0", "0", "0", "0", "0", "0")[:2] == (0, "within limits\n")


# -- dry runs say so --------------------------------------------------------------------------
def test_dry_run_status_and_enable_say_they_are_dry_runs(lite6):
    code, out, _ = lite6("--dry-run", "status")
    assert code == 0 and out.rstrip().endswith("dry run: nothing was read from an arm; these are placeholder values")
    assert doc(lite6, "--dry-run", "status")["dry_run"] is True
    code, out, _ = lite6("--dry-run", "enable")
    assert code == 0
    assert out == "dry run: the frames above would enable the motors (all) and set state ready; nothing was sent\n"
    assert doc(lite6, "--dry-run", "enable") == {"enabled": "all", "dry_run": True}
    assert "dry_run" not in doc(lite6, "status") and "dry run" not in lite6("enable")[1]


@pytest.mark.parametrize("what", ["tcp-offset", "mount", "reset-on-stop", "self-collision", "limits"])
def test_a_dry_run_of_a_read_from_the_report_stream_says_it_reads_nothing(lite6, what):
    """These reads take a report frame, which a dry run has none of: exit 2 saying so, no traceback."""
    code, out, err = lite6("--dry-run", "get", what)
    assert code == 2 and out == "" and "Traceback" not in err, err
    assert err.startswith(f"lite6: error: dry run: `get {what}` reads the report stream"), err


def test_a_dry_run_capture_keeps_the_capture_file(lite6):
    code, out, _ = lite6("--dry-run", "calibrate", "tcp", "capture")
    assert code == 0 and out == "dry run: the frames above would read the pose; nothing was captured\n"
    assert doc(lite6, "calibrate", "tcp", "show")["poses"] == []


# -- units and columns as labelled ----------------------------------------------------------------
def test_get_dh_labels_its_angles_truly(lite6):
    d = doc(lite6, "get", "dh")
    assert d["units"] == {"angles": "deg", "lengths": "mm"}
    assert d["dh"]["J2"] == {"theta_offset": -90.0, "d": 0.0, "alpha": -90.0, "a": 0.0}
    assert d["dh"]["J1"]["d"] == pytest.approx(243.3, abs=1e-3)
    r = doc(lite6, "--radians", "get", "dh")
    assert r["units"]["angles"] == "rad" and r["dh"]["J3"]["alpha"] == pytest.approx(3.1416, abs=1e-4)
    code, out, _ = lite6("get", "dh")
    assert out.splitlines()[0].split() == ["joint", "theta", "offset", "(deg)", "d", "(mm)", "alpha", "(deg)",
                                           "a", "(mm)"]


def test_get_limits_has_column_names(lite6):
    code, out, _ = lite6("get", "limits")
    lines = out.splitlines()
    assert code == 0
    assert lines[0].split() == ["limit", "jerk", "/s^3", "min", "acc", "/s^2", "max", "acc", "/s^2", "min", "speed",
                                "/s", "max", "speed", "/s"]
    assert lines[1].startswith("tcp (mm)") and lines[2].startswith("joint (deg)")
    assert doc(lite6, "get", "limits")["limits"]["tcp"]["max_speed"] == 500.0


def test_report_all_fields_says_wire_units_and_stamps_each_report(lite6):
    code, out, _ = lite6("--json", "report", "--all-fields", "--count", "2")
    assert code == 0
    reports = [json.loads(line) for line in out.splitlines()]
    assert len(reports) == 2
    for r in reports:
        assert r["units"] == "wire (mm, rad)"
        assert r["wall"][:2] == "20" and r["wall"][10] == "T" and r["t"] >= 0  # when it arrived
    code, out, err = lite6("report", "--all-fields")
    assert "wire units (mm, rad" in err and out.startswith("t=")
    assert "units" not in doc(lite6, "report")  # the summary is in the command's units, as before


def test_gpio_controller_get_and_monitor_show_pins_in_the_same_order(lite6):
    assert lite6("gpio", "controller", "set", "0", "1")[0] == 0
    assert lite6("gpio", "controller", "set", "5", "1")[0] == 0
    _, out, _ = lite6("gpio", "controller", "get")
    row = next(line for line in out.splitlines() if line.startswith("outputs 0-15"))
    assert row.split()[-1] == "1000010000000000"
    _, out, _ = lite6("monitor", "--count", "1")
    row = next(line for line in out.splitlines() if "controller outputs 0-15" in line)
    assert "1000010000000000" in row


# -- servo codes ----------------------------------------------------------------------------------
def test_an_injected_servo_code_shows_in_errors_and_servo_dbmsg_reads_it_while_in_error(lite6):
    code, out, _ = lite6("sim", "fault", "servo", "--joint", "3", "--value", "35")
    assert code == 0 and "error 13" in out
    d = doc(lite6, "errors")
    assert d["error_code"] == 13
    assert [(s["joint"], s["code"]) for s in d["servo"]] == [(3, 35)]
    _, out, _ = lite6("errors")
    assert any(line.startswith("joint 3 servo  35") for line in out.splitlines()), out
    pairs = doc(lite6, "proto", "servo_dbmsg")["response"]["status_code_pairs"]
    assert pairs[5] == 35  # joint 3's (status, code) pair, while the arm is in error 13
    assert lite6("recover")[0] == 0
    assert doc(lite6, "errors")["servo"] == []  # clean-error clears the servo code with the error


def test_sim_fault_clear_points_at_lite6_recover(lite6):
    code, out, _ = lite6("sim", "fault", "clear")
    assert code == 0
    assert out == "injected faults cleared (an error the arm is in stays: `lite6 recover` clears it)\n"
    assert "clean-error" not in out
