"""The friendly forms docs/COVERAGE.md counts strictly (their frames are compared with the SDK's
in tests/interop/test_strict_rows.py): on the simulator, what they answer and show in --json,
and bad input refused with exit 2 before anything is sent."""

from __future__ import annotations

import pytest

from ..helpers import private_env
from ..inprocess import sent_registers
from ..inprocess import traced as run
from ..inprocess import traced_json as as_json


@pytest.fixture
def environ(tmp_path):
    return private_env(tmp_path)


def _ready(environ):
    run(environ, "enable")
    run(environ, "move", "line", "250", "0", "200", "180", "0", "0")


def test_the_linear_speed_limit_factor_is_set_and_read_back(environ):
    # the controller's default, 1.2 (the SDK's set_linear_spd_limit_factor documents it)
    assert as_json(environ, "get", "linear-speed-limit-factor")[0]["linear_speed_limit_factor"] == 1.2
    _, err = run(environ, "set", "linear-speed-limit-factor", "1.5")
    assert sent_registers(err)[-1] == 232
    assert as_json(environ, "get", "linear-speed-limit-factor")[0]["linear_speed_limit_factor"] == 1.5


def test_harmonic_types_are_read_joint_by_joint(environ):
    data, err = as_json(environ, "get", "harmonic-types")
    assert data["harmonic_types"] == {f"J{n}": 1 for n in range(1, 7)}
    assert [r for r in sent_registers(err) if r != 1] == [102] * 6  # (1: the version read on connecting)


def test_mode_set_teach_with_motion_detection_off(environ):
    run(environ, "enable")
    data, _ = as_json(environ, "mode", "set", "teach", "--detection-param", "off")
    assert data["mode"] == 2 and data["detection_param"] == 1
    assert as_json(environ, "mode")[0]["mode"] == 2


def test_unsynchronised_joint_velocity_is_accepted(environ):
    run(environ, "enable")
    run(environ, "mode", "set", "joint-velocity")
    data, err = as_json(environ, "velocity", "joint", "10", "0", "0", "0", "0", "0", "--unsync", "--duration", "0.3")
    assert data["sync"] is False and data["duration"] == 0.3 and sent_registers(err)[-1] == 81
    run(environ, "velocity", "stop")


@pytest.mark.parametrize("kind", ["plan", "plan-keep"])
def test_check_from_the_plan_answers_and_moves_nothing(environ, kind):
    _ready(environ)
    before = as_json(environ, "get", "position")[0]["position"]
    data, _ = as_json(environ, "move", "line", "250", "50", "200", "180", "0", "0", "--check-from", kind)
    assert data["check_only"] is True and data["can_move"] is True
    data, _ = as_json(environ, "move", "line", "900", "0", "200", "180", "0", "0", "--check-from", kind, code=2)
    assert as_json(environ, "get", "position")[0]["position"] == before


def test_a_circle_in_the_tool_frame_ends_where_the_tool_frame_says(environ):
    _ready(environ)
    # the tool points down (roll 180): the tool's +y is the base's -y, its +z the base's -z;
    # half a circle from here through (0, 20, 20) to (0, 40, 0) in the tool frame ends 40 mm along -y
    data, _ = as_json(environ, "move", "circle", "0", "20", "20", "0", "0", "0", "0", "40", "0", "0", "0", "0",
                      "--tool", "--percent", "50")
    assert data["percent"] == 50
    x, y, z = as_json(environ, "get", "position")[0]["position"][:3]
    assert (x, y, z) == pytest.approx((250, -40, 200), abs=0.5)


def test_a_circle_with_axis_angle_orientations(environ):
    _ready(environ)
    run(environ, "--radians", "move", "circle", "250", "50", "200", "3.1416", "0", "0", "250", "0", "250",
        "3.1416", "0", "0", "--axis-angle", "--percent", "50")
    x, y, z = as_json(environ, "get", "position")[0]["position"][:3]
    # through (0, 200), (50, 200) and (0, 250) in y, z: centre (25, 225); half of it ends opposite the start
    assert (x, y, z) == pytest.approx((250, 50, 250), abs=0.5)


@pytest.mark.parametrize("args", [
    "set linear-speed-limit-factor 0", "set linear-speed-limit-factor -1", "set linear-speed-limit-factor 11",
    "set linear-speed-limit-factor x", "set linear-speed-limit-factor", "set linear-speed-limit-factor 1 2",
    "mode set servo --detection-param off", "mode set teach --detection-param maybe",
    "velocity joint 500 0 0 0 0 0 --unsync", "velocity joint 1 2 3 --unsync", "velocity line 900 0 0 0 0 0",
    "move line 250 0 200 180 0 0 --check-from sideways", "move home --check-from",
    "move circle 0 20 20 0 0 0 0 40 0 0 0 0 --tool --percent 2000",
    "move circle 900 20 20 0 0 0 0 40 0 0 0 0 --axis-angle",
])
def test_bad_input_is_exit_2_and_nothing_is_sent(environ, args):
    _, err = run(environ, *args.split(), code=2)
    assert "rror" in err and sent_registers(err) == [], err


def test_a_tool_frame_circle_out_of_reach_is_refused_before_sending(environ):
    _ready(environ)
    _, err = run(environ, "move", "circle", "0", "300", "0", "0", "0", "0", "0", "600", "0", "0", "0", "0",
                 "--tool", "--percent", "50", code=2)
    assert "lite6: error: " in err and 27 not in sent_registers(err), err
