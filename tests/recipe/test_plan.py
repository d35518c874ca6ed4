"""What validation produces: the flat list of steps, in wire units, with repeats and calls expanded."""

from __future__ import annotations

import math
import time

import pytest

from lite6cli.recipe import validate as V
from lite6cli.recipe.model import RecipeInvalid
from lite6cli.recipe.validate import validate

DEG = math.pi / 180


def test_nested_repeats_unroll_with_their_loop_variables(write):
    plan = validate(write("r.yaml", """
        version: 1
        vars: {rows: 2, cols: 3, pitch: 50, x0: 200}
        steps:
          - repeat:
              times: "{rows}"
              as: r
              steps:
                - repeat:
                    times: "{cols}"
                    as: c
                    steps:
                      - move_line: ["{x0 + r * pitch}", "{c * pitch - 50}", 200, 180, 0, 0]
          - wait: "{rows * cols / 4}"
        """))
    xy = [tuple(op.args["pose"][:2]) for op in plan.steps[:-1]]
    assert xy == [(200, -50), (200, 0), (200, 50), (250, -50), (250, 0), (250, 50)]
    assert plan.steps[-1].args == {"seconds": 1.5}
    assert {op.mark.line for op in plan.steps[:-1]} == {12}


def test_targets_offsets_and_units(write):
    plan = validate(write("r.yaml", """
        version: 1
        poses:
          home: {joints: [0, 10, 40, 0, 30, 0]}
          pick: {pose: [250, -100, 120, 180, 0, 0]}
        steps:
          - move_joint: home
          - move_line: {to: pick, offset: [0, 0, 80]}
          - move_line: home
          - move_joint: pick
          - move_joint: {to: home, offset: [0, 0, 30]}
          - move_line: {to: {joints: [0, 0, 90, 0, 90, 0]}}
        """))
    a = [op.args for op in plan.steps]
    assert a[0]["joints"] == pytest.approx([0, 10 * DEG, 40 * DEG, 0, 30 * DEG, 0])
    assert a[1]["pose"] == pytest.approx([250, -100, 200, math.pi, 0, 0])
    assert "joints" in a[2] and "pose" not in a[2]  # a joint target for a line: FK when it runs
    assert "pose" in a[3] and "joints" not in a[3]  # a pose for a joint move: IK when it runs
    assert a[4]["offset"] == pytest.approx([0, 0, 30, 0, 0, 0])
    assert a[5]["joints"] == pytest.approx([0, 0, math.pi / 2, 0, math.pi / 2, 0])
    assert [op.label for op in plan.steps] == [
        "move_joint home", "move_line pick + [0, 0, 80]", "move_line home", "move_joint pick",
        "move_joint home + [0, 0, 30]", "move_line [0, 0, 90, 0, 90, 0]"]


def test_radians_recipe_and_defaults_in_wire_units(write):
    plan = validate(write("r.yaml", """
        version: 1
        units: {angles: rad}
        defaults: {speed: 150, acc: 1000, joint_speed: 0.5, joint_acc: 2, radius: 5}
        steps:
          - move_joint: [0.1, 0.2, 0.3, 0, 1.5, 0]
          - move_line: {to: [250, 0, 200, 3.14159, 0, 0], speed: 80, radius: 0}
          - move_line: {to: [250, 0, 200, 3.14159, 0, 0], radius: 0}
        """))
    j, line1, line2 = (op.args for op in plan.steps)
    assert j["joints"] == pytest.approx([0.1, 0.2, 0.3, 0, 1.5, 0])
    assert (j["speed"], j["acc"], j["radius"]) == (0.5, 2.0, 5.0)
    assert (line1["speed"], line1["acc"], line1["radius"]) == (80.0, 1000.0, 0.0)
    assert line1["pose"][3] == pytest.approx(3.14159)
    assert line2["speed"] == 150.0
    assert all(op.blend for op in plan.steps)


def test_defaults_without_a_defaults_section_are_the_cli_ones(write):
    plan = validate(write("r.yaml", "version: 1\nsteps:\n  - move_line: [250, 0, 200, 180, 0, 0]\n"
                          "  - move_joint: [0, 0, 0, 0, 0, 0]\n"))
    line, joint = (op.args for op in plan.steps)
    assert (line["speed"], line["acc"], line["radius"]) == (100.0, 2000.0, -1.0)
    assert joint["speed"] == pytest.approx(20 * DEG) and joint["acc"] == pytest.approx(500 * DEG)
    assert not any(op.blend for op in plan.steps)


def test_on_works_where_a_switch_is_expected_and_stays_text_elsewhere(write):
    plan = validate(write("r.yaml", """
        version: 1
        name: no
        steps:
          - vacuum: on
          - vacuum: off
          - vacuum: {state: yes, wait: true, timeout: 2}
          - vacuum: {state: on, hardware_version: 2}
          - gpio: {controller: 3, value: on}
          - move_line: {to: [0, 0, 10, 0, 0, 0], relative: yes}
          - set: {fence: on}
        """))
    assert plan.name == "no"
    vac = [op.args for op in plan.steps[:4]]
    assert vac == [{"on": True, "wait": False, "timeout": 3.0, "hardware_version": 1},
                   {"on": False, "wait": False, "timeout": 3.0, "hardware_version": 1},
                   {"on": True, "wait": True, "timeout": 2.0, "hardware_version": 1},
                   {"on": True, "wait": False, "timeout": 3.0, "hardware_version": 2}]  # TO3/TO4, TI3
    assert plan.steps[4].args["value"] == 1
    assert plan.steps[5].args["relative"] is True
    assert plan.steps[6].args["settings"][0][2] == {"on": 1}


def test_setup_and_set_use_the_settings_table(write):
    plan = validate(write("r.yaml", """
        version: 1
        setup:
          tcp_offset: [0, 0, 60, 0, 0, 90]
          tcp_load: {mass: 0.3, center: [0, 0, 30]}
        steps:
          - set: {collision_sensitivity: 2, tcp-load: [0.1, 0, 0, 10]}
        """))
    (setup,) = plan.setup
    assert [(n, r) for n, r, _, _ in setup.args["settings"]] == [("tcp_offset", "set_tcp_offset"),
                                                                 ("tcp_load", "set_load_param")]
    assert setup.args["settings"][0][2]["offset"] == pytest.approx((0, 0, 60, 0, 0, math.pi / 2))
    assert setup.args["settings"][0][3] is True  # resets: ready again after it
    assert plan.steps[0].args["settings"][1][2] == {"mass": 0.1, "center_of_mass": (0.0, 0.0, 10.0)}


def test_call_inlines_the_file_with_its_vars_setup_and_marks(write):
    write("sub/part.yaml", """
        version: 1
        setup: {tcp_offset: [0, 0, 40, 0, 0, 0]}
        vars: {n: 1, dz: "{n * 10}"}
        steps:
          - repeat: {times: "{n}", steps: [{move_line: [250, 0, "{200 + dz}", 180, 0, 0]}]}
        """)
    plan = validate(write("main.yaml", """
        version: 1
        vars: {k: 2}
        steps:
          - call: sub/part.yaml
          - repeat:
              times: 2
              as: i
              steps:
                - call: {file: sub/part.yaml, vars: {n: "{k + i}"}}
        """))
    actions = [op.action for op in plan.steps]
    assert actions == ["set"] + ["move_line"] + (["set"] + ["move_line"] * 2) + (["set"] + ["move_line"] * 3)
    z = [op.args["pose"][2] for op in plan.steps if op.action == "move_line"]
    assert z == [210, 220, 220, 230, 230, 230]
    first = plan.steps[1]
    assert first.mark.file == "sub/part.yaml" and [m.where for m in first.calls] == ["main.yaml:4"]
    assert plan.files == ["main.yaml", "sub/part.yaml"]


def test_digest_follows_every_file(write):
    write("sub.yaml", "version: 1\nsteps:\n  - wait: 1\n")
    main = write("main.yaml", "version: 1\nsteps:\n  - call: sub.yaml\n")
    first = validate(main).digest
    assert validate(main).digest == first
    write("sub.yaml", "version: 1\nsteps:\n  - wait: 2\n")
    assert validate(main).digest != first


def test_times_zero_runs_nothing(write):
    plan = validate(write("r.yaml", "version: 1\nsteps:\n  - repeat: {times: 0, steps: [{wait: 1}]}\n"
                          "  - wait: 2\n"))
    assert [op.args for op in plan.steps] == [{"seconds": 2.0}]


def test_expansion_is_bounded(write, monkeypatch):
    monkeypatch.setattr(V, "MAX_STEPS", 100)
    path = write("r.yaml", "version: 1\nsteps:\n  - repeat: {times: 1000, steps: [{wait: 0}]}\n")
    with pytest.raises(RecipeInvalid) as info:
        validate(path)
    assert [f"{p.mark}: {p.message}" for p in info.value.problems] == [
        "r.yaml:3:36: the recipe expands to more than 100 steps"]


def test_ten_thousand_steps_validate_quickly(write, capsys):
    lines = ["version: 1", "poses:", "  home: {joints: [0, 10, 40, 0, 30, 0]}", "vars: {dz: 5}", "steps:"]
    for i in range(10_000):
        kind = i % 4
        if kind == 0:
            lines.append(f"  - move_line: {{to: [{200 + i % 50}, {i % 30 - 15}, 200, 180, 0, 0], speed: 120}}")
        elif kind == 1:
            lines.append("  - move_joint: home")
        elif kind == 2:
            lines.append(f"  - move_line: {{to: [250, 0, \"{{150 + dz * {i % 7}}}\", 180, 0, 0], radius: 5}}")
        else:
            lines.append("  - gripper: close")
    path = write("big.yaml", "\n".join(lines) + "\n")
    t0 = time.perf_counter()
    plan = validate(path)
    elapsed = time.perf_counter() - t0
    with capsys.disabled():
        print(f"\n  validated a 10,000-step recipe in {elapsed * 1000:.0f} ms (target: under 1 s)")
    assert len(plan.steps) == 10_000  # the speed target (1 s) is measured in tests/bench/bench_recipe.py
