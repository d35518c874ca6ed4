"""`lite6 vacuum on|off|status --hardware-version 2`: the contact-pin vacuum gripper (TO3/TO4,
sensor TI3) on a served simulator, beside the plugged-in one (TO0/TO1, TI0)."""

from __future__ import annotations

import json
import time

from lite6cli.protocol import toolio

TO = toolio.TOOL_OUTPUT_BITS  # TO0, TO1, TO2, TO3, TO4 in the 0x0A15/0x0A18 word


def _outputs(served) -> int:
    return served.call(lambda c: c.s.io.tool_outputs)


def _status(lite6, t: str, *extra: str) -> dict:
    r = lite6("-r", t, "--json", "vacuum", "status", *extra)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def _until(pred, timeout: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout
    while not pred():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.02)
    return True


def test_the_contact_pin_vacuum_switches_to3_to4_and_senses_on_ti3(lite6, served):
    t = served.target
    assert lite6("-r", t, "enable").returncode == 0
    r = lite6("-r", t, "vacuum", "on", "--hardware-version", "2", "--wait", "--wait-timeout", "0.3")
    assert r.returncode == 4 and "TI3" in r.stderr  # nothing under the cup
    assert _outputs(served) == TO[3]  # TO3 on, TO4 off; TO0/TO1 untouched
    assert _status(lite6, t, "--hardware-version", "2") == {
        "suction": True, "object_held": False, "outputs": [1, 0], "hardware_version": 2}
    assert lite6("sim", "object", "on", "--target", t).returncode == 0
    r = lite6("-r", t, "vacuum", "on", "--hardware-version", "2", "--wait")
    assert r.returncode == 0, r.stderr
    assert _status(lite6, t, "--hardware-version", "2")["object_held"] is True
    # the plugged-in vacuum's outputs are off and its sensor (TI0) reads nothing
    assert _status(lite6, t) == {"suction": False, "object_held": False, "outputs": [0, 0], "hardware_version": 1}
    assert json.loads(lite6("-r", t, "--json", "gpio", "tool", "get").stdout)["inputs"][0] == 0
    r = lite6("-r", t, "vacuum", "off", "--hardware-version", "2", "--wait")
    assert r.returncode == 0, r.stderr  # TI3 reads released once TO3 is off
    assert _outputs(served) == TO[4]
    assert _status(lite6, t, "--hardware-version", "2")["suction"] is False


def test_a_delayed_switch_of_the_contact_pins_fires_later(lite6, served):
    t = served.target  # 50x: 5 simulated seconds are 0.1 s
    r = lite6("-r", t, "--json", "vacuum", "on", "--hardware-version", "2", "--delay", "5")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["hardware_version"] == 2
    assert _until(lambda: _outputs(served) == TO[3])


def test_check_reads_the_versions_outputs_and_sends_nothing(lite6, served):
    t = served.target
    r = lite6("-r", t, "--json", "vacuum", "on", "--hardware-version", "2", "--check")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert (doc["before"], doc["after"], doc["changed"]) == ({"TO3": 0, "TO4": 0}, {"TO3": 1, "TO4": 0}, True)
    assert _outputs(served) == 0


def test_a_version_other_than_1_or_2_is_refused_before_anything_is_sent(lite6, served):
    t = served.target
    for args in (("vacuum", "on", "--hardware-version", "3"), ("vacuum", "status", "--hardware-version", "0"),
                 ("vacuum", "off", "--hardware-version", "two")):
        r = lite6("-r", t, *args)
        assert r.returncode == 2 and "--hardware-version" in r.stderr, (args, r.stderr)
    assert _outputs(served) == 0


def test_a_recipes_vacuum_step_takes_the_hardware_version(lite6, served, tmp_path):
    t = served.target
    recipe = tmp_path / "contact.yaml"
    recipe.write_text("version: 1\nname: contact-pin vacuum\nsteps:\n"
                      "  - vacuum: {state: on, wait: true, timeout: 2, hardware_version: 2}\n")
    assert lite6("-r", t, "enable").returncode == 0
    assert lite6("sim", "object", "on", "--target", t).returncode == 0
    r = lite6("-r", t, "run", str(recipe))
    assert r.returncode == 0, r.stderr
    assert _outputs(served) == TO[3]  # TO3 on, TO4 off, and TI3 read the object
    assert lite6("sim", "object", "off", "--target", t).returncode == 0
    r = lite6("-r", t, "run", str(recipe))
    assert r.returncode == 4 and "TI3" in r.stderr, r.stderr
