"""A saved state is checked field by field (sim/store.py): any bad one sets the file aside."""

from __future__ import annotations

import json
import os

import pytest

from lite6cli.sim.embedded import open_state
from lite6cli.sim.store import SimState, StateFileError, save_state, state_from_json, state_text


def test_a_saved_state_reads_back_equal():
    s = SimState(joints=(0.1, -0.2, 0.3, 0, 0.5, -1.0), trajectories={"a.traj": [[0.0] * 6]})
    assert state_from_json(json.loads(state_text(s))) == s


@pytest.mark.parametrize("data,where", [
    ({"joints": "abc"}, "joints"), ({"joints": [1e400] * 6}, "joints"), ({"joints": [0] * 5}, "joints"),
    ({"joints": [0, 0, 0, 0, 0, 99]}, "joints"), ({"mode": "x"}, "mode"), ({"state": 9}, "state"),
    ({"enabled": True}, "enabled"), ({"sim_time": -1}, "sim_time"),
    ({"settings": {"tcp_jerk": -1}}, "settings.tcp_jerk"), ({"settings": []}, "settings"),
    ({"settings": {"common_params": {"1": "zz"}}}, "settings.common_params"),
    ({"io": {"tool_analog": [1, 99999]}}, "io.tool_analog"), ({"io": {"controller_outputs": 1 << 20}}, "io"),
    ({"trajectories": {"t": [[0, 0]]}}, "trajectories.t"), ({"recording": "x"}, "recording"),
    ([], "the state"),
])
def test_every_field_is_checked(data, where):
    with pytest.raises(StateFileError, match=where.replace(".", r"\.")):
        state_from_json(data)


def test_unknown_fields_are_ignored_and_missing_ones_default():
    assert state_from_json({"future": 1, "joints": [0.5, 0, 0, 0, 0, 0]}).joints[0] == 0.5


@pytest.mark.parametrize("text", ['{"joints": "abc"}', "{not json", '{"joints": [1e400, 0, 0, 0, 0, 0]}'])
def test_a_bad_file_is_set_aside_and_a_fresh_arm_starts(tmp_path, text):
    path = tmp_path / "default.json"
    path.write_text(text)
    warnings: list[str] = []
    assert open_state(path, warnings.append) == SimState()
    assert len(warnings) == 1 and "set aside" in warnings[0]
    aside = list(tmp_path.glob("default.json.bad-*"))
    assert len(aside) == 1 and aside[0].read_text() == text and not path.exists()


def test_temporaries_of_an_interrupted_save_are_removed(tmp_path):
    path = tmp_path / "default.json"
    save_state(SimState(), path)
    old, new = tmp_path / ".default.json.abc.tmp", tmp_path / ".default.json.def.tmp"
    old.write_text("{")
    new.write_text("{")  # a save in progress now: left alone
    os.utime(old, (1, 1))
    open_state(path, lambda m: None)
    assert not old.exists() and new.exists()


def test_every_field_of_the_state_has_a_rule():
    """A field added to SimState (or its settings and IO) must be readable back: each field,
    as saved, passes its check (a new field without a rule would set every saved arm aside)."""
    import dataclasses

    from lite6cli.sim import store

    for klass, prefix in ((store.SimState, ""), (store.Settings, "settings."), (store.IOState, "io.")):
        for f in dataclasses.fields(klass):
            default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
            if dataclasses.is_dataclass(default):
                continue  # the nested records are walked in their own right
            saved = json.loads(json.dumps(default))
            store._check(prefix, f.name, default, saved)  # raises StateFileError without a rule
