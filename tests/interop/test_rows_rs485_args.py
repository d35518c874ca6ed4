"""docs/COVERAGE.md's RS-485 rows with every argument the SDK documents: `target='control_box'`
(`lite6 tool rs485 baud|timeout|send --control-box`), `protocol=` (`--transparent`, `send`'s
default) and set_rs485_data's `min_res_len` (`send --min-reply N`).

Each frame comparison runs the SDK's own XArmAPI body (Base's, past its connection checks) on a
bare command object with non-default values, so a dropped target or protocol shows as a host id
or a parameter type. What the frames cannot show (the rate read before a write, the reply's
length check, what the control box's bus answers) is compared on one simulator, the SDK and
lite6 side by side. `use_503_port` (the SDK's second TCP port, 503) is not offered: lite6 speaks
to the control port only.
"""

from __future__ import annotations

import functools
import inspect
import struct
from types import SimpleNamespace

import pytest

from tests.helpers import private_env
from tests.inprocess import invoke

from .row_cases import Frames, Shown, check_frames, check_shown, sdk_value
from .sdk_frames import capture
from .test_sdk_against_sim import Guarded, Sim, arm, make_ready, sim, wait_until  # noqa: F401 (the SDK on a simulator, as fixtures)
from .test_sdk_commands import ours, same

TGPIO_W16B, TGPIO_R16B = 0x7F, 0x80
RS485_RTU, RS485_AGENT = 124, 241
BOX_HOST = 11
RTU = [0x01, 0x03, 0x00, 0x00, 0x00, 0x02]  # read two holding registers of unit 1
RTU_CRC = RTU + [0xC4, 0x0B]


def _hex(data: list[int]) -> list[str]:
    return [f"{b:02x}" for b in data]


def _fake(cmd) -> SimpleNamespace:
    """Enough of an XArmAPI for Base's RS-485 bodies: the command object, no error, no logging,
    and the helpers they call (Base's own, unwrapped)."""
    from xarm.x3.base import Base

    fake = SimpleNamespace(arm_cmd=cmd, state=0, error_code=0, tgpio_modbus_baud=0, control_box_modbus_baud=0,
                           _ignore_error=False, _ignore_state=False, get_err_warn_code=lambda *a, **k: None,
                           log_api_info=lambda *a, **k: None, _check_code=lambda code, *a, **k: code)
    for name in ("checkset_modbus_baud", "_get_modbus_baudrate_inx", "set_common_param", "get_common_param",
                 "_check_modbus_code"):
        setattr(fake, name, functools.partial(inspect.unwrap(getattr(Base, name)), fake))
    return fake


def _sdk(entry: str, *args, **kwargs):
    """The SDK's `entry` (Base's body, its own choice of register, host id and parameter type)."""
    def call(cmd):
        from xarm.x3.base import Base

        inspect.unwrap(getattr(Base, entry))(_fake(cmd), *args, **kwargs)
    return call


CASES = [
    # the control box's rate: 128 on host 11, the tool's address 0x0A0B
    Frames("get_rs485_baudrate", ("tool", "rs485", "baud", "--control-box"), _sdk("get_rs485_baudrate", target="control_box")),
    # the control box's timeouts: common parameters 24 (Modbus-RTU) and 25 (transparent), an i32
    Frames("set_rs485_timeout", ("tool", "rs485", "timeout", "300", "--control-box"),
           _sdk("set_rs485_timeout", 300, target="control_box")),
    Frames("set_rs485_timeout", ("tool", "rs485", "timeout", "45", "--control-box", "--transparent"),
           _sdk("set_rs485_timeout", 45, target="control_box", protocol="transparent")),
    Frames("set_rs485_timeout", ("tool", "rs485", "timeout", "70", "--transparent"),
           _sdk("set_rs485_timeout", 70, target="robot", protocol="transparent")),
    Frames("get_rs485_timeout", ("tool", "rs485", "timeout", "--control-box"), _sdk("get_rs485_timeout", target="control_box")),
    Frames("get_rs485_timeout", ("tool", "rs485", "timeout", "--control-box", "--transparent"),
           _sdk("get_rs485_timeout", target="control_box", protocol="transparent")),
    Frames("get_rs485_timeout", ("tool", "rs485", "timeout", "--transparent"),
           _sdk("get_rs485_timeout", target="robot", protocol="transparent")),
    # frames on the control box's bus (host 11): Modbus-RTU (124), transparent as typed and with
    # the CRC added (241); min_res_len checks the reply only, so it sends the same
    Frames("set_rs485_data", ("tool", "rs485", "send", "--control-box", "--rtu", "--min-reply", "5", *_hex(RTU)),
           _sdk("set_rs485_data", RTU, min_res_len=5, target="control_box")),
    Frames("set_rs485_data", ("tool", "rs485", "send", "--control-box", "--no-crc", *_hex(RTU_CRC)),
           _sdk("set_rs485_data", RTU_CRC, target="control_box", protocol="transparent")),
    Frames("set_rs485_data", ("tool", "rs485", "send", "--control-box", "--min-reply", "3", *_hex(RTU)),
           _sdk("set_rs485_data", RTU, min_res_len=3, target="control_box", protocol="transparent", auto_crc=True)),
    Frames("set_rs485_data", ("tool", "rs485", "send", "--rtu", "--min-reply", "7", *_hex(RTU)),
           _sdk("set_rs485_data", RTU, min_res_len=7, target="robot")),
]

# the control box's bus away from the tool's while SHOWN runs (the `box_apart` fixture)
BOX = {"box_baud_index": 5, "box_rtu_timeout": 53, "box_tt_timeout": 67,  # 115200 bit/s
       "tool_baud_index": 11, "tool_rtu_timeout": 37, "tool_tt_timeout": 41}


_v = sdk_value  # the SDK entry's value, code 0 asserted


SHOWN = [
    Shown("get_rs485_baudrate", ("tool", "rs485", "baud", "--control-box"), lambda d: d["baud"],
          _v("get_rs485_baudrate", target="control_box")),
    Shown("get_rs485_baudrate", ("tool", "rs485", "baud"), lambda d: d["baud"], _v("get_rs485_baudrate", target="robot")),
    Shown("get_rs485_timeout", ("tool", "rs485", "timeout", "--control-box"), lambda d: d["timeout_ms"],
          _v("get_rs485_timeout", target="control_box")),
    Shown("get_rs485_timeout", ("tool", "rs485", "timeout", "--control-box", "--transparent"), lambda d: d["timeout_ms"],
          _v("get_rs485_timeout", target="control_box", protocol="transparent")),
    Shown("get_rs485_timeout", ("tool", "rs485", "timeout"), lambda d: d["timeout_ms"], _v("get_rs485_timeout")),
]

OWN_TESTS = {
    "set_rs485_baudrate": "test_control_box_baud_reads_then_writes_as_the_sdk_does",
    "set_rs485_data": "test_min_reply_fails_where_min_res_len_does",
}


@pytest.fixture
def box_apart(sim: Sim):  # noqa: F811
    saved = sim.call(lambda c: {k: getattr(c.s.io, k) for k in BOX})
    sim.call(lambda c: [setattr(c.s.io, k, v) for k, v in BOX.items()])
    yield
    sim.call(lambda c: [setattr(c.s.io, k, v) for k, v in saved.items()])


@pytest.mark.parametrize("case", CASES, ids=[f"{c.entry}: {' '.join(c.args)}" for c in CASES])
def test_frames(tmp_path, case):
    check_frames(tmp_path, case)


@pytest.mark.parametrize("case", SHOWN, ids=[f"{c.entry}: {' '.join(c.args)}" for c in SHOWN])
def test_shown(arm: Guarded, sim: Sim, tmp_path, box_apart, case):  # noqa: F811
    check_shown(arm, sim.port, tmp_path, case)


def _lite6(sim: Sim, tmp_path, *args: str, code: int = 0):  # noqa: F811
    result, env = invoke(["-r", f"tcp://127.0.0.1:{sim.port}", *args], private_env(tmp_path))
    assert result.exit_code == code, (result.exit_code, env.stderr.getvalue())
    return env


def _requests(sim: Sim, mark, *registers: int) -> list[tuple[int, bytes]]:  # noqa: F811
    requests, _ = sim.trace.since(mark)
    return [(r[0], r[3]) for r in requests if r[0] in registers]


def test_control_box_baud_writes_what_the_sdk_writes(tmp_path, monkeypatch):
    # set_rs485_baudrate(baud, target='control_box'): the SDK reads the control box's rate index
    # (128, host 11, 0x0A0B) and, when it differs, writes the new index to 0x1A0B on host 11 with
    # no soft reboot after it (the tool's end board alone has one). A dry run has no rate to read,
    # so lite6 writes at once: the write must be the SDK's
    import xarm.x3.base as sdk_base

    from .sdk_frames import _SleeplessTime

    monkeypatch.setattr(sdk_base, "time", _SleeplessTime([]))  # its 0.3 s and 1 s waits
    theirs = capture(_sdk("set_rs485_baudrate", 115200, target="control_box"), replies={TGPIO_R16B: struct.pack(">i", 1)})
    assert theirs[0][6] == TGPIO_R16B and theirs[0][7] == BOX_HOST
    writes = [f for f in theirs if f[6] == TGPIO_W16B]
    assert len(writes) == 1 and writes[0][7] == BOX_HOST
    same(ours(tmp_path, "tool", "rs485", "baud", "115200", "--control-box"), writes)


def test_control_box_baud_reads_then_writes_as_the_sdk_does(arm: Guarded, sim: Sim, tmp_path):  # noqa: F811
    # on one simulator, from 9600 to 115200: the SDK reads the index, writes the new one, reads it
    # again, all on host 11; lite6 the same. The tool's rate stays where it was, both ways.
    make_ready(arm)
    tool_before = arm.get_rs485_baudrate()
    assert arm.set_rs485_baudrate(9600, target="control_box") == 0
    mark = sim.trace.mark()
    assert arm.set_rs485_baudrate(115200, target="control_box") == 0
    theirs = _requests(sim, mark, TGPIO_R16B, TGPIO_W16B)
    assert [r for r, _ in theirs] == [TGPIO_R16B, TGPIO_W16B, TGPIO_R16B], theirs
    assert all(body[0] == BOX_HOST for _, body in theirs), theirs

    assert arm.set_rs485_baudrate(9600, target="control_box") == 0
    mark = sim.trace.mark()
    _lite6(sim, tmp_path, "tool", "rs485", "baud", "115200", "--control-box")
    assert _requests(sim, mark, TGPIO_R16B, TGPIO_W16B) == theirs
    assert arm.get_rs485_baudrate(target="control_box") == (0, 115200)
    assert arm.get_rs485_baudrate() == tool_before

    mark = sim.trace.mark()  # unchanged: one read each, no write
    assert arm.set_rs485_baudrate(115200, target="control_box") == 0
    theirs = _requests(sim, mark, TGPIO_R16B, TGPIO_W16B)
    mark = sim.trace.mark()
    _lite6(sim, tmp_path, "tool", "rs485", "baud", "115200", "--control-box")
    assert _requests(sim, mark, TGPIO_R16B, TGPIO_W16B) == theirs and [r for r, _ in theirs] == [TGPIO_R16B]
    assert arm.set_rs485_baudrate(2000000, target="control_box") == 0


def test_control_box_timeouts_are_kept_apart_from_the_tools(arm: Guarded, sim: Sim, tmp_path):  # noqa: F811
    # what one side sets on the control box's bus the other reads back; the tool's stay as they were
    make_ready(arm)
    tool = (arm.get_rs485_timeout(), arm.get_rs485_timeout(protocol="transparent"))
    assert arm.set_rs485_timeout(250, target="control_box") == 0
    assert "control box RS-485 rtu timeout: 250 ms" in _lite6(sim, tmp_path, "tool", "rs485", "timeout",
                                                               "--control-box").stdout.getvalue()
    _lite6(sim, tmp_path, "tool", "rs485", "timeout", "80", "--control-box", "--transparent")
    assert arm.get_rs485_timeout(target="control_box", protocol="transparent") == (0, 80)
    assert arm.get_rs485_timeout(target="control_box") == (0, 250)
    assert (arm.get_rs485_timeout(), arm.get_rs485_timeout(protocol="transparent")) == tool


def test_min_reply_fails_where_min_res_len_does(arm: Guarded, sim: Sim, tmp_path):  # noqa: F811
    # the tool's device answers a two-register read with 7 bytes (01 03 04 + two words): asked for
    # at least 7, both succeed with the same bytes; asked for 8, the SDK's code is not 0 and lite6
    # exits 4 naming the length; the request is the same frame either way
    from xarm.x3.code import APIState

    make_ready(arm)
    code, reply = arm.set_rs485_data(RTU, min_res_len=7)
    assert code == 0 and len(reply) == 7, (code, reply)
    env = _lite6(sim, tmp_path, "--json", "tool", "rs485", "send", "--rtu", "--min-reply", "7", *_hex(RTU))
    assert env.stdout.getvalue().count(" ".join(_hex(list(reply)))) == 1

    mark = sim.trace.mark()
    assert arm.set_rs485_data(RTU, min_res_len=8)[0] == APIState.MODBUS_ERR_LENG
    theirs = _requests(sim, mark, RS485_RTU)
    mark = sim.trace.mark()
    err = _lite6(sim, tmp_path, "tool", "rs485", "send", "--rtu", "--min-reply", "8", *_hex(RTU), code=4).stderr.getvalue()
    assert "replied 7 byte(s), fewer than the 8 expected" in err, err
    assert _requests(sim, mark, RS485_RTU) == theirs and len(theirs) == 1
    assert arm.error_code == 0  # a short reply is no controller error


@pytest.mark.parametrize("protocol,flags", [("modbus_rtu", ("--rtu",)), ("transparent", ("--no-crc",))])
def test_nothing_on_the_control_box_bus_is_error_111_both_ways(arm: Guarded, sim: Sim, tmp_path, protocol, flags):  # noqa: F811
    # nothing attached to the control box's RS-485: the controller raises 111 (100 + its host id,
    # the code the SDK looks for there) and the SDK returns a code that is not 0 with no bytes;
    # lite6 exits 4 naming the error; both sent one frame to host 11
    make_ready(arm)
    data = RTU if protocol == "modbus_rtu" else RTU_CRC
    register = RS485_RTU if protocol == "modbus_rtu" else RS485_AGENT
    mark = sim.trace.mark()
    code, reply = arm.set_rs485_data(data, target="control_box", protocol=protocol)
    assert code != 0 and list(reply) == [] and arm.error_code == 111, (code, reply, arm.error_code)
    theirs = _requests(sim, mark, register)
    assert len(theirs) == 1 and theirs[0][1][0] == BOX_HOST

    make_ready(arm)
    mark = sim.trace.mark()
    err = _lite6(sim, tmp_path, "tool", "rs485", "send", "--control-box", *flags, *_hex(data), code=4).stderr.getvalue()
    assert "no reply from the control box's RS-485 device" in err and "error 111" in err, err
    assert _requests(sim, mark, register) == theirs
    assert sim.call(lambda c: c.s.error_code) == 111
    assert wait_until(lambda: arm.error_code == 111, 2.0)  # the SDK's report shows it, then clears it
    make_ready(arm)
