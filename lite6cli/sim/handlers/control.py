"""Control and state registers (11-19): enable, state machine, errors, mode."""

from __future__ import annotations

from ..dispatch import ALL_JOINTS, Warn, handles


def _joint_bits(servo_id: int) -> int:
    if servo_id == 8:
        return ALL_JOINTS
    if 1 <= servo_id <= 6:
        return 1 << (servo_id - 1)
    if servo_id == 7:
        return 0  # the Lite 6 has no 7th joint: accepted, nothing changes
    raise Warn(12, f"servo id {servo_id} (1-7 or 8 for all)")


@handles("motion_en")
def motion_en(ctl, p, call):
    bits = _joint_bits(p["servo_id"])
    ctl.stop(4)  # enabling resets the system like STOP
    if ctl.s.error_code and p["enable"]:
        return  # motors stay off while an error is uncleared
    if p["enable"]:
        ctl.s.enabled |= bits
        ctl.s.brakes_released |= bits
    else:
        ctl.s.enabled &= ~bits
        ctl.s.brakes_released &= ~bits
    ctl.changed()


@handles("set_brake")
def set_brake(ctl, p, call):
    bits = _joint_bits(p["servo_id"])
    ctl.stop(4)
    if p["value"]:  # detached, as the SDK's set_servo_detach means it: brake open, motor off
        ctl.s.brakes_released |= bits
    else:
        ctl.s.brakes_released &= ~bits
    ctl.s.enabled &= ~bits  # either way the motor no longer holds the joint (docs/PROTOCOL.md §6.2)
    ctl.changed()


@handles("set_state")
def set_state(ctl, p, call):
    state = p["state"]
    if state == 0:
        if not ctl.s.error_code and ctl.s.enabled & ALL_JOINTS == ALL_JOINTS:
            ctl.set_state(1 if (ctl.current or ctl.queue) else 2)
    elif state == 3:
        if ctl.s.state in (0, 1, 2):
            ctl.set_state(3)
    elif state in (4, 6):
        ctl.stop(4)  # the simulated arm stops within one tick: deceleration-stop ends the same way
    else:
        raise Warn(12, f"state {state} cannot be set (0, 3, 4 or 6)")


@handles("get_state")
def get_state(ctl, p, call):
    return {"state": ctl.s.state}


@handles("get_cmdnum")
def get_cmdnum(ctl, p, call):
    return {"cmdnum": min(ctl.cmdnum, 0xFFFF)}


@handles("get_error")
def get_error(ctl, p, call):
    return {"error_code": ctl.s.error_code, "warn_code": ctl.s.warn_code}


@handles("clean_err")
def clean_err(ctl, p, call):
    # a pressed e-stop cannot be cleared: release it first (docs/PROTOCOL.md §9.1)
    ctl.s.error_code = 1 if ctl.s.estop_pressed else 0
    ctl.s.servo_codes = (0,) * 8
    ctl.s.error_info = {}
    ctl.stop(4)
    ctl.changed()


@handles("clean_war")
def clean_war(ctl, p, call):
    ctl.s.warn_code = 0
    ctl.changed()


@handles("set_mode")
def set_mode(ctl, p, call):
    mode = p["mode"]
    if mode not in (0, 1, 2, 4, 5, 6, 7):
        raise Warn(12, f"mode {mode} is not available on the Lite 6")
    ctl.stop(5)  # a mode change resets the system: state 5 until SET_STATE 0
    ctl.s.mode = mode
    ctl.changed()
