"""TCP and user-frame calibration: taught poses kept in a capture file, the computation asked of
the controller (registers 111-114, docs/PROTOCOL.md §6.16), and the result applied as the TCP
offset or the world offset. Poses travel in wire units (mm, rad) inside this module.

A capture file is plain text under the state directory, one pose per line (x y z in mm, then
roll pitch yaw), with a `# units: deg` line saying how its angles are written; `--from FILE`
reads the same format (angles as the command line types them unless the file says otherwise).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence

from ..errors import BadInput, ControllerError
from ..kinematics.geometry import rotate_rpy
from ..paths import state_dir, write_atomically
from ..protocol import units as arm_units
from . import values as A
from .values import Units

TYPE_CHECKING = False
if TYPE_CHECKING:
    from typing import Any

    from ..client.arm import Arm

# how many poses each calibration takes, and what each one is
POINTS = {"tcp": 4, "user-frame": 3}
ROLES = {"tcp": ("pose 1", "pose 2", "pose 3", "pose 4"),
         "user-frame": ("origin", "+x point", "xy-plane point")}
PARAM_ERROR = 12  # the controller's answer when the poses do not determine the result


def capture_path(environ: Mapping[str, str], kind: str) -> str:
    return state_dir(environ, "calibrate", f"{kind}.poses")


def parse_numbers(text: str, names: Sequence[str], where: str) -> list[float]:
    """len(names) finite numbers separated by commas or spaces, or BadInput naming `where`."""
    words = text.replace(",", " ").split()
    if len(words) != len(names):
        raise BadInput(f"{where}: {len(names)} numbers ({' '.join(names)}) are needed, got {len(words)}")
    out = []
    for name, word in zip(names, words):
        try:
            value = float(word)
        except ValueError:
            raise BadInput(f"{where}: {name} = {word!r} is not a number") from None
        if not math.isfinite(value):
            raise BadInput(f"{where}: {name} = {word!r} is not finite")
        out.append(value)
    return out


def parse_pose(text: str, units: Units, where: str) -> list[float]:
    """Six numbers (commas or spaces) as typed -> a wire pose, checked against the arm's ranges."""
    numbers = parse_numbers(text, A.POSE_NAMES, where)
    try:
        return A.pose_to_wire(units, numbers)
    except BadInput as exc:
        raise BadInput(f"{where}: {exc}") from None


def read_poses(path: str, units: Units) -> list[list[float]]:
    """The poses of a capture (or --from) file as wire poses; [] when there is no such file."""
    try:
        with open(path, encoding="utf-8") as fh:
            lines = fh.read().splitlines()
    except FileNotFoundError:
        return []
    except (OSError, UnicodeDecodeError) as exc:
        raise BadInput(f"cannot read {path}: {exc}") from None
    poses = []
    for number, line in enumerate(lines, 1):
        text, _, comment = line.partition("#")
        key, sep, value = comment.partition(":")
        if sep and key.strip() == "units" and not text.strip():
            if value.strip() not in ("deg", "rad"):
                raise BadInput(f"{path}:{number}: units are deg or rad, not {value.strip()!r}")
            units = A.units_for(value.strip() == "rad")
        elif text.strip():
            poses.append(parse_pose(text, units, f"{path}:{number}"))
    return poses


def format_poses(kind: str, poses: Sequence[Sequence[float]]) -> str:
    """A capture file's text: the poses in mm and degrees, each line named by its role."""
    out = [f"# lite6 calibrate {kind}: x y z (mm) roll pitch yaw", "# units: deg"]
    for role, pose in zip(ROLES[kind], poses):
        numbers = arm_units.pose_from_wire(pose, radians=False)
        out.append(" ".join(f"{v:.4f}" for v in numbers) + f"  # {role}")
    return "\n".join(out) + "\n"


def captured(environ: Mapping[str, str], kind: str) -> list[list[float]]:
    return read_poses(capture_path(environ, kind), A.DEGREES)


def capture(environ: Mapping[str, str], kind: str, pose: Sequence[float]) -> list[list[float]]:
    """Append `pose` (wire units) to the capture file; the poses now captured."""
    poses = captured(environ, kind)
    if len(poses) >= POINTS[kind]:
        raise BadInput(f"{len(poses)} poses are captured already, all that {kind} calibration takes",
                       hint=f"`lite6 calibrate {kind} compute`, or `lite6 calibrate {kind} clear` to start again")
    poses.append(list(pose))
    write_atomically(capture_path(environ, kind), format_poses(kind, poses))
    return poses


def clear(environ: Mapping[str, str], kind: str) -> int:
    """Forget the captured poses; how many there were."""
    count = len(captured(environ, kind))
    try:
        os.unlink(capture_path(environ, kind))
    except FileNotFoundError:
        pass
    return count


def frame_warnings(arm: Arm) -> list[str]:
    """Why a pose read now is not the bare flange in the base frame (the calibrations' input)."""
    from ..protocol.reports import decode_report

    frame = arm.report_once("rich")
    if frame is None:
        return []
    rep = decode_report(frame)
    out = []
    if rep.tcp_offset and any(abs(v) > 1e-6 for v in rep.tcp_offset):
        out.append("a TCP offset is set: the pose is the current TCP's, not the flange's "
                   "(`lite6 set tcp-offset 0 0 0 0 0 0` first for a fresh calibration)")
    if rep.world_offset and any(abs(v) > 1e-6 for v in rep.world_offset):
        out.append("a world offset is set: the pose is in the user frame, not the base frame "
                   "(`lite6 set world-offset 0 0 0 0 0 0` first for a fresh calibration)")
    return out


def choose_poses(kind: str, environ: Mapping[str, str], units: Units, typed: Sequence[str],
                 from_file: str | None) -> list[list[float]]:
    """The poses to compute from: typed (--pose), a file (--from) or the capture file, exactly
    as many as the calibration takes, all checked before anything is sent."""
    if typed and from_file:
        raise BadInput("give the poses with --pose or --from, not both")
    if typed:
        poses = [parse_pose(t, units, f"--pose {i + 1}") for i, t in enumerate(typed)]
        source = "--pose"
    elif from_file:
        if not os.path.exists(from_file):
            raise BadInput(f"--from {from_file}: no such file")
        poses, source = read_poses(from_file, units), from_file
    else:
        poses, source = captured(environ, kind), "the capture file"
    need = POINTS[kind]
    if len(poses) != need:
        hint = (f"`lite6 calibrate {kind} capture` at each of the {need} poses" if source == "the capture file"
                else None)
        raise BadInput(f"{kind} calibration takes {need} poses ({', '.join(ROLES[kind])}); "
                       f"{source} has {len(poses)} (nothing was sent)", hint=hint)
    return poses


def _ask(arm: Arm, register: str, params: dict[str, Any], what: str) -> dict[str, Any]:
    try:
        return arm.call(register, params)
    except ControllerError as exc:
        if exc.code == PARAM_ERROR and not arm.at_start("warning"):  # else a warning from before, said so
            raise ControllerError(f"{exc}: the poses do not determine the {what}",
                                  hint=POOR_POSES[what] + "; then `lite6 warnings clear`",
                                  code=exc.code) from None
        raise


POOR_POSES = {"TCP offset": "teach the four poses with the tool tilted differently (at least ~10 deg apart)",
              "TCP orientation": "check the two orientations",
              "user frame": "teach three distinct points: origin, along +x, then towards +y"}


def _flat(poses: Sequence[Sequence[float]]) -> tuple[float, ...]:
    return tuple(v for pose in poses for v in pose[:6])


def tcp_offset(arm: Arm, poses: Sequence[Sequence[float]]) -> dict[str, Any]:
    """The controller's four-point TCP position (mm), the common point and how far the four
    tips lie from it (mm): the calibration's quality."""
    xyz = list(_ask(arm, "cali_tcp_pose", {"four_poses": _flat(poses)}, "TCP offset")["tcp_xyz"])
    tips = [[p + d for p, d in zip(pose[:3], rotate_rpy(pose[3:6], xyz))] for pose in poses]
    point = [sum(t[i] for t in tips) / len(tips) for i in range(3)]
    spread = max(math.dist(t, point) for t in tips)
    return {"offset": xyz, "point": point, "spread": spread}


def tcp_orientation(arm: Arm, flange: Sequence[float], tool: Sequence[float]) -> list[float]:
    """The tool frame's roll, pitch, yaw relative to the flange (rad)."""
    params = {"rpy_be_rpy_bt": tuple(flange[:3]) + tuple(tool[:3])}
    return list(_ask(arm, "cali_tcp_orient", params, "TCP orientation")["rpy"])


def user_frame(arm: Arm, poses: Sequence[Sequence[float]], trust_y: bool = False,
               origin: Sequence[float] | None = None) -> list[float]:
    """The world offset (mm, rad) that makes the taught origin (0, 0, 0), the second point lie on
    +x and the third in the xy-plane: orientation first (113), then position (114)."""
    rpy = list(_ask(arm, "cali_wrld_orient", {"three_poses": _flat(poses), "mode": 0,
                                              "trust_ind": 1 if trust_y else 0}, "user frame")["rpy"])
    at = list(origin if origin is not None else poses[0][:3])
    xyz = list(_ask(arm, "cali_wrld_pose", {"rpy_ub_pos_b_uorg": tuple(rpy) + tuple(at)}, "user frame")["xyz"])
    return xyz + rpy


def current_offsets(arm: Arm) -> tuple[list[float], list[float]]:
    """(TCP offset, world offset) now set, wire units; zeros where there is no report (dry run)."""
    from ..protocol.reports import report_field

    frame = arm.report_once("rich")
    tcp, world = ((report_field(frame, name) if frame is not None else None) for name in ("tcp_offset", "world_offset"))
    return list(tcp or [0.0] * 6), list(world or [0.0] * 6)


def apply(arm: Arm, what: str, offset: Sequence[float]) -> list[float]:
    """Set the TCP offset or the world offset (wire units), checked as `lite6 set` checks it, then
    ready again (the controller stops the arm on these settings)."""
    from .settings import SETTINGS  # here: the keep-out check reads current_offsets on every move

    setting = SETTINGS["tcp-offset" if what == "tcp" else "world-offset"]
    register, params = setting.build(A.RADIANS, list(offset))
    arm.call(register, params)
    arm.call("set_state", {"state": 0})
    return list(offset)
