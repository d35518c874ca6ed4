"""Validating a 10,000-line G-code program: every line interpreted, every target and arc checked.

Target: under 1 s. The baseline, in the same run, is the vendor SDK's way of
reading such a file (its regular expressions clean every line and find its
words, nothing checked), so the ratio shows what full validation costs.
Run: python tests/bench/bench_gcode.py [--lines N] [--repeat R]
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from lite6cli.gcode.program import compile_program  # noqa: E402
from tests.bench.timing import best  # noqa: E402

START = [250.0, 0.0, 200.0, 180.0, 0.0, 0.0]
BLOCK = [  # ten lines: lines, an arc by R, a full circle by I/J, IO, a dwell, comments
    "G1 X260 Y0 Z200 F3000 (to the right)",
    "Y10",
    "G2 X270 Y0 R10",
    "G3 X270 Y0 I-10 J0 P1",
    "G91 G1 Z5 ; up",
    "G90 G0 X250 Y0 Z200 A180 B0 C0",
    "M62 P1",
    "M65 P9",
    "M67 E0 Q2.5",
    "G4 P0.01",
]


def program(lines: int) -> list[str]:
    return [f"N{i} {BLOCK[i % len(BLOCK)]}" for i in range(lines)]


def sdk_like(lines: list[str]) -> int:
    clean, words = re.compile(r"\s+|\(.*?\)|;.*"), re.compile(r"([A-Z])([-+]?[0-9.]+)")
    return sum(len(words.findall(clean.sub("", line.strip().upper()))) for line in lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lines", type=int, default=10_000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    lines = program(args.lines)
    result = compile_program("bench.ngc", lines, START)
    assert not result.problems, result.problems[:3]
    ours = best(lambda: compile_program("bench.ngc", lines, START), args.repeat)
    base = best(lambda: sdk_like(lines), args.repeat)
    print(f"{args.lines} lines, {len(result.actions)} actions: validated in {ours * 1000:.0f} ms "
          f"(target < 1000 ms); baseline (SDK-style regex read, no checks) {base * 1000:.0f} ms; "
          f"ratio {ours / base:.1f}x")
    return 0 if ours < 1.0 else 1


if __name__ == "__main__":
    sys.exit(main())
