"""Tool IO (123-130), controller GPIO (131-141), delayed and positional IO (142-147), RS-485."""

from __future__ import annotations

from ...protocol import toolio
from .. import modbus_device, motion, tool_io
from ..dispatch import Fault, Warn, handles

END_BOARD_VERSION = dict(zip(toolio.VERSION_ADDRS, (1, 0, 0)))  # the simulated tool board: 1.0.0
BASE_BOARD_VERSION = dict(zip(toolio.VERSION_ADDRS, (1, 1, 0)))  # and base board (host 10): 1.1.0


def _now_or_queued(ctl, call, sync, fn) -> None:
    """sync=1 executes in the motion queue (after queued moves); otherwise at once."""
    motion.after_queued_motion(ctl, call, fn, queued=bool(sync))


@handles("tgpio_w16b", "tgpio_w32b")
def tgpio_write(ctl, p, call):
    addr, value = p["addr"], int(p["value"])
    if p["host_id"] == toolio.BOX_HOST:
        if addr == toolio.TOOL_BAUD_WRITE_ADDR:  # the control box's RS-485 rate: no reboot needed
            ctl.s.io.box_baud_index = value
        return
    if p["host_id"] != toolio.TOOL_HOST:
        return  # other hosts' registers are not modelled
    if addr == toolio.TOOL_OUT_ADDR:
        _now_or_queued(ctl, call, p.get("sync", 0), lambda c: tool_io.write_tool_word(c, value))
    elif addr == toolio.TOOL_BAUD_WRITE_ADDR:
        ctl.s.io.tool_baud_index = value
    # other addresses (end-board reboot 0x0607, vendor registers) are accepted and ignored


@handles("tgpio_r16b", "tgpio_r32b")
def tgpio_read(ctl, p, call):
    io = ctl.s.io
    addr = p["addr"]
    if p["host_id"] == toolio.BASE_BOARD_HOST:
        return {"value": BASE_BOARD_VERSION.get(addr, 0)}
    if p["host_id"] == toolio.BOX_HOST:
        return {"value": io.box_baud_index if addr == toolio.TOOL_BAUD_READ_ADDR else 0}
    values = {
        # TI0, TI1; of TI3/TI4 (a Lite 6 has no such pins) only the contact-pin vacuum's sensor on TI3
        toolio.TOOL_IN_ADDR: (tool_io.tool_inputs(ctl) & 0x03) | tool_io.contact_vacuum_sensor(ctl),
        toolio.TOOL_IN2_ADDR: (tool_io.tool_inputs(ctl) >> 2) & 1,
        toolio.TOOL_OUT_READBACK_ADDR: io.tool_outputs,
        toolio.TOOL_AI_ADDRS[0]: io.tool_analog[0],
        toolio.TOOL_AI_ADDRS[1]: io.tool_analog[1],
        toolio.TOOL_BAUD_READ_ADDR: io.tool_baud_index,
        **END_BOARD_VERSION,
    }
    return {"value": values.get(addr, 0)}


@handles("tgpio_mb_tiout", "tgpio_com_tiout")
def tool_timeouts(ctl, p, call):
    # the tool's RS-485 timeouts (ms): Modbus-RTU (123) and transparent (240), read back by 233
    if call.register == 123:
        ctl.s.io.tool_rtu_timeout = p["timeout"]
    else:
        ctl.s.io.tool_tt_timeout = p["timeout"]


@handles("rs485_rtu", "rs485_agent")
def rs485(ctl, p, call):
    # the tool's bus has the simulated Modbus-RTU device (docs/PROTOCOL.md §6.15); the
    # control box's RS-485 (host 11) has nothing on it: no reply, as the tool's bus without a
    # device, with the control box's error (111); other hosts: an empty reply
    transparent = call.register != 124
    frame = bytes(p["data"] if transparent else p["rtu_frame"])
    if p["host_id"] == toolio.TOOL_HOST:
        reply = modbus_device.exchange(ctl, frame, transparent)
    elif p["host_id"] == toolio.BOX_HOST:
        reply = modbus_device.silence(ctl, toolio.BOX_COMM_ERROR)
    else:
        reply = b""
    return {"host_id": p["host_id"], "data" if transparent else "rtu_reply": reply}


@handles("tgpio_err")
def tgpio_err(ctl, p, call):
    return {"err": (0, 0)}


@handles("cgpio_get_digit")
def cgpio_get_digit(ctl, p, call):
    return {"inputs": ctl.s.io.controller_inputs & 0xFFFF}


@handles("cgpio_get_analog1", "cgpio_get_analog2")
def cgpio_get_analog(ctl, p, call):
    return {"raw": ctl.s.io.analog_in[call.register - 132]}


@handles("cgpio_set_digit")
def cgpio_set_digit(ctl, p, call):
    if "word_8_15" in p:
        word, base = p["word_8_15"], 8
    else:
        word, base = p["word_0_7"], 0
    mask, level = (word >> 8) & 0xFF, word & 0xFF
    changes = [(base + i, (level >> i) & 1) for i in range(8) if mask >> i & 1]

    def apply(c):
        for io_index, lvl in changes:
            tool_io.write_controller_output(c, io_index, lvl)

    _now_or_queued(ctl, call, p.get("sync", 0), apply)


@handles("cgpio_set_analog1", "cgpio_set_analog2")
def cgpio_set_analog(ctl, p, call):
    raw = p["raw"]
    if raw > toolio.ANALOG_RAW_MAX:
        raise Warn(12, "analog output raw value is 0-4095 (0-10 V)")
    channel = call.register - 135
    _now_or_queued(ctl, call, p.get("sync", 0), lambda c: tool_io.set_analog_out(c, channel, raw))


def _set_function(ctl, p, key: str, allowed: set[int]) -> None:
    if not 0 <= p["io"] <= 15:
        raise Warn(12, "io is 0-15")
    if p["function"] not in allowed:
        raise Warn(12, f"function {p['function']} is not one of {sorted(allowed)}")
    funcs = list(getattr(ctl.s.io, key))
    funcs[p["io"]] = p["function"]
    setattr(ctl.s.io, key, tuple(funcs))


@handles("cgpio_set_in_fun")
def cgpio_set_in_fun(ctl, p, call):
    _set_function(ctl, p, "input_functions", {0, 1, 2, 11, 12, 13, 14, 255})


@handles("cgpio_set_out_fun")
def cgpio_set_out_fun(ctl, p, call):
    _set_function(ctl, p, "output_functions", {0, 1, 2, 11, 12, 13, 14, 15, 16, 17, 18, 255})


@handles("cgpio_get_state")
def cgpio_get_state(ctl, p, call):
    io = ctl.s.io
    return {
        "module_state": 0, "module_error": 0,
        "di_func_state": io.controller_inputs & 0xFF, "di_config_state": io.controller_inputs & 0xFFFF,
        "do_func_state": io.controller_outputs & 0xFF, "do_config_state": io.controller_outputs & 0xFFFF,
        "analog_in": tuple(io.analog_in), "analog_out": tuple(io.analog_out),
        "input_func_config_ci": tuple(io.input_functions[:8]),
        "output_func_config_co": tuple(io.output_functions[:8]),
        "input_config_di": tuple(io.input_functions[8:16]),
        "output_config_do": tuple(io.output_functions[8:16]),
    }


def _check_io(p, top: int) -> None:
    if not 0 <= p["io"] <= top:
        raise Warn(12, f"io is 0-{top}")


@handles("delayed_cgpio_set", "delayed_tgpio_set")
def delayed_set(ctl, p, call):
    tool = call.register == 143
    _check_io(p, len(toolio.TIMED_TOOL_BITS) - 1 if tool else toolio.CONTROLLER_OUTPUTS - 1)
    if p["delay"] < 0:
        raise Warn(12, "delay must not be negative")
    tool_io.add_pending(ctl, tool_io.PendingIO("tgpio" if tool else "cgpio", p["io"], 1 if p["level"] else 0,
                                             fire_at=ctl.now + p["delay"]))


def _arm_in_turn(ctl, call, item: tool_io.PendingIO) -> None:
    """A position trigger is a queued command (both SDKs hold it back while the command buffer
    is full, as they do motion): it is armed when the queue reaches it, so a program queueing
    one per cycle has one armed at a time; C36 counts the armed ones (docs/PROTOCOL.md §6.10).
    It answers its sender with a "non-motion task triggered" feedback (type 4) when it fires."""
    item.origin, item.register = call.origin, call.register
    if ctl.current is None and not ctl.queue:
        tool_io.add_pending(ctl, item)  # at once: C36 is this request's own error
        return

    def arm(c) -> None:
        try:
            tool_io.add_pending(c, item)
        except Fault as exc:  # reached in the queue: the controller's error, as any fault there
            c.fault(exc.code)

    motion.after_queued_motion(ctl, call, arm, triggered=False)


@handles("position_cgpio_set", "position_tgpio_set")
def position_set(ctl, p, call):
    tool = call.register == 145
    _check_io(p, len(toolio.TIMED_TOOL_BITS) - 1 if tool else toolio.CONTROLLER_OUTPUTS - 1)
    _arm_in_turn(ctl, call, tool_io.PendingIO("tgpio" if tool else "cgpio", p["io"], 1 if p["level"] else 0,
                                              xyz=tuple(p["xyz"]), radius=p["tolerance_radius"]))


@handles("position_cgpio_set_analog")
def position_set_analog(ctl, p, call):
    _check_io(p, toolio.CONTROLLER_ANALOG_OUTPUTS - 1)
    _arm_in_turn(ctl, call, tool_io.PendingIO("analog", p["io"], p["raw"], xyz=tuple(p["xyz"]),
                                              radius=p["tolerance_radius"]))


@handles("set_io_stop_reset")
def set_io_stop_reset(ctl, p, call):
    if p["io_type"] == 0:
        ctl.s.io.cgpio_reset_on_stop = 1 if p["on"] else 0
    elif p["io_type"] == 1:
        ctl.s.io.tgpio_reset_on_stop = 1 if p["on"] else 0
    else:
        raise Warn(12, "io_type is 0 (controller) or 1 (tool)")
    return {"cmd_count": ctl.cmdnum}
