"""Control flow, run-time variables, conditions that read the arm, procedures, handlers and events.

Each construct runs on a throwaway simulator whose inputs the test sets, so
both arms of an `if` and the end of a loop are seen on a real run.
"""

from __future__ import annotations

import math

import pytest

from lite6cli.errors import ControllerError, Lite6Error
from lite6cli.recipe import program as P
from lite6cli.recipe.model import RecipeInvalid
from lite6cli.recipe.runner import Events, LoopLimit, Options, Runner
from lite6cli.recipe.simcheck import connect, throwaway_sim, wait_motion
from lite6cli.recipe.validate import validate


class Log(Events):
    def __init__(self):
        self.messages, self.steps, self.handlers, self.notes = [], [], [], []

    def message(self, op, text):
        self.messages.append(text)

    def finished(self, index, op, duration):
        self.steps.append(index + 1)

    def handler(self, kind, op, duration):
        self.handlers.append((kind, op.label))

    def note(self, text):
        self.notes.append(text)


def run(write, text: str, inputs: int = 0, *, simulated: bool = False, during=None, log=None, **options):
    plan = validate(write("r.yaml", text))
    sim = throwaway_sim()
    sim.controller.s.io.controller_inputs = inputs
    arm = connect(sim)
    log = log if log is not None else Log()

    def wait(on_poll):
        wait_motion(sim, runner.arm, on_poll)
        if during is not None:
            during(sim, runner)

    runner = Runner(arm, plan, log, Options(simulated=simulated, **options), wait=wait, clock=sim.clock.now)
    runner.run()
    return log, runner, sim


IF = """
    version: 1
    steps:
      - if:
          cond: "controller_input(2) == 1 and controller_input(3) == 0"
          then: [{log: two}]
          elif: [{cond: "{controller_input(3)}", then: [{log: three}]}]
          else: [{log: neither}]
      - log: after
    """


@pytest.mark.parametrize("inputs,said", [(0b0100, "two"), (0b1000, "three"), (0b1100, "three"), (0, "neither")])
def test_if_elif_else_take_the_branch_the_inputs_choose(write, inputs, said):
    log, _, _ = run(write, IF, inputs)
    assert log.messages == [said, "after"]


def test_while_until_repeat_until_and_the_loop_variables(write):
    log, runner, _ = run(write, """
        version: 1
        vars: {n: 0}
        steps:
          - while: {cond: n < 3, steps: [{count: n}, {log: "w{n}"}]}
          - until: {cond: n == 0, steps: [{count: {name: n, by: -1}}]}
          - repeat: {until: "n >= 2", as: i, steps: [{count: n}, {log: "r{i} n{n}"}]}
          - repeat: {times: "{n}", as: k, steps: [{log: "t{k}"}]}
          - log: "end {n}"
        """)
    assert log.messages == ["w1", "w2", "w3", "r0 n1", "r1 n2", "t0", "t1", "end 2"]


def test_forever_break_continue_and_stop_with_exit_code(write):
    log, runner, _ = run(write, """
        version: 1
        vars: {n: 0}
        steps:
          - forever:
              - count: n
              - if: {cond: n == 2, then: [continue]}
              - if: {cond: n > 4, then: [break]}
              - log: "n{n}"
          - repeat:
              times: 3
              as: i
              steps:
                - if: {cond: "i == 1", then: [continue]}
                - log: "i{i}"
          - stop: {message: "stopped at {n}", exit: 7}
          - log: never
        """)
    assert log.messages == ["n1", "n3", "n4", "i0", "i2"]
    assert (str(runner.ended_by), runner.ended_by.code) == ("stopped at 5", 7)  # read when it runs, like log


def test_a_loop_past_its_max_fails_after_stopping(write):
    with pytest.raises(LoopLimit, match=r"while loop at r.yaml:3 reached its max: 2 iterations"):
        run(write, "version: 1\nsteps:\n  - while: {cond: true, max: 2, steps: [{log: x}]}\n")


def test_read_set_var_and_moves_over_run_time_values(write):
    log, runner, sim = run(write, """
        version: 1
        vars: {parts: 0, pitch: 10}
        steps:
          - read: {input: {controller: 1}, as: present}
          - set_var: {twice: "{present * 2}", flag: "present == 1 and not false"}
          - repeat:
              until: parts >= 3
              max: 5
              steps:
                - count: parts
                - move_joint: {to: ["{parts * pitch}", 10, 40, 0, 30, 0], speed: 120}
          - set_var: {j1: "joint(1)"}
          - log: "present {present} twice {twice} flag {flag} parts {parts} j1 {j1}"
        """, 0b10)
    assert log.messages == ["present 1 twice 2 flag True parts 3 j1 30"]
    assert sim.controller.s.joints[0] == pytest.approx(math.radians(30), abs=1e-6)  # the third target


def test_conditions_read_pose_joints_outputs_analog_and_codes(write):
    log, _, _ = run(write, """
        version: 1
        steps:
          - move_joint: [20, 10, 40, 0, 30, 0]
          - gpio: {controller: 1, value: 1}
          - if:
              cond: "joint(1) > 19.9 and joint(1) < 20.1 and pose(3) > 0 and controller_output(1) == 1
                     and tool_output(0) == 0 and analog_input(0) == 0 and tool_analog(1) < 3.4
                     and error_code() == 0 and warning_code() == 0 and not object_detected()"
              then: [{log: yes}]
              else: [{log: no}]
        """)
    assert log.messages == ["yes"]


def test_procedures_with_parameters_and_defaults(write):
    log, _, _ = run(write, """
        version: 1
        vars: {n: 0}
        procedures:
          say:
            params: {what: 1, times: 2}
            steps:
              - repeat: {times: "{times}", steps: [{log: "say {what}"}]}
          bump:
            params: [by]
            steps: [{count: {name: n, by: "{by}"}}, {call: {procedure: say, vars: {what: "{n}", times: 1}}}]
        steps:
          - call: say
          - call: {procedure: bump, vars: {by: 5}}
          - call: {procedure: bump, vars: {by: "{n}"}}
        """)
    assert log.messages == ["say 1", "say 1", "say 5", "say 10"]


def test_checkpoint_paths_name_loops_and_procedures(write):
    plan = validate(write("main.yaml", """
        version: 1
        vars: {n: 0}
        procedures:
          pick: {steps: [{log: "x"}, {gripper: open}]}
        steps:
          - repeat: {times: 12, as: i, steps: [{call: pick}]}
          - while: {cond: n < 1, steps: [{count: n}, {call: pick}]}
        """))
    op = [op for op in plan.steps if op.action == "gripper"][2]
    assert P.describe_path(op.trail, op.mark.line, {}) == "main:6 > repeat 3 of 12 > main:6 > pick:4"
    last = plan.steps[-1]
    key = next(k for k in plan.initial if k.startswith("loop@"))
    assert P.describe_path(last.trail, last.mark.line, {key: 2}) == "main:7 > while 2 > main:7 > pick:4"


class Order(Log):
    """Also notes the arm's state when the run reports the stop and when each handler step finishes."""

    def __init__(self, sim_of):
        super().__init__()
        self.sim_of, self.order = sim_of, []

    def stopped(self, index, op, reason, arm_stopped):
        self.order.append(("stopped", index + 1, arm_stopped))

    def message(self, op, text):
        super().message(op, text)
        self.order.append((text, self.sim_of().controller.s.state))


# a controller error the checks before sending cannot foresee: the safety boundary (error 35)
LIMIT = """
    version: 1
    vars: {tries: 0}
    on_error: ON_ERROR
    finally: [{log: finally}]
    setup: {tcp_boundary: [300, -300, 300, -300, 500, 0], fence: on}
    steps:
      - move_line: [250, 0, 200, 180, 0, 0]
      - move_line: {to: ["{100 - tries * 100}", 0, 0, 0, 0, 0], relative: true}
      - log: "done after {tries}"
    """


def test_on_error_runs_on_the_stopped_arm_then_finally_and_the_error_ends_the_run(write):
    sims = []
    log = Order(lambda: sims[-1])
    real = throwaway_sim

    def keep():
        sims.append(real())
        return sims[-1]

    import lite6cli.recipe.simcheck as simcheck  # noqa: F401

    globals()["throwaway_sim"] = keep
    try:
        with pytest.raises(ControllerError) as info:
            run(write, LIMIT.replace("ON_ERROR", "[{log: handled}, {count: tries}, {log: 'tries {tries}'}]"),
                log=log)
    finally:
        globals()["throwaway_sim"] = real
    assert "step 2 of 3" in str(info.value) and "controller error 35" in str(info.value)
    # the arm was stopped (state 4) and reported before the handler ran; then finally; the step never ran
    assert log.order == [("stopped", 2, True), ("handled", 4), ("tries 1", 4), ("finally", 4)]


def test_on_error_resume_continues_from_the_failed_step_with_its_new_values(write):
    log, runner, sim = run(write, LIMIT.replace("ON_ERROR", "[{count: tries}, recover, {set: {fence: off}}, {log: 'retry {tries}'}, resume]"),
                           allow_recover=True)
    assert log.messages == ["retry 1", "done after 1", "finally"]
    assert log.steps == [1, 2, 3] and sim.controller.s.error_code == 0


def test_recover_needs_the_operators_leave(write):
    log = Log()
    with pytest.raises(ControllerError, match="controller error 35"):  # the error stands
        run(write, LIMIT.replace("ON_ERROR", "[recover, resume]"), log=log)
    assert log.notes[0].startswith("on_error failed: recover: clearing an error needs `lite6 run --allow-recover`; "
                                   "the arm is stopped")


def test_input_events_run_between_steps(write):
    def during(sim, runner):
        sim.controller.s.io.controller_inputs = 0b10000  # the door opens during the first move

    log, _, _ = run(write, """
        version: 1
        on:
          - {input: {controller: 4}, value: 1, steps: [{log: door}]}
        steps:
          - move_joint: [10, 10, 40, 0, 30, 0]
          - log: one
          - log: two
        """, during=during)
    assert log.messages == ["door", "one", "two"]  # once: the input stays high


def test_stop_when_ends_at_the_cycle_boundary(write):
    def during(sim, runner):
        if runner.store.get("r.yaml:n") == 2:
            sim.controller.s.io.controller_inputs = 0b100000

    log, runner, _ = run(write, """
        version: 1
        vars: {n: 0}
        stop_when: {input: {controller: 5}, value: 1}
        steps:
          - forever:
              - count: n
              - move_joint: ["{n * 5}", 10, 40, 0, 30, 0]
              - log: "cycle {n} done"
        """, during=during)
    assert log.messages == ["cycle 1 done", "cycle 2 done"] and runner.cycle_stop
    assert runner.stop_state["store"]["r.yaml:n"] == 2


def test_a_rehearsal_leaves_a_loop_whose_condition_never_changes(write):
    log, runner, _ = run(write, "version: 1\nsteps:\n  - until: {cond: controller_input(3) == 1, steps: [{log: x}]}\n",
                         simulated=True)
    assert log.messages == ["x"] * 3
    assert runner.notes == ["r.yaml:3: the until loop was taken 3 times in the rehearsal, then left "
                            "(its condition did not end it)"]


def test_a_straight_line_recipe_compiles_to_its_steps(write):
    plan = validate(write("r.yaml", "version: 1\nsteps:\n  - wait: 1\n  - gripper: open\n"))
    assert plan.code == plan.steps and not plan.initial


BAD = [
    ("steps:\n  - break\n", "r.yaml:3:5: break outside a loop"),
    ("steps:\n  - repeat: {times: 2, steps: [{call: p}]}\nprocedures: {p: {steps: [continue]}}\n",
     "r.yaml:4:26: continue outside a loop"),
    ("steps:\n  - if: {cond: nope == 1, then: []}\n", "r.yaml:3:16: bad expression: unknown name 'nope'"),
    ("steps:\n  - while: {cond: 3 + 4, steps: []}\n", "r.yaml:3:19: cond: '3 + 4' is a number, not a condition"),
    ("steps:\n  - if: {cond: 1, then: []}\n", "r.yaml:3:16: cond: a condition is true or false, got the number 1"),
    ("steps:\n  - if: {cond: controller_input(99), then: []}\n",
     "r.yaml:3:16: bad expression: controller_input(99): the pins are 0 .. 15"),
    ("steps:\n  - if: {cond: 'abs(2) > 1', then: []}\n", "r.yaml:3:17: bad expression: calls are not allowed (abs(...))"),
    ("procedures:\n  p: {steps: [{call: q}]}\n  q: {steps: [{call: p}]}\nsteps:\n  - call: p\n",
     "r.yaml:4:22: procedure 'p' calls itself (p -> q -> p)"),
    ("unattended: true\nsteps:\n  - while: {cond: true, steps: []}\n",
     "r.yaml:4:5: while: this recipe is marked unattended: every loop that ends on a condition needs max: N"),
    ("steps:\n  - resume\n", "r.yaml:3:5: resume belongs in on_error:"),
    ("steps:\n  - call: {procedure: p, vars: {x: 1}}\nprocedures: {p: {params: [y], steps: []}}\n",
     "r.yaml:3:33: procedure 'p' has no parameter 'x'"),
    ("steps:\n  - if: {cond: true}\n", "r.yaml:3:9: if needs 'then'"),
    ("steps:\n  - stop: {exit: 300}\n", "r.yaml:3:18: exit = 300 is outside the allowed range 0 .. 125"),
    ("steps:\n  - read: {input: {controller: 2}}\n", "r.yaml:3:11: read needs 'as'"),
    ("steps:\n  - set_var: {i: 1}\n  - repeat: {times: 2, as: i, steps: []}\n",
     "r.yaml:4:28: as: 'i' is already a var or an outer loop variable"),
]


@pytest.mark.parametrize("body,message", BAD)
def test_every_malformed_construct_is_refused_with_its_place(write, body, message):
    with pytest.raises(RecipeInvalid) as info:
        validate(write("r.yaml", "version: 1\n" + body))
    found = [f"{p.mark}: {p.message}" for p in info.value.problems]
    assert any(f.startswith(message) for f in found), found


def test_every_branch_and_handler_is_checked_at_once(write):
    with pytest.raises(RecipeInvalid) as info:
        validate(write("r.yaml", """
            version: 1
            on_error: [{wait: -1}]
            finally: [{gripper: shut}]
            on: [{input: {controller: 1}, value: 1, steps: [{frob: 1}]}]
            procedures: {p: {steps: [{wait: "{nope}"}]}}
            steps:
              - if: {cond: true, then: [{wait: -2}], else: [{wait: -3}]}
              - while: {cond: false, steps: [{call: p}]}
            """))
    assert [p.mark.line for p in info.value.problems] == [2, 3, 4, 5, 7, 7]


def test_a_bad_recipe_is_refused_by_run_with_exit_2_and_nothing_sent(write, cli, served):
    write("bad.yaml", "version: 1\nsteps:\n  - gpio: {controller: 0, value: 1}\n  - break\n")
    before = served.call(lambda ctl: ctl.cmdnum), served.call(lambda ctl: ctl.s.io.controller_outputs)
    code, out, err = cli("-r", served.target, "run", "bad.yaml")
    assert code == 2 and "bad.yaml:4:5: break outside a loop" in err
    assert (served.call(lambda ctl: ctl.cmdnum), served.call(lambda ctl: ctl.s.io.controller_outputs)) == before


def test_values_a_run_reaches_are_checked_when_the_step_runs(write):
    with pytest.raises(Lite6Error, match="with the values the run reached: wait = -1 must be at least 0"):
        run(write, "version: 1\nvars: {n: 1}\nsteps:\n  - count: {name: n, by: -2}\n  - wait: '{n}'\n")
