"""Every motion form with an end or a path outside the workspace is refused, with no motion frame sent:
the CLI, the shell (the same commands), `lite6 run` and `recipe check`."""

from __future__ import annotations

import io
import math
import sys
import textwrap

import pytest

from lite6cli.app.env import Environment
from lite6cli.app.motion_checks import check_point, circle_end, relative_end
from lite6cli.cli.main import run
from lite6cli.errors import BadInput
from lite6cli.protocol.registers import BY_NAME

from ..helpers import private_env
from ..inprocess import invoke, sent_registers

MOTION = {BY_NAME[n].number for n in ("move_line", "move_relative", "move_circle", "move_joint",
                                      "move_jointb", "move_line_tool", "move_line_aa")}
# start: a 150 mm TCP offset, the TCP at z = 100 pointing down (roll 180)
SETUP = [["set", "tcp-offset", "0", "0", "150", "0", "0", "0"], ["enable"],
         ["move", "line", "250", "0", "100", "180", "0", "0"]]
OUTSIDE = [
    "move line 0 0 -350 0 0 0 --relative",  # z = -250
    "move line 0 0 -350 0 0 0 --relative --axis-angle",
    "move line 0 0 350 0 0 0 --tool",  # the tool's z points down: z = -250
    "move line 0 400 0 0 0 0 --relative",  # 472 mm from the base axis
    "move circle 250 10 100 180 0 0 250 20 100.001 180 0 0",  # nearly collinear: a huge circle
    # through-points inside, but the whole circle (centre -50 0 100, radius 300) dips to z = -200
    "move circle -50 0 400 180 0 0 -350 0 100 180 0 0 --percent 100",
    "move arc 250 10 100.0000001 180 0 0 250 20 100 180 0 0",
    "move joint 0 0 260 0 0 0 --relative",  # J3 from 50 to 310
]


@pytest.fixture
def environ(tmp_path):
    environ = private_env(tmp_path, sim_speed=1000)
    for line in SETUP:
        result, env = invoke(line, environ)
        assert result.exit_code == 0, env.stderr.getvalue()
    return environ


def test_the_resolution_matches_the_controller():
    start = [250.0, 0.0, 100.0, math.pi, 0.0, 0.0]
    assert relative_end(start, [0, 0, -30, 0, 0, 0])[:3] == [250, 0, 70]
    assert relative_end(start, [0, 0, 30, 0, 0, 0], tool=True)[:3] == pytest.approx([250, 0, 70])
    assert relative_end(start, [10, 0, 0, 0, 0, 0], tool=True)[:3] == pytest.approx([260, 0, 100])
    assert circle_end(start, [250, 50, 150, 0, 0, 0], [250, 100, 100, 0, 0, 0], None)[:3] == \
        pytest.approx([250, 100, 100])
    with pytest.raises(BadInput, match="Z = -170.0"):
        check_point([0, 0, -170], "it")
    with pytest.raises(BadInput, match="on one line"):
        circle_end(start, [260, 0, 100], [270, 0, 100], 50)

def test_a_tool_frame_end_is_composed_as_the_controller_composes_it():
    """The whole pose, not only the position: the next tool step starts from this orientation."""
    import numpy as np

    from lite6cli.kinematics import rotations as rot

    rng = np.random.default_rng(7)
    for _ in range(200):
        start = [*rng.uniform(-300, 300, 3), *rng.uniform(-3.1, 3.1, 3)]
        delta = [*rng.uniform(-50, 50, 3), *rng.uniform(-1.5, 1.5, 3)]
        want = rot.pose_to_matrix(start) @ rot.pose_to_matrix(delta)
        got = rot.pose_to_matrix(relative_end(start, delta, tool=True))
        assert np.allclose(got, want, atol=1e-9)


def _check_outside(environ, line: str) -> None:
    result, env = invoke(["--trace", *line.split()], environ)
    err = env.stderr.getvalue()
    assert result.exception is None
    assert result.exit_code == 2, err
    assert not MOTION & set(sent_registers(err)), err
    assert "nothing was sent" in err, err


@pytest.mark.parametrize("line", OUTSIDE)
def test_the_cli_refuses_before_sending(environ, line):
    _check_outside(environ, line)


def test_the_same_moves_inside_the_workspace_still_run(environ):
    for line in ("move line 0 0 -30 0 0 0 --relative", "move line 0 0 30 0 0 0 --tool",
                 "move arc 250 50 150 180 0 0 250 100 100 180 0 0"):
        result, env = invoke(line.split(), environ)
        assert result.exit_code == 0, (line, env.stderr.getvalue())


@pytest.mark.parametrize("line", OUTSIDE[::2])
def test_the_shell_refuses_before_sending(environ, monkeypatch, line):
    monkeypatch.setattr(sys, "stdin", io.StringIO(line + "\n"))
    env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=environ)
    assert run(["--trace", "shell"], env) == 2
    err = env.stderr.getvalue()
    assert not MOTION & set(sent_registers(err)), err
    assert "nothing was sent" in err and "stopped at line 1 (exit 2)" in err, err


@pytest.mark.parametrize("step", [
    "move_line: {to: [0, 0, -350, 0, 0, 0], relative: true}",
    "move_line: {to: [0, 0, 350, 0, 0, 0], tool: true}",
    "move_joint: {to: [0, 0, 260, 0, 0, 0], relative: true}",
    "move_circle: {pose1: [250, 10, 100, 180, 0, 0], pose2: [250, 20, 100.001, 180, 0, 0], percent: 50}",
    "move_arc: {via: [250, 10, 100.0000001, 180, 0, 0], to: [250, 20, 100, 180, 0, 0]}",
])
@pytest.mark.parametrize("verb", [["run"], ["recipe", "check"]])
def test_recipes_refuse_the_step_before_sending_it(environ, tmp_path, step, verb):
    path = tmp_path / "r.yaml"
    path.write_text(textwrap.dedent(f"""\
        version: 1
        setup: {{tcp_offset: [0, 0, 150, 0, 0, 0]}}
        steps:
          - move_line: [250, 0, 100, 180, 0, 0]
          - {step}
        """))
    result, env = invoke(["--trace", *verb, str(path)], environ)
    err = env.stderr.getvalue()
    assert result.exception is None
    assert result.exit_code in (2, 4), err
    assert "step 2 of 2" in err and "nothing was sent" in err, err
    if verb == ["run"]:  # the first step's move_line went out; the second step's move never did
        assert sum(r in MOTION for r in sent_registers(err)) == 1, err


def test_a_relative_move_queued_behind_a_blended_one_is_checked_from_where_that_one_ends(environ, tmp_path):
    path = tmp_path / "r.yaml"
    path.write_text(textwrap.dedent("""\
        version: 1
        steps:
          - move_line: [250, 0, 100, 180, 0, 0]
          - move_line: {to: [250, 0, -100, 180, 0, 0], radius: 5}
          - move_line: {to: [0, 0, -100, 0, 0, 0], relative: true}
        """))
    result, env = invoke(["recipe", "check", str(path)], environ)
    err = env.stderr.getvalue()
    # from where the arm is when step 3 is sent (still near z = 100) it would end near z = 0 and pass
    assert result.exit_code == 4 and "Z = -200.0" in err and "nothing was sent" in err, err
