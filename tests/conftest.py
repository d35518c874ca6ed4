"""Suite-wide: no test leaves a background simulator running (docs/DESIGN.md §3)."""

from __future__ import annotations

import os
import signal
import time

import pytest

from lite6cli import paths


def _records(base) -> list:
    return sorted(base.glob("**/lite6/sim/*.run"))


def stop_simulators(base) -> list[str]:
    """Stop (SIGTERM, then SIGKILL) every simulator with a live record under `base`; their names."""
    left = []
    for record_path in _records(base):
        record = paths.read_record(str(record_path))
        if record is None or not paths.process_alive(int(record["pid"])):
            continue
        pid = int(record["pid"])
        left.append(f"{record_path.stem} (pid {pid})")
        os.kill(pid, signal.SIGTERM)
        deadline = time.monotonic() + 5
        while paths.process_alive(pid) and time.monotonic() < deadline:
            time.sleep(0.02)
        if paths.process_alive(pid):
            os.kill(pid, signal.SIGKILL)
    return left


@pytest.fixture(scope="session", autouse=True)
def no_simulator_left(tmp_path_factory):
    """After the whole run: every simulator a test started under its temporary state homes has
    been stopped by that test; any still running is stopped here and fails the run."""
    yield
    left = stop_simulators(tmp_path_factory.getbasetemp())
    assert not left, f"tests left simulators running: {', '.join(left)}"
