"""`sim serve --port P` keeps every port of its set out of the kernel's ephemeral range, where an
outgoing connection (or its TIME_WAIT socket) may hold one (docs/DESIGN.md §3)."""

from __future__ import annotations

import re
import signal
import subprocess
import sys

from lite6cli.protocol.ports import highest_safe_port, port_in_range, shifted
from lite6cli.sim.daemon import ephemeral_range

from ..helpers import ROOT, private_env, run_lite6


def test_a_port_whose_shifted_ports_reach_the_ephemeral_range_is_refused(tmp_path):
    low, high = ephemeral_range()
    done = run_lite6(["sim", "serve", "--port", "10502"], private_env(tmp_path))
    assert done.returncode == 2, done.stdout + done.stderr
    what, inside = port_in_range(10502, low, high)
    assert f"--port 10502 puts its {what} port {inside} in the kernel's ephemeral range {low}-{high}" in done.stderr
    safe = highest_safe_port(low)
    assert f"the highest safe --port is {safe}, or --port auto" in done.stderr
    assert port_in_range(safe, low, high) is None and port_in_range(safe + 1, low, high) is not None
    assert done.stdout == ""


def test_port_auto_serves_on_a_safe_port_set(tmp_path):
    low, high = ephemeral_range()
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "sim", "serve", "--port", "auto"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=private_env(tmp_path), cwd=ROOT)
    try:
        line = proc.stdout.readline()
    finally:
        proc.send_signal(signal.SIGINT)
        proc.wait(10)
    found = re.search(r"listening on 127\.0\.0\.1:(\d+)", line)
    assert found, line + proc.stderr.read()
    port = int(found.group(1))
    assert all(not low <= p <= high for p in (port, *shifted(port).values()))
