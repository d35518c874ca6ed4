"""Recipes that would run or expand without end are bounded: on_error's `resume` at one step
(max_resumes:, recipes/README.md) and repeat counts checked before the body is expanded."""

from __future__ import annotations

import tracemalloc

import pytest

from lite6cli.recipe.model import RecipeInvalid
from lite6cli.recipe.runner import Options, Runner
from lite6cli.recipe.simcheck import check, connect, sleep, throwaway_sim, wait_motion
from lite6cli.recipe.validate import MAX_WORK, validate

from .test_control import Log

# a line move the controller refuses (error 21: no IK) from the arm at joints 0
FAILING = """
    version: 1
    unattended: true
    HEAD
    on_error: [{log: "handled"}, resume]
    steps:
      - move_joint: {to: [0, 0, 0, 0, 0, 0]}
      - move_line: {to: [1, 0, 154.2, 180, 0, 0]}
      - log: "after"
    """


def run(write, head: str = "") -> tuple[Log, BaseException | None]:
    plan = validate(write("r.yaml", FAILING.replace("HEAD", head)))
    sim = throwaway_sim()
    log = Log()
    runner = Runner(connect(sim), plan, log, Options(allow_recover=True),
                    wait=lambda on_poll: wait_motion(sim, runner.arm, on_poll), clock=lambda: sim.now,
                    sleep=lambda seconds: sleep(sim, seconds))
    try:
        runner.run()
    except Exception as exc:  # noqa: BLE001 - the error that stands is what is tested
        return log, exc
    return log, None


@pytest.mark.parametrize("head, tries", [("", 3), ("max_resumes: 1", 1), ("max_resumes: 5", 5)])
def test_resume_at_a_step_that_always_fails_stops_after_max_resumes(write, head, tries):
    log, error = run(write, head)
    assert error is not None, "the run ended as if the recipe had finished"
    assert getattr(error, "exit_code", None) == 4
    assert f"max_resumes: {tries}" in str(error) and "the error stands" in str(error)
    assert log.messages.count("handled") == tries + 1  # on_error ran each time, the last did not resume
    assert "after" not in log.messages


def test_recipe_check_reports_the_step_that_resume_cannot_get_past(write):
    plan = validate(write("r.yaml", FAILING.replace("HEAD", "")))
    result = check(plan)
    assert result.failure is not None and result.failed_step == 1


def test_max_resumes_is_checked(write):
    with pytest.raises(RecipeInvalid) as info:
        validate(write("r.yaml", FAILING.replace("HEAD", "max_resumes: 1e6")))
    assert "max_resumes = 1000000 is outside the allowed range 0 .. 1000" in str(info.value.problems)


HUGE = {
    "times: 1e15": """
        version: 1
        steps:
          - repeat: {times: 1e15, steps: [{wait: 0.1}]}
        """,
    "1e6 x 1e6": """
        version: 1
        steps:
          - repeat:
              times: 1000000
              steps:
                - repeat: {times: 1000000, steps: [{wait: 0.1}]}
        """,
    "1e5 x 1e5 in a call-free body": """
        version: 1
        steps:
          - log: "first"
          - repeat:
              times: 100000
              steps:
                - log: "a"
                - repeat: {times: 100000, steps: [{log: "b"}]}
        """,
}


@pytest.mark.parametrize("name", HUGE)
def test_huge_repeats_are_refused_before_expanding(write, name):
    path = write("huge.yaml", HUGE[name])
    tracemalloc.start()
    try:
        with pytest.raises(RecipeInvalid) as info:
            validate(path)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    (problem,) = info.value.problems
    outer = next(i for i, text in enumerate(HUGE[name].strip().splitlines(), 1) if "repeat" in text)
    assert problem.mark.line == outer  # the outer repeat is refused: nothing of it was expanded
    assert "rounds" in problem.message and f"more than the {MAX_WORK:,}" in problem.message
    assert "refused before expanding" in problem.message
    assert peak < 50 << 20, peak  # memory, not time: the time is tests/bench/bench_recipe_bounds.py's


def test_a_large_repeat_within_the_limit_still_expands(write):
    plan = validate(write("ok.yaml", """
        version: 1
        steps:
          - repeat: {times: 1000, steps: [{log: "a"}, {log: "b"}]}
        """))
    assert len(plan.steps) == 2000
