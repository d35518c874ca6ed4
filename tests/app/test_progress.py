"""The one progress line: throttled, cleared at the end, silent when the terminal has gone."""

from __future__ import annotations

import io

from lite6cli.app import progress
from lite6cli.app.env import Environment
from lite6cli.app.progress import ProgressLine, bar


def test_redraws_at_most_every_fifth_of_a_second_and_clears_at_the_end(monkeypatch):
    now = [100.0]
    monkeypatch.setattr(progress.time, "monotonic", lambda: now[0])
    err = io.StringIO()
    line = ProgressLine(Environment(stderr=err), width=10)
    assert line.due()
    line.show("a")
    now[0] += 0.1
    assert not line.due()
    now[0] += 0.15
    assert line.due()
    line.finish()
    assert err.getvalue() == "\r  a   " + "\r" + " " * 10 + "\r"


def test_nothing_is_cleared_when_nothing_was_shown():
    err = io.StringIO()
    ProgressLine(Environment(stderr=err)).finish()
    assert err.getvalue() == ""


class _HungUp(io.StringIO):
    def write(self, text):
        raise OSError(5, "Input/output error")


def test_a_terminal_that_has_gone_is_ignored():
    line = ProgressLine(Environment(stderr=_HungUp()))
    line.show("moving")  # no exception: the caller goes on to stop the arm
    line.finish()


def test_bar():
    assert bar(0.5, 4) == "[##  ]" and bar(2.0, 4) == "[####]" and bar(-1, 4) == "[    ]"
