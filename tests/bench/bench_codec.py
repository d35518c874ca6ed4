"""Codec throughput: encode+decode of a MOVE_LINE frame and of a rich report.

Targets: at least 100k frames/s and 20k reports/s on one core.
The baseline is a bare struct pack+unpack of the same bytes in the same
process, so the ratio shows the codec's own overhead whatever the machine.
Run: python tests/bench/bench_codec.py [--seconds S]
"""

from __future__ import annotations

import argparse
import math
import struct
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from lite6cli.protocol import (  # noqa: E402
    FrameSplitter,
    decode_report,
    decode_request,
    encode_report,
    encode_request,
)
from lite6cli.protocol.reports import RICH_SIZE  # noqa: E402

MOVE = {"pose": (250.0, 0.0, 200.0, math.pi, 0.0, 0.0), "speed": 100.0, "acc": 2000.0, "mvtime": 0.0,
        "radius": -1.0, "coord": 0, "is_axis_angle": 0, "only_check_type": 0}
REPORT = {"state": 1, "mode": 0, "cmdnum": 3, "joints": (0.1,) * 7, "pose": (87.0, 0, 154.2, math.pi, 0, 0),
          "torques": (0.0,) * 7, "arm_type": 9, "axis": 6, "version": "v2.5.5", "error_code": 0,
          "tcp_offset": (0.0,) * 6, "servo_codes": (0,) * 14, "temperatures": (30,) * 7}


def rate(fn, seconds: float) -> float:
    n, t0 = 0, time.perf_counter()
    deadline = t0 + seconds
    while True:
        for _ in range(1000):
            fn()
        n += 1000
        now = time.perf_counter()
        if now >= deadline:
            return n / (now - t0)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=1.5)
    s = ap.parse_args().seconds

    frame = encode_request(21, MOVE, tid=7, protocol=3)
    bare = struct.Struct("<HHHB10f3B")  # same size, one struct, no names: the floor

    def codec_frame():
        decode_request(encode_request(21, MOVE, tid=7, protocol=3))

    def bare_frame():
        bare.unpack(bare.pack(7, 3, 44, 21, 250.0, 0.0, 200.0, math.pi, 0.0, 0.0, 100.0, 2000.0, 0.0, -1.0, 0, 0, 0))

    report = encode_report(REPORT, "rich")
    bare_report = struct.Struct(f"<{RICH_SIZE}s")

    def codec_report():
        decode_report(encode_report(REPORT, "rich"))

    def codec_report_decode():
        decode_report(report)

    def bare_rep():
        bare_report.unpack(bare_report.pack(report))

    stream = frame * 100
    splitter = FrameSplitter()

    def split_100():
        splitter.feed(stream)

    results = [
        ("move frame encode+decode", rate(codec_frame, s), rate(bare_frame, s), 100_000, "frames/s"),
        ("rich report encode+decode", rate(codec_report, s), rate(bare_rep, s), 20_000, "reports/s"),
        ("rich report decode only", rate(codec_report_decode, s), None, None, "reports/s"),
        ("split 100 frames (per frame)", rate(split_100, s) * 100, None, None, "frames/s"),
    ]
    print(f"codec throughput, one core, {s:g} s per case")
    for name, r, base, target, unit in results:
        line = f"  {name:30s} {r:12,.0f} {unit}"
        if base:
            line += f"   ({r / base:.2f}x of bare struct, {base:,.0f}/s)"
        if target:
            line += f"   target >= {target:,}: {'ok' if r >= target else 'MISSED'}"
        print(line)


if __name__ == "__main__":
    main()
