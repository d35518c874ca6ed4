"""`recipe check --input-script FILE`: a timed input schedule (the `lite6 sim script` format) plays on
the rehearsal's simulated clock, so both arms of an `if`, the end of a `while` and a `wait_for`
are rehearsed as the inputs change."""

from __future__ import annotations

import json

import pytest

from lite6cli.app.siminputs import script_requests
from lite6cli.app.values import DEGREES
from lite6cli.recipe.simcheck import check
from lite6cli.recipe.validate import validate

RECIPE = """
    version: 1
    steps:
      - move_joint: [0, 10, 40, 0, 30, 0]
      - while:
          cond: controller_input(3) == 0
          steps:
            - if: {cond: controller_input(2) == 1, then: [{log: part}], else: [{log: empty}]}
            - wait: 0.5
      - wait_for: {input: {controller: 4}, value: 1, timeout: 30}
      - log: end
    """
SCRIPT = """
    - {after: 4, input: {controller: 2, value: 1}}
    - {after: 5, input: {controller: 2, value: 0}}
    - {after: 6, input: {controller: 3, value: 1}}
    - {after: 9, input: {controller: 4, value: 1}}
    """


def test_both_arms_of_an_if_the_end_of_a_while_and_a_wait_for(write):
    plan = validate(write("r.yaml", RECIPE))
    script = script_requests(write("s.yaml", SCRIPT).read_text(), "s.yaml", DEGREES)
    result = check(plan, script=script)
    assert result.failure is None
    labels = [op.label for op in plan.steps]
    ran = {labels[i] for i in result.durations}
    assert {"log part", "log empty", "log end"} <= ran
    assert not result.notes  # the while ended on its condition, not on the rehearsal's limit
    assert 6 <= list(result.loops.values())[0] <= 10  # from the move's end (~2 s) to 6 s, 0.5 s each
    wait_for = labels.index("wait for controller input 4 = 1")
    assert result.durations[wait_for] == pytest.approx(9 - 6, abs=0.8)  # from the loop's end until 9 s
    without = check(plan)  # no script: the loop is left after 3 rounds, the wait taken as arrived
    assert without.failure is None and without.notes and "log part" not in {labels[i] for i in without.durations}


def test_the_cli_takes_the_script_and_a_wait_it_never_ends_fails(write, cli):
    write("r.yaml", RECIPE)
    write("s.yaml", SCRIPT)
    code, out, err = cli("--json", "recipe", "check", "r.yaml", "--input-script", "s.yaml")
    assert code == 0, err
    assert not json.loads(out)["notes"]
    write("never.yaml", "- {after: 3, input: {controller: 3, value: 1}}\n")
    write("w.yaml", RECIPE.replace(", timeout: 30", ""))
    code, out, err = cli("recipe", "check", "w.yaml", "--input-script", "never.yaml")
    assert code == 3 or code == 4, (code, err)
    assert "controller input 4 never reads 1: the input script does not set it" in err


def test_a_bad_script_is_refused_before_the_rehearsal(write, cli):
    write("r.yaml", RECIPE)
    write("bad.yaml", "- {after: 1, input: {controller: 99, value: 1}}\n")
    code, out, err = cli("recipe", "check", "r.yaml", "--input-script", "bad.yaml")
    assert code == 2 and "bad.yaml:1:3: item 1: controller input pin 99 does not exist" in err, err


def test_a_loop_that_only_polls_lets_simulated_time_pass(write):
    plan = validate(write("r.yaml", "version: 1\nvars: {n: 0}\nsteps:\n"
                          "  - until: {cond: controller_input(3) == 1, steps: [{count: n}]}\n  - log: '{n}'\n"))
    script = script_requests("- {after: 2, input: {controller: 3, value: 1}}\n", "s.yaml", DEGREES)
    result = check(plan, script=script)
    assert result.failure is None and not result.notes
    assert 15 <= list(result.loops.values())[0] <= 25  # one 0.1 s poll a round, until 2 s
