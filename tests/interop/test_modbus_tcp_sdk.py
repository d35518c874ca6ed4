"""The vendor SDK's ten standard Modbus-TCP entries against the simulator, frame for frame the same
as `lite6 modbus` sends for the same arguments (docs/MODBUS_TCP.md).

The SDK's own command object (UxbusCmdTcp) writes to a port that hands each frame to a
simulator and returns its reply; `lite6 --trace modbus ...` prints the frames it sends.
The two are compared from byte 2 on: the transaction id counts each side's own requests
(lite6 sends GET_VERSION first), everything after it must be identical.
"""

from __future__ import annotations

import json
import queue

import pytest
from xarm.core.wrapper.uxbus_cmd_tcp import UxbusCmdTcp

from lite6cli.sim.embedded import EmbeddedSim
from tests.helpers import private_env
from tests.inprocess import invoke


class SimPort:
    """The SDK's arm_port: write() hands the frame to the simulator, read() returns its reply."""

    def __init__(self, sim: EmbeddedSim):
        self.sim, self.sent, self.replies = sim, [], queue.Queue()

    def flush(self) -> None:
        pass

    def write(self, data: bytes) -> int:
        self.sent.append(bytes(data))
        reply = self.sim.request(bytes(data))
        if reply is not None:
            self.replies.put(reply)
        return 0

    def read(self, timeout: float = 0) -> bytes | int:
        try:
            return self.replies.get(timeout=min(timeout, 2))
        except queue.Empty:
            return -1


# (SDK entry, its arguments, the lite6 command line, what the SDK returns)
CASES = [
    ("write_single_holding_register", (300, 7), ("write-single", "300", "7"), 0),
    ("write_multiple_holding_registers", (256, [1, 2, 65535]), ("write-holding", "256", "1", "2", "65535"), 0),
    ("read_holding_registers", (256, 3), ("read-holding", "256", "3"), (0, [1, 2, 65535])),
    ("mask_write_holding_register", (257, 0x00F0, 0x0005), ("mask-write", "257", "0x00f0", "0x0005"), 0),
    ("write_and_read_holding_registers", (256, 2, 258, [9]), ("read-write", "256", "2", "258", "9"), (0, (1, 5))),
    ("write_single_coil_bit", (2, 1), ("write-coil", "2", "1"), 0),
    ("write_multiple_coil_bits", (300, [1, 0, 1]), ("write-coils", "300", "1", "0", "1"), 0),
    ("read_coil_bits", (0, 8), ("read-coils", "0", "8"), (0, [0, 0, 1, 0, 0, 0, 0, 0])),
    ("read_input_bits", (0, 4), ("read-discrete", "0", "4"), (0, [0, 0, 0, 0])),
    ("read_input_registers", (32, 4), ("read-input", "32", "4"), (0, [0, 0, 0, 0])),
]


@pytest.fixture
def sides(tmp_path):
    port = SimPort(EmbeddedSim.throwaway())
    return private_env(tmp_path), UxbusCmdTcp(port), port


def test_each_sdk_entry_and_lite6_send_the_same_frame(sides):
    # one test, in order: the reads see what the writes before them wrote, on both sides
    environ, cmd, port = sides
    for entry, args, cli, expected in CASES:
        before = len(port.sent)
        got = getattr(cmd, entry)(*args)
        assert got == expected, entry
        (sdk_frame,) = port.sent[before:]
        result, env = invoke(["--trace", "--json", "modbus", *cli], environ)
        err = env.stderr.getvalue()
        assert result.exception is None and result.exit_code == 0, err
        ours = [bytes.fromhex(line[3:].split("  ")[0]) for line in err.splitlines() if line.startswith("-> ")]
        ours = [f for f in ours if f[2:4] == b"\x00\x00"]  # the Modbus-TCP frame, not the handshake
        assert len(ours) == 1, err
        assert ours[0][2:] == sdk_frame[2:], (entry, ours[0].hex(" "), sdk_frame.hex(" "))
        if isinstance(expected, tuple):  # a read: lite6 shows the values the SDK returned
            assert json.loads(env.stdout.getvalue())["values"] == list(expected[1]), entry


# docs/COVERAGE.md's rows this file compares (tests/interop/row_cases.py)
OWN_TESTS = {entry: "test_each_sdk_entry_and_lite6_send_the_same_frame" for entry, *_ in CASES}


def test_an_exception_is_named_and_the_sdk_sees_the_same_code(sides):
    environ, cmd, _port = sides
    code, _raw = cmd.read_holding_registers(40, 1)
    assert code == 0x80 + 2  # the SDK adds 0x80 to the exception code
    result, env = invoke(["modbus", "read-holding", "40", "1"], environ)
    assert result.exit_code == 4
    assert "exception 2 (illegal data address)" in env.stderr.getvalue()
