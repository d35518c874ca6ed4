"""The quick path (lite6cli/cli/quick.py): one-off reads without Click, same results as the tree."""

from __future__ import annotations

import io
import json
import re
import subprocess
import sys

import pytest

from lite6cli.app.env import Environment
from lite6cli.cli import quick
from lite6cli.cli.main import run as run_click
from lite6cli.cli.reads import READERS

from ..helpers import private_env, run_lite6, serving
from ..ports import free_control_port


def _both(args: list[str], environ: dict[str, str]) -> tuple[tuple, tuple]:
    """(exit code, stdout, stderr) of the line through the quick path and through Click."""
    outcomes = []
    for runner in (quick.run, run_click):
        env = Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=environ)
        env.json = "--json" in args
        code = runner(list(args), env)
        outcomes.append((code, env.stdout.getvalue(), env.stderr.getvalue()))
    return outcomes[0], outcomes[1]


@pytest.fixture(scope="module")
def moved_arm(tmp_path_factory):
    """A served simulator whose arm has moved away from zero (so values are not all 0)."""
    with serving(50) as thread:
        environ = private_env(tmp_path_factory.mktemp("quick"))
        for line in (["enable"], ["move", "joint", "20", "-10", "30", "5", "40", "-15"],
                     ["set", "tcp-offset", "0", "0", "20", "0", "0", "0"]):
            assert run_click(["-r", thread.target, *line],
                             Environment(stdout=io.StringIO(), stderr=io.StringIO(), environ=environ)) == 0
        yield thread.target, environ


@pytest.mark.parametrize("what", sorted(READERS))
@pytest.mark.parametrize("flags", [[], ["--json"], ["--radians"], ["--radians", "--json"]],
                         ids=["human", "json", "radians", "radians-json"])
def test_every_get_value_prints_the_same_as_the_click_command(moved_arm, what, flags):
    target, environ = moved_arm
    fast, tree = _both([*flags, "-r", target, "get", what], environ)
    assert fast == tree
    assert fast[0] == 0 and fast[1]


@pytest.mark.parametrize("line", [
    ["status"], ["--json", "status"], ["status", "--json"], ["--radians", "status"],
    ["get", "--json", "joints"], ["--timeout", "2", "get", "joints"], ["--timeout=2.5", "status"],
    ["-v", "--trace", "get", "cmdnum"], ["--robot=TARGET", "get", "position"],
])
def test_status_and_option_forms_print_the_same(moved_arm, line):
    target, environ = moved_arm
    args = [a.replace("TARGET", target) for a in line]
    if not any(a.startswith("--robot=") for a in args):
        args = ["-r", target, *args]
    fast, tree = _both(args, environ)
    # --trace stamps each frame with when it went (app/connect.py): the rest is byte-identical
    fast, tree = [(code, out, re.sub(r"  @\S+ \+\S+s$", "", err, flags=re.M)) for code, out, err in (fast, tree)]
    assert fast == tree and fast[0] == 0


def test_target_from_the_environment_and_radians_from_the_config_file(moved_arm, tmp_path):
    target, environ = moved_arm
    (tmp_path / "lite6").mkdir()
    (tmp_path / "lite6" / "config.yaml").write_text("radians: true\n")
    environ = {**environ, "LITE6_ROBOT": target, "XDG_CONFIG_HOME": str(tmp_path)}
    fast, tree = _both(["--json", "get", "joints"], environ)
    assert fast == tree
    assert json.loads(fast[1])["units"] == {"angles": "rad"}


def test_no_controller_fails_the_same_way_within_the_timeout(tmp_path):
    closed = f"tcp://127.0.0.1:{free_control_port()}"
    fast, tree = _both(["--json", "--timeout", "0.5", "-r", closed, "get", "position"], private_env(tmp_path))
    assert fast == tree
    assert fast[0] == 3 and json.loads(fast[1])["error"]["kind"] == "connection"


def test_dry_run_shows_the_same_frame(tmp_path):
    fast, tree = _both(["--dry-run", "get", "position"], private_env(tmp_path))
    assert fast == tree and "get_tcp_pose" in fast[2]


@pytest.mark.parametrize("line", [
    [], ["get"], ["get", "nowhere"], ["get", "position", "joints"], ["--help"], ["get", "--help"],
    ["-h", "status"], ["status", "--radians"], ["--timeout", "0.01", "status"], ["--timeout", "soon", "status"],
    ["--timeout"], ["-r"], ["-r", "--json", "status"], ["-vv", "status"], ["--", "status"],
    ["-r=sim", "status"], ["move", "home"], ["info"], ["status", "extra"], ["--bogus", "status"],
])
def test_lines_it_does_not_know_go_to_click(line):
    assert quick.parse(line) is None


def test_lines_it_knows_are_parsed_with_their_options():
    line = quick.parse(["-r", "tcp://127.0.0.1:9", "--radians", "--timeout", "1.5", "-v", "get", "--json", "dh"])
    assert (line.verb, line.what, line.json) == ("get", "dh", True)
    assert line.options == {"robot": "tcp://127.0.0.1:9", "radians": True, "timeout": 1.5, "trace": False,
                            "dry_run": False, "verbose": 1}
    assert quick.parse(["status"]).verb == "status"


def test_a_usage_error_still_comes_from_click(tmp_path):
    proc = run_lite6(["get", "nowhere"], private_env(tmp_path))
    assert proc.returncode == 2 and "Invalid value for 'WHAT'" in proc.stderr


QUICK_PATH_FORBIDDEN = ("click", "dataclasses", "typing", "inspect", "re", "json", "pathlib", "numpy", "rich",
                        "yaml", "encodings.idna")


def importers(importtime_stderr: str, names: set[str]) -> dict[str, str]:
    """For each module in `names`, the lite6cli module whose import loaded it (from -X importtime).

    importtime lists each module after the ones it imported, one indent deeper; the first
    shallower line after a module is its importer.
    """
    rows = []
    for line in importtime_stderr.splitlines():
        if line.startswith("import time:") and line.count("|") == 2:
            name = line.split("|")[2]
            rows.append((len(name) - len(name.lstrip()), name.strip()))
    found = {}
    for i, (depth, name) in enumerate(rows):
        if name in names:
            chain = [n for d, n in rows[i + 1:] if d < depth]
            found[name] = next((n for n in chain if n.startswith("lite6cli")), "?")
    return found


def test_a_quick_read_imports_neither_click_nor_the_heavy_standard_modules(moved_arm):
    """The quick-path rule (docs/ARCHITECTURE.md §2): a failure names the lite6cli module to fix."""
    target, environ = moved_arm
    # modules the interpreter had before (an editable install's finder loads some at start-up) don't count
    probe = ("import sys\nbefore = set(sys.modules)\nfrom lite6cli.cli import main\ntry:\n"
             "    main(['-r', sys.argv[1], 'get', 'position'])\nexcept SystemExit as e:\n    code = e.code\n"
             f"heavy = sorted(m for m in {QUICK_PATH_FORBIDDEN!r} if m in sys.modules and m not in before)\n"
             "print(code, ' '.join(heavy) or '-')\n")
    r = subprocess.run([sys.executable, "-X", "importtime", "-c", probe, target], capture_output=True,
                       text=True, env=environ, timeout=60)
    out = r.stdout.strip().splitlines()
    heavy = set(out[-1].split()[1:]) - {"-"}
    assert out[-1] == "0 -", {m: f"imported by {by}" for m, by in importers(r.stderr, heavy).items()}


def test_the_quick_path_check_names_the_importer():
    sample = ("import time:       100 |        100 |     typing\n"
              "import time:       200 |        300 |   lite6cli.cli.args\n"
              "import time:       300 |        600 | lite6cli.cli.reads\n")
    assert importers(sample, {"typing"}) == {"typing": "lite6cli.cli.args"}


def test_a_failure_while_closing_the_arm_is_an_exit_code_both_ways(moved_arm, monkeypatch):
    from lite6cli.errors import ConnectionFailed

    target, environ = moved_arm
    real_close = Environment.close

    def failing_close(self):
        real_close(self)
        raise ConnectionFailed("the state could not be written")

    monkeypatch.setattr(Environment, "close", failing_close)
    fast, tree = _both(["--json", "-r", target, "get", "cmdnum"], environ)
    assert fast[0] == tree[0] == 3
    assert fast[1] == tree[1]  # the value, then the error document... as the tree prints them


def test_ctrl_c_during_a_quick_read_is_130_with_the_same_message(moved_arm, monkeypatch):
    def interrupted(env):
        raise KeyboardInterrupt

    monkeypatch.setattr(Environment, "arm", interrupted)  # Ctrl-C while connecting
    target, environ = moved_arm
    for flags in ([], ["--json"]):
        fast, tree = _both([*flags, "-r", target, "get", "joints"], environ)
        assert fast[0] == tree[0] == 130
        assert fast[1] == tree[1]
        # both paths write the newline past the echoed ^C to env.stderr (Click's own is bypassed)
        assert fast[2] == tree[2] == "\n" + tree[2].lstrip("\n")
