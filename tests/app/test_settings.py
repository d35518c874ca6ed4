"""The settings table takes values as typed: command-line words and YAML values give the same frame."""

from __future__ import annotations

import math

import pytest

from lite6cli.app.settings import SETTINGS
from lite6cli.app.values import DEGREES, RADIANS
from lite6cli.errors import BadInput


@pytest.mark.parametrize("what, words, typed", [
    ("tcp-offset", ["0", "0", "60", "0", "0", "90"], [0, 0, 60.0, 0, 0, 90]),
    ("tcp-load", ["0.3", "0", "0", "30"], [0.3, 0, 0, 30]),
    ("collision-sensitivity", ["3"], [3]),
    ("fence", ["on"], [True]),
    ("fence", ["off"], [False]),
    ("tool-model", ["lite-gripper"], ["lite-gripper"]),
    ("tool-model", ["box", "10", "20", "30", "0", "0", "5"], ["box", 10, 20, 30, 0, 0, 5]),
    ("joint-max-acc", ["100"], [100.0]),
])
def test_words_and_typed_values_build_the_same_call(what, words, typed):
    assert SETTINGS[what].build(DEGREES, words) == SETTINGS[what].build(DEGREES, typed)


def test_angles_follow_the_units_value():
    _, deg = SETTINGS["world-offset"].build(DEGREES, [0, 0, 0, 0, 0, 90])
    _, rad = SETTINGS["world-offset"].build(RADIANS, [0, 0, 0, 0, 0, math.pi / 2])
    assert deg["offset"] == pytest.approx(rad["offset"])


@pytest.mark.parametrize("what, values, message", [
    ("collision-sensitivity", [9], "N = 9 is outside the allowed range 0 .. 5"),
    ("collision-sensitivity", ["x"], "N = 'x' is not a number"),
    ("tcp-jerk", [True], "MM/S3 = 'on' is not a number"),
    ("tcp-load", [0.3, 0, 0], "expected 4 value(s): MASS CX CY CZ"),
    ("fence", [1.5], "expected on or off"),
    ("tool-model", [7], "unknown tool model 7"),
])
def test_bad_values_are_refused_with_the_same_words_for_both_front_ends(what, values, message):
    with pytest.raises(BadInput) as info:
        SETTINGS[what].build(DEGREES, values)
    assert str(info.value) == message
