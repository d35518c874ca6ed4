"""Fan-out benchmark: `lite6 -r @lab status` over N simulated arms (one `lite6 sim serve --arms N`
process, each arm on its own ports) vs N sequential one-off `lite6 -r tcp://... status` calls
against the same arms, in the same run. Prints both wall times, the ratio and the CPU used.
(Goal in the issue: 50 arms, at least 10x faster than sequential, under 2 s on this machine.)

Run: python tests/bench/bench_fleet.py [--arms N] [--forks F]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from lite6cli.protocol.ports import shifted  # noqa: E402
from tests.ports import free_control_port  # noqa: E402

STEP = 10  # `sim serve --arms`: control ports 10 apart


def free(port: int) -> bool:
    with socket.socket() as s:
        try:
            s.bind(("127.0.0.1", port))
            return True
        except OSError:
            return False


def base_port(arms: int) -> int:
    for _ in range(50):
        base = free_control_port()
        wanted = [p for k in range(arms) for p in (base + STEP * k, *shifted(base + STEP * k).values())]
        if all(free(p) for p in wanted):
            return base
    raise RuntimeError("no free run of ports")


def children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--arms", type=int, default=50)
    ap.add_argument("--forks", type=int, default=10)
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="bench-fleet-"))
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    env.update(XDG_STATE_HOME=str(tmp / "state"), XDG_CONFIG_HOME=str(tmp / "config"))
    for _attempt in range(3):  # a port taken between the look and the bind: another run of ports
        base = base_port(args.arms)
        server = subprocess.Popen([sys.executable, "-m", "lite6cli", "--json", "sim", "serve", "--port", str(base),
                                   "--arms", str(args.arms)], env=env, stdout=subprocess.PIPE,
                                  stderr=subprocess.DEVNULL, text=True)
        lines = [server.stdout.readline() for _ in range(args.arms)]  # one "listening" line per arm
        if all(lines):
            break
        server.wait(10)
    else:
        raise RuntimeError("sim serve --arms did not start")
    try:
        targets = [f"tcp://127.0.0.1:{base + STEP * k}" for k in range(args.arms)]
        inv = tmp / "inventory.yaml"
        inv.write_text("lab:\n  hosts:\n" + "".join(f"    arm{k:02d}:\n      lite6_target: {t}\n"
                                                      for k, t in enumerate(targets)))
        lite6 = [sys.executable, "-m", "lite6cli"]
        cpu0, t0 = children_cpu(), time.perf_counter()
        out = subprocess.run([*lite6, "-i", str(inv), "-r", "@lab", "--forks", str(args.forks), "--json", "status"],
                             env=env, capture_output=True, text=True)
        fan, fan_cpu = time.perf_counter() - t0, children_cpu() - cpu0
        doc = json.loads(out.stdout)
        assert out.returncode == 0 and doc["recap"]["ok"] == args.arms, out.stderr[-2000:]
        cpu0, t0 = children_cpu(), time.perf_counter()
        for target in targets:
            r = subprocess.run([*lite6, "-r", target, "--json", "status"], env=env, capture_output=True, text=True)
            assert r.returncode == 0, r.stderr
        seq, seq_cpu = time.perf_counter() - t0, children_cpu() - cpu0
    finally:
        server.terminate()
        server.wait(10)
    load = os.getloadavg()[0]
    print(f"arms={args.arms} forks={args.forks} load={load:.1f}")
    print(f"{'what':<44} {'wall s':>8} {'cpu s':>8}")
    print(f"{'lite6 -r @lab status (one process)':<44} {fan:8.2f} {fan_cpu:8.2f}")
    print(f"{f'{args.arms} x lite6 -r tcp://... status (baseline)':<44} {seq:8.2f} {seq_cpu:8.2f}")
    print(f"speed-up: {seq / fan:.1f}x")


if __name__ == "__main__":
    main()
