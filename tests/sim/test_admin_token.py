"""The admin channel is its owner's alone, and so is every file the tool keeps (docs/DESIGN.md §3)."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from lite6cli.protocol.ports import shifted
from lite6cli.sim import admin_token
from lite6cli.sim.admin_client import admin_request

from ..helpers import ROOT, private_env, run_lite6, serving, stop_simulators

NOBODY = 65534

# another local user's client: a bare socket, one JSON line, the reply printed
_AS_NOBODY = textwrap.dedent("""
    import encodings.idna, json, os, socket, sys  # loaded first: nobody cannot read root's stdlib
    os.setgroups([]); os.setgid(%(uid)d); os.setuid(%(uid)d)
    for line in sys.argv[2:]:
        with socket.create_connection(("127.0.0.1", int(sys.argv[1])), timeout=5) as s:
            s.sendall(line.encode() + b"\\n")
            data = b""
            while not data.endswith(b"\\n"):
                chunk = s.recv(65536)
                if not chunk:
                    break
                data += chunk
        print(data.decode().strip())
""") % {"uid": NOBODY}


@pytest.mark.skipif(os.geteuid() != 0, reason="switching to another uid needs root (as in CI)")
def test_an_admin_request_from_another_uid_is_refused_and_the_arm_untouched():
    with serving(5) as sim:
        admin = shifted(sim.server.port)["admin"]
        guessed = json.dumps({"fault": "estop", "token": "0" * 32})
        requests = [json.dumps({"fault": "estop"}), guessed, json.dumps({"stop": True}),
                    json.dumps({"reset": True}), json.dumps({"input": {"io": "controller", "pin": 2, "value": 1}})]
        done = subprocess.run([sys.executable, "-c", _AS_NOBODY, str(admin), *requests],
                              capture_output=True, text=True, timeout=30, cwd="/")
        assert done.returncode == 0, done.stderr
        replies = [json.loads(line) for line in done.stdout.splitlines()]
        assert len(replies) == len(requests)
        assert all(r["ok"] is False and "token" in r["error"] for r in replies), replies
        estop, inputs, state = sim.call(lambda ctl: (ctl.s.estop_pressed, ctl.s.io.controller_inputs, ctl.s.state))
        assert (estop, inputs) == (0, 0)
        # still serving, and its owner (who can read the token) is obeyed
        token_file = Path(admin_token.token_path(sim.server.port))
        assert stat.S_IMODE(token_file.stat().st_mode) == 0o600
        assert stat.S_IMODE(token_file.parent.stat().st_mode) == 0o700
        assert admin_request("127.0.0.1", sim.server.port, {"fault": "estop"})["ok"] is True
        assert sim.call(lambda ctl: ctl.s.estop_pressed) == 1


def test_a_request_without_the_token_is_refused_even_by_the_owner():
    with serving(5) as sim:
        reply = admin_request("127.0.0.1", sim.server.port, {"fault": "estop"}, token="not-the-token")
        assert reply["ok"] is False and "token" in reply["error"]
        assert sim.call(lambda ctl: ctl.s.estop_pressed) == 0


def _modes(root: Path) -> dict[str, int]:
    return {str(p.relative_to(root)): stat.S_IMODE(p.stat().st_mode) for p in [root, *root.rglob("*")]}


@pytest.mark.parametrize("umask", [0o022, 0o000])
def test_files_are_0600_and_folders_0700_whatever_the_umask(tmp_path, umask):
    env = private_env(tmp_path, background=True, idle=30)
    env["LITE6_SIM_SPEED"] = "20"
    state = tmp_path / "state"

    def lite6(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "lite6cli", *args], env=env, cwd=ROOT, text=True,
                              capture_output=True, timeout=60, preexec_fn=lambda: os.umask(umask))

    try:
        for args in (["enable"], ["traj", "record", "start"],
                     ["move", "joint", "10", "0", "0", "0", "0", "0", "--speed", "60"],
                     ["traj", "record", "stop"], ["traj", "save", "kept.traj"],
                     ["log", str(tmp_path / "out" / "rows.csv"), "--duration", "0.2"]):
            done = lite6(*args)
            assert done.returncode == 0, (args, done.stdout + done.stderr)
        recipe = tmp_path / "fails.yaml"
        recipe.write_text("version: 1\nname: fails\nsteps:\n  - move_joint: {to: {joints: [0, 0, 0, 0, 0, 0]}}\n"
                          "  - stop: {message: halt, error: true}\n")
        lite6("run", str(recipe))  # a stopped run writes its checkpoint
    finally:
        stop_simulators(tmp_path)
    modes = _modes(state)
    files = {p: m for p, m in modes.items() if (state / p).is_file()}
    folders = {p: m for p, m in modes.items() if (state / p).is_dir()}
    assert any(p.endswith(".log") for p in files) and any(p.endswith(".lock") for p in files)
    assert any(p.endswith(".json") for p in files) and any("kept.traj" in p for p in files)
    assert {p: m for p, m in files.items() if m != 0o600} == {}
    assert {p: m for p, m in folders.items() if m != 0o700} == {}
    out = tmp_path / "out"
    assert stat.S_IMODE(out.stat().st_mode) == 0o700
    assert stat.S_IMODE((out / "rows.csv").stat().st_mode) == 0o600


def test_sim_serve_on_its_own_says_where_its_admin_token_is(tmp_path):
    from ..ports import free_control_port

    port = free_control_port()
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "sim", "serve", "--port", str(port)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=private_env(tmp_path))
    try:
        line = proc.stdout.readline()
    finally:
        proc.terminate()
        proc.wait(10)
    assert f"its token in {admin_token.token_path(port)}" in line, line
    assert not os.path.exists(admin_token.token_path(port))  # withdrawn when it stopped
    assert run_lite6(["sim", "status"], private_env(tmp_path)).returncode in (0, 1)
