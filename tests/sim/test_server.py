"""The simulator over real loopback TCP: serving, reports, robustness, faults, `lite6 sim serve`."""

from __future__ import annotations

import glob
import json
import os
import random
import signal
import socket
import subprocess
import sys
import time

import pytest

from lite6cli.protocol import ReportSplitter, decode_report, decode_response, encode_request
from lite6cli.protocol.frame import FrameSplitter
from lite6cli.protocol.ports import shifted
from lite6cli.sim.admin_client import admin_request
from lite6cli.sim.model import Controller
from lite6cli.sim.server import ServerThread, SimServer

from ..ports import free_control_port


@pytest.fixture
def server():
    port = free_control_port()
    thread = ServerThread(SimServer(Controller(speed=20), port=port)).start()
    thread.port = port
    yield thread
    thread.stop()


class Client:
    def __init__(self, port: int):
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=3)
        self.splitter = FrameSplitter(minimum_length=2)
        self.tid = 0
        self.frames: list[bytes] = []

    def call(self, register, params=None, protocol=3):
        self.tid += 1
        self.sock.sendall(encode_request(register, params, tid=self.tid, protocol=protocol))
        while True:
            while self.frames:
                frame = self.frames.pop(0)
                if frame[6] != 0xFF:
                    rsp = decode_response(frame)
                    assert rsp.tid == self.tid
                    return rsp
            data = self.sock.recv(65536)
            if not data:
                raise ConnectionError("closed")
            self.frames.extend(self.splitter.feed(data))

    def close(self):
        self.sock.close()


def read_reports(port: int, n: int, timeout: float = 5.0):
    sock = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    splitter, out = ReportSplitter(), []
    try:
        while len(out) < n:
            out.extend(splitter.feed(sock.recv(65536)))
    finally:
        sock.close()
    return [decode_report(f) for f in out[:n]]


def admin(port: int, request: dict) -> dict:
    return admin_request("127.0.0.1", port, request)


def test_two_clients_are_served_with_echoed_ids(server):
    a, b = Client(server.port), Client(server.port)
    assert a.call(1, protocol=2).params["version"].startswith("6,9,")
    assert b.call(13, protocol=3).protocol == 3
    a.call(11, {"servo_id": 8, "enable": 1})
    assert b.call(13).params["state"] == 4
    a.close()
    b.close()


def test_report_streams_have_their_layouts(server):
    ports = shifted(server.port)
    assert {r.size for r in read_reports(ports["develop"], 3)} == {87}
    assert {r.size for r in read_reports(ports["normal"], 2)} == {145}
    rich = read_reports(ports["rich"], 2)
    assert {r.size for r in rich} == {587} and rich[0].arm_type == 9 and rich[0].axis == 6


def test_develop_stream_runs_at_100_hz(server):
    port = shifted(server.port)["develop"]
    sock = socket.create_connection(("127.0.0.1", port), timeout=3)
    splitter, count = ReportSplitter(), 0
    t0 = time.monotonic()
    while time.monotonic() - t0 < 1.0:
        count += len(splitter.feed(sock.recv(65536)))
    sock.close()
    assert 80 <= count <= 115  # 100 Hz give or take a loaded machine


def test_reports_track_motion(server):
    c = Client(server.port)
    c.call(11, {"servo_id": 8, "enable": 1})
    c.call(19, {"mode": 0})
    c.call(12, {"state": 0})
    c.call(23, {"joints": (1.0, 0, 0, 0, 0, 0, 0), "speed": 1.0, "acc": 10.0, "mvtime": 0})
    deadline = time.monotonic() + 5
    while c.call(13).params["state"] != 2 and time.monotonic() < deadline:
        time.sleep(0.02)
    rep = read_reports(shifted(server.port)["rich"], 1)[0]
    assert rep.joints[0] == pytest.approx(1.0, abs=1e-6) and rep.state == 2 and rep.error_code == 0
    c.close()


def test_hostile_bytes_never_kill_the_simulator(server):
    rng = random.Random(7)
    good = Client(server.port)
    for i in range(300):
        s = socket.create_connection(("127.0.0.1", server.port), timeout=3)
        kind = i % 3
        if kind == 0:
            payload = rng.randbytes(rng.randrange(1, 200))
        elif kind == 1:  # truncated valid frame
            frame = encode_request(23, {"joints": (0.1,) * 7, "speed": 1, "acc": 1, "mvtime": 0})
            payload = frame[: rng.randrange(1, len(frame))]
        else:  # oversized: a length field far beyond any register, then junk
            payload = b"\x00\x01\x00\x02\xff\xf0\x0d" + rng.randbytes(rng.randrange(0, 300))
        s.sendall(payload)
        s.close()
        if i % 50 == 0:
            assert good.call(13).params["state"] in (2, 4, 5)
    # and several thousand random frames down one connection
    s = socket.create_connection(("127.0.0.1", server.port), timeout=3)
    try:
        for _ in range(3000):
            reg = rng.randrange(0, 256)
            body = rng.randbytes(rng.randrange(0, 60))
            s.sendall(b"\x00\x09\x00\x03" + (len(body) + 1).to_bytes(2, "big") + bytes([reg]) + body)
    except OSError:
        pass  # the simulator may drop the offending connection
    s.close()
    assert good.call(1).params["version"].startswith("6,9,")
    good.close()


def test_admin_faults(server):
    c = Client(server.port)
    assert admin(server.port, {"fault": "estop"})["ok"]
    assert c.call(15).params["error_code"] == 1
    assert c.call(13).state & 0x40
    assert admin(server.port, {"fault": "nonsense"})["ok"] is False
    assert admin(server.port, {"set": {"tool_inputs": 3}})["ok"]
    assert c.call(128, {"host_id": 9, "addr": 0x0A14}).params["value"] == 3
    admin(server.port, {"fault": "drop"})
    with pytest.raises((ConnectionError, OSError)):
        for _ in range(50):
            c.call(13)
            time.sleep(0.02)
    d = Client(server.port)  # a new connection is served again
    assert d.call(13).params["state"] == 4
    admin(server.port, {"fault": "silence"})
    d.sock.settimeout(0.3)
    with pytest.raises(socket.timeout):
        d.call(13)
    admin(server.port, {"fault": "clear"})
    d.close()


def test_feedback_frame_when_a_move_finishes(server):
    c = Client(server.port)
    for reg, p in ((11, {"servo_id": 8, "enable": 1}), (19, {"mode": 0}), (12, {"state": 0}),
                   (254, {"mask": 2})):
        c.call(reg, p)
    c.call(23, {"joints": (0.2, 0, 0, 0, 0, 0, 0), "speed": 1.0, "acc": 10.0, "mvtime": 0})
    move_tid = c.tid
    deadline = time.monotonic() + 5
    feedback = None
    while feedback is None and time.monotonic() < deadline:
        c.frames.extend(c.splitter.feed(c.sock.recv(65536)))
        feedback = next((f for f in c.frames if f[6] == 0xFF), None)
    assert feedback is not None and len(feedback) == 21
    assert int.from_bytes(feedback[:2], "big") == move_tid and feedback[8] == 2 and feedback[12] == 0
    c.close()


def test_sim_serve_process(tmp_path):
    port = free_control_port()
    state = tmp_path / "arm.json"
    env = {**os.environ, "XDG_STATE_HOME": str(tmp_path)}
    before = set(glob.glob("/tmp/xarmcontroller_uds_*"))
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "sim", "serve", "--port", str(port),
                             "--speed", "50", "--state", str(state)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        line = proc.stdout.readline()
        assert f"listening on 127.0.0.1:{port}" in line
        c = Client(port)
        c.call(11, {"servo_id": 8, "enable": 1})
        c.call(19, {"mode": 0})
        c.call(12, {"state": 0})
        c.call(23, {"joints": (0.5, 0, 0, 0, 0, 0, 0), "speed": 3.0, "acc": 20.0, "mvtime": 0})
        time.sleep(0.3)
        c.close()
    finally:
        proc.send_signal(signal.SIGINT)
        rc = proc.wait(10)
    assert rc == 0, proc.stderr.read()
    saved = json.loads(state.read_text())
    assert saved["joints"][0] == pytest.approx(0.5, abs=1e-6)
    assert set(glob.glob("/tmp/xarmcontroller_uds_*")) == before


def test_sim_serve_refuses_a_busy_port():
    port = free_control_port()
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", port))
        busy.listen()
        r = subprocess.run([sys.executable, "-m", "lite6cli", "sim", "serve", "--port", str(port)],
                           capture_output=True, text=True, timeout=20)
    assert r.returncode == 3 and "cannot listen" in r.stderr
