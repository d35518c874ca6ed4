"""The simulated Modbus-RTU device on the tool's RS-485 (sim/modbus_device.py), over the wire."""

from __future__ import annotations

import json

import pytest

from lite6cli.protocol import modbus_rtu as M
from lite6cli.sim.admin import handle
from lite6cli.sim.store import SimState, state_from_json

from .wire import Wire


def rtu(w: Wire, frame: bytes) -> bytes:
    p = w("rs485_rtu", host_id=9, rtu_frame=frame)
    assert p["host_id"] == 9
    return bytes(p["rtu_reply"])


def transparent(w: Wire, frame: bytes) -> bytes:
    return bytes(w("rs485_agent", host_id=9, data=frame)["data"])


def test_reads_and_writes_of_each_table():
    w = Wire()
    assert rtu(w, M.read_request(1, M.READ_INPUT, 0, 3)) == M.registers_reply(1, 4, [100, 200, 300])
    assert rtu(w, M.read_request(1, M.READ_DISCRETE, 0, 3)) == bytes([1, 2, 1, 0b101])
    req = M.write_multiple_request(1, 5, [7, 8, 9])
    assert rtu(w, req) == req[:6]
    assert rtu(w, M.write_single_request(1, 0, 0xBEEF)) == M.write_single_request(1, 0, 0xBEEF)
    assert rtu(w, M.read_request(1, M.READ_HOLDING, 0, 8)) == M.registers_reply(1, 3, [0xBEEF, 0, 0, 0, 0, 7, 8, 9])
    assert rtu(w, M.write_coil_request(1, 7, True)) == M.write_coil_request(1, 7, True)
    assert rtu(w, M.read_request(1, M.READ_COILS, 0, 8)) == bytes([1, 1, 1, 0x80])
    assert w.ctl.s.error_code == 0


def test_write_coils_mask_write_and_read_write():
    w = Wire()
    req = M.write_coils_request(1, 1, [1, 0, 1, 1])
    assert rtu(w, req) == req[:6]
    assert w.ctl.s.io.modbus_coils == (0, 1, 0, 1, 1, 0, 0, 0)
    rtu(w, M.write_single_request(1, 4, 0x0012))
    req = M.mask_write_request(1, 4, 0x00F2, 0x0025)  # the Modbus specification's own example
    assert rtu(w, req) == req
    assert w.ctl.s.io.modbus_holding[4] == 0x0017
    req = M.read_write_request(1, 3, 3, 4, [7, 8])  # written first, so the read sees 7 and 8
    assert rtu(w, req) == M.registers_reply(1, 0x17, [0, 7, 8])
    req = M.read_write_request(1, 4, 1, 0, [9])
    assert M.decode_reply(req, rtu(w, req)).values == [7]
    assert w.ctl.s.io.modbus_holding[:6] == (9, 0, 0, 0, 7, 8)


@pytest.mark.parametrize("frame,code", [
    (M.read_request(1, M.READ_HOLDING, 7, 2), M.ILLEGAL_ADDRESS),
    (M.read_request(1, M.READ_COILS, 8, 1), M.ILLEGAL_ADDRESS),
    (M.write_single_request(1, 8, 1), M.ILLEGAL_ADDRESS),
    (M.write_multiple_request(1, 6, [1, 2, 3]), M.ILLEGAL_ADDRESS),
    (bytes([1, 0x05, 0, 0, 0x12, 0x34]), M.ILLEGAL_VALUE),  # a coil is FF00 or 0000
    (bytes([1, 0x03, 0, 0, 0, 0]), M.ILLEGAL_VALUE),  # count 0
    (bytes([1, 0x10, 0, 0, 0, 2, 3, 0, 0, 0]), M.ILLEGAL_VALUE),  # byte count disagrees
    (bytes([1, 0x2B, 0x0E, 1, 0]), M.ILLEGAL_FUNCTION),
    (bytes([1, 0x11]), M.ILLEGAL_FUNCTION),  # report server id: not in this device
    (M.write_coils_request(1, 6, [1, 1, 1]), M.ILLEGAL_ADDRESS),
    (bytes([1, 0x0F, 0, 0, 0, 9, 1, 0xFF]), M.ILLEGAL_VALUE),  # 9 coils need 2 bytes
    (M.mask_write_request(1, 8, 0, 1), M.ILLEGAL_ADDRESS),
    (bytes([1, 0x16, 0, 0, 0, 1]), M.ILLEGAL_VALUE),  # no OR mask
    (M.read_write_request(1, 0, 9, 0, [1]), M.ILLEGAL_ADDRESS),
    (M.read_write_request(1, 0, 1, 7, [1, 2]), M.ILLEGAL_ADDRESS),  # the write runs past address 7
    (bytes([1, 0x17, 0, 0, 0, 1, 0, 0, 0, 1, 4, 0, 1]), M.ILLEGAL_VALUE),  # byte count disagrees
])
def test_exception_replies(frame, code):
    w = Wire()
    assert rtu(w, frame) == M.exception_reply(1, frame[1], code)
    assert w.ctl.s.io.modbus_holding == (0,) * 8  # nothing written


def test_another_baud_rate_gets_no_reply_and_error_19():
    w = Wire()
    w.ready()
    w("tgpio_w16b", host_id=9, addr=0x1A0B, value=5.0)  # the tool at 115200, the device at 2 Mbit/s
    assert rtu(w, M.read_request(1, M.READ_HOLDING, 0, 1)) == b""
    assert w.ctl.s.error_code == 19 and w.ctl.s.state == 4
    assert w("get_error")["error_code"] == 19
    w("clean_err")
    handle(w.ctl, {"modbus": {"baud": 115200}})  # a device at the same rate answers
    assert rtu(w, M.read_request(1, M.READ_HOLDING, 0, 1)) == M.registers_reply(1, 3, [0])


def test_the_timeout_matters():
    w = Wire()
    w("tgpio_w16b", host_id=9, addr=0x1A0B, value=1.0)
    handle(w.ctl, {"modbus": {"baud": 9600}})
    # 8 request bytes + 1 ms + 7 reply bytes at 9600 bit/s: about 23 ms
    w("tgpio_mb_tiout", timeout=30)
    assert rtu(w, M.read_request(1, M.READ_HOLDING, 0, 1)) == M.registers_reply(1, 3, [0])
    w("tgpio_mb_tiout", timeout=20)
    assert rtu(w, M.read_request(1, M.READ_HOLDING, 0, 1)) == b""
    assert w.ctl.s.error_code == 19
    assert bytes(w("get_common_param", param_type=4)["value"]) == (20).to_bytes(4, "big")


def test_a_silent_device_for_another_unit_a_bad_crc_and_the_control_box():
    w = Wire()
    assert rtu(w, M.read_request(2, M.READ_HOLDING, 0, 1)) == b""
    w.ctl.s.error_code = 0
    good = M.with_crc(M.read_request(1, M.READ_INPUT, 7, 1))
    assert transparent(w, good) == M.with_crc(M.registers_reply(1, 4, [800]))
    assert transparent(w, good[:-1] + bytes([good[-1] ^ 1])) == b""
    assert w.ctl.s.error_code == 19
    w.ctl.s.error_code = 0
    # nothing on the control box's bus: no reply, and its own error (111, 100 + its host id)
    assert bytes(w("rs485_rtu", host_id=11, rtu_frame=good[:-2])["rtu_reply"]) == b""
    assert w.ctl.s.error_code == 111 and w.ctl.s.state == 4
    w.ctl.s.error_code = 0
    assert bytes(w("rs485_agent", host_id=11, data=good)["data"]) == b""
    assert w.ctl.s.error_code == 111


def test_the_control_box_bus_has_its_own_rate_and_timeouts():
    w = Wire()
    w("tgpio_w16b", host_id=11, addr=0x1A0B, value=5.0)  # 115200 there, no reboot needed
    assert w("tgpio_r16b", host_id=11, addr=0x0A0B)["value"] == 5
    assert w("tgpio_r16b", host_id=9, addr=0x0A0B)["value"] == 11  # the tool's at 2 Mbit/s still
    w("set_common_param", param_type=24, value=(300).to_bytes(4, "little"))
    w("set_common_param", param_type=25, value=(45).to_bytes(4, "little"))
    assert bytes(w("get_common_param", param_type=24)["value"]) == (300).to_bytes(4, "big")
    assert bytes(w("get_common_param", param_type=25)["value"]) == (45).to_bytes(4, "big")
    assert bytes(w("get_common_param", param_type=4)["value"]) == (100).to_bytes(4, "big")  # the tool's
    assert (w.ctl.s.io.box_baud_index, w.ctl.s.io.box_rtu_timeout, w.ctl.s.io.box_tt_timeout) == (5, 300, 45)
    back = state_from_json(json.loads(json.dumps(w.ctl.s.to_json())))  # saved with the arm
    assert (back.io.box_baud_index, back.io.box_rtu_timeout, back.io.box_tt_timeout) == (5, 300, 45)
    rsp = w.raw("set_common_param", {"param_type": 24, "value": (-1).to_bytes(4, "little", signed=True)})
    assert rsp.has_warning and w("get_error")["warn_code"] == 12 and w.ctl.s.io.box_rtu_timeout == 300
    # the tool's device answers whatever the control box's bus is set to
    assert rtu(w, M.read_request(1, M.READ_HOLDING, 0, 1)) == M.registers_reply(1, 3, [0])


def test_the_device_is_saved_with_the_arm_and_checked_on_load():
    w = Wire()
    rtu(w, M.write_single_request(1, 3, 4242))
    handle(w.ctl, {"modbus": {"unit": 9, "input": {"2": 7}}})
    data = json.loads(json.dumps(w.ctl.s.to_json()))  # as saved
    back = state_from_json(data)
    assert back.io.modbus_holding[3] == 4242 and back.io.modbus_unit == 9 and back.io.modbus_input[2] == 7
    data["io"]["modbus_holding"] = [0, 0x10000, 0, 0, 0, 0, 0, 0]
    with pytest.raises(ValueError, match="modbus_holding"):
        state_from_json(data)
    assert SimState().io.tool_baud_index == SimState().io.modbus_baud_index == 11  # both 2 Mbit/s


@pytest.mark.parametrize("spec,error", [
    ({"unit": 0}, "unit"), ({"baud": 1234}, "baud"), ({"holding": {"8": 1}}, "address"),
    ({"coils": {"0": 2}}, "coils"), ({"nope": 1}, "cannot set"), ([], "object"),
])
def test_admin_refuses_a_bad_device_change_whole(spec, error):
    w = Wire()
    with pytest.raises(ValueError, match=error):
        handle(w.ctl, {"modbus": spec})
    assert handle(w.ctl, {"modbus": {}})["modbus"]["unit"] == 1
