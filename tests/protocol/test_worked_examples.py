"""Every worked example of docs/PROTOCOL.md that gives bytes, byte for byte.

Each case: encoding the values gives exactly the bytes, and decoding the bytes
gives back the values (floats to fp32 precision). Where the manual and the
vendor SDK disagree, the case follows the SDK's wire behaviour and says so.
"""

from __future__ import annotations

import math
import struct

import pytest

from lite6cli.protocol import decode_request, decode_response, encode_request, encode_response

PI = math.pi
# fp32 little-endian constants that recur in the manual (docs/PROTOCOL.md §3)
F_PI = "DB 0F 49 40"
F_0 = "00 00 00 00"
F_1 = "00 00 80 3F"
F_M1 = "00 00 80 BF"
F_3 = "00 00 40 40"
F_10 = "00 00 20 41"
F_50 = "00 00 48 42"
F_100 = "00 00 C8 42"
F_200 = "00 00 48 43"
F_300 = "00 00 96 43"
F_400 = "00 00 C8 43"
F_2000 = "00 00 FA 44"
F_PI3 = "92 0A 86 3F"  # pi/3
POSE_400 = (400.0, 0.0, 200.0, PI, 0.0, 0.0)
POSE_400_HEX = f"{F_400} {F_0} {F_200} {F_PI} {F_0} {F_0}"
ZEROS6 = " ".join([F_0] * 6)


def f32(*values: float) -> str:
    """Little-endian fp32 bytes, packed independently of the codec under test."""
    return struct.pack(f"<{len(values)}f", *values).hex(" ")


def req(register, params, hexstr, **kw):
    return pytest.param("request", register, params, hexstr, kw, id=f"req-{register}-{len(hexstr)}")


def rsp(register, params, hexstr, **kw):
    return pytest.param("response", register, params, hexstr, kw, id=f"rsp-{register}-{len(hexstr)}")


VERSION = "6,9,LI1006,DL1000,v2.5.5"
VERSION_HEX = VERSION.encode().hex(" ") + " 00" * (40 - len(VERSION))
SN = "LI1006XXXXXXXX\x00DL1000XXXXXXXX"
SN_HEX = SN.encode().hex(" ") + " 00" * (40 - len(SN))

CASES = [
    # --- 1-10 system
    req(1, {}, "00 01 00 02 00 01 01"),
    rsp(1, {"version": VERSION}, f"00 01 00 02 00 2A 01 00 {VERSION_HEX}"),
    req(2, {}, "00 01 00 02 00 01 02"),
    rsp(2, {"sn": SN}, f"00 01 00 02 00 2A 02 00 {SN_HEX}"),
    req(4, {}, "00 01 00 02 00 01 04"),
    rsp(4, {}, "00 01 00 02 00 02 04 10", state=0x10),
    req(5, {}, "00 01 00 02 00 01 05"),
    rsp(5, {"tau_or_i": 0}, "00 01 00 02 00 03 05 00 00"),
    req(6, {"value": 6}, "00 01 00 02 00 02 06 06"),
    rsp(6, {"radius": 0.0}, f"00 01 00 02 00 06 06 00 {F_0}"),
    req(10, {"value": 2}, "00 01 00 02 00 02 0A 02"),
    rsp(10, {"cmd_count": 0}, "00 01 00 02 00 04 0A 00 00 00"),
    # --- 11-20 control
    req(11, {"servo_id": 8, "enable": 1}, "00 01 00 02 00 03 0B 08 01"),
    rsp(11, {}, "00 01 00 02 00 02 0B 10", state=0x10),
    rsp(11, {}, "00 01 00 02 00 02 0B 00"),
    req(12, {"state": 0}, "00 01 00 02 00 02 0C 00"),
    rsp(12, {}, "00 01 00 02 00 02 0C 00"),
    req(13, {}, "00 01 00 02 00 01 0D"),
    rsp(13, {"state": 2}, "00 01 00 02 00 03 0D 00 02"),
    req(15, {}, "00 01 00 02 00 01 0F"),
    rsp(15, {"error_code": 0, "warn_code": 0}, "00 01 00 02 00 04 0F 00 00 00"),
    req(16, {}, "00 01 00 02 00 01 10"),
    rsp(16, {}, "00 01 00 02 00 02 10 10", state=0x10),
    # SDK >= fw 1.10.0 sends both bytes with protocol 3; the manual's usage example sends one
    req(19, {"mode": 0, "detection": 0}, "00 01 00 03 00 03 13 00 00", protocol=3),
    req(19, {"mode": 0}, "00 01 00 02 00 02 13 00"),
    # --- 21-30 motion
    req(21, {"pose": POSE_400, "speed": 100.0, "acc": 2000.0, "mvtime": 0.0},
        f"00 01 00 02 00 25 15 {POSE_400_HEX} {F_100} {F_2000} {F_0}"),
    rsp(21, {"cmd_count": 1}, "00 01 00 02 00 04 15 00 00 01"),
    # SDK 1.18 capture of set_position(200, 50, 200, 180 deg, 0, 0, speed=100): "common" form
    req(21, {"pose": (200.0, 50.0, 200.0, PI, 0.0, 0.0), "speed": 100.0, "acc": 2000.0, "mvtime": 0.0,
             "radius": -1.0, "coord": 0, "is_axis_angle": 0, "only_check_type": 0},
        f"00 08 00 03 00 2C 15 {F_200} {F_50} {F_200} {F_PI} {F_0} {F_0} {F_100} {F_2000} {F_0} {F_M1}"
        " 00 00 00", tid=8, protocol=3),
    req(22, {"pose": POSE_400, "speed": 100.0, "acc": 2000.0, "mvtime": 0.0, "radius": 50.0},
        f"00 01 00 02 00 29 16 {POSE_400_HEX} {F_100} {F_2000} {F_0} {F_50}"),
    rsp(22, {"cmd_count": 1}, "00 01 00 02 00 04 16 00 00 01"),
    req(23, {"joints": (PI / 3, 0, 0, 0, 0, 0, 0), "speed": math.radians(20), "acc": math.radians(500), "mvtime": 0.0},
        f"00 01 00 02 00 29 17 {F_PI3} {ZEROS6} C2 B8 B2 3E 58 A0 0B 41 {F_0}"),
    rsp(23, {"cmd_count": 1}, "00 01 00 02 00 04 17 00 00 01"),
    req(24, {"joints": (PI / 3, 0, 0, 0, 0, 0, 0), "speed": math.radians(20), "acc": math.radians(500), "radius": 10.0},
        f"00 01 00 02 00 29 18 {F_PI3} {ZEROS6} C2 B8 B2 3E 58 A0 0B 41 {F_10}"),
    # manual bytes decode to pi rad/s and 6.981317 rad/s^2 (its printed labels do not match)
    req(25, {"speed": PI, "acc": 6.981317, "mvtime": 0.0}, f"00 01 00 02 00 0D 19 {F_PI} F3 66 DF 40 {F_0}"),
    rsp(25, {"cmd_count": 1}, "00 01 00 02 00 04 19 00 00 01"),
    req(26, {"seconds": 3.0}, f"00 01 00 02 00 05 1A {F_3}"),
    rsp(26, {"cmd_count": 1}, "00 01 00 02 00 04 1A 00 00 01"),
    # manual (legacy) form, length 0x41; its acc/percent bytes are unreadable: 2000 and 50 here
    req(27, {"pose1": POSE_400, "pose2": (400.0, 100.0, 200.0, PI, 0.0, 0.0), "speed": 100.0,
             "acc": 2000.0, "mvtime": 0.0, "percent": 50.0},
        f"00 01 00 02 00 41 1B {POSE_400_HEX} {F_400} {F_100} {F_200} {F_PI} {F_0} {F_0}"
        f" {F_100} {F_2000} {F_0} {F_50}"),
    # the SDK's common form (fw >= 1.11.100), length 68
    req(27, {"pose1": POSE_400, "pose2": (400.0, 100.0, 200.0, PI, 0.0, 0.0), "speed": 100.0,
             "acc": 2000.0, "mvtime": 0.0, "percent": 50.0, "coord": 0, "is_axis_angle": 0,
             "only_check_type": 0},
        f"00 01 00 02 00 44 1B {POSE_400_HEX} {F_400} {F_100} {F_200} {F_PI} {F_0} {F_0}"
        f" {F_100} {F_2000} {F_0} {F_50} 00 00 00"),
    req(28, {"pose": POSE_400, "speed": 100.0, "acc": 2000.0, "mvtime": 0.0},
        f"00 01 00 02 00 25 1C {POSE_400_HEX} {F_100} {F_2000} {F_0}"),
    req(29, {"joints": (PI / 3, 0, 0, 0, 0, 0, 0), "speed": 0.0, "acc": 0.0, "mvtime": 0.0},
        f"00 01 00 02 00 29 1D {F_PI3} {ZEROS6} {F_0} {F_0} {F_0}"),
    rsp(29, {}, "00 01 00 02 00 02 1D 00"),
    req(30, {"pose": POSE_400, "speed": 0.0, "acc": 0.0, "coord": 1.0},
        f"00 01 00 02 00 25 1E {POSE_400_HEX} {F_0} {F_0} {F_1}"),
    rsp(30, {}, "00 01 00 02 00 02 1E 00"),
    # --- 31-40 motion parameters
    req(31, {"jerk": 2000.0}, f"00 01 00 02 00 05 1F {F_2000}"),
    rsp(31, {"cmd_count": 0}, "00 01 00 02 00 04 1F 00 00 00"),
    req(32, {"acc": 6000.0}, "00 01 00 02 00 05 20 00 80 BB 45"),
    req(32, {"acc": 1000.0}, "00 01 00 02 00 05 20 00 00 7A 44"),
    req(33, {"jerk": 10000.0}, "00 01 00 02 00 05 21 00 40 1C 46"),
    req(34, {"acc": 400.0}, f"00 01 00 02 00 05 22 {F_400}"),
    rsp(34, {"cmd_count": 0}, "00 01 00 02 00 04 22 00 00 00"),
    req(35, {"offset": POSE_400}, f"00 01 00 02 00 19 23 {POSE_400_HEX}"),
    rsp(35, {}, "00 01 00 02 00 02 23 10", state=0x10),
    req(36, {"mass": 1.0, "center_of_mass": (400.0, 0.0, 200.0)},
        f"00 01 00 02 00 11 24 {F_1} {F_400} {F_0} {F_200}"),
    rsp(36, {}, "00 01 00 02 00 02 24 00"),
    req(37, {"sensitivity": 4}, "00 01 00 02 00 02 25 04"),
    rsp(37, {}, "00 01 00 02 00 02 25 10", state=0x10),
    req(38, {"sensitivity": 4}, "00 01 00 02 00 02 26 04"),
    rsp(38, {}, "00 01 00 02 00 02 26 10", state=0x10),
    # --- 41-50 state queries
    req(41, {}, "00 01 00 02 00 01 29"),
    # the manual's values are the xArm 6 zero pose (207, 0, 112, pi, 0, 0)
    rsp(41, {"pose": (207.0, 0.0, 112.0, PI, 0.0, 0.0)},
        f"00 01 00 02 00 1A 29 00 00 00 4F 43 {F_0} 00 00 E0 42 {F_PI} {F_0} {F_0}"),
    req(42, {}, "00 01 00 02 00 01 2A"),
    rsp(42, {"joints": (PI / 3, 0, 0, 0, 0, 0, 0)}, f"00 01 00 02 00 1E 2A 00 {F_PI3} {ZEROS6}"),
    req(43, {"pose": POSE_400}, f"00 01 00 02 00 19 2B {POSE_400_HEX}"),
    rsp(43, {"joints": (0.0, 0.0818028, -0.6411519, 0.0, 0.5593491, 0.0, 0.0)},
        "00 01 00 02 00 1E 2B 00 " + f32(0.0, 0.0818028, -0.6411519, 0.0, 0.5593491, 0.0, 0.0)),
    req(44, {"joints": (PI / 3, 0, 0, 0, 0, 0, 0)}, f"00 01 00 02 00 1D 2C {F_PI3} {ZEROS6}"),
    # z bytes printed 08 01 A0 42 in the manual; 08 01 E0 42 (112.002) by consistency (OCR)
    rsp(44, {"pose": (103.5002, 179.2676, 112.0020142, -PI, -0.0, PI / 3)},
        "00 01 00 02 00 1A 2C 00 " + f32(103.5002, 179.2676) + " 08 01 E0 42 DB 0F 49 C0 00 00 00 80 "
        + F_PI3),
    req(45, {"joints": (PI / 3, 0, 0, 0, 0, 0, 0)}, f"00 01 00 02 00 1D 2D {F_PI3} {ZEROS6}"),
    rsp(45, {"out_of_limit": 0}, "00 01 00 02 00 03 2D 00 00"),
    req(47, {"max_tcp_speed": 400.0}, f"00 01 00 02 00 05 2F {F_400}"),
    rsp(47, {"cmd_count": 0}, "00 01 00 02 00 04 2F 00 00 00"),
    # --- 51-100 settings
    req(51, {"direction": (0.0, 0.0, -1.0)}, f"00 01 00 02 00 0D 33 {F_0} {F_0} {F_M1}"),
    req(52, {"limits": (600, 200, 500, 100, 600, 200)},
        "00 01 00 02 00 19 34 58 02 00 00 C8 00 00 00 F4 01 00 00 64 00 00 00 58 02 00 00 C8 00 00 00"),
    req(61, {"on": 1}, "00 01 00 02 00 02 3D 01"),
    # the SDK always sends 81 NUL-padded bytes (length 0x52) ...
    req(62, {"filename": "test.traj"}, "00 01 00 02 00 52 3E " + b"test.traj".hex(" ") + " 00" * 72),
    req(63, {"filename": "test.traj"}, "00 01 00 02 00 52 3F " + b"test.traj".hex(" ") + " 00" * 72),
    # ... the manual's example sends the bare name (length 0x0A); both decode
    req(62, {"filename": "test.traj"}, "00 01 00 02 00 0A 3E " + b"test.traj".hex(" "), variant=1),
    # the SDK sends little-endian i32; the manual prints 00 00 00 01 (big-endian)
    req(64, {"times": 1, "speed_factor": 1}, "00 01 00 02 00 09 40 01 00 00 00 01 00 00 00"),
    req(64, {"times": 1}, "00 01 00 02 00 05 40 01 00 00 00"),
    # --- 101-115
    req(115, {"robot_sn": "XI120307201L1B"}, "00 01 00 02 00 0F 73 " + b"XI120307201L1B".hex(" ")),
    rsp(115, {"result": 0.0}, f"00 01 00 02 00 06 73 00 {F_0}"),
    # --- 123-130 tool IO (the manual prints 04 15 for the address: OCR of 0A 15)
    req(127, {"host_id": 9, "addr": 0x0A15, "value": 257.0}, "00 01 00 02 00 08 7F 09 0A 15 00 80 80 43"),
    # gripper open on fw >= 2.4.101 with protocol 3: sync byte appended (docs/PROTOCOL.md §11)
    req(127, {"host_id": 9, "addr": 0x0A15, "value": 257.0, "sync": 1},
        "00 05 00 03 00 09 7F 09 0A 15 00 80 80 43 01", tid=5, protocol=3),
    req(127, {"host_id": 9, "addr": 0x0A15, "value": 512.0, "sync": 1},
        "00 06 00 03 00 09 7F 09 0A 15 00 00 00 44 01", tid=6, protocol=3),
    rsp(127, {}, "00 01 00 02 00 02 7F 00"),
    req(128, {"host_id": 9, "addr": 0x0A14}, "00 01 00 02 00 04 80 09 0A 14"),
    rsp(128, {"value": 0}, "00 01 00 02 00 06 80 00 00 00 00 00"),
    req(128, {"host_id": 9, "addr": 0x0A17}, "00 01 00 02 00 04 80 09 0A 17"),
    rsp(128, {"value": 1805}, "00 01 00 02 00 06 80 00 00 00 07 0D"),
    # --- 131-141 controller GPIO
    req(131, {}, "00 01 00 02 00 01 83"),
    rsp(131, {"inputs": 0xFFFD}, "00 01 00 02 00 04 83 00 FF FD"),
    rsp(132, {"raw": 0x12}, "00 01 00 02 00 04 84 00 00 12"),
    rsp(133, {"raw": 0x12}, "00 01 00 02 00 04 85 00 00 12"),
    req(134, {"word_0_7": 0x8000}, "00 01 00 02 00 03 86 80 00"),
    req(134, {"word_0_7": 0x0000, "word_8_15": 0x0101}, "00 01 00 02 00 05 86 00 00 01 01"),
    req(134, {"word_0_7": 0x8000, "sync": 1}, "00 01 00 02 00 04 86 80 00 01"),
    req(135, {"raw": 2047}, "00 01 00 02 00 03 87 07 FF"),
    req(136, {"raw": 4095, "sync": 0}, "00 01 00 02 00 04 88 0F FF 00"),
    req(137, {"io": 2, "function": 1}, "00 01 00 02 00 03 89 02 01"),
    req(138, {"io": 3, "function": 11}, "00 01 00 02 00 03 8A 03 0B"),
    req(139, {}, "00 01 00 02 00 01 8B"),
    rsp(139, {"module_state": 0, "module_error": 0, "di_func_state": 0x0100, "di_config_state": 0xFFFD,
              "do_func_state": 0, "do_config_state": 0xFF00, "analog_in": (0x11, 0x15),
              "analog_out": (0, 0), "input_func_config_ci": (0,) * 8, "output_func_config_co": (0,) * 8},
        "00 01 00 02 00 24 8B 00 00 00 01 00 FF FD 00 00 FF 00 00 11 00 15 00 00 00 00" + " 00" * 16),
    # --- 142-147 delayed and position-triggered IO
    req(142, {"io": 0, "level": 1, "delay": 3.0}, f"00 01 00 02 00 07 8E 00 01 {F_3}"),
    req(143, {"io": 0, "level": 1, "delay": 3.0}, f"00 01 00 02 00 07 8F 00 01 {F_3}"),
    req(144, {"io": 0, "level": 1, "xyz": (400.0, 0.0, 200.0), "tolerance_radius": 50.0},
        f"00 01 00 02 00 13 90 00 01 {F_400} {F_0} {F_200} {F_50}"),
    req(145, {"io": 0, "level": 1, "xyz": (300.0, 0.0, 300.0), "tolerance_radius": 3.0},
        f"00 01 00 02 00 13 91 00 01 {F_300} {F_0} {F_300} {F_3}"),
    req(146, {"io_type": 0, "on": 1}, "00 01 00 02 00 03 92 00 01"),
    rsp(146, {"cmd_count": 0}, "00 01 00 02 00 04 92 00 00 00"),
    req(147, {"io": 0, "raw": 0, "xyz": (400.0, 0.0, 200.0), "tolerance_radius": 50.0},
        f"00 01 00 02 00 14 93 00 00 00 {F_400} {F_0} {F_200} {F_50}"),
    # --- 204 payload identification (lengths verified in the manual)
    req(204, {"type": 1, "estimated_mass": 0.5}, "00 01 00 02 00 06 CC 01 00 00 00 3F"),
    rsp(204, {"result": (0.5, 0.0, 0.0, 30.0)}, "00 01 00 02 00 12 CC 00 00 00 00 3F 00 00 00 00 00 00 00 00 00 00 F0 41"),
    rsp(204, {"result": (1.0,) + (0.0,) * 9}, f"00 01 00 02 00 2A CC 00 {F_1}" + f" {F_0}" * 9),
]


def _close(a, b) -> bool:
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(_close(x, y) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return math.isclose(a, b, rel_tol=1e-6, abs_tol=1e-6)
    return a == b


@pytest.mark.parametrize("direction,register,params,hexstr,kw", CASES)
def test_encode_gives_the_bytes(direction, register, params, hexstr, kw):
    frame = bytes.fromhex(hexstr)
    tid = kw.get("tid", 1)
    protocol = kw.get("protocol", 2)
    if direction == "request":
        got = encode_request(register, params, tid=tid, protocol=protocol, variant=kw.get("variant"))
    else:
        got = encode_response(register, params, tid=tid, protocol=protocol, state=kw.get("state", 0))
    assert got.hex(" ") == frame.hex(" ")


@pytest.mark.parametrize("direction,register,params,hexstr,kw", CASES)
def test_decode_gives_the_values(direction, register, params, hexstr, kw):
    frame = bytes.fromhex(hexstr)
    msg = decode_request(frame) if direction == "request" else decode_response(frame)
    assert msg.register == register
    assert msg.tid == kw.get("tid", 1)
    assert msg.protocol == kw.get("protocol", 2)
    if direction == "response":
        assert msg.state == kw.get("state", 0)
    assert set(msg.params) == set(params)
    for name, value in params.items():
        assert _close(msg.params[name], value), (name, msg.params[name], value)


def test_every_listed_register_has_a_byte_exact_case():
    listed = {1, 2, 4, 5, 6, 10, 11, 12, 13, 15, 16, 19, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30,
              *range(31, 39), *range(41, 46), 47, 51, 52, *range(61, 65), 115, 127, 128,
              *range(131, 140), *range(142, 148), 204}
    covered = {c.values[1] for c in CASES}
    assert listed - covered == set()


def test_state_byte_flags():
    rsp = decode_response(bytes.fromhex("00 01 00 02 00 04 15 70 00 01"))
    assert rsp.has_error and rsp.has_warning and rsp.not_ready and not rsp.invalid
    assert rsp.flags == ["error", "warning", "not-ready"]
    assert decode_response(bytes.fromhex("00 01 00 02 00 02 0B 08")).invalid


def test_recurring_constants_decode_as_little_endian_fp32():
    # docs/PROTOCOL.md §3
    for hexstr, value in [("92 0A 86 3F", PI / 3), ("DB 0F 49 C0", -PI), ("DB 0F C9 40", 2 * PI),
                          ("C2 B8 B2 3E", 0.3490658), ("58 A0 0B 41", 8.7266464),
                          ("00 00 4F 43", 207.0), ("00 00 E0 42", 112.0)]:
        assert math.isclose(struct.unpack("<f", bytes.fromhex(hexstr))[0], value, rel_tol=1e-6)
    assert struct.unpack("<f", bytes.fromhex("00 00 80 7F"))[0] == math.inf
