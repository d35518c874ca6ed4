"""The shell's completion latency and its start-up time to the first prompt.

Completion: 100 partial lines through the shell's completer (prompt-toolkit
Completions, as Tab produces them), after the start-up prewarm. Targets:
median under 10 ms, worst under 50 ms. The baseline, in the same
process, is Click's own `ShellComplete.get_completions` for the same words
(what a bash completion request costs once the process is up).

Start-up: a pseudo-terminal, from spawning `lite6 shell` (embedded simulator,
fresh state) to its first prompt; the baseline is `python -c "print(...)"`
spawned the same way. Runs are interleaved and the median of each is taken.

Run: python tests/bench/bench_shell.py [--runs N]
"""

from __future__ import annotations

import argparse
import io
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

FULL_LINES = [
    "move line 250 0 200 180 0 0 --speed 50 --acc 2000", "move joint 30 0 60 0 60 0 --speed 30 --relative",
    "move home --speed 20 --no-wait", "move circle 250 50 200 180 0 0 250 0 250 180 0 0 --percent 50",
    "mode set cartesian-velocity", "state set pause", "gpio controller input-function 3 estop",
    "gpio tool set 0 1", "registers move_servo_cart", "proto move_servoj", "traj play --speed 2 --times 3",
    "sim fault collision --target sim", "set tcp-offset 0 0 60 0 0 0", "--json status", "-r sim://left enable",
    "servo stream wave.csv --rate 250", "completion bash", ":watch -n 3 0.5 status", ":pose go home --line",
    ":record job.yaml", ":units rad", "gripper close", "vacuum on --wait",
]


def partial_lines(n: int = 100) -> list[str]:
    """n prefixes of the lines above: cut mid-word, after a space, at an option's dashes."""
    cuts = []
    for line in FULL_LINES:
        for i in range(1, len(line) + 1):
            if line[i - 1] == " " or (i < len(line) and line[i] == " ") or line[i - 2:i] == "--":
                cuts.append(line[:i])
    step = len(cuts) / n
    return [""] + [cuts[int(k * step)] for k in range(n - 1)]


def bench_completion() -> None:
    from click.shell_completion import ShellComplete, split_arg_string
    from prompt_toolkit.completion import CompleteEvent
    from prompt_toolkit.document import Document

    from lite6cli.app.env import Environment
    from lite6cli.cli.main import cli
    from lite6cli.repl.completer import ShellCompleter, prewarm
    from lite6cli.repl.session import ShellSession

    with tempfile.TemporaryDirectory() as tmp:
        env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ={"XDG_STATE_HOME": tmp})
        session = ShellSession(env)
        completer = ShellCompleter(session)
        event = CompleteEvent(completion_requested=True)
        t0 = time.perf_counter()
        list(completer.get_completions(Document(""), event))
        cold = time.perf_counter() - t0
        prewarm()
        lines = partial_lines()
        ours, base, counts = [], [], []
        for _ in range(2):  # the first pass warms caches; the second is measured
            ours.clear()
            base.clear()
            for text in lines:
                t0 = time.perf_counter()
                got = list(completer.get_completions(Document(text), event))
                ours.append(time.perf_counter() - t0)
                counts.append(len(got))
                words = split_arg_string(text)
                incomplete = words.pop() if words and not text.endswith(" ") else ""
                t0 = time.perf_counter()
                if not text.lstrip().startswith(":"):
                    try:
                        ShellComplete(cli, {"obj": Environment()}, "lite6", "_X").get_completions(words, incomplete)
                    except Exception:
                        pass
                base.append(time.perf_counter() - t0)
        session.close()

    def ms(v: float) -> str:
        return f"{v * 1000:6.2f} ms"

    med, worst = statistics.median(ours), max(ours)
    bmed, bworst = statistics.median(base), max(base)
    slowest = lines[ours.index(worst)]
    print(f"completion, {len(lines)} partial lines ({sum(counts[-len(lines):])} completions offered)")
    print(f"  shell completer   median {ms(med)}  worst {ms(worst)}  (worst: {slowest!r})")
    print(f"  Click baseline    median {ms(bmed)}  worst {ms(bworst)}")
    print(f"  ratio to baseline median {med / bmed:5.2f}x    worst {worst / bworst:5.2f}x")
    print(f"  targets: median < 10 ms: {'ok' if med < 0.010 else 'MISSED'}; "
          f"worst < 50 ms: {'ok' if worst < 0.050 else 'MISSED'}")
    print(f"  first Tab before the start-up prewarm (imports every command): {ms(cold)}")


def _spawn_until(argv: list[str], pattern: str, env: dict[str, str]) -> float:
    from tests.repl.pty_term import Term

    t0 = time.perf_counter()
    term = Term(argv, env)
    term.expect(pattern, timeout=30)
    elapsed = time.perf_counter() - t0
    term.send("\x04")
    term.wait_exit(10)
    return elapsed


def bench_startup(runs: int) -> None:
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    env.update(TERM="xterm")
    samples: dict[str, list[float]] = {"baseline": [], "one-off": [], "shell": []}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(runs + 1):
            state = {**env, "XDG_STATE_HOME": os.path.join(tmp, str(i)), "XDG_CONFIG_HOME": tmp}
            base = _spawn_until([sys.executable, "-c", "print('re' 'ady')"], "ready", state)
            one_off = _spawn_until([sys.executable, "-m", "lite6cli", "state"], "stopped:", state)
            shell = _spawn_until([sys.executable, "-m", "lite6cli", "shell"], r"sim://default \w+>", state)
            if i:  # the first round warms the file cache
                samples["baseline"].append(base)
                samples["one-off"].append(one_off)
                samples["shell"].append(shell)
    b, o, s = (statistics.median(samples[k]) for k in ("baseline", "one-off", "shell"))
    print(f"start-up to the first prompt, median of {runs} interleaved runs in a pty ({os.cpu_count()} cpus)")
    print(f"  python -c print     {b * 1000:7.1f} ms   1.00x")
    print(f"  lite6 state         {o * 1000:7.1f} ms  {o / b:5.2f}x   (a one-off command on the same simulator)")
    print(f"  lite6 shell         {s * 1000:7.1f} ms  {s / b:5.2f}x   (to the first prompt; {s / o:4.2f}x lite6 state)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=7)
    args = ap.parse_args()
    bench_completion()
    print()
    bench_startup(args.runs)


if __name__ == "__main__":
    main()
