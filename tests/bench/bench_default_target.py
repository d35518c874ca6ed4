"""The default target's costs, each against a baseline measured in the same run.

1. `lite6 get position` on the default target (the background simulator) vs the same with
   `-r tcp://...` against a `lite6 sim serve` process (target: within 1.5x).
2. The first command, the one that has to start the simulator (target: under 1 s).
3. `lite6 status` on the default target vs `python -c pass` (target: at most 4x).

Run: python tests/bench/bench_default_target.py [--runs N]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from tests.helpers import stop_simulators  # noqa: E402
from tests.ports import free_control_port  # noqa: E402

LITE6 = [sys.executable, "-m", "lite6cli"]


def timed(argv: list[str], env: dict[str, str]) -> float:
    t = time.perf_counter()
    subprocess.run(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, cwd=ROOT)
    return time.perf_counter() - t


def median_ms(argv: list[str], env: dict[str, str], runs: int) -> float:
    timed(argv, env)  # warm the page cache
    return statistics.median(timed(argv, env) for _ in range(runs)) * 1000


def interleaved_ms(a: list[str], b: list[str], env: dict[str, str], runs: int) -> tuple[float, float]:
    """Medians of a and b run in turns, so that a change in the machine's load hits both."""
    timed(a, env), timed(b, env)
    times: tuple[list[float], list[float]] = ([], [])
    for _ in range(runs):
        times[0].append(timed(a, env))
        times[1].append(timed(b, env))
    return statistics.median(times[0]) * 1000, statistics.median(times[1]) * 1000


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=15)
    runs = ap.parse_args().runs
    home = Path(tempfile.mkdtemp(prefix="lite6-bench-"))
    # An installed package has its bytecode compiled; with PYTHONDONTWRITEBYTECODE set, every
    # module changed since its last .pyc is compiled again on each run (~13 ms for status).
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("LITE6_") and k != "PYTHONDONTWRITEBYTECODE"}
    env.update(XDG_STATE_HOME=str(home / "state"), XDG_CONFIG_HOME=str(home / "config"), LITE6_SIM_IDLE="60")
    port = free_control_port()
    serve = subprocess.Popen([*LITE6, "sim", "serve", "--port", str(port)], env=env, cwd=ROOT,
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    rows = []
    try:
        serve.stdout.readline()
        firsts = []
        for _ in range(max(3, runs // 3)):  # each a cold start: stop the simulator in between
            firsts.append(timed([*LITE6, "get", "position"], env))
            subprocess.run([*LITE6, "sim", "stop"], env=env, cwd=ROOT, stdout=subprocess.DEVNULL, check=True)
        first = statistics.median(firsts) * 1000
        default = median_ms([*LITE6, "get", "position"], env, runs)
        served = median_ms([*LITE6, "-r", f"tcp://127.0.0.1:{port}", "get", "position"], env, runs)
        status, python = interleaved_ms([*LITE6, "status"], [sys.executable, "-c", "pass"], env, runs)
        rows = [
            ("get position, default target", f"{default:.1f} ms", f"sim serve {served:.1f} ms",
             f"{default / served:.2f}x (target <= 1.5x)"),
            ("first command (starts the simulator)", f"{first:.0f} ms", "-", "target < 1000 ms"),
            ("status, default target", f"{status:.1f} ms", f"python -c pass {python:.1f} ms",
             f"{status / python:.2f}x (target <= 4x)"),
        ]
    finally:
        serve.terminate()
        serve.wait(10)
        stop_simulators(home)
    width = max(len(r[0]) for r in rows)
    for r in rows:
        print(f"{r[0]:<{width}}  {r[1]:>9}  {r[2]:<24}  {r[3]}")


if __name__ == "__main__":
    main()
