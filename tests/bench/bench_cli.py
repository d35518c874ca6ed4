"""Client benchmarks against a running `lite6 sim serve` (a separate process), vs the vendor SDK.

1. `lite6 get position` end to end as a process, vs a script doing the same with the
   vendor SDK (target: at least 5x faster).
2. Request round trips per second through `Arm`, vs the SDK's `get_state` in the same
   process against the same simulator (target: at least 2x).
3. `lite6 servo stream` at 250 Hz: achieved rate and p99 period jitter (target < 1 ms).

Run: python tests/bench/bench_cli.py [--runs N]
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from tests.ports import free_control_port  # noqa: E402

# the port shift of docs/PROTOCOL.md §14 (OFF = control port - 502)
SDK_PATCH = """
from xarm.core.config.x_config import XCONF
from xarm.x3 import report, base
for n in ('TCP_CONTROL_PORT', 'TCP_REPORT_RT_PORT', 'TCP_REPORT_NORM_PORT', 'TCP_REPORT_RICH_PORT',
          'TCP_REPORT_REAL_PORT'):
    setattr(XCONF.SocketConf, n, getattr(XCONF.SocketConf, n) + OFF)
_create = report.ReportDataStructure.create.__func__
base.ReportDataStructure.create = classmethod(lambda cls, port, **kw: _create(cls, port - OFF, **kw))
"""
SDK_SCRIPT = ("import sys\nOFF = int(sys.argv[1]) - 502\n" + SDK_PATCH
              + "from xarm.wrapper import XArmAPI\narm = XArmAPI('127.0.0.1', forbid_uds=True)\n"
              + "print(arm.get_position())\narm.disconnect()\n")


def lite6_cmd() -> list[str]:
    script = Path(sys.executable).with_name("lite6")
    return [str(script)] if script.exists() else [sys.executable, "-m", "lite6cli"]


BARE_LOOP = """
import sys
from lite6cli.client.streaming import Pacer
pacer = Pacer(float(sys.argv[1]))
for _ in range(int(sys.argv[2])):
    pacer.wait()
print(pacer.stats()["jitter_p99_ms"])
"""


def bare_loop_jitter_p99(period: float, n: int) -> float:
    """p99 period jitter (ms) of the Pacer `servo stream` uses, sending nothing: the machine's floor.

    In its own process, like the stream (this one still hosts the SDK's threads)."""
    out = subprocess.run([sys.executable, "-c", BARE_LOOP, str(period), str(n)], capture_output=True,
                         text=True, check=True, timeout=120).stdout
    return float(out)


def timed(cmd, env=None) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, env=env, timeout=120)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=7)
    runs = ap.parse_args().runs
    port = free_control_port()
    env = {**os.environ, "XDG_STATE_HOME": tempfile.mkdtemp()}
    server = subprocess.Popen([*lite6_cmd(), "sim", "serve", "--port", str(port)], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, env=env)
    try:
        server.stdout.readline()
        target = f"tcp://127.0.0.1:{port}"
        print(f"simulator: separate process on {target}")

        # 1. one-off get position, as processes, interleaved
        ours, theirs = [], []
        sdk = [sys.executable, "-c", SDK_SCRIPT, str(port)]
        timed([*lite6_cmd(), "-r", target, "get", "position"], env)
        for _ in range(runs):
            ours.append(timed([*lite6_cmd(), "-r", target, "get", "position"], env))
            theirs.append(timed(sdk, env))
        a, b = statistics.median(ours), statistics.median(theirs)
        print(f"1. get position as a process: lite6 {a * 1000:.0f} ms, SDK script {b * 1000:.0f} ms "
              f"-> {b / a:.1f}x faster (target >= 5x: {'ok' if b / a >= 5 else 'MISSED'})")

        # 2. round trips in one process, in interleaved rounds (the machine's load drifts)
        from lite6cli.client.arm import Arm
        from lite6cli.client.connection import Connection
        from lite6cli.client.transport import TcpTransport

        exec(SDK_PATCH, {"OFF": port - 502})  # noqa: S102 - our own constant text
        from xarm.wrapper import XArmAPI

        arm = Arm(Connection(TcpTransport("127.0.0.1", port, 3.0))).connect()
        sdk_arm = XArmAPI("127.0.0.1", forbid_uds=True)
        contenders = {"Arm": lambda: arm.request("get_state"), "SDK": sdk_arm.get_state}
        n, rates, ratios = 1500, {"Arm": [], "SDK": []}, []
        for r in range(max(runs, 3)):
            for name in (("Arm", "SDK") if r % 2 == 0 else ("SDK", "Arm")):
                call = contenders[name]
                t0 = time.perf_counter()
                for _ in range(n):
                    call()
                rates[name].append(n / (time.perf_counter() - t0))
            ratios.append(rates["Arm"][-1] / rates["SDK"][-1])
        arm.conn.close()
        sdk_arm.disconnect()
        ratio = statistics.median(ratios)
        print(f"2. round trips ({len(ratios)} interleaved rounds of {n}): Arm {statistics.median(rates['Arm']):,.0f}/s, "
              f"SDK {statistics.median(rates['SDK']):,.0f}/s; per-round ratio median {ratio:.2f}x "
              f"[{min(ratios):.2f}-{max(ratios):.2f}] (target >= 2x: {'ok' if ratio >= 2 else 'MISSED'})")

        # 3. servo stream at 250 Hz for 4 s
        csv = Path(tempfile.mkdtemp()) / "wave.csv"
        rows = ["j1,j2,j3,j4,j5,j6"] + [f"{10 * math.sin(i / 50):.4f},0,{20 + 5 * math.sin(i / 80):.4f},0,20,0"
                                        for i in range(1000)]
        csv.write_text("\n".join(rows) + "\n")
        base = [*lite6_cmd(), "-r", target]
        for args in (["enable"], ["move", "joint", "0", "0", "20", "0", "20", "0"], ["mode", "set", "servo"]):
            subprocess.run([*base, *args], check=True, env=env, capture_output=True)
        out = subprocess.run([*base, "--json", "servo", "stream", str(csv), "--rate", "250"], check=True,
                             env=env, capture_output=True, text=True).stdout
        import json

        d = json.loads(out)
        base_p99 = bare_loop_jitter_p99(0.004, 1000)
        print(f"3. servo stream: {d['targets']} targets at {d['rate_achieved']:.1f} Hz (asked 250); "
              f"mean period {d['period_mean_ms']:.3f} ms; p99 jitter {d['jitter_p99_ms']:.3f} ms "
              f"(target < 1 ms: {'ok' if d['jitter_p99_ms'] < 1 else 'MISSED'}); "
              f"{d['late_restarts']} schedule shifts after the OS stalled us")
        print(f"   baseline: a bare 250 Hz loop sending nothing, same machine: p99 jitter {base_p99:.3f} ms "
              f"-> the stream's p99 is {d['jitter_p99_ms'] / max(base_p99, 1e-6):.2f}x the machine's own")
    finally:
        server.terminate()
        server.wait(10)


if __name__ == "__main__":
    main()
