"""Simulator server figures: develop-stream timing, request throughput, IK solves.

(a) The 30003 develop stream with 5 clients connected for ~5 s: mean period per
    client and the p99 jitter (|interval - 10 ms|). Targets: mean within 1 % of
    10 ms, p99 jitter < 2 ms.
(b) Sustained GET_STATE throughput over loopback, one round trip at a time and
    pipelined (batches of --window requests in flight). Target: 10k requests/s.
    Printed against a baseline measured by the same client code against a
    minimal asyncio echo server, also over loopback, also in its own process.
    One round at a time is measured twice: with a plain blocking socket, and with
    lite6's TcpTransport, which polls briefly for the reply before sleeping (on a
    VM a wake-up from another core costs more than the simulator's answer).
(c) IK solves per second (lite6cli.kinematics.ik) against a baseline loop of
    empty Python calls and one of 4x4 numpy matmuls, in this process.

The simulator runs as a separate process (`python -m lite6cli sim serve`), so
this process's client threads and the server do not share a GIL; the figures
then show what an independent client sees. --in-process runs a ServerThread
here instead, to show the difference. Nothing here is a test: it prints figures.

Run: python tests/bench/bench_sim.py [--seconds S] [--clients N] [--in-process]
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import os
import random
import selectors
import signal
import socket
import statistics
import struct
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from lite6cli.protocol import encode_request  # noqa: E402

DEVELOP_PERIOD = 0.010
GET_STATE = 13


# -- ports and processes ------------------------------------------------------------------------

def _free(port: int) -> bool:
    with socket.socket() as s:
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


def free_control_port() -> int:
    """P in 10000-30000 with P, its report ports (30001-30003 + P - 502) and admin port free."""
    rng = random.Random()
    for _ in range(200):
        p = rng.randrange(10000, 30000)
        shift = p - 502
        if all(_free(q) for q in (p, 30001 + shift, 30002 + shift, 30003 + shift, 30010 + shift)):
            return p
    raise RuntimeError("no free port set")


def _wait_line(proc: subprocess.Popen, timeout: float) -> str:
    assert proc.stdout is not None
    sel = selectors.DefaultSelector()
    sel.register(proc.stdout, selectors.EVENT_READ)
    if not sel.select(timeout):
        raise RuntimeError("the server printed nothing")
    line = proc.stdout.readline()
    if not line:
        raise RuntimeError(f"the server exited: {proc.wait()}")
    return line.strip()


@contextlib.contextmanager
def subprocess_server(args: list[str]) -> Iterator[str]:
    proc = subprocess.Popen([sys.executable, *args], cwd=ROOT, stdout=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        yield _wait_line(proc, 15.0)
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(5)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@contextlib.contextmanager
def simulator(port: int, in_process: bool) -> Iterator[str]:
    if not in_process:
        with subprocess_server(["-m", "lite6cli", "sim", "serve", "--port", str(port), "--speed", "1"]) as line:
            yield f"subprocess `python -m lite6cli sim serve --port {port}`: {line}"
        return
    from lite6cli.sim.model import Controller
    from lite6cli.sim.server import ServerThread, SimServer

    thread = ServerThread(SimServer(Controller(speed=1.0), port=port)).start()
    try:
        yield f"in-process ServerThread on port {port} (shares this process's GIL)"
    finally:
        thread.stop()


class _Echo(asyncio.Protocol):
    def connection_made(self, transport):
        self.transport = transport

    def data_received(self, data):
        self.transport.write(data)


class _Sink(asyncio.Protocol):
    def __init__(self, clients: set):
        self.clients = clients

    def connection_made(self, transport):
        self.transport = transport
        self.clients.add(transport)

    def connection_lost(self, exc):
        self.clients.discard(self.transport)


async def _ticker(clients: set, frame: bytes) -> None:
    """The simulator's pacing, reduced to nothing: absolute 10 ms deadlines, one write each."""
    loop = asyncio.get_running_loop()
    start, k = loop.time(), 0
    while True:
        k += 1
        delay = start + k * DEVELOP_PERIOD - loop.time()
        if delay > 0:
            await asyncio.sleep(delay)
        for t in list(clients):
            t.write(frame)


def serve_baseline(port: int) -> None:
    """Echo on PORT; a bare 100 Hz pusher of 87-byte frames on the develop port of PORT."""
    async def main():
        loop = asyncio.get_running_loop()
        clients: set = set()
        servers = [await loop.create_server(_Echo, "127.0.0.1", port),
                   await loop.create_server(lambda: _Sink(clients), "127.0.0.1", 30003 + port - 502)]
        task = loop.create_task(_ticker(clients, struct.pack(">I", 87) + bytes(83)))
        print(f"baseline server on 127.0.0.1:{port}", flush=True)
        stop = asyncio.Event()
        loop.add_signal_handler(signal.SIGINT, stop.set)
        await stop.wait()
        task.cancel()
        for srv in servers:
            srv.close()

    asyncio.run(main())


# -- (a) the develop stream ---------------------------------------------------------------------------

def develop_stream(port: int, clients: int, seconds: float) -> dict[str, float]:
    """Arrival times of every develop frame on `clients` sockets, read by one selector loop."""
    dport = 30003 + port - 502
    sel = selectors.DefaultSelector()
    socks = []
    for i in range(clients):
        s = socket.create_connection(("127.0.0.1", dport), timeout=3)
        s.setblocking(False)
        sel.register(s, selectors.EVENT_READ, i)
        socks.append(s)
    bufs = [b""] * clients
    arrivals: list[list[float]] = [[] for _ in range(clients)]
    sizes: set[int] = set()
    warmup_end = time.perf_counter() + 0.5
    end = warmup_end + seconds
    try:
        while time.perf_counter() < end:
            for key, _ in sel.select(0.05):
                i = key.data
                t = time.perf_counter()
                data = key.fileobj.recv(1 << 16)
                if not data:
                    raise RuntimeError("the develop stream closed")
                buf = bufs[i] + data
                while len(buf) >= 4:
                    size = struct.unpack_from(">I", buf)[0]
                    if len(buf) < size:
                        break
                    sizes.add(size)
                    buf = buf[size:]
                    if t >= warmup_end:
                        arrivals[i].append(t)
                bufs[i] = buf
    finally:
        for s in socks:
            s.close()
    periods = [b - a for times in arrivals for a, b in zip(times, times[1:])]
    means = [(times[-1] - times[0]) / (len(times) - 1) for times in arrivals]
    jitter = sorted(abs(p - DEVELOP_PERIOD) for p in periods)
    return {
        "clients": clients, "frames": sum(map(len, arrivals)), "frame_size": max(sizes),
        "mean_period_ms": statistics.mean(means) * 1e3,
        "worst_client_mean_ms": max(means, key=lambda m: abs(m - DEVELOP_PERIOD)) * 1e3,
        "p50_jitter_ms": jitter[len(jitter) // 2] * 1e3,
        "p95_jitter_ms": jitter[int(0.95 * (len(jitter) - 1))] * 1e3,
        "p99_jitter_ms": jitter[int(0.99 * (len(jitter) - 1))] * 1e3,
        "max_jitter_ms": jitter[-1] * 1e3,
    }


# -- (b) request throughput -------------------------------------------------------------------------------

def _read_frames(recv, buf: bytearray, count: int) -> None:
    """Read `count` complete frames (6-byte header, u16 length at 4) into nothing."""
    while count:
        while len(buf) >= 6:
            total = 6 + ((buf[4] << 8) | buf[5])
            if len(buf) < total:
                break
            del buf[:total]
            count -= 1
            if not count:
                return
        chunk = recv()
        if not chunk:
            raise RuntimeError("connection closed")
        buf += chunk


def round_trips(port: int, seconds: float, window: int, lite6_transport: bool = False) -> float:
    """Requests/s with `window` GET_STATE frames in flight (1 = one round trip at a time).

    With `lite6_transport`, through lite6's TcpTransport (which polls briefly before sleeping)
    instead of a plain blocking socket."""
    from lite6cli.client.transport import TcpTransport

    frames = [encode_request(GET_STATE, tid=t, protocol=2 if t == 1 else 3) for t in range(1, 65536)]
    if lite6_transport:
        tr = TcpTransport("127.0.0.1", port, 5.0)
        sock, send, recv = tr.sock, tr.send, lambda: tr.recv(5.0)
    else:
        sock = socket.create_connection(("127.0.0.1", port), timeout=5)
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        send, recv = sock.sendall, lambda: sock.recv(1 << 16)
    with sock:
        buf = bytearray()
        tid, n = 0, 0
        warm = time.perf_counter() + 0.3
        t0 = None
        while True:
            batch = b"".join(frames[(tid + k) % 65535] for k in range(window))
            tid = (tid + window) % 65535
            send(batch)
            _read_frames(recv, buf, window)
            now = time.perf_counter()
            if t0 is None:
                if now >= warm:
                    t0, n = now, 0
                continue
            n += window
            if now - t0 >= seconds:
                return n / (now - t0)


# -- (c) IK ---------------------------------------------------------------------------------------------

def rate(fn, items, seconds: float) -> float:
    best = 0.0
    for _ in range(3):
        n, t0 = 0, time.perf_counter()
        while True:
            for it in items:
                fn(it)
            n += len(items)
            now = time.perf_counter()
            if now - t0 >= seconds / 3:
                break
        best = max(best, n / (now - t0))
    return best


def ik_figures(seconds: float) -> dict[str, float]:
    import numpy as np

    from lite6cli import kinematics as kin

    rng = np.random.default_rng(1)
    lim = np.array(kin.JOINT_LIMITS)
    joints = rng.uniform(lim[:, 0] * 0.8, lim[:, 1] * 0.8, size=(500, 6))
    poses = [(list(kin.fk(q)), list(q + rng.normal(0, 0.05, 6))) for q in joints]
    m = np.eye(4)

    def empty(_):
        return None

    return {
        "ik_per_s": rate(lambda pr: kin.ik(pr[0], reference=pr[1]), poses, seconds),
        "empty_call_per_s": rate(empty, poses, seconds),
        "matmul_per_s": rate(lambda _: m @ m, poses, seconds),
    }


# -- main ---------------------------------------------------------------------------------------------

def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=5.0, help="develop-stream measurement time")
    ap.add_argument("--clients", type=int, default=5)
    ap.add_argument("--rt-seconds", type=float, default=2.0, help="time per throughput measurement")
    ap.add_argument("--window", type=int, default=32, help="requests in flight when pipelined")
    ap.add_argument("--in-process", action="store_true", help="run the simulator as a thread here")
    ap.add_argument("--serve-baseline", type=int, metavar="PORT", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.serve_baseline:
        serve_baseline(args.serve_baseline)
        return

    print(f"python {sys.version.split()[0]}, {os.cpu_count()} CPUs")
    port = free_control_port()
    with simulator(port, args.in_process) as where:
        print(f"simulator: {where}")
        time.sleep(0.3)
        d = develop_stream(port, args.clients, args.seconds)
        sim_rt = round_trips(port, args.rt_seconds, 1)
        sim_rt_lite6 = round_trips(port, args.rt_seconds, 1, lite6_transport=True)
        sim_pipe = round_trips(port, args.rt_seconds, args.window)

    bport = free_control_port()
    with subprocess_server([__file__, "--serve-baseline", str(bport)]):
        b = develop_stream(bport, args.clients, args.seconds)
        echo_rt = round_trips(bport, args.rt_seconds, 1)
        echo_rt_lite6 = round_trips(bport, args.rt_seconds, 1, lite6_transport=True)
        echo_pipe = round_trips(bport, args.rt_seconds, args.window)

    ok_mean = abs(d["mean_period_ms"] - 10.0) <= 0.1 and abs(d["worst_client_mean_ms"] - 10.0) <= 0.1
    print(f"\n(a) develop stream (30003+shift), {d['clients']} clients, {args.seconds:g} s, "
          f"{d['frames']} frames of {d['frame_size']} bytes")
    print(f"    mean period {d['mean_period_ms']:.4f} ms (worst client {d['worst_client_mean_ms']:.4f} ms)"
          f"   target 10 ms +/- 1 %: {'ok' if ok_mean else 'MISSED'}")
    print(f"    jitter p50 / p95 / p99 / max  {d['p50_jitter_ms']:.3f} / {d['p95_jitter_ms']:.3f} / "
          f"{d['p99_jitter_ms']:.3f} / "
          f"{d['max_jitter_ms']:.3f} ms   target p99 < 2 ms: {'ok' if d['p99_jitter_ms'] < 2 else 'MISSED'}")
    print(f"    baseline (bare asyncio 100 Hz pusher, own process): mean {b['mean_period_ms']:.4f} ms, "
          f"jitter p50 / p95 / p99 / max  {b['p50_jitter_ms']:.3f} / {b['p95_jitter_ms']:.3f} / "
          f"{b['p99_jitter_ms']:.3f} / "
          f"{b['max_jitter_ms']:.3f} ms")
    print(f"    p99 jitter ratio simulator / baseline: {d['p99_jitter_ms'] / max(b['p99_jitter_ms'], 1e-6):.2f}")

    print("\n(b) GET_STATE over loopback (baseline: asyncio echo server in its own process, same client)")
    for label, sim, echo in (("round trip", sim_rt, echo_rt), ("  lite6 client", sim_rt_lite6, echo_rt_lite6),
                             (f"pipelined x{args.window}", sim_pipe, echo_pipe)):
        print(f"    {label:<14} {sim:>9,.0f} req/s   echo {echo:>9,.0f} /s   ratio {sim / echo:.2f}"
              f"   target 10k/s: {'ok' if sim >= 10_000 else 'MISSED'}")

    ik = ik_figures(3.0)
    print("\n(c) IK (lite6cli.kinematics.ik, 500 reachable poses, nearest to a perturbed reference)")
    print(f"    {ik['ik_per_s']:,.0f} solves/s   = {ik['ik_per_s'] / ik['empty_call_per_s']:.4f} x empty calls "
          f"({ik['empty_call_per_s']:,.0f}/s), {ik['ik_per_s'] / ik['matmul_per_s']:.3f} x 4x4 matmuls "
          f"({ik['matmul_per_s']:,.0f}/s); the simulator needs 250/s (one per tick)")


if __name__ == "__main__":
    main()
