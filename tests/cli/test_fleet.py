"""Many arms: -r NAME and -r @GROUP through the inventory, the serial check, the fan-out and its
recap and exit code, Ctrl-C of a fan-out stopping every arm, and the lease per arm
(docs/AUTOMATION.md). Every arm is a simulator served on its own loopback ports."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import ExitStack
from pathlib import Path

import pytest

from lite6cli.protocol.ports import shifted
from lite6cli.sim.store import serials_for

from ..helpers import private_env, run_lite6, serve
from ..ports import _free, free_control_port


@pytest.fixture
def cell(request, tmp_path: Path) -> Iterator[tuple[list, dict[str, str]]]:
    """Three served arms a, b, c in group `cell` (and a host `gone` on a port nobody serves, in
    group `with_gone`), the inventory in the config folder: (servers, environment). Simulated
    time runs 50x, or at the speed a test marks with @pytest.mark.parametrize("cell", [S])."""
    speed = getattr(request, "param", 50)
    with ExitStack() as stack:
        sims = []
        for _ in range(3):
            sim = serve(speed=speed)
            stack.callback(sim.stop)
            sims.append(sim)
        env = private_env(tmp_path)
        lines = ["all:", "  children:", "    cell:", "      hosts:"]
        for name, sim in zip("abc", sims):
            port = sim.target.rsplit(":", 1)[1]
            lines += [f"        {name}:", "          ansible_host: 127.0.0.1",
                      f"          lite6_target: {sim.target}", f"          lite6_serial: {serials_for(':' + port)[0]}"]
        lines += ["    with_gone:", "      children:", "        cell:", "      hosts:", "        gone:",
                  f"          lite6_target: tcp://127.0.0.1:{free_control_port()}"]
        inv = tmp_path / "config" / "lite6" / "inventory.yaml"
        inv.parent.mkdir(parents=True)
        inv.write_text("\n".join(lines) + "\n")
        yield sims, env


def lite6_json(env: dict[str, str], *args: str, code: int = 0) -> dict:
    out = run_lite6(["--json", *args], env)
    assert out.returncode == code, out.stdout + out.stderr
    return json.loads(out.stdout)


def test_r_name_picks_a_host_and_its_serial_is_checked(cell, tmp_path: Path) -> None:
    sims, env = cell
    doc = lite6_json(env, "-r", "b", "info")
    assert doc["arm_sn"] == serials_for(":" + sims[1].target.rsplit(":", 1)[1])[0]
    # the same address under another serial: a wrong arm, refused before anything but the reads
    wrong = tmp_path / "wrong.yaml"
    wrong.write_text(f"all:\n  hosts:\n    b:\n      lite6_target: {sims[1].target}\n"
                     "      lite6_serial: LI1006S0000000\n")
    out = run_lite6(["-i", str(wrong), "-r", "b", "--trace", "enable"], env)
    assert out.returncode == 3, out.stderr
    assert "has serial" in out.stderr and "LI1006S0000000" in out.stderr
    sent = [line.split("  ")[1].split()[0] for line in out.stderr.splitlines() if line.startswith("-> ")]
    assert sent == ["get_version", "get_robot_sn"]
    assert lite6_json(env, "-r", "b", "status")["state"] == 4  # still stopped: nothing enabled


def test_fan_out_status_recap_and_exit_code(cell) -> None:
    sims, env = cell
    doc = lite6_json(env, "-r", "@cell", "status")
    assert [a["name"] for a in doc["arms"]] == ["a", "b", "c"]
    assert {a["status"] for a in doc["arms"]} == {"ok"} and doc["exit"] == 0
    assert [a["result"]["target"] for a in doc["arms"]] == [s.target for s in sims]
    # one arm unreachable: marked so, the others ok, the exit code the worst (3)
    doc = lite6_json(env, "-r", "@with_gone", "status", code=3)
    status = {a["name"]: a["status"] for a in doc["arms"]}
    assert status == {"a": "ok", "b": "ok", "c": "ok", "gone": "unreachable"}
    assert doc["recap"] == {"ok": 3, "changed": 0, "failed": 0, "unreachable": 1, "interrupted": 0, "stopped": 0,
                           "skipped": 0}
    # without --json: one prefixed line per arm line, then the recap
    out = run_lite6(["-r", "@cell", "-r", "gone", "get", "joints"], env)
    assert out.returncode == 3
    lines = out.stdout.splitlines()
    assert {line.split(" | ")[0].strip() for line in lines if " | " in line} == {"a", "b", "c"}
    assert "RECAP" in lines
    assert any(line.startswith("gone") and "unreachable=1" in line for line in lines)
    assert any(line.startswith("gone") and "cannot connect" in line for line in out.stderr.splitlines())


def test_fan_out_moves_every_arm_and_sets_each(cell) -> None:
    sims, env = cell
    assert lite6_json(env, "-r", "@cell", "enable")["exit"] == 0
    doc = lite6_json(env, "-r", "@cell", "--forks", "2", "move", "joint", "10", "5", "20", "0", "15", "-5",
                     "--speed", "60")
    assert doc["recap"]["ok"] == 3
    for sim in sims:
        joints = lite6_json(env, "-r", sim.target, "get", "joints")["joints"]
        assert joints == pytest.approx([10, 5, 20, 0, 15, -5], abs=0.01)
    assert lite6_json(env, "-r", "@cell", "--serial", "1", "set", "tcp-offset", "0", "0", "40", "0", "0", "0",
                      )["recap"]["changed"] == 3
    for sim in sims:
        assert lite6_json(env, "-r", sim.target, "get", "tcp-offset")["tcp_offset"][2] == pytest.approx(40)


@pytest.mark.parametrize("cell", [1], indirect=True)  # real time: the motion lasts to be interrupted
def test_ctrl_c_of_a_fan_out_stops_every_arm(cell) -> None:
    sims, env = cell
    assert lite6_json(env, "-r", "@cell", "enable")["exit"] == 0
    proc = subprocess.Popen([sys.executable, "-m", "lite6cli", "-r", "@cell", "move", "joint", "90", "0", "0",
                             "0", "0", "0", "--speed", "5"], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 30
        while not all(sim.call(lambda c: c.s.state) == 1 for sim in sims):
            assert time.monotonic() < deadline and proc.poll() is None, "the arms never all moved"
            time.sleep(0.02)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 130, out + err
    for sim in sims:
        assert sim.call(lambda c: c.s.state) == 4  # stopped, not still moving
        assert lite6_json(env, "-r", sim.target, "get", "joints")["joints"][0] < 89


@pytest.mark.parametrize("cell", [1], indirect=True)
def test_the_lease_refuses_a_second_mover_not_a_reader(cell) -> None:
    sims, env = cell
    lite6_json(env, "-r", "a", "enable")
    first = subprocess.Popen([sys.executable, "-m", "lite6cli", "-r", "a", "move", "joint", "60", "0", "0",
                              "0", "0", "0", "--speed", "5"], env=env, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 30
        while sims[0].call(lambda c: c.s.state) != 1:
            assert time.monotonic() < deadline and first.poll() is None
            time.sleep(0.02)
        second = run_lite6(["-r", "a", "move", "joint", "0", "0", "0", "0", "0", "0"], env)
        assert second.returncode == 1, second.stderr
        assert f"pid {first.pid}" in second.stderr and "move joint" in second.stderr
        # the same arm by its address: the lease is named by the serial, so it is the same lease
        reader = run_lite6(["-r", "a", "status"], env)
        assert reader.returncode == 0, reader.stderr  # readers are never blocked
        # another arm is free
        assert run_lite6(["-r", "b", "enable"], env).returncode == 0
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=60)
    # once the first has ended, a mover gets the lease (waiting for it if need be)
    assert run_lite6(["-r", "a", "--wait-lease", "5", "enable"], env).returncode == 0
    assert run_lite6(["-r", "a", "--wait-lease", "5", "move", "joint", "1", "0", "0", "0", "0", "0"],
                     env).returncode == 0


def test_one_sim_serve_process_serves_many_arms_each_its_own(tmp_path: Path) -> None:
    env = private_env(tmp_path)
    for _ in range(50):  # three arms 10 ports apart, every shifted port free
        base = free_control_port()
        if all(_free(p) for k in (1, 2)
               for p in (base + 10 * k, *shifted(base + 10 * k).values())):
            break
    server = subprocess.Popen([sys.executable, "-m", "lite6cli", "--json", "sim", "serve", "--port", str(base),
                               "--arms", "3"], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        ports = [json.loads(server.stdout.readline())["listening"]["port"] for _ in range(3)]
        assert ports == [base, base + 10, base + 20]
        args = [a for p in ports for a in ("-r", f"tcp://127.0.0.1:{p}")]
        doc = lite6_json(env, *args, "info")
        serials = [a["result"]["arm_sn"] for a in doc["arms"]]
        assert serials == [serials_for(f":{p}")[0] for p in ports] and len(set(serials)) == 3
    finally:
        server.send_signal(signal.SIGINT)
        server.communicate(timeout=30)
    assert server.returncode == 0


def test_arms_lists_what_each_arm_answers(cell, tmp_path: Path) -> None:
    sims, env = cell
    doc = lite6_json(env, "arms", code=3)  # `gone` answers nothing: exit 3
    rows = {r["name"]: r for r in doc["arms"]}
    assert list(rows) == ["a", "b", "c", "gone"]
    for name, sim in zip("abc", sims):
        assert rows[name]["reachable"] and rows[name]["problem"] is None
        assert rows[name]["serial"] == rows[name]["expected_serial"] == serials_for(":" + sim.target.rsplit(":", 1)[1])[0]
        assert rows[name]["state"] in (2, 4) and rows[name]["error"] == 0
    assert not rows["gone"]["reachable"] and "cannot connect" in rows["gone"]["problem"]
    assert lite6_json(env, "arms", "@cell")["arms"][0]["name"] == "a"  # all three answer: exit 0
    out = run_lite6(["arms", "@cell"], env)
    assert out.returncode == 0 and out.stdout.splitlines()[0].split()[:3] == ["name", "target", "reachable"]


RECIPE = """version: 1
name: Two moves
units: {angles: deg}
steps:
  - move_joint: {to: [0, 10, 30, 0, 20, 0], speed: 60}
  - move_line: {to: [200, 0, 200, 180, 0, 0], speed: 150}
"""


def test_run_a_recipe_on_a_group_and_one_unreachable(cell, tmp_path: Path) -> None:
    sims, env = cell
    recipe = tmp_path / "two.yaml"
    recipe.write_text(RECIPE)
    assert lite6_json(env, "-r", "@cell", "enable")["exit"] == 0
    doc = lite6_json(env, "-r", "@with_gone", "run", str(recipe), code=3)
    assert {a["name"]: a["status"] for a in doc["arms"]} == {"a": "ok", "b": "ok", "c": "ok", "gone": "unreachable"}
    for sim in sims:  # every arm at the recipe's end pose
        pose = lite6_json(env, "-r", sim.target, "get", "position")["position"]
        assert pose[:3] == pytest.approx([200, 0, 200], abs=0.1)


@pytest.mark.parametrize("cell", [1], indirect=True)
def test_stop_on_fault_stops_the_others(cell) -> None:
    sims, env = cell
    assert lite6_json(env, "-r", "a", "-r", "b", "enable")["exit"] == 0  # c is not: its move fails (exit 4)
    doc = lite6_json(env, "-r", "a", "-r", "b", "-r", "c", "--stop-on-fault", "move", "joint", "90", "0", "0",
                     "0", "0", "0", "--speed", "5", code=4)
    status = {a["name"]: a["status"] for a in doc["arms"]}
    assert status == {"a": "stopped", "b": "stopped", "c": "failed"}, doc  # exit: c's fault, 4
    for sim in sims:
        assert sim.call(lambda c: c.s.state) != 1  # nothing left moving


def test_set_reads_first_changed_and_check_writes_nothing(cell) -> None:
    sims, env = cell
    first = lite6_json(env, "-r", "@cell", "set", "tcp-load", "0.3", "0", "0", "30")
    assert first["recap"]["changed"] == 3 and {a["status"] for a in first["arms"]} == {"changed"}
    again = lite6_json(env, "-r", "@cell", "set", "tcp-load", "0.3", "0", "0", "30")
    assert again["recap"]["ok"] == 3 and [a["result"]["changed"] for a in again["arms"]] == [False] * 3
    out = run_lite6(["-r", "a", "--trace", "set", "tcp-load", "0.3", "0", "0", "30"], env)
    assert out.returncode == 0 and "set_load_param" not in out.stderr and "nothing sent" in out.stdout
    # --check: reads the arm, says it would change, sends no write
    out = run_lite6(["-r", "a", "--trace", "--json", "set", "tcp-load", "0.5", "0", "0", "30", "--check"], env)
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["changed"] is True and doc["check"] is True and doc["before"] == pytest.approx([0.3, 0, 0, 30], abs=1e-3)
    assert "set_load_param" not in out.stderr
    assert lite6_json(env, "-r", "a", "get", "tcp-load")["tcp_load"]["mass"] == pytest.approx(0.3, abs=1e-3)
    # a setting lite6 cannot read back: --check refuses rather than guess
    assert run_lite6(["-r", "a", "set", "tcp-jerk", "1000", "--check"], env).returncode == 2


def test_the_python_api_connects_by_inventory_name(cell) -> None:
    import lite6cli as lite6

    sims, env = cell
    with lite6.connect("c", environ=env) as arm:  # the inventory in env's config folder
        assert arm.target == sims[2].target
        arm.enable()
        arm.move_joint([5, 0, 10, 0, 5, 0], speed=60)
    assert lite6_json(env, "-r", "c", "get", "joints")["joints"] == pytest.approx([5, 0, 10, 0, 5, 0], abs=0.01)


@pytest.mark.parametrize("cell", [4], indirect=True)
def test_wait_lease_waits_for_the_first_mover(cell) -> None:
    sims, env = cell
    lite6_json(env, "-r", "a", "enable")
    first = subprocess.Popen([sys.executable, "-m", "lite6cli", "-r", "a", "move", "joint", "40", "0", "0",
                              "0", "0", "0", "--speed", "10"], env=env, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 30
        while sims[0].call(lambda c: c.s.state) != 1:
            assert time.monotonic() < deadline and first.poll() is None
            time.sleep(0.02)
        # queued behind the first: it waits for the lease, then moves from where the first ended
        second = run_lite6(["-r", "a", "--wait-lease", "120", "--json", "move", "joint", "0", "0", "0", "0", "0",
                            "0", "--speed", "60"], env)
        assert first.wait(60) == 0, first.stderr.read() if first.stderr else ""
        assert second.returncode == 0, second.stderr
    finally:
        if first.poll() is None:
            first.kill()
        first.communicate()
    assert lite6_json(env, "-r", "a", "get", "joints")["joints"] == pytest.approx([0] * 6, abs=0.01)
