"""repl/link.py on its own: the held connection kept apart from the line dispatch."""

from __future__ import annotations

import io

from lite6cli.app.env import Environment
from lite6cli.repl.link import Link

from ..helpers import private_env


def link(tmp_path) -> tuple[Link, list[str]]:
    said: list[str] = []
    env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=private_env(tmp_path))
    return Link(env, said.append), said


def test_one_connection_held_until_lost_then_reopened_saying_so(tmp_path):
    held, said = link(tmp_path)
    assert held.current_arm() is None  # never connects by itself
    first = held.arm()
    assert held.arm() is first and held.current_arm() is first and said == []
    held.mark_lost("the test cut it")
    assert held.lost == "the test cut it" and held.current_arm() is None
    second = held.arm()
    assert second is not first and first.conn.closed and held.lost is None
    assert said == ["lite6: connection to sim://default lost (the test cut it); reconnecting...",
                    "lite6: reconnected to sim://default"]
    held.close(lambda *a: said.append(f"error {a}"))
    assert second.conn.closed and held.current_arm() is None and len(said) == 2


def test_a_stop_without_a_connection_says_nothing_was_stopped(tmp_path):
    held, said = link(tmp_path)
    assert held.emergency_stop("F2") is False
    assert said == ["lite6: F2: not connected, nothing to stop"]


def test_a_stop_on_the_held_connection_is_confirmed(tmp_path):
    held, said = link(tmp_path)
    arm = held.arm()
    assert held.emergency_stop("F2") is True
    assert arm.state() == 4 and said == ["lite6: F2: the arm is stopped (state 4)"]
    held.close(lambda *a: None)
