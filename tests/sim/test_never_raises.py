"""No request makes a served simulator raise, on any of its ports (docs/DESIGN.md §4): bad
values and deep JSON get an error reply, the connection is kept where the protocol allows,
clients that leave without reading add nothing to the log, and a fuzz of every port leaves no
traceback (or refused-request line) in it. The simulator is `lite6 sim serve` as a process,
its stderr a file, as the background simulator's log is."""

from __future__ import annotations

import json
import os
import signal
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lite6cli.protocol import studio
from lite6cli.protocol.ports import shifted
from lite6cli.sim.admin import ACTIONS

from ..ports import free_control_port

# what a handler that raised leaves in the log (asyncio's traceback, or guard.py's bounded line)
RAISED = ("Traceback", "raised", "unexpected error", "Fatal error", "socket.send()")


class Served:
    def __init__(self, tmp: Path):
        self.port = free_control_port()
        self.ports = {"control": self.port, **shifted(self.port)}
        self.log = tmp / "sim.log"
        self.out = open(self.log, "ab")
        env = {k: v for k, v in os.environ.items() if not k.startswith("LITE6_")}
        env.update(XDG_STATE_HOME=str(tmp / "state"), XDG_CONFIG_HOME=str(tmp / "config"))
        self.proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "sim", "serve", "--port", str(self.port)],
                                     stdout=self.out, stderr=self.out, env=env)
        deadline = time.monotonic() + 20
        while "listening on" not in self.log.read_text(errors="replace"):
            assert self.proc.poll() is None and time.monotonic() < deadline, self.log.read_text()
            time.sleep(0.02)

    def text(self) -> str:
        return self.log.read_text(errors="replace")

    def with_token(self, line: bytes) -> bytes:
        """An admin line as its owner sends it: a JSON object carries the simulator's token, so the
        request reaches the handlers (anything else is refused at the door, which is tested too)."""
        from lite6cli.sim import admin_token

        try:
            req = json.loads(line)
        except (ValueError, RecursionError):
            return line
        if not isinstance(req, dict):
            return line
        return json.dumps({**req, "token": admin_token.read(self.port)}).encode()

    def admin(self, request: bytes, sock: socket.socket | None = None) -> dict:
        """One admin line and its reply (on `sock`, if given: the connection is kept)."""
        own = sock is None
        sock = sock or socket.create_connection(("127.0.0.1", self.ports["admin"]), timeout=10)
        try:
            sock.sendall(self.with_token(request.rstrip(b"\n")) + b"\n")
            reply = b""
            while not reply.endswith(b"\n"):
                chunk = sock.recv(65536)
                assert chunk, "the simulator closed the admin connection without a reply"
                reply += chunk
            return json.loads(reply)
        finally:
            if own:
                sock.close()

    def serving(self) -> bool:
        """It still answers a control request (get_version, register 1) and the admin port."""
        self.admin(b'{"fault": "clear"}')  # the fuzz may have made it silent or slow
        with socket.create_connection(("127.0.0.1", self.port), timeout=10) as s:
            s.sendall(struct.pack(">HHHB", 7, 2, 1, 1))
            head = s.recv(7)
        return len(head) == 7 and head[:2] == b"\x00\x07" and self.admin(b'{"status": true}')["ok"]

    def stop(self) -> None:
        self.proc.send_signal(signal.SIGINT)
        try:
            self.proc.wait(15)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(5)
        self.out.close()


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    server = Served(tmp_path_factory.mktemp("served"))
    yield server
    server.stop()


def raised_lines(text: str) -> list[str]:
    return [line for line in text.splitlines() if any(word in line for word in RAISED)]


def test_overflowing_values_and_deep_json_get_an_error_reply_on_the_same_connection(served):
    before = len(served.text())
    with socket.create_connection(("127.0.0.1", served.ports["admin"]), timeout=10) as s:
        for request in (b'{"fault": "collision", "value": 1e308}', b"[" * 50_000, b'{"a":' * 10_000,
                        b'{"fault": "servo", "value": 1e308}', b'{"fault": "delay", "value": NaN}',
                        b'{"input": {"io": "tool", "pin": 1e308, "value": 1}}'):
            reply = served.admin(request, s)
            assert reply["ok"] is False and reply["error"], (request[:40], reply)
        assert served.admin(b'{"status": true}', s)["ok"]  # the same connection still serves
    body = b"[" * 20_000
    with socket.create_connection(("127.0.0.1", served.ports["studio"]), timeout=10) as s:
        s.sendall(f"POST {studio.LIST_PATH} HTTP/1.1\r\nContent-Length: {len(body)}\r\n\r\n".encode() + body)
        reply = b""
        while chunk := s.recv(65536):
            reply += chunk
    assert reply.startswith(b"HTTP/1.1 400 ") and b'"code": 1' in reply
    assert served.serving()
    assert raised_lines(served.text()[before:]) == []


def _unread(port: int, request: bytes, count: int) -> None:
    """`count` requests pipelined, none of the replies read, then a reset (not a polite close)."""
    with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        s.sendall(request * count)
        time.sleep(0.2)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))


def test_clients_that_leave_without_reading_do_not_fill_the_log(served):
    before = len(served.text())
    _unread(served.ports["admin"], b'{"status": true}\n', 100_000)
    _unread(served.port, struct.pack(">HHHB", 1, 2, 1, 13), 100_000)  # get_state
    for stream in ("normal", "rich", "develop"):
        s = socket.create_connection(("127.0.0.1", served.ports[stream]), timeout=10)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        time.sleep(0.3)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
        s.close()
    assert served.serving()  # by then every request sent before has been handled
    grown = served.text()[before:]
    assert len(grown) < 4096, grown[:2000]


# -- the fuzz: one entry per server; a new port is one line ------------------------------------------
def _frame(tid: int, proto: int, register: int, payload: bytes, length: int | None) -> bytes:
    n = len(payload) + 1 if length is None else length
    return struct.pack(">HHHB", tid, proto, n & 0xFFFF, register) + payload


control_frames = st.one_of(
    st.builds(_frame, st.integers(0, 0xFFFF), st.sampled_from([2, 0, 1, 0xFFFF]), st.integers(0, 255),
              st.binary(max_size=80), st.one_of(st.none(), st.integers(0, 0xFFFF))),
    st.binary(min_size=1, max_size=200),
)
modbus_tcp_frames = st.builds(  # protocol id 0 on the control port: the standard Modbus-TCP server
    lambda tid, unit, fn, addr, count, extra, length: struct.pack(
        ">HHHBBHH", tid, 0, (6 + len(extra)) if length is None else length, unit, fn, addr, count) + extra,
    st.integers(0, 0xFFFF), st.integers(0, 255),
    st.one_of(st.sampled_from([1, 2, 3, 4, 5, 6, 15, 16, 22, 23]), st.integers(0, 255)),
    st.one_of(st.integers(0, 300), st.integers(0, 0xFFFF)), st.one_of(st.integers(0, 130), st.integers(0, 0xFFFF)),
    st.binary(max_size=80), st.one_of(st.none(), st.integers(0, 0xFFFF)),
)
json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-(1 << 70), 1 << 70), st.floats(allow_nan=True),
              st.sampled_from([1e308, -1e308, 0.5, 3600, 1e15]), st.text(max_size=12),
              st.sampled_from(["estop", "collision", "servo", "drop", "silence", "clear", "controller", "tool"])),
    lambda inner: st.one_of(st.lists(inner, max_size=6),
                            st.dictionaries(st.sampled_from([*ACTIONS, "after", "script", "status", "io", "pin",
                                                             "value", "volts", "joint", "unit", "baud", "input",
                                                             "server", "trajectories", "reset"]), inner, max_size=4)),
    max_leaves=12)
EDGES = [1e308, -1e308, 3.5e38, 1 << 64, -1, 0, 1, 2, 7, 0.5]  # past a float32, an int64; in and out of range
numbers = st.one_of(st.sampled_from(EDGES), st.integers(-(1 << 70), 1 << 70), st.floats(allow_nan=True))
io_spec = st.fixed_dictionaries({}, optional={"io": st.sampled_from(["controller", "tool", "x"]), "pin": numbers,
                                              "value": numbers, "volts": numbers})
admin_actions = st.one_of(  # well-formed requests with hostile values: what reaches the handlers
    st.fixed_dictionaries({"fault": st.sampled_from(["estop", "collision", "servo", "drop", "delay", "clear", "x"])},
                          optional={"value": numbers, "joint": numbers, "after": numbers}),
    st.fixed_dictionaries({"input": io_spec}, optional={"after": numbers}),
    st.fixed_dictionaries({"analog": io_spec}),
    st.fixed_dictionaries({"object": numbers}),
    st.fixed_dictionaries({"guide": st.lists(numbers, max_size=7)}),
    st.fixed_dictionaries({"guide_pose": st.lists(numbers, max_size=7)}),
    st.fixed_dictionaries({"set": st.dictionaries(st.sampled_from(["tool_inputs", "controller_inputs",
                                                                   "object_present", "tool_analog", "analog_in"]),
                                                  st.one_of(numbers, st.lists(numbers, max_size=3)))}),
    st.fixed_dictionaries({"modbus": st.dictionaries(st.sampled_from(["unit", "baud", "input", "holding"]),
                                                     st.one_of(numbers, st.dictionaries(st.text(max_size=3),
                                                                                        numbers, max_size=3)))}),
    st.fixed_dictionaries({"script": st.lists(st.fixed_dictionaries({"input": io_spec},
                                                                    optional={"after": numbers}), max_size=3)}),
)
admin_lines = st.one_of(
    admin_actions.map(lambda v: json.dumps(v).encode()),
    admin_actions.map(lambda v: json.dumps(v).encode()),  # twice: most lines reach a handler
    json_values.map(lambda v: json.dumps(v).encode()),  # NaN and Infinity included
    st.binary(max_size=200).map(lambda b: b.replace(b"\n", b" ")),
).map(lambda line: line + b"\n")
gcode_lines = st.one_of(
    st.text(alphabet="GMXYZABCFPSQRIJKTN0123456789.-+ ;()%\t\r", max_size=60).map(lambda t: (t + "\n").encode()),
    st.binary(max_size=120),
)
http_requests = st.builds(
    lambda method, path, body, length: (f"{method} {path} HTTP/1.1\r\nContent-Length: "
                                        f"{len(body) if length is None else length}\r\n\r\n").encode() + body,
    st.sampled_from(["POST", "GET", "PUT", "X"]),
    st.sampled_from([studio.LIST_PATH, studio.API_PATH, "/", "/%00", "/" + "a" * 300]),
    st.one_of(json_values.map(lambda v: json.dumps(v).encode()),
              st.sampled_from([json.dumps({"cmd": studio.DELETE_CMD, "args": [{"filename": n}]}).encode()
                               for n in ("..", ".", "/etc/passwd", "a\0b", "", "x" * 1000)]),
              st.binary(max_size=100)),
    st.one_of(st.none(), st.integers(0, 70_000)),
) | st.binary(max_size=200)

SERVERS = {  # port name (as shifted() calls it) -> what to send it
    "control": control_frames,
    "control (Modbus-TCP)": modbus_tcp_frames,
    "normal": st.binary(max_size=100),
    "rich": st.binary(max_size=100),
    "develop": st.binary(max_size=100),
    "admin": admin_lines,
    "gcode": gcode_lines,
    "studio": http_requests,
}


def _send(port: int, data: bytes) -> None:
    with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
        s.sendall(data)
        s.settimeout(0.02)
        try:
            s.recv(65536)
        except (TimeoutError, ConnectionError):
            pass


@pytest.mark.parametrize("name", SERVERS)
def test_fuzz_every_port_leaves_no_traceback(served, name):
    before = len(served.text())

    @settings(max_examples=150, deadline=None, derandomize=True,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
    @given(data=st.lists(SERVERS[name], min_size=1, max_size=4))
    def fuzz(data):
        if name == "admin":
            data = [served.with_token(line.rstrip(b"\n")) + b"\n" for line in data]
        _send(served.ports[name.split()[0]], b"".join(data))

    fuzz()
    assert served.serving(), served.text()[before:][-2000:]
    assert raised_lines(served.text()[before:]) == [], served.text()[before:][-3000:]
