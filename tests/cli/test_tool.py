"""`lite6 tool rs485 ...` and `lite6 tool modbus ...` on the simulator's Modbus-RTU device."""

from __future__ import annotations

import pytest

from ..helpers import private_env
from ..inprocess import sent_registers
from ..inprocess import traced as run
from ..inprocess import traced_json as as_json


@pytest.fixture
def environ(tmp_path):
    return private_env(tmp_path)


def test_json_shapes(environ):
    assert as_json(environ, "tool", "rs485", "baud")[0] == {"baud": 2000000, "index": 11, "port": "tool"}
    assert as_json(environ, "tool", "rs485", "baud", "2000000")[0] == \
        {"baud": 2000000, "index": 11, "changed": False, "port": "tool"}
    assert as_json(environ, "tool", "rs485", "timeout")[0] == {"timeout_ms": 100, "channel": "rtu", "port": "tool"}
    assert as_json(environ, "tool", "rs485", "timeout", "40", "--transparent")[0] == \
        {"timeout_ms": 40, "channel": "transparent", "port": "tool"}
    assert as_json(environ, "tool", "rs485", "timeout", "--transparent")[0]["timeout_ms"] == 40
    data, err = as_json(environ, "tool", "modbus", "write-holding", "1", "10", "0x14")
    assert data == {"unit": 1, "function": 16, "address": 1, "count": 2, "channel": "rtu",
                    "request": "01 10 00 01 00 02 04 00 0a 00 14", "values": [10, 20]}
    assert sent_registers(err) == [1, 124]  # the version, then the request
    data, _ = as_json(environ, "tool", "modbus", "read-holding", "0", "3", "--transparent")
    assert data["values"] == [0, 10, 20] and data["channel"] == "transparent"
    assert data["request"] == "01 03 00 00 00 03 05 cb"
    assert as_json(environ, "tool", "modbus", "read-input", "6", "2")[0]["values"] == [700, 800]
    assert as_json(environ, "tool", "modbus", "write-coil", "1", "on")[0]["values"] == [1]
    assert as_json(environ, "tool", "modbus", "read-coils", "0", "3")[0]["values"] == [0, 1, 0]
    assert as_json(environ, "tool", "modbus", "read-discrete", "0", "3", "-u", "1")[0]["values"] == [1, 0, 1]
    assert as_json(environ, "tool", "modbus", "write-single", "7", "65535")[0]["values"] == [65535]
    data, err = as_json(environ, "tool", "rs485", "send", "01", "04", "00", "00", "00", "01")
    assert data == {"port": "tool", "sent": "01 04 00 00 00 01 31 ca", "reply": "01 04 02 00 64 b8 db", "crc_ok": True}
    assert sent_registers(err) == [1, 241]
    # --rtu: through 124 without a CRC; the controller adds it and checks the reply's
    data, err = as_json(environ, "tool", "rs485", "send", "--rtu", "01", "04", "00", "00", "00", "01")
    assert data == {"port": "tool", "sent": "01 04 00 00 00 01", "reply": "01 04 02 00 64", "crc_ok": None}
    assert sent_registers(err) == [1, 124]


def test_human_output(environ):
    out, _ = run(environ, "tool", "modbus", "read-input", "0", "2")
    assert out == "unit 1 input[0] = 100 (0x0064)\nunit 1 input[1] = 200 (0x00c8)\n"
    out, _ = run(environ, "tool", "rs485", "send", "01", "04", "00", "00", "00", "01")
    assert out == "sent  01 04 00 00 00 01 31 ca\nreply 01 04 02 00 64 b8 db  (CRC ok)\n"


def test_an_exception_is_named_exit_4(environ):
    data, _ = as_json(environ, "tool", "modbus", "read-holding", "6", "4", code=4)
    assert "illegal-data-address" in data["error"]["message"]
    assert data["error"]["details"] == [{"exception": 2, "name": "illegal-data-address",
                                         "meaning": "the address (or address + count) is outside the device's map"}]
    _, err = run(environ, "tool", "modbus", "read-holding", "0", "1", "--unit", "5", code=4)
    assert "no reply from the tool's RS-485 device at 2000000 bit/s" in err


def test_another_baud_rate_gets_no_reply_until_set_back(environ):
    _, err = run(environ, "tool", "rs485", "baud", "115200")
    # as the SDK: read the rate, write its index to 0x1A0B, soft-reboot the end board (0x0607), read back
    assert sent_registers(err)[-4:] == [128, 127, 127, 128]
    assert "1a 0b 00 00 a0 40" in err and "06 07 00 00 80 3f" in err
    _, err = run(environ, "tool", "modbus", "read-holding", "0", "1", code=4)
    assert "no reply" in err and "115200 bit/s" in err and "error 19" in err
    run(environ, "recover")
    run(environ, "tool", "rs485", "baud", "2000000")
    assert as_json(environ, "tool", "modbus", "read-holding", "0", "1")[0]["values"] == [0]


@pytest.mark.parametrize("args", [
    "tool rs485 baud 1234", "tool rs485 baud fast", "tool rs485 timeout 0", "tool rs485 timeout 70000",
    "tool rs485 send zz", "tool rs485 send 123", "tool rs485 send", "tool rs485 send --rtu --no-crc 01 03",
    "tool modbus read-holding 0 126", "tool modbus read-coils 0 2001", "tool modbus read-holding 0 0",
    "tool modbus read-holding 65535 2", "tool modbus read-holding -1", "tool modbus read-input 0x1g",
    "tool modbus read-holding 0 --unit 0", "tool modbus read-holding 0 -u 248",
    "tool modbus write-single 0 65536", "tool modbus write-holding 0", "tool modbus write-holding 0 1 -2",
    "tool modbus write-holding 0 " + " ".join(["1"] * 124), "tool modbus write-coil 0 maybe",
    "tool modbus write-coils 0", "tool modbus write-coils 0 on maybe", "tool modbus write-coils 65535 on on",
    "tool modbus mask-write 0 0x10000 0", "tool modbus mask-write 0 1", "tool modbus mask-write 0 1 -1",
    "tool modbus read-write 0 126 0 1", "tool modbus read-write 0 1 0", "tool modbus read-write 0 0 0 1",
    "tool modbus read-write 0 1 0 " + " ".join(["1"] * 122), "tool modbus read-write 0 1 65535 1 2",
    "tool rs485 params 248 9600", "tool rs485 params 1", "tool rs485 params 1 1234",
    "tool rs485 params --parity 1", "tool rs485 params 1 9600 --stop-bits 3", "tool rs485 params 1 9600 --parity 3",
    "tool rs485 baud 1234 --control-box", "tool rs485 timeout 0 --control-box", "tool rs485 timeout 70000 --control-box",
    "tool rs485 send --control-box zz", "tool rs485 send --control-box --rtu --no-crc 01 03",
    "tool rs485 send --min-reply -1 01 03", "tool rs485 send --min-reply many 01 03", "tool rs485 send --min-reply 65536 01",
])
def test_bad_input_is_exit_2_and_nothing_is_sent(environ, args):
    _, err = run(environ, *args.split(), code=2)
    assert "lite6: error: " in err and sent_registers(err) == [], err


def test_dry_run_shows_the_frame(environ):
    out, err = run(environ, "--dry-run", "tool", "modbus", "read-holding", "0", "2")
    assert out == "would send 01 03 00 00 00 02\n" and sent_registers(err) == [124]


def test_write_coils_mask_write_and_read_write_on_the_device(environ):
    data, err = as_json(environ, "tool", "modbus", "write-coils", "0", "on", "off", "on")
    assert data == {"unit": 1, "function": 15, "address": 0, "count": 3, "channel": "rtu",
                    "request": "01 0f 00 00 00 03 01 05", "values": [1, 0, 1]}
    assert sent_registers(err) == [1, 124]
    assert as_json(environ, "tool", "modbus", "read-coils", "0", "4")[0]["values"] == [1, 0, 1, 0]
    run(environ, "tool", "modbus", "write-single", "2", "0x12")
    data, _ = as_json(environ, "tool", "modbus", "mask-write", "2", "0x00f2", "0x0025")
    assert data["function"] == 22 and data["values"] == [0xF2, 0x25]
    assert data["request"] == "01 16 00 02 00 f2 00 25"
    data, _ = as_json(environ, "tool", "modbus", "read-write", "1", "3", "3", "7", "8", "--transparent")
    assert data["values"] == [0, 0x17, 7] and data["write_address"] == 3 and data["written"] == [7, 8]
    assert data["function"] == 23 and data["channel"] == "transparent"
    out, _ = run(environ, "tool", "modbus", "mask-write", "2", "0xffff", "0")
    assert out == "unit 1 holding[2] masked: AND 0xffff OR 0x0000\n"
    out, _ = run(environ, "tool", "modbus", "read-write", "2", "1", "5", "1")
    assert out == "unit 1 holding[5..] written: 1\nunit 1 holding[2] = 23 (0x0017)\n"
    data, _ = as_json(environ, "tool", "modbus", "mask-write", "8", "0", "0", code=4)
    assert data["error"]["details"][0]["name"] == "illegal-data-address"


def test_rs485_params_are_kept_and_read_back(environ):
    assert as_json(environ, "tool", "rs485", "params")[0] == {
        "slave_id": 1, "baud": 2000000, "baud_index": 11, "stop_bits": 1, "parity": 0, "set": False}
    data, err = as_json(environ, "tool", "rs485", "params", "7", "9600", "--stop-bits", "2", "--parity", "2")
    assert data == {"slave_id": 7, "baud": 9600, "baud_index": 1, "stop_bits": 2, "parity": 2, "set": True}
    assert sent_registers(err) == [1, 232]
    out, _ = run(environ, "tool", "rs485", "params")
    assert out == "Modbus-RTU: slave 7, 9600 bit/s, 2 stop bit(s), parity 2\n"
    # the tool's own bus is another setting: its rate and the device's answers are unchanged
    assert as_json(environ, "tool", "rs485", "baud")[0]["baud"] == 2000000
    assert as_json(environ, "tool", "modbus", "read-input", "0", "1")[0]["values"] == [100]


def test_params_usage_and_rate_refusal_name_what_they_are(environ):
    """BAUD is optional (no arguments reads), and a bad rate for the Modbus-RTU parameters is not
    blamed on the tool's RS-485, which `params` does not claim to set."""
    import click

    from lite6cli.cli.commands.tool import params

    assert click.Context(params, info_name="params").get_usage() == "Usage: params [OPTIONS] [SLAVE_ID] [BAUD]"
    _, err = run(environ, "tool", "rs485", "params", "1", "1234", code=2)
    assert "tool's RS-485" not in err and "1234 bit/s" in err and sent_registers(err) == [], err
    _, err = run(environ, "tool", "rs485", "baud", "1234", code=2)
    assert "the tool's RS-485 does not support 1234 bit/s" in err


def test_the_control_box_port_is_kept_apart_from_the_tools(environ):
    # its own rate (host 11, no end-board reboot) and timeouts (common parameters 24 / 25)
    assert as_json(environ, "tool", "rs485", "baud", "--control-box")[0] == \
        {"baud": 2000000, "index": 11, "port": "control box"}
    out, err = run(environ, "tool", "rs485", "baud", "115200", "--control-box")
    assert out == "control box RS-485: 115200 bit/s\n"
    assert sent_registers(err)[-3:] == [128, 127, 128] and "0b 1a 0b 00 00 a0 40" in err and "06 07" not in err
    assert as_json(environ, "tool", "rs485", "baud", "--control-box")[0]["baud"] == 115200
    assert as_json(environ, "tool", "rs485", "baud")[0]["baud"] == 2000000  # the tool's as it was
    data, err = as_json(environ, "tool", "rs485", "timeout", "250", "--control-box")
    assert data == {"timeout_ms": 250, "channel": "rtu", "port": "control box"} and sent_registers(err)[-1] == 232
    run(environ, "tool", "rs485", "timeout", "90", "--control-box", "--transparent")
    data, err = as_json(environ, "tool", "rs485", "timeout", "--control-box")
    assert data["timeout_ms"] == 250 and sent_registers(err)[-1] == 233
    assert as_json(environ, "tool", "rs485", "timeout", "--control-box", "--transparent")[0]["timeout_ms"] == 90
    assert as_json(environ, "tool", "rs485", "timeout")[0]["timeout_ms"] == 100  # the tool's as it was
    assert as_json(environ, "tool", "rs485", "timeout", "--transparent")[0]["timeout_ms"] == 100


def test_nothing_answers_on_the_control_box_port(environ):
    # nothing is attached there: no reply, the controller's error 111, exit 4 (as the tool's bus
    # without its device gives 19); after `lite6 recover` the tool's device still answers
    data, err = as_json(environ, "tool", "rs485", "send", "--control-box", "01", "03", "00", "00", "00", "02", code=4)
    assert "no reply from the control box's RS-485 device at 2000000 bit/s: controller error 111" in data["error"]["message"]
    assert "--control-box" in data["error"]["hint"]
    assert "rs485_agent host_id=11" in err
    _, err = run(environ, "tool", "rs485", "send", "--control-box", "--rtu", "01", "03", "00", "00", "00", "02", code=4)
    assert "error 111" in err
    run(environ, "recover")
    assert as_json(environ, "tool", "rs485", "send", "--rtu", "01", "03", "00", "00", "00", "02")[0]["reply"] == \
        "01 03 04 00 00 00 00"


def test_min_reply_checks_the_replys_length(environ):
    # the device's reply to a two-register read is 7 bytes (without its CRC through 124, 9 with it)
    args = ("tool", "rs485", "send", "01", "03", "00", "00", "00", "02")
    assert as_json(environ, *args[:3], "--rtu", "--min-reply", "7", *args[3:])[0]["reply"] == "01 03 04 00 00 00 00"
    assert as_json(environ, *args[:3], "--min-reply", "9", *args[3:])[0]["crc_ok"] is True
    data, _ = as_json(environ, *args[:3], "--rtu", "--min-reply", "8", *args[3:], code=4)
    assert data["error"]["message"] == "the tool's RS-485 device replied 7 byte(s), fewer than the 8 expected"
    assert as_json(environ, "errors")[0]["error_code"] == 0  # a short reply is no controller error


def test_control_box_dry_run_shows_host_11(environ):
    _, err = run(environ, "--dry-run", "tool", "rs485", "send", "--control-box", "--rtu", "01", "03", "00", "00", "00", "02")
    assert "rs485_rtu host_id=11 rtu_frame=01 03 00 00 00 02" in err and sent_registers(err) == [124]
    _, err = run(environ, "--dry-run", "tool", "rs485", "baud", "9600", "--control-box")
    assert sent_registers(err) == [127] and "0b 1a 0b" in err
