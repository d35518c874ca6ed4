"""A layout derives its plans on first use (docs/ARCHITECTURE.md §2: 140 registers load at
start-up). Fan-out threads (app/fanout.py) decode replies with the same layouts at the same
moment: no thread may see a half-derived layout and take a good reply for a short one."""

from __future__ import annotations

import sys
import threading

from lite6cli.protocol.fields import Field as F
from lite6cli.protocol.fields import Layout


def _fresh() -> Layout:
    # eight optional fields: 256 subsets to derive, a window wide enough to be seen
    return Layout([F("state", "u8"), *(F(f"opt{i}", "u8", optional=True) for i in range(8))])


def test_threads_decoding_a_fresh_layout_all_get_the_plan() -> None:
    bad: list[str] = []
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)  # switch threads as often as the interpreter can: the race shows
    try:
        _race(bad)
    finally:
        sys.setswitchinterval(interval)
    assert bad == [], bad[:3]


def _race(bad: list[str]) -> None:
    for _ in range(60):
        layout = _fresh()
        start = threading.Barrier(6)

        def decode(layout: Layout = layout, start: threading.Barrier = start) -> None:
            start.wait()
            try:
                if layout.decode(b"\x04")["state"] != 4:
                    bad.append("wrong value")
            except Exception as exc:  # a half-derived layout: "fit none of the sizes"
                bad.append(str(exc))

        threads = [threading.Thread(target=decode) for _ in range(6)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
