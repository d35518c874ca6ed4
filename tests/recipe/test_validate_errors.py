"""Broken recipes: every problem at its exact file:line:column, all of them at once, before anything runs."""

from __future__ import annotations

import pytest

from lite6cli.recipe.model import RecipeInvalid
from lite6cli.recipe.validate import format_problems, validate

HEAD = "version: 1\nposes:\n  home: {joints: [0, 10, 40, 0, 30, 0]}\n  pick: {pose: [250, -100, 120, 180, 0, 0]}\n" \
       "vars: {rows: 3, pitch: 50}\nsteps:\n"  # steps start on line 7


def problems(write, text: str, name: str = "r.yaml") -> list[str]:
    path = write(name, text)
    with pytest.raises(RecipeInvalid) as info:
        validate(path)
    return [f"{p.mark}: {p.message}" for p in info.value.problems]


CASES = [
    # the file and its top level
    ("steps: []\n", "r.yaml:1:1: a recipe needs 'version'"),
    ("version: 1\n", "r.yaml:1:1: a recipe needs 'steps'"),
    ("version: 2\nsteps: []\n", "r.yaml:1:10: version: this lite6 reads recipe version 1, got the number 2"),
    ("version: 1\nstep: []\nsteps: []\n", "r.yaml:2:1: unknown key 'step' in a recipe (did you mean 'steps'?)"),
    ("- move_joint: home\n", "r.yaml:1:1: a recipe: expected a mapping, got a list"),
    ("version: 1\nname: [a]\nsteps: []\n", "r.yaml:2:7: name: expected text, got a list"),
    ("version: 1\nunits: {angles: grad}\nsteps: []\n", "r.yaml:2:17: angles: expected deg | rad, got grad (did you mean 'rad'?)"),
    ("version: 1\ndefaults: {speed: 900}\nsteps: []\n",
     "r.yaml:2:19: speed = 900 is outside the allowed range 0 .. 500 mm/s"),
    ("version: 1\ndefaults: {joint_speed: 200}\nsteps: []\n",
     "r.yaml:2:25: joint_speed = 200 is outside the allowed range 0 .. 180 deg/s"),
    ("version: 1\nsteps: {move_joint: home}\n", "r.yaml:2:8: steps: expected a list of steps, got a mapping"),
    ("version: 1\nsteps: []\nsteps: []\n", "r.yaml:3:1: duplicate key 'steps' (first given at line 2)"),
    # poses and vars
    ("version: 1\nposes:\n  a: {joints: [0, 200, 0, 0, 0, 0]}\nsteps: []\n",
     "r.yaml:3:19: J2 = 200 is outside the allowed range -150 .. 150 deg"),
    ("version: 1\nposes:\n  a: {pose: [250, 0, 900, 180, 0, 0]}\nsteps: []\n",
     "r.yaml:3:22: Z = 900 is outside the allowed range -165 .. 683.5 mm"),
    ("version: 1\nposes:\n  a: {joints: [0, 0, 0]}\nsteps: []\n", "r.yaml:3:15: pose 'a': expected 6 numbers, got 3"),
    ("version: 1\nposes:\n  a: [0, 0, 0, 0, 0, 0]\nsteps: []\n",
     "r.yaml:3:6: pose 'a': expected {joints: [...]} or {pose: [...]}, got a list"),
    ("version: 1\nvars: {a-b: 1}\nsteps: []\n", "r.yaml:2:8: var name 'a-b' is not a name (letters, digits and _)"),
    ("version: 1\nvars: {a: '{b + 1}'}\nsteps: []\n", "r.yaml:2:13: bad expression: unknown name 'b'"),
    ("version: 1\nvars: {a: fast}\nsteps: []\n", "r.yaml:2:11: var 'a': expected a number, got the text 'fast'"),
    # steps
    (HEAD + "  - move_joint: hom\n", "r.yaml:7:17: unknown pose 'hom' (did you mean 'home'?)"),
    (HEAD + "  - mov_joint: home\n", "r.yaml:7:5: unknown action 'mov_joint' (did you mean 'move_joint'?)"),
    (HEAD + "  - move_joint: home\n    speed: 3\n",
     "r.yaml:8:5: a step has exactly one action; 'move_joint' and 'speed' are two (options go inside the "
     "action, e.g. move_joint: {to: ..., speed: ...})"),
    (HEAD + "  - wait\n", "r.yaml:7:5: a step is a mapping with one action (e.g. `- wait: 1`), got the text 'wait'"),
    (HEAD + "  - move_line: {to: pick, sped: 150}\n",
     "r.yaml:7:27: unknown key 'sped' in move_line (did you mean 'speed'?)"),
    (HEAD + "  - move_line: {speed: 150}\n", "r.yaml:7:16: move_line needs 'to'"),
    (HEAD + "  - move_line: {to: pick, speed: 900}\n",
     "r.yaml:7:34: speed = 900 is outside the allowed range 0 .. 500 mm/s"),
    (HEAD + "  - move_line: {to: pick, radius: -2}\n",
     "r.yaml:7:35: radius = -2 is outside the allowed range 0 .. 1000 mm"),
    (HEAD + "  - move_line: {to: pick, offset: [0, 0, 600]}\n",
     "r.yaml:7:35: Z = 720 is outside the allowed range -165 .. 683.5 mm (target pick with offset "
     "[0, 0, 600, 0, 0, 0])"),
    (HEAD + "  - move_line: [400, 300, 200, 180, 0, 0]\n",
     "r.yaml:7:17: X, Y = 400, 300 is 500.0 mm from the base axis; the Lite 6 reaches 440 mm"),
    (HEAD + "  - move_joint: [0, 0, 0, 0, 130, 0]\n",
     "r.yaml:7:30: J5 = 130 is outside the allowed range -124 .. 124 deg"),
    (HEAD + "  - move_line: {to: pick, offset: [0, 0]}\n", "r.yaml:7:35: offset: expected 3 or 6 numbers, got 2"),
    (HEAD + "  - move_line: {to: pick, relative: maybe}\n",
     "r.yaml:7:37: relative: expected on or off (true/false), got the text 'maybe'"),
    (HEAD + "  - move_line: {to: [0, 0, 10, 0, 0, 0], relative: true, tool: true}\n",
     "r.yaml:7:58: relative and tool are two different frames: choose one"),
    (HEAD + "  - move_line: {to: {joints: [0, 0, 0, 0, 0, 0], pose: [1, 2, 3, 4, 5, 6]}}\n",
     "r.yaml:7:50: move_line to: a target is {joints: [6 angles]} or {pose: [x, y, z, roll, pitch, yaw]}"),
    (HEAD + "  - move_circle: {pose1: pick}\n", "r.yaml:7:18: move_circle needs 'pose2'"),
    (HEAD + "  - move_circle: {pose1: pick, pose2: home, percent: 0}\n",
     "r.yaml:7:54: percent = 0 is outside the allowed range 0.1 .. 1000 %"),
    (HEAD + "  - gripper: clse\n", "r.yaml:7:14: gripper: expected open | close | stop, got clse (did you mean "
     "'close'?)"),
    (HEAD + "  - vacuum: maybe\n", "r.yaml:7:13: vacuum: expected on or off (true/false), got the text 'maybe'"),
    (HEAD + "  - vacuum: {state: on, hardware_version: 3}\n",
     "r.yaml:7:43: hardware_version = 3 is outside the allowed range 1 .. 2"),
    (HEAD + "  - wait: -1\n", "r.yaml:7:11: wait = -1 must be at least 0 seconds"),
    (HEAD + "  - wait: soon\n", "r.yaml:7:11: wait: expected a number, got the text 'soon'"),
    (HEAD + "  - wait: rows\n",
     "r.yaml:7:11: wait: expected a number, got the text 'rows' (an expression is written \"{rows}\")"),
    (HEAD + "  - gpio: {tool: 5, value: 1}\n", "r.yaml:7:18: tool pin = 5 is outside the allowed range 0 .. 1"),
    (HEAD + "  - gpio: {controller: 3, value: 2}\n", "r.yaml:7:34: value = 2 is outside the allowed range 0 .. 1"),
    (HEAD + "  - gpio: {tool: 0, controller: 3, value: 1}\n",
     "r.yaml:7:11: gpio names one of tool: or controller: (a pin number)"),
    (HEAD + "  - wait_for: {input: {controller: 2}, value: 1, timeout: 0}\n",
     "r.yaml:7:59: timeout = 0 must be more than 0 seconds"),
    (HEAD + "  - wait_for: {input: {sensor: 2}, value: 1}\n",
     "r.yaml:7:24: unknown key 'sensor' in wait_for input (expected tool, controller)"),
    (HEAD + "  - set: {tcp_ofset: [0, 0, 0, 0, 0, 0]}\n",
     "r.yaml:7:11: unknown setting 'tcp_ofset' (did you mean 'tcp_offset'?)"),
    (HEAD + "  - set: {collision_sensitivity: 9}\n",
     "r.yaml:7:34: collision_sensitivity = 9 is outside the allowed range 0 .. 5"),
    (HEAD + "  - set: {tcp_load: {mass: 3}}\n", "r.yaml:7:21: MASS = 3 is outside the allowed range 0 .. 1 kg"),
    # expressions
    (HEAD + "  - wait: '{rows.real}'\n", "r.yaml:7:17: bad expression: attribute access ('.') is not allowed"),
    (HEAD + "  - wait: '{abs(rows)}'\n", "r.yaml:7:13: bad expression: calls are not allowed (abs(...))"),
    (HEAD + "  - wait: \"{rowz * 2}\"\n",
     "r.yaml:7:13: bad expression: unknown name 'rowz' (did you mean 'rows'?)"),
    (HEAD + "  - wait: '{1 / (rows - 3)}'\n", "r.yaml:7:15: bad expression: division by zero"),
    (HEAD + "  - wait: {rows}\n",
     "r.yaml:7:11: wait: expected a number, got a mapping (quote an expression: \"{rows}\")"),
    (HEAD + "  - log: 'row {rows'\n", "r.yaml:7:15: bad expression: missing '}'"),
    # repeat and call
    (HEAD + "  - repeat: {times: -1, steps: []}\n", "r.yaml:7:21: times = -1 must be at least 0"),
    (HEAD + "  - repeat: {times: 2.5, steps: []}\n", "r.yaml:7:21: times: expected a whole number, got 2.5"),
    (HEAD + "  - repeat: {times: 2}\n", "r.yaml:7:13: repeat needs 'steps'"),
    (HEAD + "  - repeat: {times: 2, as: rows, steps: []}\n",
     "r.yaml:7:28: as: 'rows' is already a var or an outer loop variable"),
    (HEAD + "  - repeat: {times: 2, as: 2i, steps: []}\n",
     "r.yaml:7:28: as: '2i' is not a name (letters, digits and _)"),
    (HEAD + "  - repeat:\n      times: 4\n      as: i\n      steps:\n        - wait: '{3 / (i - 2) ** 2}'\n",
     "r.yaml:11:21: bad expression: division by zero"),  # only when i = 2
    (HEAD + "  - repeat:\n      times: 0\n      steps:\n        - gripper: shut\n",
     "r.yaml:10:20: gripper: expected open | close | stop, got shut"),
    (HEAD + "  - call: missing.yaml\n", "r.yaml:7:11: cannot read missing.yaml: No such file or directory"),
    (HEAD + "  - call: {path: x.yaml}\n", ["r.yaml:7:11: call needs 'file'",
                                           "r.yaml:7:12: unknown key 'path' in call (expected file, vars)"]),
    (HEAD + "  - call: {vars: {}}\n", "r.yaml:7:11: call needs 'file'"),
]


def _id(expected: str | list[str]) -> str:
    first = expected if isinstance(expected, str) else expected[-1]
    return first.split(": ", 1)[1][:48]


@pytest.mark.parametrize("text,expected", CASES, ids=[_id(c[1]) for c in CASES])
def test_broken_recipe(write, text, expected):
    assert problems(write, text) == ([expected] if isinstance(expected, str) else expected)


def test_at_least_thirty_cases():
    assert len(CASES) >= 30


def test_every_problem_at_once_in_file_order(write):
    found = problems(write, HEAD + "  - gripper: clse\n  - wait: -1\n  - move_joint: hom\n  - frob: 1\n")
    assert found == [
        "r.yaml:7:14: gripper: expected open | close | stop, got clse (did you mean 'close'?)",
        "r.yaml:8:11: wait = -1 must be at least 0 seconds",
        "r.yaml:9:17: unknown pose 'hom' (did you mean 'home'?)",
        "r.yaml:10:5: unknown action 'frob' (one of: move_joint, move_line, move_home, move_arc, move_circle, "
        "gripper, vacuum, gpio, analog, wait, wait_for, set, log, recover, traj, servo_stream, velocity, repeat, call, if, "
            "while, until, forever, break, continue, stop, resume, set_var, count, read)",
    ]


def test_a_repeated_step_is_reported_once(write):
    found = problems(write, HEAD + "  - repeat:\n      times: 100\n      steps:\n        - gripper: shut\n")
    assert found == ["r.yaml:10:20: gripper: expected open | close | stop, got shut"]


def test_a_broken_var_does_not_cascade(write):
    found = problems(write, "version: 1\nvars: {a: '{1 +}', b: '{a * 2}'}\nsteps:\n  - wait: '{b}'\n")
    assert found == ["r.yaml:2:16: bad expression: the expression ends too early"]


def test_format_shows_the_line_and_a_caret(write):
    path = write("r.yaml", HEAD + "  - move_line: {to: pick, speed: 900}\n")
    with pytest.raises(RecipeInvalid) as info:
        validate(path)
    assert format_problems(info.value) == (
        "r.yaml:7:34: speed = 900 is outside the allowed range 0 .. 500 mm/s\n"
        "    - move_line: {to: pick, speed: 900}\n"
        "                                   ^")


def test_include_cycle_is_named_with_the_chain(write):
    write("a.yaml", "version: 1\nsteps:\n  - wait: 0\n  - call: b.yaml\n")
    write("b.yaml", "version: 1\nsteps:\n  - call: c.yaml\n")
    write("c.yaml", "version: 1\nsteps:\n  - call: {file: a.yaml}\n")
    with pytest.raises(RecipeInvalid) as info:
        validate("a.yaml")
    assert [f"{p.mark}: {p.message}" for p in info.value.problems] == [
        "c.yaml:3:18: include cycle: a.yaml -> b.yaml -> c.yaml -> a.yaml (called from b.yaml:3)"]


def test_self_call_is_a_cycle(write):
    assert problems(write, "version: 1\nsteps:\n  - call: r.yaml\n") == ["r.yaml:3:11: include cycle: r.yaml -> r.yaml"]


def test_problems_in_a_called_file_carry_its_own_name(write):
    write("sub.yaml", "version: 1\nvars: {n: 1}\nsteps:\n  - wait: '{n - 2}'\n")
    found = problems(write, "version: 1\nsteps:\n  - call: {file: sub.yaml, vars: {m: 1}}\n  - call: sub.yaml\n")
    assert found == ["r.yaml:3:35: sub.yaml has no var 'm'",
                     "sub.yaml:4:11: wait = -1 must be at least 0 seconds (called from r.yaml:3)"]


def test_call_vars_are_checked_in_the_callee(write):
    write("sub.yaml", "version: 1\nvars: {speed: 100}\nsteps:\n  - move_line: {to: [250, 0, 200, 180, 0, 0], "
          "speed: '{speed}'}\n")
    assert problems(write, "version: 1\nsteps:\n  - call: {file: sub.yaml, vars: {speed: 900}}\n") == [
        "sub.yaml:4:54: speed = 900 is outside the allowed range 0 .. 500 mm/s (called from r.yaml:3)"]


def test_the_same_loader_rules_apply_to_recipes(write):
    assert problems(write, "version: 1\nsteps:\n  - wait: 1\n    wait: 2\n") == [
        "r.yaml:4:5: duplicate key 'wait' (first given at line 3)"]
