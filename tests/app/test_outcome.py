"""guarded(): a signal that arrives outside a wait that stops the arm still stops it."""

from __future__ import annotations

import io
import math

from lite6cli.app.env import Environment
from lite6cli.app.outcome import guarded
from lite6cli.app.signals import Terminated
from lite6cli.protocol.registers import lookup

from ..inprocess import sent_registers

SET_STATE = lookup("set_state").number


def environment(tmp_path) -> Environment:
    environ = {"LITE6_SIM_INPROCESS": "1", "XDG_STATE_HOME": str(tmp_path / "s"),
               "XDG_CONFIG_HOME": str(tmp_path / "c")}
    return Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=environ, trace=True)


def test_a_signal_after_a_move_was_sent_stops_the_arm(tmp_path):
    env = environment(tmp_path)

    def body() -> int:
        arm = env.arm()
        arm.enable(True, servo=8)
        arm.move_joint([math.radians(90), 0, 0, 0, 0, 0], speed=math.radians(5), acc=math.radians(50))
        env.stderr.truncate(0)
        env.stderr.seek(0)
        raise Terminated(15)  # e.g. `kill` before the command began to wait for the move

    assert guarded(env, body) == 128 + 15
    err = env.stderr.getvalue()
    assert SET_STATE in sent_registers(err), err
    assert "ended by SIGTERM; the arm is stopped (state 4)" in err
    after = environment(tmp_path)
    assert after.arm().state() == 4
    assert after.arm().joints()[0] < math.radians(45)  # stopped short of 90
    after.close()


def test_a_signal_before_any_motion_sends_no_stop(tmp_path):
    env = environment(tmp_path)

    def body() -> int:
        env.arm().state()
        raise KeyboardInterrupt

    assert guarded(env, body) == 130
    err = env.stderr.getvalue()
    assert SET_STATE not in sent_registers(err)
    assert "interrupted" in err and "the arm is stopped" not in err


def test_a_signal_inside_the_click_tree_stops_the_arm_before_the_context_closes(tmp_path, monkeypatch):
    """The tree closes the connection as its context ends; the stop must come before that."""
    from lite6cli.app import waiting
    from lite6cli.cli.main import run

    def killed(*args, **kwargs):
        raise Terminated(15)  # as if `kill` came just before the wait began

    monkeypatch.setattr(waiting, "wait_for_motion", killed)  # where every motion command waits
    env = environment(tmp_path)
    assert run(["enable"], env) == 0
    env = environment(tmp_path)
    assert run(["move", "joint", "90", "0", "0", "0", "0", "0", "--speed", "5"], env) == 128 + 15
    err = env.stderr.getvalue()
    assert "ended by SIGTERM; the arm is stopped (state 4)" in err, err
    after = environment(tmp_path)
    assert after.arm().state() == 4
    after.close()
