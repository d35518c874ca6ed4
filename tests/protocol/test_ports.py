"""The port shift: report and admin ports follow the control port (docs/PROTOCOL.md §1, §14)."""

from __future__ import annotations

from lite6cli.client.targets import parse_target
from lite6cli.protocol.ports import CONTROL_PORT, shifted


def test_report_ports_shift_with_the_control_port():
    p = shifted(parse_target("tcp://127.0.0.1:10502").port)
    assert (p["normal"], p["rich"], p["develop"]) == (40001, 40002, 40003)


def test_an_arm_on_the_standard_control_port_has_the_documented_ports():
    assert shifted(CONTROL_PORT) == {"normal": 30001, "rich": 30002, "develop": 30003, "gcode": 504,
                                     "studio": 18333, "admin": 30010}


def test_the_admin_port_moves_with_the_others():
    assert shifted(1502)["admin"] == 31010
    assert shifted(10502)["admin"] - shifted(10502)["develop"] == 30010 - 30003
