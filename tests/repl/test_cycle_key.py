"""F4 in the shell while `run` runs a recipe: a stop at the end of the current cycle, with a checkpoint."""

from __future__ import annotations

import json
import os
import re
import sys
import textwrap

from lite6cli.recipe.checkpoint import default_path

from ..recipe.test_progress import cycles
from .pty_term import Term

F4 = "\x1bOS"  # what xterm sends for F4
RECIPE = cycles("Four cycles", 4)


def test_f4_during_a_run_ends_it_at_the_cycle_boundary_with_a_checkpoint(tmp_path):
    path = tmp_path / "four.yaml"
    path.write_text(textwrap.dedent(RECIPE).lstrip())
    env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
    env.update(XDG_STATE_HOME=str(tmp_path / "state"), XDG_CONFIG_HOME=str(tmp_path / "config"),
               LITE6_SIM_SPEED="2", TERM="xterm", HOME=str(tmp_path), LITE6_SIM_INPROCESS="1")
    with Term([sys.executable, "-m", "lite6cli", "shell", "--no-status"], env, cols=160) as term:
        term.expect(r"sim://default>")
        term.send(F4)  # at the prompt: it says what it is for
        term.expect(r"F4 asks a running recipe \(`run FILE`\) to stop at the end of its cycle; no recipe is running")
        term.sendline(f"run {path}")
        term.expect(r"running Four cycles \(.*\): 8 steps, about .*; F4 stops it at the end of a cycle")
        term.expect(r"cycle 1 of 4 \(F4 ends it\)  step 1 of 8")  # the progress line names the key
        term.expect(r"cycle 2 of 4 \(F4 ends it\)  step 3 of 8", timeout=20)
        term.send(F4)
        term.expect(r"a stop at the end of the cycle is asked for: the current cycle finishes first")
        done = term.expect(r"Four cycles: (\d) of 8 steps done in [\d.]+ s; stopped at the end of a cycle: "
                           rf"`lite6 run {re.escape(str(path))} --resume` continues", timeout=20)
        steps_run = int(done.group(1))
        assert steps_run in (4, 6)  # whole cycles only (the key came during the second, the third at the latest)
        term.expect(r"sim://default>")
        saved = json.loads(default_path(path, env).read_text())
        assert saved["next_step"] == steps_run + 1 and saved["reason"] == "stopped at the end of a cycle"
        term.sendline(f"run {path} --resume")  # continues with the next cycle
        term.expect(rf"Four cycles: {8 - steps_run} of 8 steps done in [\d.]+ s\r?\n", timeout=30)
        term.expect(r"sim://default>")
        assert not default_path(path, env).exists()  # a run that ends clears it
        term.send("\x04")
        assert term.wait_exit() == 0
