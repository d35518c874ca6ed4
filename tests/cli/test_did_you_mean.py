"""Messages a user can act on: an unknown option named with "did you mean", at every level of the
tree, for targets, procedures and input scripts; a target typed in metres; real ranges in --help."""

from __future__ import annotations

import pytest

from lite6cli.protocol.registers import BY_NUMBER

from ..helpers import private_env, run_lite6
from ..inprocess import invoke, runner, sent_registers


@pytest.fixture
def lite6(tmp_path):
    run = runner(private_env(tmp_path, sim_speed=200))
    assert run("enable")[0] == 0
    return run


@pytest.mark.parametrize("args, said", [
    (("move", "joint", "0", "10", "40", "0", "30", "0", "--sped", "30"),
     "No such option '--sped'."),
    (("move", "line", "250", "0", "200", "180", "0", "0", "--chek-only"),
     "No such option '--chek-only'. (Did you mean one of: '--check-from', '--check-only'?)"),
    (("set", "tcp-offset", "0", "0", "60", "0", "0", "0", "--speed", "3"), "No such option '--speed'."),
    (("moev", "home"), "No such command 'moev'. (Did you mean one of: 'mode', 'move'?)"),
    (("move", "hoem"), "No such command 'hoem'. Did you mean 'home'?"),
    (("proto", "get_joint_poss"), "Did you mean one of: 'get_joint_pos'"),
])
def test_a_typo_is_named_with_what_was_meant(lite6, args, said):
    code, out, err = lite6("--trace", *args)
    assert code == 2, err
    assert said in err, err
    if "--sped" in args:
        assert "Did you mean" in err and "'--speed'" in err, err
    assert "unexpected extra arguments" not in err and "expected 6 value" not in err, err
    assert sent_registers(err) == [], err


def test_negative_numbers_and_known_options_still_pass(lite6):
    code, out, err = lite6("move", "joint", "-10", "0", "0", "0", "0", "0", "--relative", "-v", "--speed=40")
    assert code == 0, err


@pytest.mark.parametrize("target, meant", [
    ("sim:/default", "did you mean 'sim://default'?"),
    ("smi://left", "did you mean 'sim://left'?"),
    ("tcp:/10.0.0.2", "did you mean 'tcp://10.0.0.2'?"),
])
def test_a_mistyped_target_says_what_was_meant(tmp_path, target, meant):
    result, env = invoke(["status"], {**private_env(tmp_path), "LITE6_ROBOT": target})
    assert result.exit_code == 2
    err = env.stderr.getvalue()
    assert meant in err and "is not a number" not in err, err


def test_a_procedure_typo_in_call_says_what_was_meant(tmp_path, lite6):
    path = tmp_path / "pr.yaml"
    path.write_text("version: 1\nprocedures:\n  pick:\n    steps:\n      - wait: 0.1\nsteps:\n  - call: pik\n")
    code, out, err = lite6("recipe", "check", str(path))
    assert code == 2
    assert "pr.yaml:7:11: call: no procedure 'pik'" in err and "(did you mean 'pick'?)" in err, err


def test_an_input_script_error_has_line_and_column(tmp_path, lite6):
    script = tmp_path / "s.yaml"
    script.write_text("- {after: 1, object: on}\n-   {aftr: 2, object: on}\n")
    code, out, err = lite6("sim", "script", str(script))
    assert code == 2
    assert "s.yaml:2:6: item 2: unknown key 'aftr' (did you mean 'after'?)" in err, err


def test_a_target_in_metres_is_refused_without_a_terminal(lite6):
    code, out, err = lite6("--trace", "move", "line", "0.25", "0", "0.2", "180", "0", "0")
    assert code == 2, err
    assert "lengths are millimetres" in err and "--yes" in err and "nothing moved" in err, err
    assert all(BY_NUMBER[r].name.startswith("get_") for r in sent_registers(err)), err  # read, never moved
    code, out, err = lite6("move", "line", "0.25", "0", "0.2", "180", "0", "0", "--yes")
    assert code == 0, err
    assert lite6("get", "position")[1].startswith("0.25, 0, 0.2"), "the confirmed move went there"


def test_a_recipe_target_in_metres_is_refused_at_validation(tmp_path, lite6):
    path = tmp_path / "m.yaml"
    path.write_text("version: 1\nsteps:\n  - move_line: [0.25, 0, 0.2, 180, 0, 0]\n")
    code, out, err = lite6("run", str(path))
    assert code == 2 and "m.yaml:3:16:" in err and "lengths are millimetres" in err, err


def test_help_shows_the_real_ranges(tmp_path):
    def shown(*args: str) -> str:
        r = run_lite6([*args, "--help"], private_env(tmp_path))
        assert r.returncode == 0, r.stderr
        return " ".join(r.stdout.split())  # as read, not as wrapped

    out = shown("move", "line")
    assert "[0 .. 500 mm/s]" in out and "[0 .. 50000 mm/s^2]" in out and "1000000" not in out, out
    out = shown("move", "joint")
    assert "[0 .. 180 deg/s]" in out and "1000000" not in out, out
