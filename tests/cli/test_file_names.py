"""Names that become files (protocol/names.py): `.`, `..`, separators, NUL, control characters
and over-long names are refused with exit 2 before anything is sent, by the client, and by the
simulator when the same names arrive raw."""

from __future__ import annotations

import json
import socket
import time

import pytest

from lite6cli.client.arm import Arm
from lite6cli.client.connection import Connection
from lite6cli.client.transport import TcpTransport
from lite6cli.protocol import studio
from lite6cli.protocol.names import name_problem
from lite6cli.sim.server import ServerThread, served_simulator

from ..helpers import private_env, run_lite6
from ..inprocess import invoke, sent_registers
from ..ports import free_control_port

BAD = [".", "..", "a/b", "../x", "a\\b", "a\0b", "a\tb", "a\nb", "\x7f", "x" * 81, "", " a", ".hidden"]


@pytest.mark.parametrize("name", BAD)
def test_the_one_check_refuses_what_is_not_a_plain_file_name(name):
    assert name_problem(name) is not None


@pytest.mark.parametrize("name", ["default", "cell-2", "pick.v2", "x" * 80, "a b"])
def test_and_takes_plain_names(name):
    assert name_problem(name) is None


@pytest.fixture
def environ(tmp_path):
    return private_env(tmp_path)


@pytest.mark.parametrize("name", BAD)
@pytest.mark.parametrize("verb", ["save", "load"])
def test_traj_save_and_load_refuse_them_and_send_nothing(environ, tmp_path, verb, name):
    result, env = invoke(["--trace", "traj", verb, name], environ)
    assert result.exception is None, result.exception
    err = env.stderr.getvalue()
    assert result.exit_code == 2, err
    assert "trajectory name" in err
    assert sent_registers(err) == []  # not even a connection
    assert not (tmp_path / "state" / "lite6" / "sim").exists() or not any(
        (tmp_path / "state" / "lite6" / "sim").glob("*.traj/*"))


def test_traj_save_dot_as_a_process_then_traj_list_is_clean(environ):
    for name in (".", ".."):
        r = run_lite6(["traj", "save", name], environ)
        assert r.returncode == 2 and "trajectory name" in r.stderr, r.stderr
    r = run_lite6(["--json", "traj", "list"], environ)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["trajectories"] == []


@pytest.mark.parametrize("name", [".", "..", "a/b", "a\tb", "x" * 300])
def test_simulator_names_are_refused_before_any_file_is_made(environ, tmp_path, name):
    r = invoke(["state"], {**environ, "LITE6_ROBOT": f"sim://{name}"})[0]
    assert r.exit_code == 2
    r = invoke(["sim", "serve", "--name", name, "--port", str(free_control_port())], environ)[0]
    assert r.exit_code == 2
    sim_dir = tmp_path / "state" / "lite6" / "sim"
    assert not sim_dir.exists() or sorted(p.name for p in sim_dir.iterdir()) == []


# -- the simulator, sent the same names raw (as another client could) ------------------------------
@pytest.fixture
def served(tmp_path):
    port = free_control_port()
    thread = ServerThread(served_simulator(port=port, state_file=tmp_path / "arm.json")).start()
    thread.port = port
    thread.traj_dir = tmp_path / "arm.traj"
    yield thread
    thread.stop()


def _studio(port: int, body: dict, path: str = studio.API_PATH) -> dict:
    data = json.dumps(body).encode()
    with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
        s.sendall(f"POST {path} HTTP/1.1\r\nContent-Length: {len(data)}\r\n\r\n".encode() + data)
        reply = b""
        while chunk := s.recv(65536):
            reply += chunk
    return json.loads(reply.partition(b"\r\n\r\n")[2])


@pytest.mark.parametrize("name", [".", "..", "../escape", "a/b", "a\tb", "x" * 81])
def test_the_simulator_refuses_the_same_names_sent_raw(served, name):
    arm = Arm(Connection(TcpTransport("127.0.0.1", served.port, 3.0), 3.0)).connect()
    try:
        arm.request("set_traj_record", {"on": 1})
        time.sleep(0.05)
        arm.request("set_traj_record", {"on": 0})
        saved = arm.request("save_traj", {"filename": "ok"})
        assert saved is not None
        status = arm.request("get_traj_rw_status").params["status"]
        assert status == 5  # the plain name saves (the recording is not empty)
        for register in ("save_traj", "load_traj"):
            reply = arm.request(register, {"filename": name})  # no client check: the bytes as sent
            assert reply is not None  # answered, the connection kept
            assert arm.request("get_traj_rw_status").params["status"] in (3, 6, 5, 2)
        assert arm.request("get_state").params is not None  # still serving on the same connection
    finally:
        arm.conn.close()
    ports = {"studio": served.port + (18333 - 502)}
    listed = _studio(ports["studio"], {"cmd": studio.LIST_CMD}, studio.LIST_PATH)["res"][1]
    assert [t["name"] for t in listed] == ["ok"]
    assert sorted(p.name for p in served.traj_dir.iterdir()) == ["ok"]
    assert not (served.traj_dir.parent / "escape").exists()
    deleted = _studio(ports["studio"], {"cmd": studio.DELETE_CMD, "args": [{"filename": name}]})
    assert deleted["code"] == 1  # no such trajectory: nothing outside the folder is touched
    assert served.traj_dir.is_dir()
