"""The Python API's read-compare-write (docs/API.md §9): `Arm.set` and `Arm.apply` write only
what differs (the registers sent, recorded), check=True writes nothing, `Arm.facts`, a serial
checked on connect, and `check_recipe` rehearsing without moving the arm."""

from __future__ import annotations

import pytest

import lite6cli as lite6

from ..helpers import ROOT, private_env
from .test_api import sent

CELL = {"tcp-offset": [0, 0, 60, 0, 0, 0], "tcp-load": [0.5, 0, 0, 30], "fence": "off",
        "reduced-mode": False, "collision-sensitivity": 2}


@pytest.fixture
def arm(tmp_path):
    with lite6.connect("sim://api-apply", environ=private_env(tmp_path, sim_speed=50)) as a:
        yield a


def writes(names: list[str]) -> list[str]:
    return [n for n in names if n.startswith("set_")]


def test_apply_writes_what_differs_then_nothing(arm, monkeypatch) -> None:
    names = sent(arm, monkeypatch)
    preview = arm.apply(CELL, check=True)
    assert preview["check"] is True and preview["changed"] is True and writes(names) == []
    first = arm.apply(CELL)
    assert [s["set"] for s in first["settings"] if s["changed"]] == ["tcp-offset", "tcp-load", "collision-sensitivity"]
    assert writes(names) == ["set_tcp_offset", "set_state", "set_load_param", "set_collis_sens", "set_state"]
    names.clear()
    assert arm.apply(CELL)["changed"] is False and writes(names) == []
    assert arm.set("tcp-offset", 0, 0, 60, 0, 0, 0) is False and writes(names) == []
    assert arm.set("tcp-offset", 0, 0, 61, 0, 0, 0) is True and "set_tcp_offset" in writes(names)
    facts = arm.facts()
    assert facts["tcp_offset"] == [0, 0, 61, 0, 0, 0] and facts["settings"]["collision-sensitivity"] == [2]


def test_a_bad_configuration_is_refused_whole_nothing_sent(arm, monkeypatch) -> None:
    names = sent(arm, monkeypatch)
    with pytest.raises(lite6.UsageError, match=r"unknown setting 'tcp-ofset' \(did you mean 'tcp-offset'\?\)"):
        arm.apply({"tcp-offset": [0, 0, 1, 0, 0, 0], "tcp-ofset": [0, 0, 2, 0, 0, 0]})
    with pytest.raises(lite6.UsageError, match="X = 900 is outside"):
        arm.apply({"tcp-offset": [900, 0, 0, 0, 0, 0]})
    assert names == []


def test_connect_checks_the_serial(tmp_path) -> None:
    env = private_env(tmp_path)
    with lite6.connect("sim://api-serial", environ=env) as a:
        serial = a.facts()["serial"]
    with lite6.connect("sim://api-serial", environ=env, serial=serial) as a:
        assert a.facts()["serial"] == serial
    with pytest.raises(lite6.ConnectionLost, match="has serial .* serial= expects LI1006NOTTHIS"):
        lite6.connect("sim://api-serial", environ=env, serial="LI1006NOTTHIS")


def test_check_recipe_rehearses_and_the_arm_stays(arm) -> None:
    before = list(arm.joints)
    result = lite6.check_recipe(ROOT / "recipes/pick_and_place.yaml", arm)
    assert result["valid"] is True and result["steps"] > 0 and result["total"] > 0
    assert len(result["end"]["pose"]) == 6 and list(arm.joints) == before
