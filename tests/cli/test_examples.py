"""Every documented example runs: each command's --help epilog (the whole Click tree), README.md
and recipes/README.md, on the simulator, with a private state dir and fast motion.

Examples that need files get them from a fixture directory (the working directory); examples
that would wait forever run in a bounded variant (below, VARIANTS); examples that name an arm
on the network run against a simulator served on a loopback port instead. Excluded, and why:
EXCLUDED.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from lite6cli.cli.main import cli

from ..helpers import ROOT, every_command, private_env
from ..inprocess import invoke
from ..ports import free_control_port

# one worker runs them all, in order (under -n; pyproject's --dist loadgroup): an example starts
# from where the one before left the arm (a trajectory recorded, then saved, then played)
pytestmark = pytest.mark.xdist_group("examples")

# the examples that are not run, with the reason
EXCLUDED = {
    "lite6 system reboot --yes": "a reboot drops the connection by design (tested in tests/sim)",
}
# an example that waits until stopped -> the command that is run instead, bounded
VARIANTS = {
    "lite6 monitor --rate 5": "lite6 monitor --rate 5 --count 2",
    # the page serves until Ctrl-C (a browser looks at it in tests/plot/test_view_browser.py)
    "lite6 view --port 8080": "lite6 view --port 8080 --seconds 1",
    "lite6 view recipes/pick_and_place.yaml --port 8081": "lite6 view recipes/pick_and_place.yaml --port 8081 --seconds 1",
    # a cell that runs until its stop input: SIGUSR1 asks for the end of the cycle, exit 0
    "lite6 run recipes/control/guarded_cell.yaml --allow-recover":
        "timeout --preserve-status -s USR1 15 lite6 run recipes/control/guarded_cell.yaml --allow-recover",
}
# examples that start from where the arm is: the start their points were chosen for
STARTS = {"circle": ("move", "line", "250", "0", "200", "180", "0", "0"),
          "arc": ("move", "line", "250", "0", "200", "180", "0", "0")}
# examples that sense an object under the vacuum cup: the simulator is given one
OBJECT_UNDER_THE_CUP = {"lite6 vacuum on --wait"}
# README transcripts (`$ lite6 ...`) followed by an error line show a refused command
_COMMENT = re.compile(r"\s+#\s.*$")
_SHELL = re.compile(r"[<>|&$;]")




def help_examples() -> list[str]:
    out = []
    for cmd in every_command(cli):
        for line in (cmd.epilog or "").splitlines():
            text = _COMMENT.sub("", line.strip())
            if text.startswith("lite6 ") and text not in out:
                out.append(text)
    return out


def doc_examples(path: Path) -> list[tuple[str, str | None]]:
    """(command, the error it is shown to print or None) from a document's code blocks."""
    out, block = [], False
    lines = path.read_text().splitlines()
    for i, line in enumerate(lines):
        if line.startswith("```"):
            block = not block
            continue
        if not block:
            continue
        text = _COMMENT.sub("", line.strip()).removeprefix("$ ")
        if not text.startswith("lite6 "):
            continue
        following = lines[i + 1] if i + 1 < len(lines) else ""
        error = following.removeprefix("lite6: error: ") if following.startswith("lite6: error: ") else None
        out.append((text, error))
    return out


class Runner:
    """Runs example command lines as a user's shell would, `lite6` being this tree."""

    def __init__(self, tmp: Path):
        self.dir = tmp / "work"
        self.dir.mkdir()
        self.bin = tmp / "bin"
        self.bin.mkdir()
        wrapper = self.bin / "lite6"
        wrapper.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m lite6cli "$@"\n')
        wrapper.chmod(0o755)
        self.env = private_env(tmp, sim_speed=200)
        self.env.update(PATH=f"{self.bin}{os.pathsep}{self.env['PATH']}", HOME=str(tmp / "home"),
                        PYTHONPATH=str(ROOT))
        for sub in (".local/share/bash-completion/completions", ".config/fish/completions", ".zfunc"):
            (tmp / "home" / sub).mkdir(parents=True)
        shutil.copytree(ROOT / "recipes", self.dir / "recipes")
        (self.dir / "path.csv").write_text("j1,j2,j3,j4,j5,j6\n0,0,10,0,10,0\n0,0,11,0,11,0\n")
        (self.dir / "wave.csv").write_text("0,0,10,0,10,0\n0,0,12,0,12,0\n")
        (self.dir / "job.txt").write_text("enable\nmove joint 10 0 20 0 20 0\nstatus\n")
        # the arm configuration `apply --help` shows
        (self.dir / "arm.yaml").write_text("tcp-offset: [0, 0, 60, 0, 0, 0]\ntcp-load: [0.5, 0, 0, 30]\n"
                                           "collision-sensitivity: 3\nfence: off\n")
        (self.dir / "capture.hex").write_text("00 01 00 02 00 03 0B 08 01\n00 01 00 02 00 02 0B 00\n")
        # an inventory of two simulated arms, as -i FILE and as the config folder's default
        cell = "cell:\n  hosts:\n    left: {lite6_target: 'sim://left'}\n    right: {lite6_target: 'sim://right'}\n"
        (self.dir / "lab.yaml").write_text(cell)
        (tmp / "config" / "lite6").mkdir(parents=True, exist_ok=True)
        (tmp / "config" / "lite6" / "inventory.yaml").write_text(cell)
        self.served: subprocess.Popen | None = None
        self.mode = ""
        self.port = 0

    def serve(self) -> str:
        """A simulator on a free loopback port, for examples that name an arm on the network."""
        if self.served is None:
            self.port = free_control_port()
            self.served = self._start(f"lite6 sim serve --port {self.port}")
            self._wait_for(self.port)
        return f"tcp://127.0.0.1:{self.port}"

    def _start(self, line: str) -> subprocess.Popen:
        return subprocess.Popen(["sh", "-c", "exec " + line], cwd=self.dir, env=self.env,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def _wait_for(self, port: int) -> None:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            r = self.run(f"lite6 -r tcp://127.0.0.1:{port} state", check=False)
            if r.returncode == 0:
                return
            time.sleep(0.2)
        raise AssertionError(f"no simulator on port {port}")

    def run(self, line: str, check: bool = True, stdin: str = "") -> subprocess.CompletedProcess:
        r = subprocess.run(["bash", "-c", line], cwd=self.dir, env=self.env, input=stdin,
                           capture_output=True, text=True, timeout=120)
        if check:
            assert "Traceback" not in r.stderr, (line, r.stderr)
        return r

    def example(self, line: str) -> subprocess.CompletedProcess:
        """Run one example (rewritten for this machine where it must be) and return its result."""
        line = VARIANTS.get(line, line)
        if "tcp://192.168.1.50" in line or "tcp://127.0.0.1:2602" in line:
            line = line.replace("tcp://192.168.1.50", self.serve()).replace("tcp://127.0.0.1:2602",
                                                                             self.serve())
        if line.startswith("lite6 sim serve"):
            return self._bounded_serve(line)
        if line.startswith("lite6 run") and "--resume" in line:
            self._interrupted_run(line.split()[2])
        if "arm.csv" in line and not line.startswith("lite6 log arm.csv") and not (self.dir / "arm.csv").exists():
            # the log the example reads, as `lite6 log`'s example writes it: under -n the two
            # examples may run on different workers, each with its own folder
            assert self.run("lite6 log arm.csv --duration 1").returncode == 0
        verb = line.split()[1]
        mode = {"velocity": "joint-velocity" if " joint " in line else "cartesian-velocity",
                "servo": "servo"}.get(verb, "position")
        if line.startswith("lite6 sim guide"):  # hand-guiding: in teach mode only, as on the arm
            mode = "teach"
        self.quick("recover")  # every example from a ready arm, whatever the last one did
        if mode != self.mode:
            self.quick("mode", "set", mode)
            self.mode = mode
        if line in OBJECT_UNDER_THE_CUP:
            self._object_under_the_cup()
        if verb == "move" and line.split()[2] in STARTS:
            self.quick(*STARTS[line.split()[2]])
        result = self.run(line, stdin="\n" * 200 if "--step" in line else "")  # Enter at every step
        if verb == "mode":  # `mode set ...` changed it: the next example sets its own again
            self.mode = ""
        return result

    def _object_under_the_cup(self) -> None:
        path = Path(self.env["XDG_STATE_HOME"]) / "lite6" / "sim" / "default.json"
        state = json.loads(path.read_text())
        state["io"]["object_present"] = 1
        path.write_text(json.dumps(state))

    def quick(self, *args: str) -> None:
        """A setup command, in this process (a tenth of the time of a process)."""
        result, env = invoke(list(args), {**self.env})
        assert result.exit_code == 0, (args, env.stderr.getvalue())

    def _bounded_serve(self, line: str) -> subprocess.CompletedProcess:
        """`sim serve` runs until stopped: serve, answer a client, then Ctrl-C."""
        port = free_control_port()
        proc = self._start(line.replace("2602", str(port)))
        try:
            self._wait_for(port)
        finally:
            proc.send_signal(signal.SIGINT)
            out, err = proc.communicate(timeout=30)
        return subprocess.CompletedProcess(line, 0 if proc.returncode in (0, 130) else proc.returncode,
                                           out, err)

    def _interrupted_run(self, recipe: str) -> None:
        """`--resume` continues a stopped run: stop one first (Ctrl-C halfway)."""
        env = {**self.env, "LITE6_SIM_SPEED": "1"}
        # -v: a line per step on stderr; Ctrl-C once a few steps are done (a condition, not a
        # sleep: under load the run may not have started after any fixed time)
        proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "run", recipe, "-v"], cwd=self.dir,
                                env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            for line in proc.stderr:
                if line.startswith("step 5 of "):
                    break
            else:
                raise AssertionError(f"{recipe} ended before its fifth step: {proc.wait()}")
        finally:
            proc.send_signal(signal.SIGINT)
            out, err = proc.communicate(timeout=60)
        assert proc.returncode == 130, (proc.returncode, err)

    def close(self) -> None:
        if self.served is not None:
            self.served.send_signal(signal.SIGINT)
            self.served.communicate(timeout=30)


@pytest.fixture(scope="module")
def runner(tmp_path_factory):
    r = Runner(tmp_path_factory.mktemp("examples"))
    yield r
    r.close()


def _cases():
    seen, cases = set(), []
    for line in help_examples():
        cases.append(pytest.param(line, None, id=f"help: {line}"))
        seen.add(line)
    for doc in ("README.md", "recipes/README.md", "docs/MODBUS_TCP.md"):
        for line, error in doc_examples(ROOT / doc):
            if line not in seen:
                seen.add(line)
                cases.append(pytest.param(line, error, id=f"{doc}: {line}"))
    return cases


CASES = _cases()


@pytest.mark.parametrize("line,error", CASES)
def test_example_runs(runner, line, error):
    if line in EXCLUDED:
        assert EXCLUDED[line]  # listed with its reason at the top of this file
        return
    r = runner.example(line)
    if error is None:
        assert r.returncode == 0, (line, r.stdout[-2000:], r.stderr[-2000:])
    else:  # the document shows it refused, with this message
        assert r.returncode in (2, 4), (line, r.returncode, r.stderr)
        assert error in r.stderr, (line, r.stderr)


def test_the_examples_were_found():
    lines = [p.values[0] for p in CASES]
    assert len(help_examples()) > 80
    for needle in ("lite6 move line 250 0 200 3.1416 0 0 --axis-angle --radians",  # a help epilog
                   "lite6 move line 400 0 -120 180 0 0",  # a README transcript
                   "lite6 run recipes/pick_and_place.yaml --step --speed-scale 0.5"):  # recipes/README.md
        assert needle in lines
    assert set(EXCLUDED) <= set(lines) and set(VARIANTS) <= set(lines)
    assert any(_SHELL.search(line) for line in lines)  # redirections and && go through a real shell


def test_set_help_lists_one_setting_per_line(lite6):
    from lite6cli.app.settings import SETTINGS

    r = lite6("set", "--help")
    lines = [line.strip() for line in r.stdout.splitlines()]
    for name, setting in SETTINGS.items():
        assert f"{name} {setting.metavar}".strip() in lines, name


def test_global_options_after_the_verb_mean_what_they_mean_before_it(lite6):
    before = lite6("--radians", "--json", "kin", "fk", "0", "0.2", "0.5", "0", "0.3", "0")
    after = lite6("kin", "fk", "0", "0.2", "0.5", "0", "0.3", "0", "--radians", "--json")
    assert before.returncode == after.returncode == 0, (before.stderr, after.stderr)
    assert after.stdout == before.stdout
    r = lite6("get", "joints", "--dry-run", "--trace")
    assert r.returncode == 0 and "-> 00" in r.stderr and "nothing sent" not in r.stdout
    r = lite6("proto", "tgpio_com_tiout", "--timeout", "100", "--dry-run")  # its own field wins
    assert r.returncode == 0, r.stderr
    assert "tgpio_com_tiout timeout=100" in r.stderr
