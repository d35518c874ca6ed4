"""app/fdread.py: a short answer read from a pipe, until it is complete, the end, or the timeout."""

from __future__ import annotations

import os
import threading
import time

import pytest

from lite6cli.app.fdread import read_until


@pytest.fixture
def pipe():
    r, w = os.pipe()
    ends = {"r": r, "w": w}
    yield ends
    for fd in ends.values():
        try:
            os.close(fd)
        except OSError:
            pass


def test_it_stops_at_the_complete_answer_and_leaves_the_rest(pipe):
    os.write(pipe["w"], b"warning: x\nready 1234\nlater")
    data = read_until(pipe["r"], lambda d: d.endswith(b"\n") and b"ready " in d, 30.0, size=1)
    assert data == b"warning: x\nready 1234\n"
    assert os.read(pipe["r"], 100) == b"later"  # nothing past the answer was read


def test_it_stops_at_the_end(pipe):
    os.write(pipe["w"], b"partial")
    os.close(pipe["w"])
    assert read_until(pipe["r"], lambda d: False, 30.0) == b"partial"


def test_a_peer_that_falls_silent_gives_what_came_by_the_timeout(pipe):
    os.write(pipe["w"], b"half an ans")
    assert read_until(pipe["r"], lambda d: d.endswith(b"\n"), 0.2) == b"half an ans"


def test_an_answer_in_pieces_is_joined(pipe):
    def write_slowly() -> None:
        for piece in (b"\x1b[", b"12;", b"40R"):
            os.write(pipe["w"], piece)
            time.sleep(0.01)

    writer = threading.Thread(target=write_slowly)
    writer.start()
    try:
        assert read_until(pipe["r"], lambda d: d.endswith(b"R"), 30.0, size=1024) == b"\x1b[12;40R"
    finally:
        writer.join()


def test_a_complete_answer_reads_nothing(pipe):
    assert read_until(pipe["r"], lambda d: True, 30.0) == b""
