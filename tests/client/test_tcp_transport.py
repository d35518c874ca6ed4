"""TcpTransport: kernel timeouts, the brief poll before sleeping, and its back-off for slow peers."""

from __future__ import annotations

import socket
import threading
import time

import pytest

from lite6cli.client import transport as T
from lite6cli.errors import ConnectionFailed


@pytest.fixture
def pair():
    """A connected (TcpTransport, peer socket) over loopback."""
    listener = socket.create_server(("127.0.0.1", 0))
    tr = T.TcpTransport("127.0.0.1", listener.getsockname()[1], 2.0)
    peer, _ = listener.accept()
    listener.close()
    yield tr, peer
    tr.close()
    peer.close()


def _reply_after(peer: socket.socket, delay: float, data: bytes) -> threading.Thread:
    def run() -> None:
        peer.recv(100)
        time.sleep(delay)
        peer.sendall(data)

    thread = threading.Thread(target=run)
    thread.start()
    return thread


def test_a_reply_already_there_is_taken_by_the_poll_and_polling_stays_on(pair, monkeypatch):
    tr, peer = pair
    waits = []
    monkeypatch.setattr(tr, "_readable", type("Spy", (), {"poll": lambda self, ms: waits.append(ms) or []})())
    for i in range(20):
        peer.sendall(b"r%d" % i)
        time.sleep(0.002)  # on the wire before we look
        assert tr.recv(1.0) == b"r%d" % i
    assert tr._spin_skip == 0
    assert waits == []  # never a sleeping wait


def test_a_slow_reply_turns_polling_off_for_a_while_and_still_arrives(pair):
    tr, peer = pair
    thread = _reply_after(peer, 0.02, b"late")
    tr.send(b"q")
    assert tr.recv(1.0) == b"late"
    thread.join()
    assert tr._spin_skip == T.SPIN_BACKOFF
    thread = _reply_after(peer, 0.0, b"next")
    tr.send(b"q")
    assert tr.recv(1.0) == b"next"
    thread.join()
    assert tr._spin_skip == T.SPIN_BACKOFF - 1  # counting down to the next poll


def test_the_poll_costs_at_most_its_window_per_back_off(pair, monkeypatch):
    tr, peer = pair
    polls = []
    real = tr._poll
    monkeypatch.setattr(tr, "_poll", lambda window: polls.append(window) or real(window))
    for _ in range(T.SPIN_BACKOFF + 2):
        with pytest.raises(TimeoutError):
            tr.recv(0.001)  # nothing ever comes
    assert len(polls) == 2  # the first receive, then one after SPIN_BACKOFF skipped ones


def test_silence_still_times_out_and_a_closed_peer_reads_as_end_of_stream(pair):
    tr, peer = pair
    t0 = time.monotonic()
    with pytest.raises(TimeoutError):
        tr.recv(0.2)
    assert 0.15 < time.monotonic() - t0 < 1.0
    peer.close()
    tr._spin_skip = 0
    assert tr.recv(1.0) == b""


def test_refused_connection_is_a_clear_failure():
    listener = socket.create_server(("127.0.0.1", 0))
    port = listener.getsockname()[1]
    listener.close()
    with pytest.raises(ConnectionFailed, match="cannot connect"):
        T.TcpTransport("127.0.0.1", port, 1.0)


def test_a_signal_every_100_ms_does_not_restart_the_receive_timeout(pair):
    import signal

    tr, peer = pair
    ticks = []
    old = signal.signal(signal.SIGALRM, lambda *_: ticks.append(1))
    signal.setitimer(signal.ITIMER_REAL, 0.1, 0.1)
    try:
        t0 = time.monotonic()
        with pytest.raises(TimeoutError):
            tr.recv(0.5)
        elapsed = time.monotonic() - t0
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    assert len(ticks) >= 3 and 0.45 < elapsed < 1.5  # restarted in full by each signal, it never ends


def test_a_send_the_peer_never_reads_fails_within_the_timeout():
    listener = socket.create_server(("127.0.0.1", 0))
    tr = T.TcpTransport("127.0.0.1", listener.getsockname()[1], 0.5)
    peer, _ = listener.accept()
    try:
        t0 = time.monotonic()
        with pytest.raises(ConnectionFailed, match="send timed out"):
            tr.send(b"x" * (64 << 20))  # far more than the socket buffers hold
        # one 0.5 s timeout for the whole send, not one per partial write (that would take several);
        # the margin is for a loaded machine's scheduling, not for the code
        assert time.monotonic() - t0 < 1.5
    finally:
        tr.close()
        peer.close()
        listener.close()


def test_short_timeouts_are_never_early_and_end_soon_after(pair):
    tr, _peer = pair
    for timeout in (0.005, 0.05):
        t0 = time.monotonic()
        with pytest.raises(TimeoutError):
            tr.recv(timeout)
        assert timeout <= time.monotonic() - t0 < timeout + 0.25
