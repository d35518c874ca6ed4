"""docs/COVERAGE.md's vacuum gripper rows, every argument the SDK documents: set_vacuum_gripper(on,
wait, timeout, delay_sec, sync, hardware_version) and get_vacuum_gripper(hardware_version).

The SDK side is the SDK's own body (xarm/x3/gpio.py, past its connection checks) on its bare command
object, called with non-default values (hardware version 2: the contact pins TO3/TO4 and TI3, a
delay, sync=False), so a dropped or misrouted argument shows as a byte. get_vacuum_gripper reads the
tool outputs first and the inputs only when suction is on: the command object is told the outputs
read "on" (its frames are its own either way), and the case with suction off, where the SDK sends
only the first read, is `contains`. The wait (wait=True, timeout), which a dry run does not poll, is
compared on one simulator with the SDK's XArmAPI (a test of its own).
"""

from __future__ import annotations

import inspect
import json
from types import MethodType, SimpleNamespace
from typing import Any

import pytest

from lite6cli.protocol import toolio
from tests.helpers import private_env
from tests.inprocess import invoke

from .row_cases import Frames, check_frames
from .test_sdk_against_sim import Guarded, Sim, arm, make_ready, sim  # noqa: F401 (the SDK on a simulator, as fixtures)

_BODIES = ("set_vacuum_gripper", "get_vacuum_gripper", "set_tgpio_digital", "get_tgpio_digital",
           "get_tgpio_output_digital")


class _Told:
    """The SDK's command object, whose read of the output word (0x0A18) is answered `outputs`."""

    def __init__(self, cmd: Any, outputs: int) -> None:
        self._cmd, self._outputs = cmd, outputs

    def __getattr__(self, name: str) -> Any:
        return getattr(self._cmd, name)

    def tgpio_addr_r16(self, addr: int, *args: Any, **kw: Any) -> Any:
        ret = self._cmd.tgpio_addr_r16(addr, *args, **kw)
        return [ret[0], self._outputs] if addr == toolio.TOOL_OUT_READBACK_ADDR else ret


def sdk(cmd: Any, outputs: int = 0) -> Any:
    """The SDK's GPIO bodies bound to a stand-in arm (firmware new enough for sync) on `cmd`."""
    from xarm.x3.gpio import GPIO

    me = SimpleNamespace(arm_cmd=_Told(cmd, outputs), log_api_info=lambda *a, **k: None,
                         version_is_ge=lambda *v: True, check_is_simulation_robot=lambda: False,
                         tgpio_state={"digital": [-1] * 5}, connected=True, state=2)
    for name in _BODIES:
        setattr(me, name, MethodType(inspect.unwrap(getattr(GPIO, name)), me))
    return me


def _on(*versions: int) -> int:
    """The 0x0A18 word with each version's vacuum on (its outputs at on's levels)."""
    word = 0
    for v in versions:
        for pin, level in zip(toolio.VACUUM_OUTPUTS[v], toolio.GRIPPER_OUTPUTS["on"]):
            word |= toolio.TOOL_OUTPUT_BITS[pin] if level else 0
    return word


HW2 = ("--hardware-version", "2")

CASES = [
    # set_vacuum_gripper: the contact pins, with the motion, at once, delayed; version 1 said outright
    Frames("set_vacuum_gripper", ("vacuum", "on", *HW2),
           lambda c: sdk(c).set_vacuum_gripper(True, wait=False, hardware_version=2)),
    Frames("set_vacuum_gripper", ("vacuum", "off", *HW2),
           lambda c: sdk(c).set_vacuum_gripper(False, wait=False, hardware_version=2)),
    Frames("set_vacuum_gripper", ("vacuum", "on", "--now", *HW2),
           lambda c: sdk(c).set_vacuum_gripper(True, wait=False, sync=False, hardware_version=2)),
    Frames("set_vacuum_gripper", ("vacuum", "off", "--delay", "1.5", *HW2),
           lambda c: sdk(c).set_vacuum_gripper(False, wait=False, delay_sec=1.5, hardware_version=2)),
    Frames("set_vacuum_gripper", ("vacuum", "on", "--delay", "0.25", "--hardware-version", "1"),
           lambda c: sdk(c).set_vacuum_gripper(True, wait=False, delay_sec=0.25, hardware_version=1)),
    Frames("set_vacuum_gripper", ("vacuum", "off", "--now"),
           lambda c: sdk(c).set_vacuum_gripper(False, wait=False, sync=False)),
    # get_vacuum_gripper (XArmAPI's, check_on=True): the outputs, then the inputs, in the SDK's order
    Frames("get_vacuum_gripper", ("vacuum", "status", *HW2),
           lambda c: sdk(c, _on(2)).get_vacuum_gripper(hardware_version=2, check_on=True)),
    Frames("get_vacuum_gripper", ("vacuum", "status"),
           lambda c: sdk(c, _on(1)).get_vacuum_gripper(hardware_version=1, check_on=True)),
    # suction off: the SDK stops after the outputs; lite6 still reads the sensor (object_held)
    Frames("get_vacuum_gripper", ("vacuum", "status", *HW2),
           lambda c: sdk(c, _on(1)).get_vacuum_gripper(hardware_version=2, check_on=True), "contains"),
]

OWN_TESTS = {
    "set_vacuum_gripper": "test_wait_and_state_of_the_contact_pin_vacuum_are_the_sdks",
}


@pytest.mark.parametrize("case", CASES, ids=[f"{c.entry}: {' '.join(c.args)}" for c in CASES])
def test_frames(tmp_path, case):
    check_frames(tmp_path, case)


def test_the_stand_in_runs_the_sdks_bodies_not_a_copy():
    # a case that passed because the stand-in wrote the frames itself would prove nothing
    from xarm.x3.gpio import GPIO

    me = sdk(object())
    for name in _BODIES:
        assert getattr(me, name).__func__ is inspect.unwrap(getattr(GPIO, name))
    assert "hardware_version" in inspect.signature(GPIO.set_vacuum_gripper).parameters


def _lite6(port: int, tmp_path, *args: str) -> tuple[int, Any]:
    result, env = invoke(["-r", f"tcp://127.0.0.1:{port}", "--json", *args], private_env(tmp_path))
    out = env.stdout.getvalue()
    return result.exit_code, json.loads(out) if out.strip() else env.stderr.getvalue()


def test_wait_and_state_of_the_contact_pin_vacuum_are_the_sdks(arm: Guarded, sim: Sim, tmp_path):  # noqa: F811
    # on one simulator: the SDK's set_vacuum_gripper(wait=True, timeout, hardware_version=2) and
    # get_vacuum_gripper(hardware_version=2) against lite6's --wait/--wait-timeout and status
    make_ready(arm)
    sim.admin({"set": {"object_present": 0}})
    assert arm.set_vacuum_gripper(True, wait=True, timeout=0.3, hardware_version=2) == 41  # nothing there
    code, status = _lite6(sim.port, tmp_path, "vacuum", "status", *HW2)
    assert code == 0 and (status["suction"], status["object_held"]) == (True, False)
    assert arm.get_vacuum_gripper(hardware_version=2) == (0, 0)
    code, err = _lite6(sim.port, tmp_path, "vacuum", "on", *HW2, "--wait", "--wait-timeout", "0.3")
    assert code == 4 and "TI3" in str(err)  # lite6 times out alike
    sim.admin({"set": {"object_present": 1}})
    assert arm.get_vacuum_gripper(hardware_version=2) == (0, 1)
    assert _lite6(sim.port, tmp_path, "vacuum", "status", *HW2)[1]["object_held"] is True
    assert arm.get_vacuum_gripper(hardware_version=1) == (0, -1)  # TO0/TO1 are off
    assert _lite6(sim.port, tmp_path, "vacuum", "status")[1]["suction"] is False
    assert _lite6(sim.port, tmp_path, "vacuum", "on", *HW2, "--wait", "--wait-timeout", "1")[0] == 0
    assert _lite6(sim.port, tmp_path, "vacuum", "off", *HW2, "--wait", "--wait-timeout", "1")[0] == 0
    assert arm.get_vacuum_gripper(hardware_version=2) == (0, -1)  # off, as lite6 left it
    assert arm.set_vacuum_gripper(True, wait=True, timeout=1, hardware_version=2) == 0
    assert _lite6(sim.port, tmp_path, "vacuum", "status", *HW2)[1] == {
        "suction": True, "object_held": True, "outputs": [1, 0], "hardware_version": 2}
    assert arm.set_vacuum_gripper(False, wait=True, timeout=1, hardware_version=2) == 0
    sim.admin({"set": {"object_present": 0}})
