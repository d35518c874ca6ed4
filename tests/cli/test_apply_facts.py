"""What an engine needs from each call (docs/AUTOMATION.md §4): `lite6 facts`, `lite6 apply FILE`
(checked whole at file:line:column, then read-compare-write), `--check` on the commands that
change something (frames traced: nothing written), and no prompt without a terminal."""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

from ..helpers import private_env, run_lite6, serving

SENT = re.compile(r"^-> [0-9a-f ]+?  (\w+)", re.MULTILINE)
# registers that change an arm; a read-only call sends none of them
WRITES = re.compile(r"^(set_|cgpio_set|tgpio_set|motion_en|move_|system_|clean_|save_conf|reload)")
assert WRITES.match("set_io_stop_reset") and WRITES.match("clean_err")

CONFIG = """\
# the cell's tool
tcp-offset: [0, 0, 60, 0, 0, 0]
tcp-load: [0.5, 0, 0, 30]
collision-sensitivity: 2
fence: off
tcp-boundary: [500, -500, 500, -500, 600, -100]
reduced-joint-speed: 60
"""


@pytest.fixture
def arm(tmp_path: Path) -> Iterator[tuple[list[str], dict[str, str], Path]]:
    """A served simulator: (the `-r TARGET` words, the environment, the tmp folder)."""
    with serving(speed=50) as sim:
        yield ["-r", sim.target], private_env(tmp_path), tmp_path


def lite6(arm, *args: str, code: int = 0, trace: bool = False, input: str | None = None):
    target, env, where = arm
    out = run_lite6([*target, *(["--trace"] if trace else []), *args], env, cwd=where, input=input)
    assert out.returncode == code, (args, out.stdout[-2000:], out.stderr[-2000:])
    return out


def writes(out) -> list[str]:
    return [r for r in SENT.findall(out.stderr) if WRITES.match(r)]


def test_apply_changes_first_then_nothing_and_check_writes_nothing(arm) -> None:
    where = arm[2]
    (where / "cell.yaml").write_text(CONFIG)
    # --check first: it reads the arm, says every setting here would change, and writes nothing
    check = lite6(arm, "--json", "apply", "cell.yaml", "--check", trace=True)
    doc = json.loads(check.stdout)
    assert doc["check"] is True and doc["changed"] is True and writes(check) == []
    assert [s["set"] for s in doc["settings"] if s["changed"]] == \
        ["tcp-offset", "tcp-load", "collision-sensitivity", "tcp-boundary", "reduced-joint-speed"]
    assert json.loads(lite6(arm, "--json", "get", "tcp-offset").stdout)["tcp_offset"] == [0] * 6

    first = lite6(arm, "--json", "apply", "cell.yaml", trace=True)
    assert json.loads(first.stdout)["changed"] is True
    assert set(writes(first)) >= {"set_tcp_offset", "set_load_param", "set_collis_sens", "set_limit_xyz",
                                  "set_reduced_p2pv"}
    assert "set_fence_on" not in writes(first)  # already off: not sent

    again = lite6(arm, "--json", "apply", "cell.yaml", trace=True)
    doc = json.loads(again.stdout)
    assert doc["changed"] is False and not any(s["changed"] for s in doc["settings"])
    assert writes(again) == []  # read only: not even the set_state a TCP offset would need
    assert "0 of 6 setting(s) changed" in lite6(arm, "apply", "cell.yaml").stdout
    facts = json.loads(lite6(arm, "--json", "facts").stdout)
    assert facts["tcp_offset"] == [0, 0, 60, 0, 0, 0] and facts["payload"] == {"mass": 0.5, "center": [0, 0, 30]}
    assert facts["settings"]["tcp-boundary"] == [500, -500, 500, -500, 600, -100]
    assert facts["settings"]["reduced-joint-speed"] == pytest.approx([60])


def test_apply_sets_io_functions_pin_by_pin(arm) -> None:
    (arm[2] / "io.yaml").write_text("controller-output-function: [[10, in-motion], [11, has-error]]\n"
                                    "controller-input-function: [8, teach]\n")
    first = lite6(arm, "--json", "apply", "io.yaml", trace=True)
    assert [s["changed"] for s in json.loads(first.stdout)["settings"]] == [True, True, True]
    assert writes(first) == ["cgpio_set_out_fun", "cgpio_set_out_fun", "cgpio_set_in_fun"]
    io = json.loads(lite6(arm, "--json", "facts").stdout)["io"]["controller"]
    assert io["output_functions"][10:12] == [2, 11] and io["input_functions"][8] == 12
    again = lite6(arm, "--json", "apply", "io.yaml", trace=True)
    assert json.loads(again.stdout)["changed"] is False and writes(again) == []
    assert "controller-output-function already 10 in-motion" in lite6(arm, "apply", "io.yaml").stdout
    (arm[2] / "typo.yaml").write_text("controller-output-function: [[10, in-motion], [11, has-eror]]\n")
    out = lite6(arm, "apply", "typo.yaml", code=2)
    assert "typo.yaml:1:47: controller-output-function: unknown function 'has-eror' (did you mean 'has-error'?)" \
        in out.stderr


def test_apply_diff_shows_before_and_after(arm) -> None:
    (arm[2] / "one.yaml").write_text("collision-sensitivity: 1\n")
    out = lite6(arm, "apply", "one.yaml", "--check", "--diff").stdout
    assert "collision-sensitivity would change to 1" in out and "- 3\n+ 1\n" in out


def test_apply_refuses_a_bad_file_whole_at_line_and_column_nothing_sent(arm) -> None:
    (arm[2] / "bad.yaml").write_text("tcp-offset: [0, 0, 60, 0, 0, 0]\ntcp-ofset: [0, 0, 1, 0, 0, 0]\n"
                                     "collision-sensitivity: 9\nfence: maybe\ndh: default\n")
    out = lite6(arm, "apply", "bad.yaml", code=2, trace=True)
    assert "bad.yaml:2:1: unknown setting 'tcp-ofset' (did you mean 'tcp-offset'?)" in out.stderr
    assert "bad.yaml:3:24: collision-sensitivity: N = 9 is outside the allowed range 0 .. 5" in out.stderr
    assert "bad.yaml:4:8: fence: expected on or off" in out.stderr
    assert "bad.yaml:5:1: dh is not applied from a file" in out.stderr
    assert SENT.findall(out.stderr) == []  # checked before connecting: not one frame
    (arm[2] / "list.yaml").write_text("- tcp-offset\n")
    assert "list.yaml:1:1: expected a mapping" in lite6(arm, "apply", "list.yaml", code=2).stderr
    (arm[2] / "broken.yaml").write_text("fence: [on\n")
    assert "broken.yaml:2:1: not YAML" in lite6(arm, "apply", "broken.yaml", code=2).stderr


def test_facts_is_one_document_and_its_settings_apply_unchanged(arm) -> None:
    lite6(arm, "set", "tcp-offset", "0", "0", "42", "0", "0", "0")
    doc = json.loads(lite6(arm, "--json", "facts", trace=True).stdout)
    for key in ("serial", "box_serial", "model", "version", "firmware", "state", "mode", "error_code",
                "warn_code", "tcp_offset", "payload", "limits", "io", "reduced_mode", "fence", "settings"):
        assert key in doc, key
    assert doc["serial"].startswith("LI1006") and doc["model"] == "Lite 6" and doc["error_code"] == 0
    assert doc["tcp_offset"] == [0, 0, 42, 0, 0, 0]
    assert len(doc["io"]["controller"]["outputs"]) == 16 and len(doc["io"]["tool"]["outputs"]) == 2
    assert set(doc["limits"]) == {"tcp", "joint"}
    # facts' settings are what `set` and `apply` take: applied back, nothing changes
    (arm[2] / "same.yaml").write_text("".join(f"{k}: {json.dumps(v)}\n" for k, v in doc["settings"].items()))
    again = lite6(arm, "--json", "apply", "same.yaml", trace=True)
    assert json.loads(again.stdout)["changed"] is False and writes(again) == []
    human = lite6(arm, "facts").stdout
    assert re.search(r"^tcp_offset\s+0, 0, 42, 0, 0, 0$", human, re.MULTILINE)
    assert re.search(r"^settings\.fence\s+False$", human, re.MULTILINE)


@pytest.mark.parametrize("words, would", [
    (["mode", "set", "servo"], True), (["mode", "set", "position"], False),
    (["state", "set", "pause"], True), (["enable"], True), (["disable"], False),
    (["gpio", "controller", "set", "3", "1"], True), (["gpio", "controller", "set", "3", "0"], False),
    (["gpio", "tool", "set", "1", "1"], True),
    (["gpio", "controller", "input-function", "8", "teach"], True),
    (["gpio", "controller", "output-function", "10", "general"], False),
    (["set", "fence", "on"], True),
    (["gpio", "controller", "analog-out", "1", "2.5"], True), (["gpio", "reset-on-stop", "tool", "on"], True),
    (["errors", "clear"], False), (["warnings", "clear"], False), (["recover"], True),
    (["gripper", "open"], True), (["gripper", "stop"], False), (["vacuum", "off", "--delay", "1"], True),
    (["brake", "release", "2"], True), (["brake", "engage", "all"], False),  # a fresh arm's brakes hold
    (["modbus", "set", "user-register", "256", "7"], True), (["modbus", "set", "user-register", "256", "0"], False),
])
def test_check_says_what_would_change_and_writes_nothing(arm, words: list[str], would: bool) -> None:
    out = lite6(arm, "--json", *words, "--check", trace=True)
    doc = json.loads(out.stdout)
    assert doc["check"] is True and doc["changed"] is would, doc
    assert writes(out) == []
    # --check is not --dry-run: together they are refused
    assert "dry run does not connect" in lite6(arm, "--dry-run", *words, "--check", code=2).stderr


def test_check_of_a_modbus_write_reads_the_address_and_writes_nothing(arm) -> None:
    doc = json.loads(lite6(arm, "--json", "modbus", "set", "user-register", "256", "7", "--check").stdout)
    assert doc["before"] == [0] and doc["after"] == [7] and doc["changed"] is True
    assert json.loads(lite6(arm, "--json", "modbus", "get", "user-register", "256").stdout)["values"] == [0]
    lite6(arm, "modbus", "set", "user-register", "256", "7")
    assert json.loads(lite6(arm, "--json", "modbus", "set", "user-register", "256", "7", "--check").stdout)[
        "changed"] is False


def test_check_of_a_brake_release_names_each_joint_and_asks_nothing(arm) -> None:
    doc = json.loads(lite6(arm, "--json", "brake", "release", "all", "--check", input="").stdout)
    assert doc["before"] == {f"J{j}": "engaged" for j in range(1, 7)}
    assert doc["after"] == {f"J{j}": "released" for j in range(1, 7)} and doc["changed"] is True


def test_a_setting_that_cannot_be_read_back_is_refused_with_check(arm) -> None:
    out = lite6(arm, "set", "tcp-jerk", "1000", "--check", code=2, trace=True)
    assert "cannot read tcp-jerk back" in out.stderr and writes(out) == []


@pytest.mark.parametrize("words", [
    ["set", "dh", "default"],
    ["brake", "release", "2"],
    ["move", "line", "0.2", "0", "0.2", "180", "0", "0"],  # metres, most likely
    ["system", "reboot"],
])
def test_no_prompt_without_a_terminal_exit_2_naming_yes(arm, words: list[str]) -> None:
    # stdin a pipe (not a terminal), even one that says yes: refused, nothing sent
    out = lite6(arm, *words, code=2, trace=True, input="y\n")
    assert "--yes" in out.stderr and writes(out) == []


def test_apply_and_facts_fan_out_with_a_recap(tmp_path: Path) -> None:
    with serving(speed=50) as left, serving(speed=50) as right:
        env = private_env(tmp_path)
        (tmp_path / "lab.yaml").write_text(f"cell:\n  hosts:\n    left:\n      lite6_target: {left.target}\n"
                                           f"    right:\n      lite6_target: {right.target}\n")
        (tmp_path / "cell.yaml").write_text(CONFIG)

        def fan(*args: str) -> dict:
            out = run_lite6(["-i", "lab.yaml", "-r", "@cell", "--json", *args], env, cwd=tmp_path)
            assert out.returncode == 0, out.stdout + out.stderr
            return json.loads(out.stdout)

        checked = fan("apply", "cell.yaml", "--check")
        assert checked["recap"]["changed"] == 2  # would change: counted, nothing written
        assert fan("apply", "cell.yaml")["recap"]["changed"] == 2
        assert fan("apply", "cell.yaml")["recap"]["ok"] == 2
        facts = fan("facts")
        assert [a["result"]["tcp_offset"] for a in facts["arms"]] == [[0, 0, 60, 0, 0, 0]] * 2
        assert len({a["result"]["serial"] for a in facts["arms"]}) == 2
