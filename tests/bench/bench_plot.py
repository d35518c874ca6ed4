"""Pictures and logs: `recipe plot` of a 1,000-move recipe, `lite6 log`'s CPU at 100 Hz.

(a) `lite6 recipe plot` of a generated recipe of 1,000 blended move_line steps (a
    100 x 100 mm square at 200 mm/s, radius 10: the rehearsal runs ~125 k control
    ticks), to PNG and SVG, wall time of the whole command. Target: < 5 s. The
    rehearsal alone (`recipe check`) is timed too, to show what drawing adds.
(b) `lite6 log` on the develop stream (100 Hz) of a simulator served in another
    process, for --seconds: CPU seconds of the logging process (user + sys, from
    wait4) per second of logging, against an idle reader in the same run (a
    process that connects to the stream and only reads the bytes). Both include
    start-up, measured separately (a run that ends after its first row) and
    subtracted. Target: < 10 % of one core.

Run: python tests/bench/bench_plot.py [--seconds S]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
sys.path.insert(0, str(ROOT))

IDLE_READER = """
import socket, sys, time
s = socket.create_connection(("127.0.0.1", int(sys.argv[1])))
end = time.monotonic() + float(sys.argv[2])
while time.monotonic() < end:
    if not s.recv(65536):
        break
"""


def recipe(n: int) -> str:
    corners = [(250, -50), (350, -50), (350, 50), (250, 50)]
    lines = [f"  - move_line: {{to: {{pose: [{x}, {y}, 200, 180, 0, 0]}}, radius: 10}}"
             for x, y in (corners[i % 4] for i in range(n))]
    return ("version: 1\nname: a thousand moves\nunits: {angles: deg}\ndefaults: {speed: 200, acc: 2000}\n"
            "steps:\n" + "\n".join(lines) + "\n")


def child_cpu(args: list[str], env: dict[str, str]) -> tuple[float, float]:
    """(CPU seconds, wall seconds) of one child process."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(args, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT)
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode:
        raise SystemExit(f"{args} failed: {proc.returncode}")
    return usage.ru_utime + usage.ru_stime, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--moves", type=int, default=1000)
    opts = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="bench_plot_"))
    env = {**os.environ, "XDG_STATE_HOME": str(tmp / "state"), "XDG_CONFIG_HOME": str(tmp / "config")}
    lite6 = [sys.executable, "-m", "lite6cli"]
    f = tmp / "many.yaml"
    f.write_text(recipe(opts.moves))
    print(f"(a) recipe plot of {opts.moves} moves")
    for label, args in (("recipe check (rehearsal only)", ["recipe", "check", str(f)]),
                        ("recipe plot -o PNG", ["recipe", "plot", str(f), "-o", str(tmp / "p.png")]),
                        ("recipe plot -o SVG", ["recipe", "plot", str(f), "-o", str(tmp / "p.svg")])):
        t0 = time.perf_counter()
        r = subprocess.run(lite6 + args, env=env, capture_output=True, text=True, cwd=ROOT)
        dt = time.perf_counter() - t0
        assert r.returncode == 0, r.stderr
        print(f"    {label:32s} {dt:6.2f} s  {'(target < 5 s)' if 'plot' in label else ''}")

    from lite6cli.protocol.ports import shifted
    from tests.ports import free_control_port

    port = free_control_port()
    server = subprocess.Popen(lite6 + ["sim", "serve", "--port", str(port)], env=env, cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(1.5)
        target = f"tcp://127.0.0.1:{port}"
        develop = shifted(port)["develop"]
        s = opts.seconds
        startup_log, _ = child_cpu(lite6 + ["-r", target, "log", os.devnull, "--duration", "0.001"], env)
        log_cpu, log_wall = child_cpu(lite6 + ["-r", target, "log", str(tmp / "l.csv"), "--duration", str(s)], env)
        startup_idle, _ = child_cpu([sys.executable, "-c", IDLE_READER, str(develop), "0"], env)
        idle_cpu, idle_wall = child_cpu([sys.executable, "-c", IDLE_READER, str(develop), str(s)], env)
        rows = sum(1 for _ in open(tmp / "l.csv")) - 1
        log_share = (log_cpu - startup_log) / s * 100
        idle_share = (idle_cpu - startup_idle) / s * 100
        print(f"(b) lite6 log at 100 Hz for {s:g} s: {rows} rows ({rows / s:.1f}/s)")
        print(f"    lite6 log    {log_share:5.2f} % of a core (CPU {log_cpu:.2f} s, start-up {startup_log:.2f} s)")
        print(f"    idle reader  {idle_share:5.2f} % of a core (CPU {idle_cpu:.2f} s, start-up {startup_idle:.2f} s)")
        print(f"    difference   {log_share - idle_share:5.2f} % (target: lite6 log < 10 %)")
    finally:
        server.terminate()
        server.wait(10)


if __name__ == "__main__":
    main()
