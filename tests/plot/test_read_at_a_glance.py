"""Pictures a person reads at a glance, checked on what matplotlib draws (the figure's own artists
and the renderer's text boxes), not on the data handed to it."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from lite6cli.app.reportlog import read_log
from lite6cli.plot import logscene
from lite6cli.plot.draw import figure
from lite6cli.recipe.pathplot import scene as plan_scene
from lite6cli.recipe.simcheck import check
from lite6cli.recipe.validate import load_plan

from ..helpers import ROOT, private_env, run_lite6

pytest.importorskip("matplotlib")

COMMANDED = 120.0  # mm/s
PERIOD = 0.01  # s: the develop stream


def bursty_log(path: Path) -> Path:
    """A log as `lite6 log` writes it of a move at COMMANDED mm/s sampled at 100 Hz on the
    controller's clock, whose frames arrived five at a time, 0.07 ms apart, every 50 ms (a busy
    machine reading a TCP stream), with controller output CO3 and input CI0 switching."""
    titles = ["t [s]", "wall [ISO 8601]", "state", "mode", *(f"j{i} [deg]" for i in range(1, 7)),
              "x [mm]", "y [mm]", "z [mm]", "roll [deg]", "pitch [deg]", "yaw [deg]", "ci [bits]", "co [bits]"]
    rows = [",".join(titles)]
    n = 400
    for k in range(n):
        tc = k * PERIOD
        arrived = 0.05 * (k // 5) + 0.00007 * (k % 5)
        s = min(tc, 3.0)  # moving for 3 s, then standing
        x, y = 200.0 + COMMANDED * s, 0.0
        j = [0.0, 10.0 + 5 * s, 40.0 - 14 * s, 0.0, 30.0, 0.0]  # J3 down to -2: near its -3.5 limit
        ci = 1 if 1.0 <= tc < 2.0 else 0
        co = 8 if tc >= 1.5 else 0
        rows.append(",".join(map(str, [f"{arrived:.6f}", "2026-12-22T00:00:00+00:00", 1, 0, *j,
                                       round(x, 3), y, 200.0, 180.0, 0.0, 0.0, ci, co])))
    path.write_text("\n".join(rows) + "\n")
    return path


def axes_named(fig, start: str):
    return next(ax for ax in fig.axes if ax.get_ylabel().startswith(start))


def test_log_speed_is_on_the_controllers_clock_never_above_the_commanded_speed(tmp_path):
    fig, plt = figure(logscene.scene(read_log(str(bursty_log(tmp_path / "arm.csv"))), "arm.csv"))
    try:
        ax = axes_named(fig, "TCP speed")
        plotted = [v for line in ax.get_lines() for v in line.get_ydata()]
        assert plotted and max(plotted) <= 1.2 * COMMANDED, max(plotted)
        assert max(plotted) >= 0.9 * COMMANDED  # and it does show the move
    finally:
        plt.close(fig)


def test_the_plot_of_a_logged_recipe_run_never_shows_more_than_the_commanded_speed(tmp_path):
    # a real run, logged by `run --log` from the simulator's report stream, then drawn as `lite6 plot`
    recipe = tmp_path / "lines.yaml"
    recipe.write_text("version: 1\nname: lines at 120\nunits: {angles: deg}\nsteps:\n"
                      "  - move_line: {to: {pose: [200, 0, 200, 180, 0, 0]}, speed: 120}\n"
                      "  - move_line: {to: {pose: [300, 0, 200, 180, 0, 0]}, speed: 120}\n"
                      "  - move_line: {to: {pose: [300, 100, 250, 180, 0, 0]}, speed: 120}\n")
    log = tmp_path / "run.csv"
    out = run_lite6(["run", str(recipe), "--log", str(log)], private_env(tmp_path))
    assert out.returncode == 0, out.stderr
    fig, plt = figure(logscene.scene(read_log(str(log)), "run.csv"))
    try:
        plotted = [v for line in axes_named(fig, "TCP speed").get_lines() for v in line.get_ydata()]
        assert plotted and max(plotted) <= 1.2 * COMMANDED, max(plotted)
        assert max(plotted) >= 0.9 * COMMANDED  # and it shows the moves at their speed
    finally:
        plt.close(fig)


def test_io_is_one_step_trace_per_pin_that_changed(tmp_path):
    fig, plt = figure(logscene.scene(read_log(str(bursty_log(tmp_path / "arm.csv"))), "arm.csv"))
    try:
        ax = axes_named(fig, "controller IO")
        assert [t.get_text() for t in ax.get_yticklabels()] == ["CI0", "CO3"]
        assert len(ax.get_lines()) == 2
        # each trace is two levels only: the pin is off or on, read off the picture
        for line in ax.get_lines():
            assert len(set(line.get_ydata())) == 2
    finally:
        plt.close(fig)


def test_joints_are_scaled_to_the_data_with_the_limits_that_are_near(tmp_path):
    fig, plt = figure(logscene.scene(read_log(str(bursty_log(tmp_path / "arm.csv"))), "arm.csv"))
    try:
        ax = axes_named(fig, "joints")
        low, high = ax.get_ylim()
        assert -15 < low < -3.5 and 40 < high < 60, (low, high)  # not the ±360 deg of J1's range
        levels = {round(float(line.get_ydata()[0]), 1) for line in ax.get_lines()
                  if line.get_linestyle() == "--"}
        assert levels == {-3.5}, levels  # J3's limit is near the data; no other is
    finally:
        plt.close(fig)


@pytest.fixture(scope="module")
def pick_and_place():
    plan = load_plan(str(ROOT / "recipes" / "pick_and_place.yaml"))  # an absolute path
    result = check(plan, trace=True)
    assert result.failure is None
    return plan_scene(plan, result, display=str(ROOT / "recipes" / "pick_and_place.yaml"))


def test_recipe_plot_labels_never_overlap_and_one_point_has_one_label(pick_and_place):
    fig, plt = figure(pick_and_place)
    try:
        renderer = fig.canvas.get_renderer()
        labels = [t for ax in fig.axes for t in ax.texts]
        assert len(labels) >= 6
        boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in labels]
        for i, (a, box_a) in enumerate(boxes):
            for b, box_b in boxes[i + 1:]:
                assert not box_a.overlaps(box_b), (a, b)
        for ax in fig.axes:  # events at one point are one label ("gripper open, gripper stop")
            anchors = [tuple(round(v) for v in t.xy) for t in ax.texts]
            assert len(anchors) == len(set(anchors)), anchors
        assert any("gripper open" in t.get_text() and "gripper stop" in t.get_text() for t in labels)
    finally:
        plt.close(fig)


def test_recipe_plot_title_and_legend_say_only_what_is_true(pick_and_place):
    assert str(ROOT) not in pick_and_place.title and "pick_and_place.yaml" in pick_and_place.title
    fig, plt = figure(pick_and_place)
    try:
        legend = [t.get_text() for t in fig.legends[0].get_texts()]
        views = [ax for ax in fig.axes if ax.get_title() in ("top (x-y)", "front (x-z)", "side (y-z)")]

        def reach_in_view(ax) -> bool:
            circle = next(p for p in ax.patches if p.get_label() == "reach (wrist centre)")
            (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
            cx, cy = circle.center
            r = circle.radius
            return any(x0 <= cx + r * math.cos(a) <= x1 and y0 <= cy + r * math.sin(a) <= y1
                       for a in (k * math.pi / 180 for k in range(360)))

        assert ("reach (wrist centre)" in legend) == any(reach_in_view(ax) for ax in views), legend
    finally:
        plt.close(fig)
