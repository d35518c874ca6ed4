"""Every number a command takes is finite and sane, or exit 2 naming it, before anything is sent."""

from __future__ import annotations

import click
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lite6cli.cli.main import cli
from lite6cli.cli.options import Finite

from ..helpers import every_command, private_env
from ..inprocess import invoke, sent_registers

BAD = ["nan", "-nan", "inf", "-inf", "1e309", "1.8e308", "1.7976931348623157e308", "1e29", "NaN", "Infinity"]




def test_every_float_parameter_in_the_tree_is_finite():
    """Click's FLOAT and FloatRange take nan (and inf without a bound): none is left in the tree."""
    loose = []
    for command in every_command(cli):
        for p in command.params:
            if isinstance(p.type, click.types.FloatParamType) and not isinstance(p.type, Finite):
                loose.append(f"{command.name} {p.name}")
    assert loose == []


# each template has one {} where a number goes; --dry-run shows every frame it would send
TEMPLATES = [  # test_the_templates_take_a_sane_number checks each runs with "1"
    "pause-for {}", "gpio tool delayed 0 1 {}", "gpio controller delayed 0 1 {}",
    "gpio controller at-position 3 1 250 0 {}", "gpio controller analog-out 0 {}",
    "gpio controller analog-at-position 0 {} 250 0 200",
    "set world-offset {} 0 0 0 0 0", "set gravity {} 0 -1", "set tcp-offset 0 0 {} 0 0 0",
    "set tcp-load {} 0 0 0", "set tool-model box {} 10 10 0 0 0", "set tcp-jerk {}",
    "set collision-sensitivity {}", "set reduced-tcp-speed {}",
    "move line {} 0 200 180 0 0", "move line 0 0 {} 0 0 0 --relative", "move line 0 0 1 0 0 0 --tool --speed {}",
    "move joint 0 {} 0 0 0 0", "move joint 0 0 0 0 0 0 --acc {}", "move joint 0 0 0 0 0 0 --radius {}",
    "move circle 250 50 200 180 0 0 250 0 250 180 0 0 --percent {}", "move arc 250 50 200 180 0 0 {} 0 250 180 0 0",
    "move home --speed {}", "servo joint 0 0 {} 0 0 0", "servo line 250 0 {} 180 0 0",
    "velocity joint {} 0 0 0 0 0", "velocity line 0 0 0 0 0 0 --duration {}",
    "kin fk 0 0 {} 0 0 0", "kin ik 250 0 {} 180 0 0", "proto move_line --pose {} 0 0 0 0 0 --speed 10 --acc 100 --mvtime 0 --radius -1 --coord 0 --is-axis-angle 0 --only-check-type 0",
    "proto sleep_instt --seconds {}", "--timeout {} status", "move joint 0 0 0 0 0 0 --wait-timeout {}",
    "vacuum on --wait --wait-timeout {}", "system identify-load --yes --mass {}",
]


@pytest.fixture(scope="module")
def environ(tmp_path_factory):
    return private_env(tmp_path_factory.mktemp("numbers"))


def test_the_templates_take_a_sane_number(environ):
    for template in TEMPLATES:
        result, env = invoke(["--dry-run", *template.format("1").split()], environ)
        assert result.exit_code == 0, (template, env.stderr.getvalue())


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(template=st.sampled_from(TEMPLATES), bad=st.sampled_from(BAD))
def test_no_non_finite_or_absurd_number_reaches_the_wire(environ, template, bad):
    args = ["--dry-run", *template.format(bad).split()]
    result, env = invoke(args, environ)
    assert result.exception is None, result.exception
    err = env.stderr.getvalue()
    if result.exit_code == 0:  # every value in BAD is refused by every template above
        pytest.fail(f"{template.format(bad)} was accepted:\n{err}")
    assert result.exit_code == 2, err
    assert sent_registers(err) == [], err
    assert "Traceback" not in err


@pytest.mark.parametrize("name,value", [
    ("LITE6_TIMEOUT", "0"), ("LITE6_TIMEOUT", "abc"), ("LITE6_TIMEOUT", "nan"), ("LITE6_TIMEOUT", "inf"),
    ("LITE6_TIMEOUT", "1e309"), ("LITE6_SIM_SPEED", "inf"), ("LITE6_SIM_SPEED", "0"), ("LITE6_SIM_SPEED", "x"),
])
@pytest.mark.parametrize("line", [["get", "joints"], ["status"], ["move", "home"]])
def test_a_bad_environment_number_is_exit_2_naming_it_before_connecting(environ, name, value, line):
    result, env = invoke(["--trace", *line], {**environ, name: value})
    err = env.stderr.getvalue()
    assert result.exit_code == 2, err
    assert name in err and sent_registers(err) == []


@pytest.mark.parametrize("text", ["timeout: .nan", "timeout: 0", "timeout: 1.0e+400", "sim_speed: .inf",
                                  "sim_speed: -1"])
def test_a_bad_config_number_is_exit_2_naming_it(tmp_path, text):
    environ = private_env(tmp_path)
    (tmp_path / "config" / "lite6").mkdir(parents=True)
    (tmp_path / "config" / "lite6" / "config.yaml").write_text(text + "\n")
    result, env = invoke(["--trace", "get", "joints"], environ)
    err = env.stderr.getvalue()
    assert result.exit_code == 2, err
    assert text.split(":")[0] in err and "config file" in err and sent_registers(err) == []


def test_sane_numbers_still_pass(environ):
    for line in ("pause-for 2", "set gravity 0 0 -9.81", "set world-offset 100 0 0 0 0 90", "--timeout 5 status"):
        result, env = invoke(["--dry-run", *line.split()], {**environ, "LITE6_TIMEOUT": "2.5"})
        assert result.exit_code == 0, env.stderr.getvalue()


def test_gravity_of_huge_components_keeps_its_direction():
    from lite6cli.app.settings import SETTINGS
    from lite6cli.app.values import DEGREES
    from lite6cli.errors import BadInput

    with pytest.raises(BadInput, match="GX"):
        SETTINGS["gravity"].build(DEGREES, ["1.7976931348623157e308", "0", "-1"])
    _, params = SETTINGS["gravity"].build(DEGREES, ["0", "3e5", "-4e5"])
    assert params["direction"] == pytest.approx((0.0, 0.6, -0.8))


# -- fuzz: random command lines (dry run: nothing connects) -------------------------------------------
HEADS = ["move joint", "move line", "move line --relative", "move line --tool", "move circle", "move arc",
         "move home", "pause-for", "set tcp-offset", "set gravity", "set world-offset", "set tool-model box",
         "set collision-sensitivity", "gpio tool delayed 0 1", "gpio controller at-position 3 1",
         "kin ik", "velocity joint", "servo line", "proto move_joint --joints", "--timeout"]
TOKENS = st.one_of(st.sampled_from(BAD + ["0", "-30", "250", "1e6", "1e7", "--speed", "--acc", "--radius",
                                          "--percent", "--radians", "x", "", "-", "--", "0x10", "1_0"]),
                   st.floats().map(repr), st.integers(-10**30, 10**30).map(str))


@settings(max_examples=120, deadline=3000, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(head=st.sampled_from(HEADS), tail=st.lists(TOKENS, max_size=14))
def test_fuzzed_command_lines_end_in_a_named_refusal_or_a_sane_frame(environ, head, tail):
    args = ["--dry-run", *head.split(), *tail]
    result, env = invoke(args, environ)
    err = env.stderr.getvalue()
    assert result.exception is None, (args, result.exception)
    assert "Traceback" not in err
    assert result.exit_code in (0, 2), (args, err)
    if result.exit_code == 2:
        assert "lite6: error: " in err and sent_registers(err) == [], (args, err)
    for token in ("nan", "inf"):  # the frames as the trace decodes them carry no non-finite number
        assert not any(token in line.split("  ", 1)[-1] for line in err.splitlines() if line.startswith("->")), \
            (args, err)
