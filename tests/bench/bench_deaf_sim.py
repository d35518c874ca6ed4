"""How long the first command takes when the default target's background simulator is alive but
deaf (SIGSTOP), next to the same command on a live one, measured in the same run.

    .venv/bin/python tests/bench/bench_deaf_sim.py [SOURCE_TREE]

SOURCE_TREE (default: this checkout) is put first on PYTHONPATH, so an older tree can be timed
the same way for comparison.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def main() -> None:
    tree = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parents[2])
    with tempfile.TemporaryDirectory(ignore_cleanup_errors=True) as tmp:
        env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
        env.update(XDG_STATE_HOME=f"{tmp}/state", XDG_CONFIG_HOME=f"{tmp}/config", LITE6_SIM_IDLE="30",
                   PYTHONPATH=str(tree))
        sims = Path(tmp, "state", "lite6", "sim")

        def run(*args: str) -> tuple[float, int, str]:
            t0 = time.monotonic()
            done = subprocess.run([sys.executable, "-m", "lite6cli", *args], env=env, capture_output=True,
                                  text=True, timeout=120, cwd=tmp)  # not this checkout's cwd on sys.path
            return time.monotonic() - t0, done.returncode, done.stderr.strip().splitlines()[-1:]

        run("status")  # starts it
        live = min(run("status")[0] for _ in range(3))
        pid = int(dict(line.split("=", 1) for line in (sims / "default.run").read_text().split())["pid"])
        os.kill(pid, signal.SIGSTOP)
        deaf, code, last = run("status")
        print(f"tree {tree}")
        print(f"status on a live simulator (baseline, best of 3): {live:.2f} s")
        print(f"status on a SIGSTOPped simulator: {deaf:.2f} s, exit {code}, {last}")
        for path in sims.glob("*.run"):
            other = int(dict(line.split("=", 1) for line in path.read_text().split())["pid"])
            for sig in (signal.SIGCONT, signal.SIGTERM):
                try:
                    os.kill(other, sig)
                except OSError:
                    pass
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline and os.path.exists(f"/proc/{other}"):
                time.sleep(0.05)
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass


if __name__ == "__main__":
    main()
