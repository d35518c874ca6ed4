"""Tab completion from the Click tree (and what only the shell knows), for a range of partial lines."""

from __future__ import annotations

import pytest
from prompt_toolkit.completion import CompleteEvent
from prompt_toolkit.document import Document

from lite6cli.cli.main import COMMANDS
from lite6cli.repl.completer import ShellCompleter, complete_line


def values(shell, text: str) -> list[str]:
    return [v for v, _help, _start in complete_line(shell.session, text)]


CASES = [
    # (partial line, must be offered, must not be offered)
    ("", set(COMMANDS) - {"shell"} | {"exit", "quit", "help"}, {"shell"}),
    ("mo", {"mode", "monitor", "move"}, {"status"}),
    ("move ", {"joint", "line", "home", "circle", "arc"}, set()),
    ("move l", {"line"}, {"joint"}),
    ("move line --", {"--speed", "--acc", "--radius", "--relative", "--tool", "--axis-angle", "--wait",
                      "--no-wait", "--json"}, set()),
    ("move joint 10 0 -20 0 --sp", {"--speed"}, {"--tool"}),
    ("move joint 1 2 3 --w", {"--wait", "--wait-timeout"}, set()),
    ("mode set ", {"position", "servo", "teach", "joint-velocity"}, set()),
    ("state set p", {"pause"}, {"ready"}),
    ("gpio ", {"tool", "controller"}, set()),
    ("gpio controller input-function 3 ", {"general", "estop", "teach"}, set()),
    ("registers move_", {"move_line", "move_joint", "move_home"}, set()),
    ("proto move_s", {"move_servoj"}, set()),
    ("--json sta", {"state", "status"}, set()),
    ("-", {"--json", "--radians", "--robot", "--dry-run", "--trace"}, set()),
    ("-r sim st", {"state", "status"}, set()),
    ("lite6 mo", {"mode", "monitor", "move"}, set()),
    ("help mo", {"mode", "monitor", "move"}, set()),
    ("traj ", {"record", "save", "load", "play", "status"}, set()),
    ("traj record ", {"start", "stop"}, set()),
    ("sim fault ", {"estop", "collision", "drop"}, set()),
    ("set ", {"tcp-offset", "tcp-load"}, set()),
    ("completion ", {"bash", "zsh", "fish"}, set()),
    ("ex", {"exit"}, set()),
    (":", {":help", ":json", ":units", ":watch", ":pose", ":record", ":teach"}, set()),
    (":j", {":json"}, {":units"}),
    (":json ", {"on", "off"}, set()),
    (":units r", {"rad"}, {"deg"}),
    (":teach ", {"on", "off"}, set()),
    (":pose ", {"save", "list", "go", "delete"}, set()),
    (":record ", {"stop"}, set()),
    (":watch 0.5 sta", {"state", "status"}, set()),
    (":watch -n 3 1 move ", {"joint", "line"}, set()),
    ("'unclosed mo", set(), set()),  # nothing sensible, and no crash
    ("move joint 'a b", set(), set()),
    ("frobnicate ", set(), set()),
]


@pytest.mark.parametrize("text,wanted,unwanted", CASES, ids=[repr(c[0]) for c in CASES])
def test_partial_lines(shell, text, wanted, unwanted):
    got = set(values(shell, text))
    assert wanted <= got, wanted - got
    assert not unwanted & got


def test_help_beside_completions_and_replacement_span(shell):
    items = {v: (h, s) for v, h, s in complete_line(shell.session, "move li")}
    assert items["line"] == ("Straight-line move of the TCP.", -2)
    top = {v: h for v, h, _ in complete_line(shell.session, "")}
    assert top["move"] == COMMANDS["move"][1]  # the tree's own one-line help
    opts = {v: h for v, h, _ in complete_line(shell.session, "move line --sp")}
    assert opts["--speed"].startswith("TCP speed, mm/s")


def test_option_value_after_equals(shell):
    items = complete_line(shell.session, "traj play --speed=")
    assert [(v, s) for v, _h, s in items] == [("1", 0), ("2", 0), ("4", 0)]
    items = complete_line(shell.session, "traj play --speed=2")
    assert [(v, s) for v, _h, s in items] == [("2", -1)]


def test_file_names(shell, tmp_path, monkeypatch):
    (tmp_path / "wave.csv").write_text("0,0,0,0,0,0\n")
    (tmp_path / "sub").mkdir()
    monkeypatch.chdir(tmp_path)
    assert {"wave.csv", "sub/"} <= set(values(shell, "servo stream "))
    assert values(shell, "servo stream wa") == ["wave.csv"]
    assert "sub/" in values(shell, ":record s")


def test_saved_pose_names(shell):
    shell("enable")
    shell(":pose save pick")
    shell(":pose save place")
    assert set(values(shell, ":pose go ")) == {"pick", "place"}
    assert values(shell, ":pose go pl") == ["place"]
    assert "--line" in values(shell, ":pose go pick --")


def test_trajectory_names(shell):
    shell("enable")
    shell("traj record start")
    shell("move joint 10 0 0 0 0 0 --speed 120")
    shell("traj record stop")
    assert shell("traj save demo.traj") == 0, shell.err
    assert "demo.traj" in values(shell, "traj load ")
    assert values(shell, "traj load de") == ["demo.traj"]
    assert values(shell, "traj load demo.traj ") == []  # one name only


def test_the_prompt_toolkit_completer(shell):
    completer = ShellCompleter(shell.session)
    got = list(completer.get_completions(Document("state set r"), CompleteEvent(completion_requested=True)))
    assert [(c.text, c.start_position) for c in got] == [("ready", -1)]
    got = {c.text: c.display_meta_text for c in completer.get_completions(Document(":t"), CompleteEvent())}
    assert got == {":teach": "teach mode for hand-guiding"}
