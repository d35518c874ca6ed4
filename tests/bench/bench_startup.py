"""Start-up time of `lite6 --version` and `lite6 --help`, as ratios to `python -c pass`.

Targets: help within 6x, version within 4x. Runs are interleaved and
the median of each is taken, so load on a shared machine hits all alike.
Run: python tests/bench/bench_startup.py [--runs N]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path


def lite6_command() -> list[str]:
    script = Path(sys.executable).with_name("lite6")
    if script.exists():
        return [str(script)]
    found = shutil.which("lite6")
    return [found] if found else [sys.executable, "-m", "lite6cli"]


def timed(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=21)
    args = ap.parse_args()
    lite6 = lite6_command()
    cases = {
        "python -c pass": [sys.executable, "-c", "pass"],
        "lite6 --version": lite6 + ["--version"],
        "lite6 --help": lite6 + ["--help"],
    }
    env_note = "console script" if lite6[0].endswith("lite6") else "python -m lite6cli"
    samples: dict[str, list[float]] = {k: [] for k in cases}
    for cmd in cases.values():  # warm the file cache
        timed(cmd)
    for _ in range(args.runs):
        for name, cmd in cases.items():
            samples[name].append(timed(cmd))
    base = statistics.median(samples["python -c pass"])
    print(f"start-up, median of {args.runs} interleaved runs ({env_note}, {os.cpu_count()} cpus)")
    targets = {"lite6 --version": 4.0, "lite6 --help": 6.0}
    for name, values in samples.items():
        med = statistics.median(values)
        line = f"  {name:18s} {med * 1000:7.1f} ms  {med / base:5.2f}x"
        if name in targets:
            line += f"   (target <= {targets[name]:.0f}x: {'ok' if med / base <= targets[name] else 'MISSED'})"
        print(line)


if __name__ == "__main__":
    main()
