"""The simulator's standard Modbus-TCP server, read and written by pymodbus (a client no one here
wrote), with the effects seen through `lite6` over the private protocol (docs/MODBUS_TCP.md)."""

from __future__ import annotations

import json
import math

import pymodbus.client as pymodbus_client  # a test dependency (pyproject [test]): a client no one here wrote
import pytest

from lite6cli import kinematics as kin
from lite6cli.protocol import modbus_tcp as mb
from lite6cli.sim.embedded import EmbeddedSim
from tests.helpers import serving
from tests.inprocess import runner


@pytest.fixture(scope="module")
def sim():
    with serving(20) as thread:
        yield thread


@pytest.fixture
def plc(sim):
    port = int(sim.target.rsplit(":", 1)[1])
    client = pymodbus_client.ModbusTcpClient("127.0.0.1", port=port, timeout=10, retries=0)
    assert client.connect()
    yield client
    client.close()


@pytest.fixture
def lite6(tmp_path, sim):
    from tests.helpers import private_env

    run = runner(private_env(tmp_path))

    def go(*args: str):
        code, out, err = run("--json", "-r", sim.target, *args)
        assert code == 0, (args, out, err)
        return json.loads(out) if out.strip() else None

    return go


def _signed(words):
    return [w - 0x10000 if w & 0x8000 else w for w in words]


def test_reads_mode_state_joints_pose_error_and_inputs(plc, sim, lite6):
    lite6("recover")
    lite6("move", "joint", "10", "20", "30", "0", "15", "5")
    lite6("gpio", "controller", "set", "5", "0")
    sim.call(lambda c: setattr(c.s.io, "controller_inputs", 0b1000_0000_0010_0101))
    st = lite6("status")
    r = plc.read_holding_registers(32, count=2, device_id=1)
    assert r.registers == [st["mode"], st["state"]]
    joints = _signed(plc.read_input_registers(89, count=7, device_id=1).registers)
    assert joints == [round(q * 10) for q in (10, 20, 30, 0, 15, 5)] + [0]
    pose = _signed(plc.read_input_registers(64, count=6, device_id=1).registers)
    expected = kin.fk([math.radians(q) for q in (10, 20, 30, 0, 15, 5)])
    want = [*expected[:3], *(math.degrees(a) for a in expected[3:6])]
    assert all(abs(p / 10 - w) <= 0.051 or abs(abs(p / 10 - w) - 360) <= 0.051 for p, w in zip(pose, want)), (pose, want)
    assert plc.read_input_registers(32, count=2, device_id=1).registers == [st["error_code"], st["warn_code"]]
    assert plc.read_input_registers(0, count=1, device_id=1).registers == [0b1000_0000_0010_0101]
    bits = plc.read_discrete_inputs(0, count=16, device_id=1).bits[:16]
    assert [i for i, b in enumerate(bits) if b] == [0, 2, 5, 15]
    # the state bits follow the arm: not stopped, in mode 0
    coils = plc.read_coils(144, count=16, device_id=1).bits
    assert coils[0] is False and coils[1] is False and coils[2] is True and not any(coils[3:16])


def test_a_coil_and_a_holding_register_act_on_the_arm(plc, lite6):
    assert not plc.write_coil(3, True, device_id=1).isError()
    gpio = lite6("gpio", "controller", "get")
    assert gpio["outputs"][3] == 1
    assert not plc.write_register(0, 0b1_0000_0000, device_id=1).isError()  # DO0 only
    outputs = lite6("gpio", "controller", "get")["outputs"]
    assert [i for i, v in enumerate(outputs) if v] == [8]
    # mode and state take effect as `mode set` / `state set`
    lite6("recover")
    assert not plc.write_register(32, 1, device_id=1).isError()
    st = lite6("status")
    assert (st["mode"], st["state"]) == (1, 5)
    assert not plc.write_register(33, 0, device_id=1).isError()
    assert lite6("status")["state"] in (1, 2)
    assert not plc.write_register(32, 0, device_id=1).isError()
    assert not plc.write_register(33, 0, device_id=1).isError()


def test_exceptions_reserved_address_unknown_function_bad_value(plc):
    r = plc.read_holding_registers(11, count=1, device_id=1)  # 11-31 reserved
    assert r.isError() and r.exception_code == 2
    r = plc.read_input_registers(100, count=40, device_id=1)  # runs into 111-127, reserved
    assert r.isError() and r.exception_code == 2
    r = plc.write_register(33, 5, device_id=1)  # state 5 cannot be set
    assert r.isError() and r.exception_code == 3
    r = plc.write_coil(130, True, device_id=1)  # brake states are read-only
    assert r.isError() and r.exception_code == 2
    from pymodbus.pdu import ExceptionResponse

    # function 0x2B (read device identification) is not one the controller serves
    from pymodbus.pdu.mei_message import ReadDeviceInformationRequest

    r = plc.execute(False, ReadDeviceInformationRequest(dev_id=1))
    assert isinstance(r, ExceptionResponse) and r.exception_code == 1


def test_user_registers_mask_write_and_read_write(plc):
    assert not plc.write_registers(256, [1, 2, 3], device_id=1).isError()
    assert not plc.mask_write_register(address=257, and_mask=0x00F0, or_mask=0x0005, device_id=1).isError()
    r = plc.readwrite_registers(read_address=256, read_count=3, write_address=258, values=[9], device_id=1)
    assert r.registers == [1, (2 & 0xF0) | (5 & ~0xF0), 9]
    assert not plc.write_coils(300, [True, False, True], device_id=1).isError()
    assert plc.read_coils(300, count=3, device_id=1).bits[:3] == [True, False, True]


def test_user_registers_are_kept_in_the_state_file(tmp_path):
    sim = EmbeddedSim("keep", path=tmp_path / "keep.json")
    frame = mb.frame(1, mb.write_registers_pdu(300, [4242, 17]))
    assert mb.split(sim.request(frame))[3] == bytes.fromhex("10 01 2c 00 02")
    sim.close()
    again = EmbeddedSim("keep", path=tmp_path / "keep.json")
    reply = again.request(mb.frame(2, mb.read_pdu(mb.READ_HOLDING, 300, 2)))
    assert mb.parse_reply(mb.read_pdu(mb.READ_HOLDING, 300, 2), mb.split(reply)[3]) == [4242, 17]
    again.close()


def test_task_registers_only_by_function_16_from_their_first_address():
    sim = EmbeddedSim.throwaway()

    def ask(pdu):
        return mb.split(sim.request(mb.frame(1, pdu)))[3]

    assert ask(mb.write_register_pdu(48, 1)) == bytes([0x86, 2])
    assert ask(mb.write_registers_pdu(49, [1])) == bytes([0x90, 2])
    assert ask(mb.write_registers_pdu(48, [1, 12])) == bytes.fromhex("10 00 30 00 02")
    assert mb.parse_reply(mb.read_pdu(3, 48, 3), ask(mb.read_pdu(3, 48, 3))) == [1, 12, 0]
    assert ask(mb.write_registers_pdu(64, [20])) == bytes.fromhex("10 00 40 00 01")


def test_every_address_of_the_map_answers_and_every_gap_is_exception_2():
    sim = EmbeddedSim.throwaway()
    for table in mb.TABLES:
        fn = mb.READ_FUNCTION[table]
        for a in range(mb.TABLE_SIZE[table]):
            reply = mb.split(sim.request(mb.frame(1, mb.read_pdu(fn, a, 1))))[3]
            if mb.block_at(table, a) is None:
                assert reply == bytes([fn | 0x80, 2]), (table, a)
            else:
                assert reply[0] == fn, (table, a, reply)
