"""States, modes, error, warning and joint (servo) codes as data (docs/PROTOCOL.md §8 and §9)."""

from __future__ import annotations

from collections import namedtuple


class Code(namedtuple("Code", "value name meaning hint", defaults=("",))):
    """A code's number, short machine name (usable on the command line), meaning and what to do."""

    __slots__ = ()


def _table(*rows: tuple) -> dict[int, Code]:
    return {row[0]: Code(*row) for row in rows}


STATES = _table(
    (0, "ready", "ready for motion (start requested)", ""),
    (1, "moving", "executing motion commands", ""),
    (2, "standby", "ready, no motion commands cached", ""),
    (3, "paused", "paused; queued commands are kept", "set state ready (0) to resume"),
    (4, "stopped", "stopped; motion commands are discarded", "enable the arm and set state ready (0)"),
    (5, "reset", "system reset after a mode or settings change; behaves like stopped",
     "set state ready (0)"),
    (6, "decelerating", "decelerating to a stop", ""),
)
# values SET_STATE accepts, by name
STATE_COMMANDS = {"ready": 0, "pause": 3, "stop": 4, "decelerate": 6}

MODES = _table(
    (0, "position", "position control (default)", ""),
    (1, "servo", "servo motion: streamed joint or Cartesian targets", ""),
    (2, "teach", "joint teaching (hand-guiding)", ""),
    (3, "cartesian-teach", "Cartesian teaching (not available)", ""),
    (4, "joint-velocity", "joint velocity control", ""),
    (5, "cartesian-velocity", "Cartesian velocity control", ""),
    (6, "joint-online", "joint online trajectory planning", ""),
    (7, "cartesian-online", "Cartesian online trajectory planning", ""),
    (11, "playback", "trajectory playback (reported, not settable)", ""),
)
MODE_BY_NAME = {c.name: c.value for c in MODES.values()}

_SERVO_JOINT_HINT = "clear the error and re-enable; `lite6 errors` shows the joint's servo code"

ERRORS = _table(
    (1, "estop-button", "emergency-stop button on the control box pressed", "release it, then re-enable"),
    (2, "estop-io", "emergency IO of the control box triggered", "ground both EI inputs, then re-enable"),
    (3, "estop-switch", "emergency stop of the three-state enabling switch pressed", "release it, then re-enable"),
    (10, "servo", "servo motor error", "clear the error and re-enable"),
    *((10 + j, f"servo-j{j}", f"servo motor error on joint {j}", _SERVO_JOINT_HINT) for j in range(1, 8)),
    (18, "ft-comm", "force-torque sensor communication error", "check the sensor cable"),
    (19, "tool-comm", "end-effector communication error (tool RS-485)", "check the tool baud rate"),
    (21, "kinematics", "kinematics error (target unreachable or no IK solution)", "re-plan the target"),
    (22, "self-collision", "self-collision", "re-plan, or drag the arm out in teach mode"),
    (23, "joint-limit", "joint angle exceeds limit", "move the joint back into range"),
    (24, "speed-limit", "speed exceeds limit", "reduce speed or acceleration"),
    (25, "planning", "planning error", "re-plan or reduce speed"),
    (26, "linux-rt", "Linux RT error", "contact support"),
    (27, "reply", "command reply error", "retry, or restart the controller"),
    (28, "end-module", "end-module communication error", "restart the controller"),
    (29, "other", "other error", "restart the controller"),
    (30, "feedback-speed", "feedback speed exceeds limit", "reduce speed"),
    (31, "collision", "collision caused abnormal current", "check for a collision, the payload and the sensitivity"),
    (32, "circle", "three-point circle calculation error", "re-teach the arc points"),
    (33, "gpio-module", "controller GPIO module error", "power-cycle the controller"),
    (34, "record-timeout", "trajectory recording timeout (max 5 min)", "record a shorter trajectory"),
    (35, "safety-boundary", "safety boundary (fence) reached", "move back inside in teach mode"),
    (36, "io-queue-full", "too many delayed / position-triggered IO commands pending (max 36)", "wait for some to fire"),
    (37, "manual-motion", "abnormal motion in manual mode", "check the payload and mounting settings"),
    (38, "joint-angle", "abnormal joint angle", "emergency-stop and contact support"),
    (39, "power-board", "power-board master/slave IC communication error", "contact support"),
    (40, "ik-failed", "IK / joint trajectory solution failed", "adjust the target"),
    (41, "friction-file", "friction file invalid", "re-identify friction"),
    (42, "calibration-file", "calibration file invalid", "re-calibrate"),
    (50, "ft-read", "six-axis F/T sensor read error", "check the sensor"),
    (51, "ft-mode", "six-axis F/T sensor set-mode error", "check the sensor"),
    (52, "ft-zero", "six-axis F/T sensor set-zero error", "check the sensor"),
    (53, "ft-overload", "six-axis F/T sensor overload", "reduce the load"),
    (60, "servoj-speed", "linear speed limit exceeded in servo-j mode", "stream closer targets"),
    (110, "base-board", "robot base-board communication error", "restart the controller"),
    (111, "rs485-device", "control-box external RS-485 device communication error", "check the device"),
)

WARNINGS = _table(
    (11, "buffer-full", "controller command buffer full", "wait for queued motion to finish"),
    (12, "param", "command parameter error", "check the command's arguments"),
    (13, "no-command", "command (register) does not exist", "check the firmware version"),
    (14, "no-solution", "command has no solution (e.g. unreachable)", "choose a reachable target"),
    (15, "modbus-buffer-full", "Modbus command buffer full", "send fewer commands at once"),
)

SERVO_ERRORS = _table(
    (10, "current-detect", "current detection error", ""),
    (11, "over-current", "current over limit", "check the payload and for collisions"),
    (12, "over-speed", "speed over limit", "reduce speed"),
    (14, "position-limit", "position command over limit", "keep the joint within its range"),
    (15, "overheat", "joint overheated", "let the joint cool down"),
    (16, "encoder-init", "encoder initialisation error", "power-cycle"),
    (17, "encoder-single", "single-turn encoder error", "power-cycle"),
    (18, "encoder-multi", "multi-turn encoder error", "power-cycle"),
    (19, "low-battery", "encoder battery low", "replace the battery"),
    (20, "driver-hw", "driver IC hardware error", "contact support"),
    (21, "driver-init", "driver IC initialisation error", "power-cycle"),
    (22, "encoder-config", "encoder configuration error", "contact support"),
    (23, "position-deviation", "large position deviation", "check the payload and for collisions"),
    (26, "positive-overrun", "positive overrun", "move the joint back into range"),
    (27, "negative-overrun", "negative overrun", "move the joint back into range"),
    (28, "not-enabled", "joint command error (joint not enabled)", "enable the joint"),
    (33, "drive-overload", "drive overload", "reduce the load"),
    (34, "motor-overload", "motor overload", "reduce the load"),
    (35, "motor-type", "motor type error", "contact support"),
    (36, "driver-type", "driver type error", "contact support"),
    (39, "over-voltage", "over-voltage", "check the power supply"),
    (40, "under-voltage", "under-voltage", "check the power supply"),
    (49, "eeprom", "EEPROM error", "contact support"),
    (52, "motor-angle-init", "motor angle initialisation error", "power-cycle"),
    (58, "torque-timeout", "torque command timeout", "restart the controller"),
)


def describe(table: dict[int, Code], value: int, kind: str = "code") -> Code:
    """The entry for `value`, or a placeholder naming the unknown value."""
    code = table.get(value)
    if code is not None:
        return code
    return Code(value, f"unknown-{value}", f"unknown {kind} {value}", "")


# The Lite 6 gripper and vacuum gripper are driven by the tool outputs TO0/TO1 (docs/PROTOCOL.md §11);
# the levels each action writes are toolio.GRIPPER_OUTPUTS
def gripper_state(to0: int, to1: int) -> str:
    """open (suction on), closed (released) or stopped, from the two tool output levels."""
    return {(1, 0): "open", (0, 1): "closed"}.get((to0, to1), "stopped")


NO_ERROR = Code(0, "none", "no error", "")
NO_WARNING = Code(0, "none", "no warning", "")


def error(value: int) -> Code:
    return NO_ERROR if value == 0 else describe(ERRORS, value, "error code")


def warning(value: int) -> Code:
    return NO_WARNING if value == 0 else describe(WARNINGS, value, "warning code")
