"""Brakes, per-joint motor state, TI2, the report-only reads, firmware versions, ping, and the
trajectory list/delete of the Studio HTTP service: wire bytes as the SDK sends them, the
simulator's behaviour, bad input (exit 2, nothing sent) and the --json shapes."""

from __future__ import annotations

import json
import sys

import pexpect
import pytest

from ..helpers import private_env, serving
from ..inprocess import invoke
from ..interop.sdk_frames import capture_one
from ..standin import StandIn


@pytest.fixture
def env(tmp_path):
    return private_env(tmp_path, sim_speed=50)


def ok(env, *args):
    result, e = invoke(list(args), env)
    assert result.exit_code == 0, (args, e.stderr.getvalue(), result.exception)
    return e.stdout.getvalue()


def js(env, *args):
    return json.loads(ok(env, "--json", *args))


def tail(frame: bytes) -> bytes:
    """Length, register and parameters: what does not depend on the tid and protocol id."""
    return frame[4:]


# -- wire: the bytes the SDK sends for the same call ---------------------------------------------

@pytest.mark.parametrize("args,sdk", [
    (("brake", "release", "3", "--yes"), lambda c: c.set_brake(3, 1)),  # set_servo_detach(3)
    (("brake", "release", "all", "--yes"), lambda c: c.set_brake(8, 1)),
    (("brake", "engage", "J6"), lambda c: c.set_brake(6, 0)),
])
def test_brake_frames_are_the_sdks(env, standin, args, sdk):
    ok(env, "-r", standin.target, *args)
    (frame,) = standin.frames_of(18)
    assert tail(frame) == tail(capture_one(sdk))


def test_joint_states_is_one_read_as_the_sdks_get_joint_states(env, standin):
    ok(env, "-r", standin.target, "get", "joint-states")
    (frame,) = standin.frames_of(42)
    assert tail(frame) == tail(capture_one(lambda c: c.get_joint_states(num=3)))


def test_versions_read_three_words_of_each_part_as_the_sdk(env, standin):
    ok(env, "-r", standin.target, "info", "--versions")
    servo, tool = standin.frames_of(102), standin.frames_of(128)
    assert [tail(f) for f in servo] == [tail(capture_one(lambda c, n=n, a=a: c.servo_addr_r16(n, a)))
                                        for n in range(1, 7) for a in (0x0801, 0x0802, 0x0803)]
    assert [tail(f) for f in tool] == [tail(capture_one(lambda c, a=a, b=b: c.tgpio_addr_r16(a, bid=b)))
                                       for b in (9, 10) for a in (0x0801, 0x0802, 0x0803)]


def test_tool_get_reads_ti2_where_the_sdk_does(env, standin):
    ok(env, "-r", standin.target, "gpio", "tool", "get")
    frames = [tail(f) for f in standin.frames_of(128)]
    assert tail(capture_one(lambda c: c.tgpio_addr_r16(0x0A12))) in frames


def test_ping_times_count_get_state_requests(env, standin):
    d = js(env, "-r", standin.target, "ping", "--count", "3")
    assert standin.registers() == [1, 13, 13, 13]  # the handshake, then the timed reads
    assert d["count"] == 3 and len(d["rtt_ms"]) == 3 and d["min_ms"] <= d["avg_ms"] <= d["max_ms"]
    assert set(d) == {"target", "count", "connect_ms", "rtt_ms", "min_ms", "avg_ms", "max_ms"}


# -- bad input: exit 2, nothing sent -----------------------------------------------------------

@pytest.mark.parametrize("args", [
    ("brake", "release", "7", "--yes"), ("brake", "engage", "J0"), ("brake", "release", "two", "--yes"),
    ("brake", "release", "3"),  # no terminal and no --yes: refused
    ("ping", "--count", "0"), ("traj", "delete", "a b"), ("traj", "length", "../x"),
])
def test_bad_input_sends_nothing(env, standin, args):
    result, e = invoke(["-r", standin.target, *args], env)
    assert result.exit_code == 2, e.stderr.getvalue()
    assert standin.frames == []


def test_a_dry_run_ping_times_nothing(env):
    result, e = invoke(["--dry-run", "ping", "--count", "2"], env)
    assert result.exit_code == 0, e.stderr.getvalue()
    assert e.stdout.getvalue() == "dry run: the frames above are what ping sends; nothing was sent or timed\n"
    assert "get_state" in e.stderr.getvalue()  # the frame it would send


def test_ping_without_a_controller_is_exit_3(env):
    s = StandIn()
    target = s.target
    s.close()  # nothing listens there now
    result, e = invoke(["--json", "-r", target, "ping"], env)
    assert result.exit_code == 3 and json.loads(e.stdout.getvalue())["error"]["kind"] == "connection"


# -- the simulator ---------------------------------------------------------------------------------

def test_a_released_brake_is_reported_per_joint_and_engaging_holds_it(env):
    ok(env, "enable")
    assert js(env, "status")["motors"] == {"enabled": [True] * 6, "brake_released": [True] * 6}
    d = js(env, "brake", "release", "2", "--yes")
    assert d == {"brake": "released", "joint": 2}
    st = js(env, "status")
    assert st["motors"]["enabled"] == [True, False, True, True, True, True]
    assert st["motors"]["brake_released"] == [True] * 6 and st["state"] == 4
    assert "motors enabled        J1, J3, J4, J5, J6" in ok(env, "status")
    assert js(env, "brake", "engage", "all") == {"brake": "engaged", "joint": "all"}
    assert js(env, "status")["motors"] == {"enabled": [False] * 6, "brake_released": [False] * 6}
    assert "brakes released       none (all held)" in ok(env, "status")


@pytest.mark.parametrize("answer,code", [("y", 0), ("n", 2)])
def test_brake_release_asks_on_a_terminal(tmp_path, answer, code):
    env = private_env(tmp_path, sim_speed=50)
    child = pexpect.spawn(sys.executable, ["-m", "lite6cli", "brake", "release", "4"], env=env,
                          encoding="utf-8", timeout=30)
    child.expect(r"lets it fall under gravity.*\[y/N\]")
    child.sendline(answer)
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == code
    released = json.loads(invoke(["--json", "status"], env)[1].stdout.getvalue())["motors"]["brake_released"]
    assert released[3] is (code == 0)


def test_ti2_from_the_simulator(env):
    assert js(env, "gpio", "tool", "get")["inputs"] == [0, 0, 0]
    ok(env, "sim", "input", "tool", "2", "1")
    d = js(env, "gpio", "tool", "get")
    assert d["inputs"] == [0, 0, 1]
    assert "TI0, TI1, TI2  0, 0, 1" in ok(env, "gpio", "tool", "get")
    result, e = invoke(["sim", "input", "tool", "3", "1"], env)
    assert result.exit_code == 2 and "0-2" in e.stderr.getvalue()


def test_the_report_only_reads(env):
    assert js(env, "get", "reset-on-stop")["reset_on_stop"] == {"controller_outputs": 0, "tool_outputs": 0}
    ok(env, "proto", "set_simulation_robot", "--on", "1")
    assert js(env, "get", "simulation")["simulation"] == 1
    ok(env, "proto", "set_self_collis_check", "--on", "0")
    assert js(env, "get", "self-collision")["self_collision"] == {"on": 0, "tool_type": 0,
                                                                    "tool_params": [0.0] * 6}
    ok(env, "proto", "set_cartv_continue", "--on", "1")
    assert js(env, "get", "cart-continuous")["cart_continuous"] == 1
    assert js(env, "get", "master-slave-ids")["master_slave_ids"] == {"master_id": 170, "slave_id": 85}


def test_joint_states_in_user_units(env):
    ok(env, "enable")
    ok(env, "move", "joint", "30", "0", "20", "0", "0", "0")
    d = js(env, "get", "joint-states")["joint_states"]
    assert d["positions"] == pytest.approx([30, 0, 20, 0, 0, 0], abs=1e-3)
    assert d["speeds"] == [0.0] * 6 and len(d["torques"]) == 6
    r = js(env, "--radians", "get", "joint-states")
    assert r["joint_states"]["positions"][0] == pytest.approx(0.5236, abs=1e-4) and r["units"]["angles"] == "rad"


def test_info_versions(env):
    d = js(env, "info", "--versions")["versions"]
    assert d == {**{f"J{n}": "2.3.0" for n in range(1, 7)}, "tool_board": "1.0.0", "base_board": "1.1.0"}
    assert "base board firmware  1.1.0" in ok(env, "info", "--versions")
    assert "versions" not in js(env, "info")


def _saved(env, name):
    ok(env, "enable")
    ok(env, "traj", "record", "start")
    ok(env, "move", "joint", "10", "0", "10", "0", "0", "0")
    ok(env, "traj", "record", "stop")
    ok(env, "traj", "save", name)


def test_traj_list_length_delete_in_process(env):
    assert js(env, "traj", "list") == {"trajectories": []}
    _saved(env, "one.traj")
    (t,) = js(env, "traj", "list")["trajectories"]
    assert t["name"] == "one.traj" and t["seconds"] > 0 and t["samples"] == round(t["seconds"] * 100)
    assert js(env, "traj", "length", "one.traj") == {"name": "one.traj", "seconds": t["seconds"],
                                                    "samples": t["samples"]}
    assert js(env, "traj", "delete", "one.traj") == {"deleted": "one.traj"}
    assert js(env, "traj", "list") == {"trajectories": []}
    for args in (("traj", "delete", "one.traj"), ("traj", "length", "one.traj")):
        result, e = invoke(list(args), env)
        assert result.exit_code == 4 and "one.traj" in e.stderr.getvalue()


def test_traj_list_and_delete_over_http_on_a_served_simulator_and_the_sdk_agrees(env):
    from xarm.x3.record import Record
    from xarm.x3.studio import Studio

    from lite6cli.protocol.ports import shifted

    with serving(50) as sim:
        t = sim.target
        for args in (("enable",), ("traj", "record", "start"), ("move", "joint", "10", "0", "10", "0", "0", "0"),
                     ("traj", "record", "stop"), ("traj", "save", "a.traj"), ("traj", "save", "b.traj")):
            ok(env, "-r", t, *args)
        assert [x["name"] for x in js(env, "-r", t, "traj", "list")["trajectories"]] == ["a.traj", "b.traj"]
        # the SDK's own calls against the simulator's Studio port (its 18333 is hard-coded: the
        # host it is given carries our port and path, and its ":18333/..." becomes a URL fragment)
        port = shifted(sim.server.port)["studio"]

        class Connected:
            connected = True
            _port = f"127.0.0.1:{port}/cmd#"

        code, listed = Record.get_trajectories(Connected())
        assert code == 0 and [x["name"] for x in listed] == ["a.traj", "b.traj"]
        assert listed[0]["duration"] == js(env, "-r", t, "traj", "length", "a.traj")["seconds"]
        assert Studio(f"127.0.0.1:{port}/v2/api#", ignore_warnning=True).delete_trajectory("a.traj") == 0
        assert [x["name"] for x in js(env, "-r", t, "traj", "list")["trajectories"]] == ["b.traj"]
        ok(env, "-r", t, "traj", "delete", "b.traj")
        assert js(env, "-r", t, "traj", "list")["trajectories"] == []


def test_traj_list_says_when_the_studio_service_is_not_there(env, standin):
    # a controller without Studio: nothing on its Studio port
    result, e = invoke(["-r", standin.target, "traj", "list"], env)
    assert result.exit_code == 3 and "Studio service does not answer" in e.stderr.getvalue()


def test_a_dry_run_brake_change_says_nothing_was_sent(env):
    assert ok(env, "--dry-run", "brake", "release", "2", "--yes").endswith(
        "dry run: the frame above would release the brake of J2; nothing was sent\n")
    assert js(env, "--dry-run", "brake", "engage", "all") == {"brake": "engage", "joint": "all", "dry_run": True}
    assert js(env, "brake", "engage", "2") == {"brake": "engaged", "joint": 2}
