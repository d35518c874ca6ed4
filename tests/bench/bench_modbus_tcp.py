"""The simulator's standard Modbus-TCP server: request round trips per second, beside the private
protocol's GET_STATE measured in the same run on the same served simulator and connection kind.

1. Reading the nine TCP pose input registers (function 4, the costliest read: it needs the FK).
2. Reading robot mode and state (function 3, holding 32-33).
3. The baseline: the private protocol's GET_STATE (register 13).

Run: python tests/bench/bench_modbus_tcp.py [--count N]
"""

from __future__ import annotations

import argparse
import socket
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))


def _rate(sock: socket.socket, frame: bytes, count: int) -> float:
    start = time.perf_counter()
    for _ in range(count):
        sock.sendall(frame)
        need = None
        got = b""
        while need is None or len(got) < need:
            got += sock.recv(4096)
            if need is None and len(got) >= 6:
                need = 6 + int.from_bytes(got[4:6], "big")
    return count / (time.perf_counter() - start)


def main() -> None:
    from lite6cli.protocol import encode_request
    from lite6cli.protocol import modbus_tcp as mb
    from tests.helpers import serving

    parser = argparse.ArgumentParser()
    parser.add_argument("--count", type=int, default=2000)
    count = parser.parse_args().count
    with serving(1.0) as sim:
        port = int(sim.target.rsplit(":", 1)[1])
        with socket.create_connection(("127.0.0.1", port)) as sock:
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            rows = [("private GET_STATE (baseline)", encode_request("get_state", None, tid=1)),
                    ("Modbus-TCP holding 32-33 (mode, state)", mb.frame(1, mb.read_pdu(mb.READ_HOLDING, 32, 2))),
                    ("Modbus-TCP input 64-72 (TCP pose)", mb.frame(1, mb.read_pdu(mb.READ_INPUT, 64, 9)))]
            for name, frame in rows:
                _rate(sock, frame, 50)  # warm up
                print(f"{name:42s} {_rate(sock, frame, count):9.0f} requests/s")


if __name__ == "__main__":
    main()
