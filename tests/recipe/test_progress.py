"""`lite6 run`'s progress: one updating line on a terminal, none off it, step lines with -v, --quiet."""

from __future__ import annotations

import io
import os
import re
import sys

import pytest

from lite6cli.app.env import Environment
from lite6cli.recipe.progress import CYCLE_END_ASKED, HumanProgress, clock, cycle_of
from lite6cli.recipe.validate import validate

from ..repl.pty_term import Term
from .conftest import ROOT, events
from .test_run_cli import SMALL, WAITS


def cycles(name: str, times: int) -> str:
    """A recipe of `times` cycles of two joint moves (lines 10 and 11 in the outermost loop, line 7)."""
    return f"""
    version: 1
    name: {name}
    poses:
      a: {{joints: [0, 10, 40, 0, 30, 0]}}
      b: {{joints: [30, 10, 40, 0, 30, 0]}}
    steps:
      - repeat:
          times: {times}
          steps:
            - move_joint: {{to: a, speed: 30}}
            - move_joint: {{to: b, speed: 30}}
    """


CYCLES = cycles("Three cycles", 3)

UNTIL = """
    version: 1
    poses:
      a: {joints: [0, 10, 40, 0, 30, 0]}
    steps:
      - repeat:
          until: controller_input(3) == 1
          max: 5
          steps:
            - move_joint: a
    """

COLUMNS = 120
BAR = r"\r  \[[# ]{10}\] \d+:\d\d ~\d+:\d\d left  cycle (\d) of 3  step \d of 6  [^\r]*"


def _pty_run(tmp_path, *args: str) -> tuple[int, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    env.update(XDG_STATE_HOME=str(tmp_path / "state"), XDG_CONFIG_HOME=str(tmp_path / "config"),
               LITE6_SIM_INPROCESS="1", LITE6_SIM_SPEED="4", TERM="xterm", HOME=str(tmp_path),
               PYTHONPATH=str(ROOT))  # the write fixture moved the working directory
    with Term([sys.executable, "-m", "lite6cli", *args], env, cols=COLUMNS) as term:
        code = term.wait_exit(60)
        return code, term.raw


def test_a_terminal_gets_one_line_that_updates_and_is_cleared(write, tmp_path):
    path = write("cycles.yaml", CYCLES)
    code, raw = _pty_run(tmp_path, "run", str(path))
    assert code == 0, raw
    bars = re.findall(BAR, raw)
    assert len(set(re.findall(BAR.replace("(\\d)", "\\d"), raw))) >= 3, raw  # redrawn as the run goes
    assert {"1", "3"} <= set(bars), raw  # the outermost loop's cycle, counted
    assert "cycles:7 > repeat 1 of 3 > cycles:10 move_joint a" in raw  # the step by its path and label
    assert "step 1 of 6  move_joint" not in raw  # no line per step without -v
    # the line is cleared before the result, and nothing is drawn after it
    assert re.search(rf"\r {{{COLUMNS - 1}}}\r(\r\n)?Three cycles: 6 of 6 steps done in ", raw), raw[-600:]
    assert "\r  [" not in raw[raw.index("Three cycles: 6 of 6"):]


def test_json_on_a_terminal_is_unchanged_and_has_no_bar(write, tmp_path):
    path = write("cycles.yaml", CYCLES)
    code, raw = _pty_run(tmp_path, "--json", "run", str(path))
    assert code == 0 and "\r  [" not in raw
    evs = events(raw.replace("\r\n", "\n"))
    assert [e["event"] for e in evs] == ["start"] + ["step"] * 6 + ["end"]


def test_piped_output_has_no_carriage_returns_and_no_step_lines(write, lite6):
    path = write("cycles.yaml", CYCLES)
    r = lite6("run", str(path))
    assert r.returncode == 0, r.stderr
    assert "\r" not in r.stderr + r.stdout and "step 1 of 6" not in r.stderr
    assert r.stderr.startswith("running Three cycles (") and r.stdout.startswith("Three cycles: 6 of 6 steps done")
    r = lite6("run", str(path), "-v")
    assert r.returncode == 0 and "\r" not in r.stderr
    assert len(re.findall(r"^step \d of 6  move_joint ", r.stderr, re.M)) == 6


def test_quiet_says_nothing_but_the_result(write, cli):
    write("small.yaml", SMALL)
    code, out, err = cli("run", "small.yaml", "--quiet")
    assert code == 0 and err == "" and out.startswith("Small: 5 of 5 steps done in ")
    code, out, err = cli("--json", "run", "small.yaml", "-q")
    assert code == 0 and [e["event"] for e in events(out)] == ["end"]


def test_quiet_still_says_the_error_and_keeps_the_exit_code(write, cli):
    write("waits.yaml", WAITS)
    code, out, err = cli("run", "waits.yaml", "--quiet")
    assert code == 3 and out == ""
    assert "running" not in err and "stopped at step 2 of 3 (waits.yaml:7): the arm is stopped" in err
    assert "lite6: error: step 2 of 3 (waits.yaml:7, wait for controller input 2 = 1)" in err


class _Terminal(io.StringIO):
    def fileno(self) -> int:
        raise OSError("not a real terminal")  # 80 columns, as a terminal that does not say


def test_the_line_names_the_cycle_of_a_loop_on_a_condition_and_the_shells_key(write):
    plan = validate(write("until.yaml", UNTIL))
    err = _Terminal()
    progress = HumanProgress(Environment(stderr=err), plan, "until.yaml", live=True, key="F4")
    line = progress.line
    assert line is not None and line.columns == 80
    op = plan.steps[0]
    loop_key = op.trail[1][1]
    line.step(0, op, 12.0, {loop_key: 2})
    text = line.text()
    # one row of 80 columns (or the carriage return cannot go back to its start): the step's innermost place
    # and label before the key's hint, which the start line gives too
    assert re.match(r"\[[# ]{10}\] 0:00 ~0:1\d left  cycle 2  step 1 of 1  until:9 move_joint a$", text), text
    line.columns = 200
    assert re.match(r"\[[# ]{10}\] 0:00 ~0:1\d left  cycle 2 \(F4 ends it\)  step 1 of 1  "
                    r"until:5 > repeat 2 > until:9 move_joint a$", line.text()), line.text()
    progress.cycle_end_asked()
    assert "cycle 2 (the last)" in line.text() and err.getvalue().endswith(CYCLE_END_ASKED + "\n")
    line.tick()
    assert "\r  [" in err.getvalue()
    progress.close()
    assert err.getvalue().endswith("\r" + " " * 79 + "\r")


def test_a_terminal_that_has_gone_does_not_stop_the_run(write):
    class HungUp(_Terminal):
        def write(self, text):
            raise OSError(5, "Input/output error")

    plan = validate(write("small.yaml", SMALL))
    progress = HumanProgress(Environment(stderr=HungUp()), plan, "small.yaml", live=True)
    progress.begin(plan, 0, [1.0] * len(plan.steps))
    progress.started(0, plan.steps[0])
    progress.message(plan.steps[4], "done")
    progress.close()


@pytest.mark.parametrize("trail,store,text", [
    (("r",), {}, None),
    (("r:7", "repeat 2 of 4", "r"), {}, "cycle 2 of 4"),
    (("r:7", ("until {}", "k"), "r:9", ("repeat {}", "j"), "r"), {"k": 3, "j": 1}, "cycle 3"),
])
def test_cycle_of(trail, store, text):
    assert cycle_of(trail, store) == text


def test_clock():
    assert [clock(s) for s in (0, 7.9, 75, 3723, -1)] == ["0:00", "0:07", "1:15", "1:02:03", "0:00"]
