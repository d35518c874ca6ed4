"""The Python API against the vendor SDK, same simulator, same run (docs/API.md).

1. 1,000 `arm.pose` reads vs the SDK's `get_position()` (both ask the controller each time).
2. 200 short moves (2 mm lines, waited) vs the SDK's `set_position(..., wait=True)`.
3. `python -c "import lite6cli"` vs `python -c pass`, interleaved runs timed here (medians).
   Goal: at most 2x.

The simulator is `lite6 sim serve` in a process of its own on a free loopback port, fast motion.
Run: python tests/bench/bench_api.py [--rounds N]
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

from tests.bench.bench_cli import SDK_PATCH, lite6_cmd  # noqa: E402
from tests.ports import free_control_port  # noqa: E402

READS, MOVES = 1000, 200


def rate(fn, n: int) -> float:
    t0 = time.perf_counter()
    for i in range(n):
        fn(i)
    return (time.perf_counter() - t0) / n


def import_cost(runs: int) -> str:
    py = sys.executable
    ours, base = [], []
    for _ in range(runs):
        for cmd, into in (([py, "-c", "import lite6cli"], ours), ([py, "-c", "pass"], base)):
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, cwd=ROOT)
            into.append(time.perf_counter() - t0)
    a, b = statistics.median(ours), statistics.median(base)
    return f"import lite6cli {a * 1000:.1f} ms, python -c pass {b * 1000:.1f} ms -> {a / b:.2f}x (goal <= 2x)"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=3)
    rounds = ap.parse_args().rounds
    port = free_control_port()
    state = tempfile.mkdtemp()
    env = {**os.environ, "XDG_STATE_HOME": state, "XDG_CONFIG_HOME": state}
    server = subprocess.Popen([*lite6_cmd(), "sim", "serve", "--port", str(port), "--speed", "1000"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        server.stdout.readline()
        target = f"tcp://127.0.0.1:{port}"
        print(f"simulator: `lite6 sim serve` in its own process on {target}, speed x1000")
        import lite6cli as lite6

        exec(SDK_PATCH, {"OFF": port - 502})  # noqa: S102 - our own constant text
        from xarm.wrapper import XArmAPI

        arm = lite6.connect(target)
        arm.enable()
        sdk = XArmAPI("127.0.0.1", forbid_uds=True)
        sdk.motion_enable(True)
        sdk.set_mode(0)
        sdk.set_state(0)
        start = [250.0, 0.0, 200.0, 180.0, 0.0, 0.0]
        arm.move_line(start, speed=200)

        def api_move(i: int) -> None:
            arm.move_line(lite6.Pose(250.0, 0.0, 200.0 + 2 * (i % 2), 180.0, 0.0, 0.0), speed=200)

        def sdk_move(i: int) -> None:
            code = sdk.set_position(250.0, 0.0, 200.0 + 2 * (i % 2), 180.0, 0.0, 0.0, speed=200, wait=True)
            assert code == 0, code

        reads = {"API": [], "SDK": []}
        moves = {"API": [], "SDK": []}
        for r in range(rounds):  # interleaved: the machine's load drifts
            order = ("API", "SDK") if r % 2 == 0 else ("SDK", "API")
            for name in order:
                reads[name].append(rate((lambda i: arm.pose) if name == "API" else (lambda i: sdk.get_position()),
                                        READS))
            for name in order:
                moves[name].append(rate(api_move if name == "API" else sdk_move, MOVES))
        sdk.disconnect()
        arm.close()
        for what, data, n in (("pose reads", reads, READS), ("short moves (waited)", moves, MOVES)):
            a, b = statistics.median(data["API"]), statistics.median(data["SDK"])
            print(f"{what}: {rounds} interleaved rounds of {n}: API {a * 1e3:.3f} ms per call, "
                  f"SDK {b * 1e3:.3f} ms per call -> API/SDK {a / b:.2f} "
                  f"(goal <= 1: {'ok' if a <= b else 'MISSED'})")
    finally:
        server.terminate()
        server.wait(10)
    print("import cost (A: import lite6cli, B: python -c pass):")
    print(import_cost(10))


if __name__ == "__main__":
    main()
