"""`lite6 ping`: is a controller there, and how fast does it answer? GET_STATE round trips."""

from __future__ import annotations

import time

import click

from ...app.env import Environment
from ...app.output import emit
from ..options import json_option


@click.command(epilog="\b\nExamples:\n  lite6 ping\n  lite6 -r tcp://192.168.1.50 ping --count 10\n"
               "  lite6 --json ping --count 3   # exit 3 when nothing answers")
@click.option("--count", "-c", type=click.IntRange(1, 10000), default=4, show_default=True,
              help="How many requests to time.")
@json_option
@click.pass_obj
def command(env: Environment, count: int) -> None:
    """Connect and time COUNT requests (GET_STATE, which changes nothing): exit 3 when no controller answers."""
    start = time.perf_counter()
    arm = env.arm()  # connecting: the handshake (GET_VERSION), or exit 3
    connect_ms = (time.perf_counter() - start) * 1000
    rtts = []
    for _ in range(count):
        t = time.perf_counter()
        arm.request("get_state")
        rtts.append(round((time.perf_counter() - t) * 1000, 3))
    data = {"target": str(arm.target) if arm.target else None, "count": count,
            "connect_ms": round(connect_ms, 3), "rtt_ms": rtts,
            "min_ms": min(rtts), "avg_ms": round(sum(rtts) / count, 3), "max_ms": max(rtts),
            **({"dry_run": True} if arm.dry_run else {})}

    def human(e: Environment, d: dict) -> None:
        if d.get("dry_run"):  # no controller answered: there is no round trip to tell
            e.stdout.write("dry run: the frames above are what ping sends; nothing was sent or timed\n")
            return
        e.stdout.write(f"{d['target']}: {count} request{'s' if count > 1 else ''}, round trip "
                       f"min {d['min_ms']:.3f} / avg {d['avg_ms']:.3f} / max {d['max_ms']:.3f} ms "
                       f"(connected in {d['connect_ms']:.1f} ms)\n")

    emit(env, data, human)
