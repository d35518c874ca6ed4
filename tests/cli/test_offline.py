"""The offline commands (`decode`, `registers`, `--version`) through the real entry point."""

from __future__ import annotations

import json
import subprocess

import pytest

from lite6cli import __version__
from lite6cli.protocol import REGISTERS, encode_report

from ..helpers import private_env, run_lite6

MOVE_JOINT = ("00 01 00 02 00 29 17 92 0A 86 3F" + " 00" * 24 + " C2 B8 B2 3E 58 A0 0B 41 00 00 00 00")


def lite6(*args: str, env: dict | None = None, input: str | None = None) -> subprocess.CompletedProcess:
    return run_lite6(args, {**private_env(), **(env or {})}, input=input)


def test_version():
    r = lite6("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"lite6 {__version__}"


def test_help_lists_the_verbs_with_an_example():
    r = lite6("--help")
    assert r.returncode == 0
    assert "decode" in r.stdout and "registers" in r.stdout and "Examples:" in r.stdout


def test_decode_move_joint_human():
    r = lite6("decode", *MOVE_JOINT.split())
    assert r.returncode == 0, r.stderr
    assert "register 23 (0x17) move_joint" in r.stdout
    assert "60°" in r.stdout and "20°/s" in r.stdout and "500°/s^2" in r.stdout
    assert "\x1b[" not in r.stdout  # plain when piped


def test_decode_json_has_named_fields_with_units():
    r = lite6("decode", "--json", MOVE_JOINT)
    doc = json.loads(r.stdout)
    assert doc["kind"] == "request" and doc["register"] == 23 and doc["name"] == "move_joint"
    assert doc["fields"]["speed"]["unit"] == "rad/s"
    assert doc["fields"]["speed"]["value"] == pytest.approx(0.3490658, rel=1e-6)
    assert doc["fields"]["joints"]["value"][0] == pytest.approx(1.0471976, rel=1e-6)


def test_global_json_flag_and_env_var():
    a = json.loads(lite6("--json", "decode", "0001000200030D0002").stdout)
    b = json.loads(lite6("decode", "0001000200030D0002", env={"LITE6_JSON": "1"}).stdout)
    assert a == b and a["kind"] == "response" and a["fields"] == {"state": 2}


def test_decode_response_flags():
    doc = json.loads(lite6("decode", "--json", "00 01 00 02 00 02 0B 10").stdout)
    assert doc["kind"] == "response" and doc["state"] == 16 and doc["flags"] == ["not-ready"]


def test_decode_several_frames_in_a_row():
    r = lite6("--json", "decode", "00 01 00 02 00 03 0B 08 01", "00 02 00 02 00 01 0D")
    docs = json.loads(r.stdout)
    assert [d["name"] for d in docs] == ["motion_en", "get_state"]
    assert [d["tid"] for d in docs] == [1, 2]


def test_decode_as_overrides_the_guess():
    # 0C 00 is both SET_STATE(0) and its reply
    guess = json.loads(lite6("--json", "decode", "00 01 00 02 00 02 0C 00").stdout)
    assert guess["kind"] == "request" and any("--as response" in n for n in guess["notes"])
    forced = json.loads(lite6("--json", "decode", "--as", "response", "00 01 00 02 00 02 0C 00").stdout)
    assert forced["kind"] == "response" and forced["state"] == 0


def test_decode_report_auto_detected():
    frame = encode_report({"state": 1, "mode": 0, "joints": (0.5,) + (0.0,) * 6,
                           "pose": (87.0, 0.0, 154.2, 3.1415927, 0.0, 0.0), "arm_type": 9, "axis": 6},
                          "rich")
    doc = json.loads(lite6("--json", "decode", frame.hex()).stdout)
    assert doc["kind"] == "report" and doc["stream"] == "rich" and doc["size"] == 587
    assert doc["fields"]["arm_type"] == 9 and doc["fields"]["state"] == 1
    assert doc["fields"]["pose"]["value"][0] == pytest.approx(87.0)


def test_decode_feedback_frame():
    frame = "00 07 00 03 00 0F FF 00 02 15 00 01 00 00 00 00 00 00 00 12 34"
    doc = json.loads(lite6("--json", "decode", frame).stdout)
    assert doc["kind"] == "feedback" and doc["tid"] == 7 and doc["name"] == "move_line"
    assert doc["fields"]["feedback_type"] == 2 and doc["fields"]["code"] == 0


@pytest.mark.parametrize("args,needle", [
    (["zz"], "not a hex digit"),
    (["0 01"], "odd number"),
    (["00 01 00 02 00 25 15 00"], "truncated"),
    (["--as", "request", "00 01 00 02 00 05 0D 00 00 00 00"], "fit"),  # GET_STATE takes no parameters
    (["--as", "response", "00 01 00 02 00 02 29 00"], "shorter"),  # GET_TCP_POSE answers 24 bytes
    (["--as", "report", "00 00 00 57 00"], "truncated"),
])
def test_decode_bad_input_exits_2_with_a_message(args, needle):
    r = lite6("decode", *args)
    assert r.returncode == 2
    assert needle in r.stderr and r.stdout == ""


def test_decode_names_trailing_bytes_of_a_reply():
    # as a request GET_STATE takes no parameters; as a reply its state is followed by two bytes
    # a newer firmware might append (docs/PROTOCOL.md §15.16)
    r = lite6("decode", "00 01 00 02 00 05 0D 00 02 00 00")
    assert r.returncode == 0, r.stderr
    assert "state  2" in r.stdout and "2 trailing bytes not in the register's layout (ignored): 00 00" in r.stdout


def test_decode_bad_input_json_error_document():
    r = lite6("--json", "decode", "00 01")
    assert r.returncode == 2
    err = json.loads(r.stdout)["error"]
    assert err["kind"] == "bad-input" and "truncated" in err["message"]


def test_usage_error_is_json_too():
    r = lite6("--json", "decode", "--as", "bogus", "00")
    assert r.returncode == 2 and json.loads(r.stdout)["error"]["kind"] == "usage"


def test_registers_lists_all_140():
    docs = json.loads(lite6("--json", "registers").stdout)
    assert len(docs) == len(REGISTERS) == 140
    assert {d["number"] for d in docs} == {r.number for r in REGISTERS}
    human = lite6("registers").stdout
    assert "move_joint" in human and "0x17" in human and "joints:fp32[7] le rad" in human


@pytest.mark.parametrize("key", ["23", "0x17", "move_joint", "MOVE-JOINT"])
def test_registers_one_by_number_or_name(key):
    doc = json.loads(lite6("--json", "registers", key).stdout)
    assert doc["number"] == 23 and doc["name"] == "move_joint" and doc["modes"] == [0, 6]
    assert [f["name"] for f in doc["request"]["fields"]][:2] == ["joints", "speed"]
    assert doc["request"]["sizes"] == [40, 41]


def test_registers_one_human_shows_variants():
    r = lite6("registers", "move_line")
    assert r.returncode == 0
    assert "request variant (fw < 1.11.100" in r.stdout and "radius" in r.stdout


def test_registers_group_filter():
    docs = json.loads(lite6("--json", "registers", "--group", "controller_gpio").stdout)
    assert {d["number"] for d in docs} == set(range(131, 142))


def test_registers_unknown_exits_2():
    r = lite6("registers", "no_such_thing")
    assert r.returncode == 2 and "no register named" in r.stderr
