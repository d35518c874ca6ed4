"""Fleet benchmarks on N simulated arms served by one `lite6 sim serve --arms N` process (each arm
on its own ports), every figure beside a baseline measured in the same run:

1. `lite6 -r @lab status` (one process, the fan-out) vs N sequential one-off `lite6 -r tcp://...
   status` calls against the same arms. Goal in the issue: 50 arms, at least 10x faster than
   sequential, under 2 s on this machine.
2. One host receiving the develop report stream (100 Hz) of every arm at once: `lite6 -r @lab
   log - --stream develop` (one process, a thread per arm) for D seconds, rows per arm and rate,
   against a plain socket reader of the same streams in this process (what the simulator sent:
   no parsing, one thread, select) and one arm's `lite6 log` alone. A dropped report would show as
   fewer rows than the plain reader counted, or a stream closed early; the backlog left unread
   in the kernel's buffers at the end is printed too.

CPU is user+system seconds: of the lite6 processes (children), and of the simulator's process
over the same interval (/proc). Run: python tests/bench/bench_fleet.py [--arms N] [--forks F]
[--seconds D] [--part status|streams|both]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import selectors
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from lite6cli.protocol.ports import shifted  # noqa: E402
from lite6cli.protocol.reports import DEVELOP_SIZE  # noqa: E402
from tests.ports import free_control_port  # noqa: E402

STEP = 10  # `sim serve --arms`: control ports 10 apart
RATE = 100.0  # Hz: the develop stream's rate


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


def process_cpu(pid: int) -> float:
    """User+system seconds of process `pid` so far (its threads included)."""
    with open(f"/proc/{pid}/stat") as fh:
        fields = fh.read().rpartition(")")[2].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


class Timed:
    """Wall, children's CPU and the simulator's CPU over a with-block."""

    def __init__(self, server_pid: int):
        self.server_pid = server_pid

    def __enter__(self) -> Timed:
        self.t0, self.c0, self.s0 = time.perf_counter(), children_cpu(), process_cpu(self.server_pid)
        return self

    def __exit__(self, *exc: object) -> None:
        self.wall = time.perf_counter() - self.t0
        self.cpu = children_cpu() - self.c0
        self.server = process_cpu(self.server_pid) - self.s0


def start_server(arms: int, env: dict[str, str]) -> tuple[subprocess.Popen, int]:
    for _attempt in range(3):  # a port taken between the look and the bind: another run of ports
        base = base_port(arms)
        server = subprocess.Popen([sys.executable, "-m", "lite6cli", "--json", "sim", "serve", "--port", str(base),
                                   "--arms", str(arms)], env=env, stdout=subprocess.PIPE,
                                  stderr=subprocess.DEVNULL, text=True)
        lines = [server.stdout.readline() for _ in range(arms)]  # one "listening" line per arm
        if all(lines):
            return server, base
        server.wait(10)
    raise RuntimeError("sim serve --arms did not start")


def bench_status(args, env, inv: Path, targets: list[str], server_pid: int) -> None:
    lite6 = [sys.executable, "-m", "lite6cli"]
    rows = []
    for forks in sorted({args.forks, args.arms}):
        with Timed(server_pid) as fan:
            out = subprocess.run([*lite6, "-i", str(inv), "-r", "@lab", "--forks", str(forks), "--json", "status"],
                                 env=env, capture_output=True, text=True)
        doc = json.loads(out.stdout)
        assert out.returncode == 0 and doc["recap"]["ok"] == args.arms, out.stderr[-2000:]
        rows.append((f"lite6 -r @lab --forks {forks} status", fan))
    with Timed(server_pid) as seq:
        for target in targets:
            r = subprocess.run([*lite6, "-r", target, "--json", "status"], env=env, capture_output=True, text=True)
            assert r.returncode == 0, r.stderr
    print(f"\n1. status on {args.arms} arms (load {os.getloadavg()[0]:.1f})")
    print(f"{'what':<48} {'wall s':>8} {'cpu s':>8} {'sim cpu s':>10} {'speed-up':>9}")
    for name, t in rows:
        print(f"{name:<48} {t.wall:8.2f} {t.cpu:8.2f} {t.server:10.2f} {seq.wall / t.wall:8.1f}x")
    print(f"{f'{args.arms} x lite6 -r tcp://... status (baseline)':<48} {seq.wall:8.2f} {seq.cpu:8.2f} "
          f"{seq.server:10.2f} {1:8.1f}x")


def plain_reader(ports: list[int], seconds: float) -> tuple[list[int], list[int], float]:
    """Frames per stream in `seconds` (by size: every develop frame is DEVELOP_SIZE bytes), the
    bytes left unread at the end, this thread's CPU."""
    import fcntl
    import termios

    socks = [socket.create_connection(("127.0.0.1", p), timeout=5) for p in ports]
    sel = selectors.DefaultSelector()
    got = [0] * len(socks)
    for i, s in enumerate(socks):
        s.setblocking(False)
        sel.register(s, selectors.EVENT_READ, i)
    cpu0 = time.thread_time()
    end = time.monotonic() + seconds
    while (left := end - time.monotonic()) > 0:
        for key, _ in sel.select(left):
            data = key.fileobj.recv(1 << 16)  # type: ignore[union-attr]
            got[key.data] += len(data)
    cpu = time.thread_time() - cpu0
    backlog = []
    for s in socks:
        buf = bytearray(4)
        fcntl.ioctl(s, termios.FIONREAD, buf)
        backlog.append(int.from_bytes(buf, sys.byteorder))
        s.close()
    return [n // DEVELOP_SIZE for n in got], backlog, cpu


def lite6_log(args: list[str], env: dict[str, str], seconds: float) -> subprocess.Popen:
    """`lite6 ARGS log - --stream develop --duration SECONDS`, started (a fan-out prefixes each
    row with its arm's name). Its stdout goes to a file: a pipe this process does not read
    meanwhile would fill and hold the log back, which is the pipe's rate, not lite6's."""
    out = tempfile.TemporaryFile("w+")
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", *args, "log", "-", "--stream", "develop", "--fields",
                             "state", "--duration", f"{seconds:g}", "--format", "jsonl"], env=env,
                            stdout=out, stderr=subprocess.PIPE, text=True)
    proc.out = out  # type: ignore[attr-defined]
    return proc


def rows_of(proc: subprocess.Popen, seconds: float) -> tuple[dict[str, int], str]:
    """Rows per arm the log printed, and its stderr."""
    _, err = proc.communicate(timeout=seconds + 120)
    assert proc.returncode == 0, err[-2000:]
    proc.out.seek(0)  # type: ignore[attr-defined]
    out = proc.out.read()  # type: ignore[attr-defined]
    proc.out.close()  # type: ignore[attr-defined]
    rows: dict[str, int] = {}
    for line in out.splitlines():
        name, sep, body = line.partition(" | ")
        name, body = (name.strip(), body) if sep else ("", line)
        if body.startswith("{") and '"state"' in body and '"units"' not in body:
            rows[name] = rows.get(name, 0) + 1
    return rows, err


def spread(values: list[float]) -> str:
    v = sorted(values) or [0.0]
    return f"{v[0]:10.1f} {statistics.median(v):7.1f} {v[-1]:6.1f}"


def bench_streams(args, env, inv: Path, ports: list[int], server_pid: int) -> None:
    d = args.seconds
    dev = [shifted(p)["develop"] for p in ports]
    with Timed(server_pid) as alone:  # what the simulator sends when only a plain reader listens
        counts0, _, plain0_cpu = plain_reader(dev, d)
    with Timed(server_pid) as fan:  # lite6 and the plain reader on the same streams, at the same time
        proc = lite6_log(["-i", str(inv), "-r", "@lab", "--forks", str(args.arms)], env, d)
        counts, backlog, plain_cpu = plain_reader(dev, d)
        rows, err = rows_of(proc, d)
    with Timed(server_pid) as one:
        single, _ = rows_of(lite6_log(["-r", f"tcp://127.0.0.1:{ports[0]}"], env, d), d)
    closed = [line for line in err.splitlines() if "closed" in line or "silent" in line]
    print(f"\n2. develop reports (100 Hz) of {args.arms} arms for {d:g} s, one receiving process "
          f"(load {os.getloadavg()[0]:.1f})")
    print(f"{'what':<50} {'rows':>7} {'Hz/arm min':>10} {'median':>7} {'max':>6} {'cpu s':>6} {'sim cpu s':>9}")
    print(f"{'plain socket reader alone (what the sim sends)':<50} {sum(counts0):7d} {spread([n / d for n in counts0])} "
          f"{plain0_cpu:6.2f} {alone.server:9.2f}")
    print(f"{'lite6 -r @lab log - --stream develop':<50} {sum(rows.values()):7d} "
          f"{spread([n / d for n in rows.values()])} {fan.cpu:6.2f} {fan.server:9.2f}")
    print(f"{'  the plain reader meanwhile (same streams)':<50} {sum(counts):7d} {spread([n / d for n in counts])} "
          f"{plain_cpu:6.2f}")
    n1 = sum(single.values())
    print(f"{'lite6 -r ONE log - --stream develop (baseline)':<50} {n1:7d} {spread([n1 / d])} {one.cpu:6.2f} "
          f"{one.server:9.2f}")
    print(f"arms logged: {len(rows)} of {args.arms}; streams closed or silent: {len(closed)}; "
          f"expected at 100 Hz: {RATE * d * args.arms:.0f} rows; left unread by the plain reader: {sum(backlog)} bytes; "
          f"the simulator's CPU share: {alone.server / d:.0%} of a core")
    print(f"CPU per report: lite6 log {1e6 * fan.cpu / max(1, sum(rows.values())):.0f} us (process start included), "
          f"plain reader {1e6 * plain0_cpu / max(1, sum(counts0)):.0f} us")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--arms", type=int, default=50)
    ap.add_argument("--forks", type=int, default=10)
    ap.add_argument("--seconds", type=float, default=10.0, help="how long the report streams are read")
    ap.add_argument("--part", choices=("status", "streams", "both"), default="both")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="bench-fleet-"))
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    env.update(XDG_STATE_HOME=str(tmp / "state"), XDG_CONFIG_HOME=str(tmp / "config"))
    server, base = start_server(args.arms, env)
    try:
        ports = [base + STEP * k for k in range(args.arms)]
        targets = [f"tcp://127.0.0.1:{p}" for p in ports]
        inv = tmp / "inventory.yaml"
        inv.write_text("lab:\n  hosts:\n" + "".join(f"    arm{k:02d}:\n      lite6_target: {t}\n"
                                                      for k, t in enumerate(targets)))
        print(f"arms={args.arms} forks={args.forks} cores={os.cpu_count()}")
        if args.part in ("status", "both"):
            bench_status(args, env, inv, targets, server.pid)
        if args.part in ("streams", "both"):
            bench_streams(args, env, inv, ports, server.pid)
    finally:
        server.terminate()
        server.wait(10)


if __name__ == "__main__":
    main()
