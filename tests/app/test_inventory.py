"""The inventory of arms (Ansible's YAML inventory format): hosts, groups, children, vars."""

from __future__ import annotations

from pathlib import Path

import pytest

from lite6cli.app.inventory import inventory_path, load, lookup
from lite6cli.errors import BadInput
from lite6cli.sim.store import ARM_SN, serials_for

LAB = """
all:
  vars:
    lite6_payload: 0.1
    site: lab
  hosts:
    solo:
      ansible_host: 192.0.2.7
  children:
    cell:
      vars:
        lite6_payload: 0.5
      hosts:
        left:
          ansible_host: 127.0.0.1
          lite6_target: sim://left
          lite6_serial: LI1006S1234567
        right:
          ansible_host: 127.0.0.1
          lite6_port: 2602
      children:
        spare:
          hosts:
            third:
              lite6_target: tcp://127.0.0.1:2702
              lite6_payload: 0.9
"""


def write(tmp_path: Path, text: str) -> str:
    path = tmp_path / "inventory.yaml"
    path.write_text(text)
    return str(path)


def test_hosts_groups_children_and_vars(tmp_path: Path) -> None:
    inv = load(write(tmp_path, LAB))
    assert list(inv.hosts) == ["solo", "left", "right", "third"]
    assert inv.groups["all"] == ["solo", "left", "right", "third"]
    assert inv.groups["cell"] == ["left", "right", "third"]  # children's hosts belong to the parent
    assert inv.groups["spare"] == ["third"]
    left, right, third, solo = (inv.hosts[n] for n in ("left", "right", "third", "solo"))
    assert left.target == "sim://left"  # lite6_target wins over ansible_host
    assert right.target == "tcp://127.0.0.1:2602"
    assert solo.target == "tcp://192.0.2.7:502"
    assert left.serial == "LI1006S1234567" and right.serial is None
    # all's vars under the group's under the host's own
    assert solo.vars["lite6_payload"] == 0.1 and left.vars["lite6_payload"] == 0.5
    assert third.vars["lite6_payload"] == 0.9 and third.vars["site"] == "lab"
    assert [h.name for h in inv.select("@cell")] == ["left", "right", "third"]
    assert [h.name for h in inv.select("@all")] == ["solo", "left", "right", "third"]


@pytest.mark.parametrize("text, says", [
    ("all: [1, 2]", "must be a mapping of hosts"),
    ("all:\n  hosts:\n    a:\n      lite6_target: ftp://x\n", "unknown target scheme"),
    ("all:\n  hosts:\n    a:\n      lite6_serial: 12\n", "lite6_serial must be"),
    ("all:\n  host:\n    a:\n", "not host"),
    ("all: {hosts: {a: {x: 1}}\n", "inventory"),
])
def test_a_bad_inventory_is_refused_naming_it(tmp_path: Path, text: str, says: str) -> None:
    with pytest.raises(BadInput, match=says):
        load(write(tmp_path, text))


def test_unknown_names_say_what_exists(tmp_path: Path) -> None:
    inv = load(write(tmp_path, LAB))
    with pytest.raises(BadInput) as exc:
        inv.select("@cel")
    assert "no group 'cel'" in str(exc.value) and "cell" in (exc.value.hint or "")
    with pytest.raises(BadInput, match="no host 'lefty'"):
        inv.select("lefty")


def test_where_the_inventory_comes_from(tmp_path: Path) -> None:
    environ = {"XDG_CONFIG_HOME": str(tmp_path / "config")}
    assert inventory_path(None, environ) is None
    default = tmp_path / "config" / "lite6" / "inventory.yaml"
    default.parent.mkdir(parents=True)
    default.write_text(LAB)
    assert inventory_path(None, environ) == str(default)
    assert inventory_path(None, {**environ, "LITE6_INVENTORY": "/x.yaml"}) == "/x.yaml"
    assert inventory_path("/y.yaml", {**environ, "LITE6_INVENTORY": "/x.yaml"}) == "/y.yaml"
    # -r NAME through it; a spelled-out target never reads it
    assert lookup("left", None, environ, {}).target == "sim://left"
    assert lookup(None, None, {**environ, "LITE6_ROBOT": "right"}, {}).name == "right"
    assert lookup("sim://left", None, {**environ, "LITE6_INVENTORY": "/missing.yaml"}, {}) is None
    assert lookup("tcp://127.0.0.1:2602", "/missing.yaml", environ, {}) is None


def test_each_simulated_arm_has_a_serial_of_its_own() -> None:
    assert serials_for("default")[0] == ARM_SN == serials_for(":502")[0]
    others = {serials_for(k)[0] for k in ("left", "right", ":2602", ":2603")}
    assert len(others) == 4 and ARM_SN not in others
    assert all(len(s) == len(ARM_SN) and s.startswith("LI1006") for s in others)
    assert serials_for("left") == serials_for("left")  # stable across restarts
