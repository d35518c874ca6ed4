"""The prompt, driven headless through prompt-toolkit's pipe input: keys, Ctrl-C, the stop key."""

from __future__ import annotations

import _thread
import json
import math
import threading

import pytest

from ..helpers import serving
from .conftest import Shell

F2 = "\x1bOQ"
F12 = "\x1b[24~"


def last_json(text: str) -> dict:
    return json.loads([line for line in text.splitlines() if line.startswith("{")][-1])


def test_lines_typed_at_the_prompt_run_and_ctrl_d_leaves(shell):
    assert shell.interact("enable\rmove joint 10 0 0 0 0 0 --speed 120\rget joints\r\x04") == 0
    assert "motors enabled" in shell.out and "10, 0, 0, 0, 0, 0" in shell.out
    assert "lite6 shell on sim://default" in shell.err  # the greeting names the target


def test_ctrl_c_at_the_prompt_clears_the_line(shell):
    assert shell.interact("status\x03state\r\x04") == 0
    assert "4 stopped" in shell.out and "commands queued" not in shell.out


def test_ctrl_c_ends_a_history_search_and_clears(shell):
    assert shell.interact("state\r\x12sta\x03\x04") == 0
    assert shell.out.count("4 stopped") == 1


@pytest.fixture
def slow_served():
    with serving(5) as thread:  # the move below then takes about 3.6 s: plenty of time to stop it
        yield thread


def test_the_stop_key_stops_the_arm_at_the_prompt(environ, slow_served):
    # F2 once the arm has moved (typed straight after the line, it could beat the move's start)
    sim = slow_served
    shell = Shell({**environ}, robot=sim.target)
    try:
        moving = lambda: sim.call(lambda ctl: ctl.s.joints[0] > math.radians(1))  # noqa: E731
        stopped = lambda: sim.call(lambda ctl: ctl.s.state == 4)  # noqa: E731
        code = shell.interact("enable\rmove joint 90 0 0 0 0 0 --speed 5 --no-wait\r",
                              later=[(moving, F2), (stopped, "--json status\r\x04")])
    finally:
        shell.close()
    assert code == 0
    assert "F2: the arm is stopped (state 4)" in shell.err
    status = last_json(shell.out)
    assert status["state"] == 4 and 1 < status["joints"][0] < 85  # stopped on its way


def test_the_stop_key_is_configurable(shell):
    from prompt_toolkit.input import create_pipe_input
    from prompt_toolkit.output import DummyOutput

    from lite6cli.repl.app import run_interactive

    shell.session.interactive = True
    with create_pipe_input() as pipe:
        pipe.send_text("enable\r" + F2 + F12 + "\x04")
        assert run_interactive(shell.session, stop_key="f12", pt_input=pipe, pt_output=DummyOutput()) == 0
    assert "F12: the arm is stopped" in shell.err and "F2:" not in shell.err


@pytest.mark.parametrize("key", ["c-c", "c-d", "tab", "a", "f99", "f3"])
def test_unusable_stop_keys_are_refused(key):
    from lite6cli.errors import BadInput
    from lite6cli.repl.keys import check_stop_key

    with pytest.raises(BadInput):
        check_stop_key(key)


def test_ctrl_c_during_a_waiting_move_stops_the_arm_and_returns_to_the_prompt(shell):
    # the first Ctrl-C lands while `move joint` waits: waiting.py stops the arm and the line fails with 130
    timer = threading.Timer(0.6, _thread.interrupt_main)
    timer.start()
    try:
        code = shell.interact("enable\rmove joint 90 0 0 0 0 0 --speed 2\r--json status\r\x04")
    finally:
        timer.cancel()
    assert code == 0
    assert "interrupted; the arm is stopped (state 4)" in shell.err
    status = last_json(shell.out)
    assert status["state"] == 4 and 0 < status["joints"][0] < 80


def test_up_arrow_and_history_suggestions(shell, environ, tmp_path):
    hist = tmp_path / "hist"
    hist.write_text("\n# earlier\n+gripper status\n")
    environ["LITE6_HISTFILE"] = str(hist)
    # prompt-toolkit loads the history in the background: the suggestion can show only after that,
    # so Right arrow comes late enough; Up + Enter once the first line has run
    assert shell.interact("grip", later=[(1.5, "\x1b[C\r"), (lambda: "gripper stopped" in shell.out,
                                                               "\x1b[A\r\x04")]) == 0
    assert shell.out.count("gripper stopped") == 2  # the suggestion (Right arrow), then Up + Enter


def test_ctrl_r_searches_the_history(shell, environ, tmp_path):
    hist = tmp_path / "hist"
    hist.write_text("\n# earlier\n+gripper status\n\n# later\n+state\n")
    environ["LITE6_HISTFILE"] = str(hist)
    assert shell.interact("\x12gripper", later=[(0.3, "\r\r\x04")]) == 0
    assert "gripper stopped" in shell.out


def test_the_history_file_is_written(shell, environ):
    from pathlib import Path

    assert shell.interact("state\r:json on\r\x04") == 0
    text = (Path(environ["XDG_STATE_HOME"]) / "lite6" / "history").read_text()
    assert "+state\n" in text and "+:json on\n" in text


def test_histfile_override_and_an_unwritable_one(shell, environ, tmp_path):
    environ["LITE6_HISTFILE"] = str(tmp_path / "mine")
    assert shell.interact("state\r\x04") == 0
    assert "+state" in (tmp_path / "mine").read_text()
    (tmp_path / "blocker").write_text("a file, not a directory")
    environ["LITE6_HISTFILE"] = str(tmp_path / "blocker" / "history")
    assert shell.interact("state\rstate\r\x04") == 0
    assert "cannot write the history file" in shell.err and "kept for this session only" in shell.err
    assert shell.out.count("4 stopped") == 3  # and the shell carried on


def test_without_the_status_bar(shell):
    assert shell.interact("state\r\x04", status=False) == 0
    assert "4 stopped" in shell.out


def test_the_stop_key_listener_while_a_command_runs():
    """On a terminal, while a command runs: the stop key is caught, other keys are kept for the prompt."""
    import os
    import time

    from lite6cli.repl.keys import StopKeyListener, key_sequences

    master, slave = os.openpty()
    pressed = []
    try:
        listener = StopKeyListener(slave, key_sequences("f2"), lambda: pressed.append(1))
        with listener:
            os.write(master, b"state\r")
            time.sleep(0.2)
        assert listener.typed.replace(b"\n", b"\r") == b"state\r"  # (the terminal may map CR to NL)
        assert not listener.pressed and not pressed
        with listener:
            os.write(master, b"move" + F2.encode())
            time.sleep(0.2)
        assert pressed == [1] and listener.pressed and listener.typed == b""  # dropped after a stop
    finally:
        os.close(master)
        os.close(slave)
