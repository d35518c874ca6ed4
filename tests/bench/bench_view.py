"""`lite6 view`: pose frames per second to a page while the arm moves, and its CPU with two browsers.

A simulator served in this process; the arm kept moving between two joint poses by `lite6 move
joint` processes; `lite6 view -r tcp://...` as a process.

(a) Frames per second: a websocket client speaking viser's protocol (its subprotocol) counts the
    messages that carry the arm's link poses, over --seconds of motion. Goal: >= 30.
    Same-run baseline: the develop report stream's own rate (frames per second read by
    `lite6 report`'s client over the same window), which bounds what the view can send.
(b) CPU of the `lite6 view` process (user + sys from /proc/PID/stat) per second of motion with two
    headless Chromium pages attached. Goal: < 15 % of one core. Same-run baseline: the same
    process over the same length of motion with no browser attached.

Run: python tests/bench/bench_view.py [--seconds S]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
sys.path.insert(0, str(ROOT))

from tests.helpers import private_env, run_lite6, serving  # noqa: E402
from tests.plot import browser  # noqa: E402
from tests.ports import free_control_port  # noqa: E402

POSES = (("60", "20", "60", "0", "40", "0"), ("-60", "40", "90", "0", "50", "0"))  # 120 deg on J1


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


class Mover(threading.Thread):
    """Keeps the arm moving between POSES until stopped."""

    def __init__(self, target: str, env: dict[str, str]) -> None:
        super().__init__(daemon=True)
        self.target, self.env, self.stop = target, env, threading.Event()

    def run(self) -> None:
        # one move queued (--no-wait) about every 2.5 s, each taking over 3 s: the queue never
        # runs dry, so the arm never stands between moves (a still arm sends no poses)
        i = 0
        while not self.stop.is_set():
            run_lite6(["-r", self.target, "move", "joint", *POSES[i % 2], "--speed", "40", "--no-wait"],
                      self.env)
            i += 1
            self.stop.wait(2.0)


def arm_messages(url: str, seconds: float) -> tuple[int, float]:
    """(messages carrying the arm's link poses, seconds counted) on one viser websocket."""
    import viser
    from websockets.sync.client import connect

    ws_url = url.replace("http://", "ws://")
    n = 0
    with connect(ws_url, subprotocols=[f"viser-v{viser.__version__}"], max_size=None) as ws:
        t0 = time.monotonic()
        while (elapsed := time.monotonic() - t0) < seconds:
            try:
                msg = ws.recv(timeout=seconds - elapsed)
            except TimeoutError:
                break
            if isinstance(msg, bytes) and b"/arm/" in msg:
                n += 1
    return n, time.monotonic() - t0


def develop_rate(target: str, env: dict[str, str], seconds: float) -> float:
    """Develop-stream frames per second as a plain client reads them."""
    from lite6cli.client.transport import TcpTransport

    host, port = target.removeprefix("tcp://").split(":")
    t = TcpTransport(host, int(port), 3.0)
    n, t0 = 0, time.monotonic()
    for _ in t.reports("develop"):
        n += 1
        if time.monotonic() - t0 >= seconds:
            break
    elapsed = time.monotonic() - t0
    t.close()
    return n / elapsed


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=10.0)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        env = private_env(Path(tmp))
        with serving(1.0) as sim:
            run_lite6(["-r", sim.target, "enable"], env)
            port = free_control_port()
            proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "-r", sim.target, "view", "--port",
                                     str(port)], env=env, stdout=subprocess.PIPE, text=True)
            mover = Mover(sim.target, env)
            pages: list[browser.Page] = []
            try:
                url = proc.stdout.readline().split()[2]
                mover.start()
                time.sleep(2.0)  # the first move under way
                base = develop_rate(sim.target, env, args.seconds)
                n, secs = arm_messages(url, args.seconds)
                c0, t0 = cpu_seconds(proc.pid), time.monotonic()
                time.sleep(args.seconds)
                idle_cpu = (cpu_seconds(proc.pid) - c0) / (time.monotonic() - t0)
                if browser.find() is None:
                    print("no Chromium: (b) skipped (apt-get install -y chromium)")
                else:
                    for _ in range(2):
                        pages.append(browser.Page(url))
                    for page in pages:
                        browser.wait_for(lambda p=page: "joints" in p.text() or None, 120, "a page loaded")
                    c0, t0 = cpu_seconds(proc.pid), time.monotonic()
                    time.sleep(args.seconds)
                    two_cpu = (cpu_seconds(proc.pid) - c0) / (time.monotonic() - t0)
            finally:
                mover.stop.set()
                for page in pages:
                    page.close()
                proc.terminate()
                proc.wait(30)
                mover.join(60)
    print(f"{'measure':58} {'value':>10}  baseline (same run)")
    print(f"{'(a) arm pose messages per second to one page':58} {n / secs:10.1f}  "
          f"develop stream {base:.1f} frames/s; goal >= 30")
    if pages:
        print(f"{'(b) lite6 view CPU, two browsers attached (% of a core)':58} {100 * two_cpu:10.1f}  "
              f"no browser {100 * idle_cpu:.1f} %; goal < 15 %")


if __name__ == "__main__":
    main()
