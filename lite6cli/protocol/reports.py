"""Report streams (docs/PROTOCOL.md §7): develop (30003), normal (30001), rich (30002).

Every report frame starts with its total size (u32 BE, counting itself).
The normal report is a prefix of the rich one; the develop report shares
the first 87 bytes and then carries force/torque estimates. Fields beyond
the end of a shorter frame are simply absent (None): controllers grow the
rich report with firmware, and the length says which fields exist.
"""

from __future__ import annotations

import struct

from ..records import Record
from .errors import CodecError, TruncatedFrame
from .fields import Field as F
from .fields import PrefixLayout
from .frame import StreamSplitter

TYPE_CHECKING = False  # annotations only: typing and dataclasses cost `lite6 status` ~10 ms
if TYPE_CHECKING:
    from typing import Any

_COMMON = (
    F("size", "u32"),
    F("state_mode", "u8", note="bits 0-3 state, bits 4-7 mode"),
    F("cmdnum", "u16"),
    F("joints", "fp32", 7, "rad"),
    F("pose", "fp32", 6, "mm,mm,mm,rad,rad,rad"),
    F("torques", "fp32", 7, "N*m"),
)

DEVELOP = PrefixLayout(_COMMON + (
    F("ft_ext_force", "fp32", 6, "N,N,N,N*m,N*m,N*m"),
    F("ft_raw", "fp32", 6, "N,N,N,N*m,N*m,N*m"),
))

RICH = PrefixLayout(_COMMON + (
    # -- the normal report ends at 145
    F("brake_bits", "u8"),
    F("enable_bits", "u8"),
    F("error_code", "u8"),
    F("warn_code", "u8"),
    F("tcp_offset", "fp32", 6, "mm,mm,mm,rad,rad,rad"),
    F("tcp_load", "fp32", 4, "kg,mm,mm,mm"),
    F("collision_sensitivity", "u8"),
    F("teach_sensitivity", "u8"),
    F("gravity_direction", "fp32", 3),
    # -- rich from here
    F("arm_type", "u8"),
    F("axis", "u8"),
    F("master_id", "u8"),
    F("slave_id", "u8"),
    F("motor_tid", "u8"),
    F("motor_fid", "u8"),
    F("version", "str", 30),
    F("tcp_limits", "fp32", 5, "mm/s^3,mm/s^2,mm/s^2,mm/s,mm/s",
      note="jerk, min acc, max acc, min speed, max speed"),
    F("joint_limits", "fp32", 5, "rad/s^3,rad/s^2,rad/s^2,rad/s,rad/s",
      note="jerk, min acc, max acc, min speed, max speed"),
    F("rotation_limits", "fp32", 2, "rad/s^3,rad/s^2", note="rotation jerk, max rotation acc"),
    F("servo_codes", "u8", 14, note="(status, error code) for joints 1-7"),
    F("tool_codes", "u8", 2, note="end board (status, error code)"),
    F("temperatures", "i8", 7, "degC"),
    F("tcp_speed", "fp32", 1, "mm/s"),
    F("joint_speeds", "fp32", 7, "rad/s"),
    F("counter", "u32"),
    F("world_offset", "fp32", 6, "mm,mm,mm,rad,rad,rad"),
    F("cgpio_reset_on_stop", "u8"),
    F("tgpio_reset_on_stop", "u8"),
    F("simulation", "u8"),
    F("self_collision", "u8"),
    F("collision_tool_type", "u8"),
    F("collision_tool_params", "fp32", 6, "mm"),
    F("voltages", "u16", 7, "V/100"),
    F("currents", "fp32", 7, "A"),
    F("cgpio_state", "u8"),
    F("cgpio_error", "u8"),
    F("di_functional", "u16"),
    F("di_configurable", "u16"),
    F("do_functional", "u16"),
    F("do_configurable", "u16"),
    F("analog_in", "u16", 2, "raw 0-4095 = 0-10 V"),
    F("analog_out", "u16", 2, "raw 0-4095 = 0-10 V"),
    F("input_functions", "u8", 8, note="CI0-CI7"),
    F("output_functions", "u8", 8, note="CO0-CO7"),
    F("input_config", "u8", 8, note="DI0-DI7"),
    F("output_config", "u8", 8, note="DO0-DO7"),
    F("ft_ext_force", "fp32", 6, "N,N,N,N*m,N*m,N*m"),
    F("ft_raw", "fp32", 6, "N,N,N,N*m,N*m,N*m"),
    F("iden_progress", "u8", 1, "%"),
    F("orientation_aa", "fp32", 3, "rad"),
    F("config_bits", "u8", note="0 reduced, 1 fence, 2 currents, 3 approx motion, 4 cartv continuous"),
    F("reduced_mode", "u8"),
    F("reduced_boundary", "i16", 6, "mm"),
    F("reduced_tcp_speed", "fp32", 1, "mm/s"),
    F("reduced_joint_speed", "fp32", 1, "rad/s"),
    F("reduced_joint_ranges", "fp32", 14, "rad"),
    F("fence_on", "u8"),
    F("collision_rebound", "u8"),
    F("cgpio_alarm", "u32"),
    F("switch_bits", "u8"),
    F("monitor_type", "u8"),
    F("monitor_state", "u8"),
    F("monitor_values", "i16", 3, note="position, speed, current"),
))

DEVELOP_SIZE = 87
DEVELOP_FT_SIZE = DEVELOP.size  # 135
NORMAL_SIZE = RICH.offset_of("arm_type")  # 145
RICH_SIZE = RICH.size  # 587
COMMON_SIZE = DEVELOP_SIZE
STREAMS = ("develop", "normal", "rich")
STREAM_SIZES = {"develop": DEVELOP_SIZE, "normal": NORMAL_SIZE, "rich": RICH_SIZE}
MAX_REPORT_SIZE = 4096


class _Schema:  # the fields, in order (their annotations); Report holds them
    stream: str
    size: int
    state: int
    mode: int
    cmdnum: int
    joints: tuple[float, ...]
    pose: tuple[float, ...]
    torques: tuple[float, ...]
    ft_ext_force: tuple[float, ...] | None
    ft_raw: tuple[float, ...] | None
    brake_bits: int | None
    enable_bits: int | None
    error_code: int | None
    warn_code: int | None
    tcp_offset: tuple[float, ...] | None
    tcp_load: tuple[float, ...] | None
    collision_sensitivity: int | None
    teach_sensitivity: int | None
    gravity_direction: tuple[float, ...] | None
    arm_type: int | None
    axis: int | None
    master_id: int | None
    slave_id: int | None
    motor_tid: int | None
    motor_fid: int | None
    version: str | None
    tcp_limits: tuple[float, ...] | None
    joint_limits: tuple[float, ...] | None
    rotation_limits: tuple[float, ...] | None
    servo_codes: tuple[int, ...] | None
    tool_codes: tuple[int, ...] | None
    temperatures: tuple[int, ...] | None
    tcp_speed: float | None
    joint_speeds: tuple[float, ...] | None
    counter: int | None
    world_offset: tuple[float, ...] | None
    cgpio_reset_on_stop: int | None
    tgpio_reset_on_stop: int | None
    simulation: int | None
    self_collision: int | None
    collision_tool_type: int | None
    collision_tool_params: tuple[float, ...] | None
    voltages: tuple[int, ...] | None
    currents: tuple[float, ...] | None
    cgpio_state: int | None
    cgpio_error: int | None
    di_functional: int | None
    di_configurable: int | None
    do_functional: int | None
    do_configurable: int | None
    analog_in: tuple[int, ...] | None
    analog_out: tuple[int, ...] | None
    input_functions: tuple[int, ...] | None
    output_functions: tuple[int, ...] | None
    input_config: tuple[int, ...] | None
    output_config: tuple[int, ...] | None
    iden_progress: int | None
    orientation_aa: tuple[float, ...] | None
    config_bits: int | None
    reduced_mode: int | None
    reduced_boundary: tuple[int, ...] | None
    reduced_tcp_speed: float | None
    reduced_joint_speed: float | None
    reduced_joint_ranges: tuple[float, ...] | None
    fence_on: int | None
    collision_rebound: int | None
    cgpio_alarm: int | None
    switch_bits: int | None
    monitor_type: int | None
    monitor_state: int | None
    monitor_values: tuple[int, ...] | None


REPORT_FIELDS = tuple(_Schema.__annotations__)
_REQUIRED = REPORT_FIELDS[:REPORT_FIELDS.index("torques") + 1]


if TYPE_CHECKING:
    _Fields = _Schema  # for the type checker: a Report has the schema's fields, typed
else:
    _Fields = object


class Report(Record, _Fields):
    """One decoded report; fields a shorter frame does not carry are None.

    A Record, not a dataclass: `lite6 status` reads a report, and dataclasses (with inspect)
    would cost it ~10 ms of imports (docs/ARCHITECTURE.md §2).
    """

    __slots__ = REPORT_FIELDS

    def __init__(self, **values: Any):
        missing = [name for name in _REQUIRED if name not in values]
        unknown = set(values) - set(REPORT_FIELDS)
        if missing or unknown:
            raise TypeError(f"Report: missing {missing}, unknown {sorted(unknown)}")
        for name in REPORT_FIELDS:
            setattr(self, name, values.get(name))

    def as_dict(self, *, present_only: bool = True) -> dict[str, Any]:
        d = {name: getattr(self, name) for name in REPORT_FIELDS}
        return {k: v for k, v in d.items() if v is not None} if present_only else d




def stream_of_size(size: int) -> str:
    """Which stream a frame of `size` bytes belongs to (develop 87/135, normal 145, rich more)."""
    if size in (DEVELOP_SIZE, DEVELOP_FT_SIZE):
        return "develop"
    if size == NORMAL_SIZE:
        return "normal"
    if size > NORMAL_SIZE:
        return "rich"
    raise CodecError(f"a report of {size} bytes matches no stream (87, 135, 145 or more)")


def _size_field(frame: bytes | memoryview) -> int:
    if len(frame) < 4:
        raise TruncatedFrame(f"report of {len(frame)} bytes has no size field")
    return struct.unpack_from(">I", frame, 0)[0]


def decode_report(frame: bytes | memoryview, stream: str | None = None) -> Report:
    """Decode one whole report frame (size field included)."""
    size = _size_field(frame)
    if size != len(frame):
        raise (TruncatedFrame if size > len(frame) else CodecError)(
            f"report size field says {size} bytes, frame has {len(frame)}"
        )
    if size < COMMON_SIZE:
        raise TruncatedFrame(f"report of {size} bytes is shorter than the common block ({COMMON_SIZE})")
    stream = stream or stream_of_size(size)
    if stream not in STREAMS:
        raise CodecError(f"unknown report stream {stream!r}")
    layout = DEVELOP if stream == "develop" else RICH
    values = layout.decode(frame, size)
    del values["size"]
    sm = values.pop("state_mode")
    return Report(stream=stream, size=size, state=sm & 0x0F, mode=sm >> 4, **values)


def report_field(frame: bytes | memoryview, name: str) -> tuple[Any, ...] | None:
    """One fixed-size field of a normal or rich report frame, read where RICH places it without
    decoding the rest (the keep-out check reads the TCP and world offsets on every move, and a
    process's first decode_report builds its decoder, ~2 ms); None when the frame is too short."""
    for f in RICH.fields:
        if f.name == name:
            offset = RICH.offset_of(name)
            if len(frame) < offset + f.size:
                return None
            return struct.unpack_from((f.order or "<") + f.code(int(f.count)), frame, offset)
    raise KeyError(name)


def encode_report(report: Report | dict[str, Any], stream: str = "rich", size: int | None = None) -> bytes:
    """Encode a report in the layout of `stream` (default sizes 87, 145, 587)."""
    values = report.as_dict(present_only=False) if isinstance(report, Report) else dict(report)
    if stream not in STREAMS:
        raise CodecError(f"unknown report stream {stream!r}")
    size = size or STREAM_SIZES[stream]
    if size < COMMON_SIZE or size > MAX_REPORT_SIZE:
        raise CodecError(f"report size {size} out of range {COMMON_SIZE}..{MAX_REPORT_SIZE}")
    state, mode = values.get("state", 0), values.get("mode", 0)
    if not (0 <= state <= 15 and 0 <= mode <= 15):
        raise CodecError(f"state {state} / mode {mode} do not fit a nibble")
    values["size"] = size
    values["state_mode"] = (mode << 4) | state
    layout = DEVELOP if stream == "develop" else RICH
    return layout.encode(values, size)


class ReportSplitter(StreamSplitter):
    """Cuts a report byte stream into frames using the 4-byte size prefix.

    Old firmware announced 233 (rich) or 133 (normal) while sending 12 more
    bytes (the gravity vector was not counted); those frames are read as
    245 / 145 bytes, like the SDK does.
    """

    __slots__ = ("maximum_size",)
    _QUIRKS = {233: 245, 133: 145}
    prefix_size = 4

    def __init__(self, maximum_size: int = MAX_REPORT_SIZE):
        super().__init__()
        self.maximum_size = maximum_size

    def frame_size(self, buf: bytearray, pos: int) -> int:
        size = int.from_bytes(buf[pos : pos + 4], "big")
        if not COMMON_SIZE <= size <= self.maximum_size:
            raise CodecError(f"report size field {size} outside {COMMON_SIZE}..{self.maximum_size}")
        return self._QUIRKS.get(size, size)

    def take(self, buf: bytearray, pos: int, total: int) -> bytes:
        frame = bytes(buf[pos : pos + total])
        if int.from_bytes(frame[:4], "big") != total:  # rewrite the size so the frame decodes like any other
            frame = total.to_bytes(4, "big") + frame[4:]
        return frame
