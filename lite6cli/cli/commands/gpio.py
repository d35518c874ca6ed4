"""`lite6 gpio tool|controller ...`: digital and analog IO, functions, delayed and positional IO."""

from __future__ import annotations

import click

from ...app import values as A
from ...app.env import Environment
from ...app.output import emit, format_value, print_table
from ...app.pins import CONTROLLER_PINS, IN_FUNCTIONS, OUT_FUNCTIONS, TOOL_PINS, function_name
from ...protocol import toolio, units
from ..options import NUMBER, NUMBERS, check_option, json_option, number

LEVEL = click.IntRange(0, 1)
# pin numbers, for inputs and outputs alike (they are numbered the same way)
TOOL_PIN = click.IntRange(TOOL_PINS[0], TOOL_PINS[-1])
CTRL_PIN = click.IntRange(CONTROLLER_PINS[0], CONTROLLER_PINS[-1])
ANALOG_CHANNEL = click.IntRange(0, toolio.CONTROLLER_ANALOG_OUTPUTS - 1)
DELAY = number(min=0, max=3600)
# the SDK's sync=False: the write does not wait for the queued motion (docs/PROTOCOL.md §6.9)
NOW = click.option("--now", is_flag=True, help="Switch at once, even mid-move (default: after the queued motion).")
RADIUS = click.option("--radius", type=number(min=0, max=1000), default=1.0, show_default=True,
                      help="Trigger distance from X Y Z, mm.")


def _pin_name(pin: int) -> str:
    return f"CO{pin}" if pin < 8 else f"DO{pin - 8}"


def _tool_pin_name(pin: int) -> str:
    return f"TO{pin}"


def _check(env: Environment, what: str, read, after) -> None:
    """--check: what `read()` finds against what the command would set; nothing written."""
    from ...app.converge import emit_check

    emit_check(env, what, None if env.dry_run else read(), after)


def _said_set(env: Environment, d: dict) -> None:
    env.stdout.write(f"{d['pin']} = {d['value']}{' now' if d['now'] else ''}\n")


def _add_triggered_outputs(group: click.Group, pin_type: click.IntRange, pin_name, io: str, what: str,
                           pins: tuple[int, int]) -> None:
    """`delayed` and `at-position` for one IO group: the same commands on their own registers."""

    # each command shows itself typed; `pins` are the two pins its examples use
    @group.command("delayed", epilog=f"\b\nExample:\n  lite6 gpio {group.name} delayed {pins[0]} 1 0.5"
                   "   # half a second from now")
    @click.argument("pin", type=pin_type)
    @click.argument("value", type=LEVEL)
    @click.argument("seconds", type=DELAY)
    @json_option
    @click.pass_obj
    def delayed(env: Environment, pin: int, value: int, seconds: float) -> None:
        env.arm().set_output_delayed(io, pin, value, seconds)
        emit(env, {"pin": pin_name(pin), "value": value, "delay": seconds},
             lambda e, d: e.stdout.write(f"{d['pin']} = {value} in {seconds:g} s\n"))

    @group.command("at-position", context_settings=NUMBERS,
                   epilog=f"\b\nExample:\n  lite6 gpio {group.name} at-position {pins[1]} 1 250 0 200 --radius 5")
    @click.argument("pin", type=pin_type)
    @click.argument("value", type=LEVEL)
    @click.argument("xyz", nargs=3, type=NUMBER, metavar="X Y Z")
    @RADIUS
    @json_option
    @click.pass_obj
    def at_position(env: Environment, pin: int, value: int, xyz, radius: float) -> None:
        env.arm().set_output_at(io, pin, value, tuple(xyz), radius)
        emit(env, {"pin": pin_name(pin), "value": value, "xyz": list(xyz), "radius": radius},
             lambda e, d: e.stdout.write(f"{d['pin']} = {value} at {format_value(tuple(xyz))} "
                                         f"(+-{radius:g} mm)\n"))

    delayed.help = f"Set {what} to VALUE after SECONDS."
    at_position.help = (f"Set {what} to VALUE when the TCP passes within RADIUS mm of X Y Z (armed in turn: "
                        "after the moves queued before it).")


@click.group(epilog="\b\nExamples:\n  lite6 gpio tool set 0 1\n  lite6 gpio tool get\n"
             "  lite6 gpio controller set 9 1\n  lite6 gpio controller analog-out 0 5.0")
def command() -> None:
    """Tool IO (3 DI, 2 DO, 2 AI) and controller GPIO (16 DI/DO, 2 AI/AO)."""


@command.group()
def tool() -> None:
    """Tool (end-effector) IO."""


@tool.command("get", epilog="\b\nExamples:\n  lite6 gpio tool get\n  lite6 --json gpio tool get")
@json_option
@click.pass_obj
def tool_get(env: Environment) -> None:
    """Tool inputs TI0/TI1/TI2, outputs TO0/TO1, analog AI0/AI1."""
    d = env.arm().tool_io()
    emit(env, d, lambda e, x: print_table(e, ("io", "value"), [
        ("TI0, TI1, TI2", format_value(tuple(x["inputs"]))), ("TO0, TO1", format_value(tuple(x["outputs"]))),
        ("AI0, AI1 (V)", format_value(tuple(x["analog_volts"])))]))


@tool.command("set", epilog="\b\nExamples:\n  lite6 gpio tool set 1 0\n  lite6 gpio tool set 0 1 --now")
@click.argument("pin", type=TOOL_PIN)
@click.argument("value", type=LEVEL)
@NOW
@check_option
@json_option
@click.pass_obj
def tool_set(env: Environment, pin: int, value: int, now: bool, check: bool) -> None:
    """Set tool output TO<PIN> to VALUE (0 or 1), after the queued motion unless --now."""
    if check:
        return _check(env, _tool_pin_name(pin), lambda: env.arm().tool_io()["outputs"][pin], value)
    env.arm().set_tool_output(pin, value, now)
    emit(env, {"pin": _tool_pin_name(pin), "value": value, "now": now}, _said_set)


_add_triggered_outputs(tool, TOOL_PIN, _tool_pin_name, "tool", "TO<PIN>", (0, 1))


@command.group()
def controller() -> None:
    """Controller GPIO: CI0-7/CO0-7 (pins 0-7) and DI0-7/DO0-7 (pins 8-15)."""


@controller.command("get", epilog="\b\nExample:\n  lite6 gpio controller get")
@json_option
@click.pass_obj
def ctrl_get(env: Environment) -> None:
    """Every controller input and output, analog values, function configuration and the GPIO
    module's state and error code."""
    d = env.arm().controller_io()
    emit(env, d, lambda e, x: print_table(e, ("io", "value"), [
        ("inputs 0-15", "".join(map(str, x["inputs"]))), ("outputs 0-15", "".join(map(str, x["outputs"]))),
        ("AI0, AI1 (V)", format_value(tuple(x["analog_in_volts"]))),
        ("AO0, AO1 (V)", format_value(tuple(x["analog_out_volts"]))),
        ("GPIO module state, error", format_value((x["module_state"], x["module_error"])))]))


@controller.command("inputs", epilog="\b\nExample:\n  lite6 gpio controller inputs")
@json_option
@click.pass_obj
def ctrl_inputs(env: Environment) -> None:
    """Just the inputs: the digital input word and both analog inputs."""
    arm = env.arm()
    word = arm.call("cgpio_get_digit")["inputs"]
    ai = [arm.call("cgpio_get_analog1")["raw"], arm.call("cgpio_get_analog2")["raw"]]
    d = {"inputs": [(word >> i) & 1 for i in range(16)], "analog_in_raw": ai,
         "analog_in_volts": [round(toolio.raw_to_analog(r), 3) for r in ai]}
    emit(env, d, lambda e, x: e.stdout.write(f"{''.join(map(str, x['inputs']))}  AI {x['analog_in_volts']}\n"))


@controller.command("set", epilog="\b\nExamples:\n  lite6 gpio controller set 3 1   # CO3\n"
                    "  lite6 gpio controller set 9 0   # DO1\n"
                    "  lite6 gpio controller set 3 0 --now   # even while the arm moves")
@click.argument("pin", type=CTRL_PIN)
@click.argument("value", type=LEVEL)
@NOW
@check_option
@json_option
@click.pass_obj
def ctrl_set(env: Environment, pin: int, value: int, now: bool, check: bool) -> None:
    """Set controller output PIN (0-15) to VALUE, after the queued motion unless --now."""
    if check:
        return _check(env, _pin_name(pin), lambda: env.arm().controller_io()["outputs"][pin], value)
    env.arm().set_controller_output(pin, value, now)
    emit(env, {"pin": _pin_name(pin), "value": value, "now": now}, _said_set)


@controller.command("analog-out", epilog="\b\nExamples:\n  lite6 gpio controller analog-out 1 2.5\n"
                    "  lite6 gpio controller analog-out 0 0 --now")
@click.argument("channel", type=ANALOG_CHANNEL)
@click.argument("volts", type=NUMBER)
@NOW
@check_option
@json_option
@click.pass_obj
def ctrl_analog(env: Environment, channel: int, volts: float, now: bool, check: bool) -> None:
    """Set analog output AO<CHANNEL> to VOLTS (0-10 V), after the queued motion unless --now."""
    A.check(units.ANALOG_OUT_V, "VOLTS", volts)
    if check:  # compared as the 12-bit words the controller keeps, shown in volts
        def volts_of(raw: int) -> float:
            return round(toolio.raw_to_analog(raw), 3)

        return _check(env, f"AO{channel} (V)", lambda: volts_of(env.arm().controller_io()["analog_out_raw"][channel]),
                      volts_of(toolio.analog_to_raw(volts)))
    raw = env.arm().set_analog_output(channel, volts, now)
    emit(env, {"channel": f"AO{channel}", "volts": volts, "raw": raw, "now": now},
         lambda e, d: e.stdout.write(f"AO{channel} = {volts:g} V (raw {raw}){' now' if now else ''}\n"))


@controller.command("input-function", epilog="\b\nExample:\n  lite6 gpio controller input-function 8 general   # DI0 a plain input")
@click.argument("pin", type=CTRL_PIN)
@click.argument("function", type=click.Choice(tuple(IN_FUNCTIONS)))
@check_option
@json_option
@click.pass_obj
def ctrl_in_fun(env: Environment, pin: int, function: str, check: bool) -> None:
    """Configure what controller input PIN does."""
    if check:
        return _check(env, f"input {pin} function", lambda: function_name(
            IN_FUNCTIONS, env.arm().controller_io()["input_functions"][pin]), function)
    env.arm().call("cgpio_set_in_fun", {"io": pin, "function": IN_FUNCTIONS[function]})
    emit(env, {"pin": pin, "function": function}, lambda e, d: e.stdout.write(f"input {pin}: {function}\n"))


@controller.command("output-function",
                    epilog="\b\nExample:\n  lite6 gpio controller output-function 10 in-motion   # DO2 high while the arm moves")
@click.argument("pin", type=CTRL_PIN)
@click.argument("function", type=click.Choice(tuple(OUT_FUNCTIONS)))
@check_option
@json_option
@click.pass_obj
def ctrl_out_fun(env: Environment, pin: int, function: str, check: bool) -> None:
    """Configure what controller output PIN signals."""
    if check:
        return _check(env, f"output {pin} function", lambda: function_name(
            OUT_FUNCTIONS, env.arm().controller_io()["output_functions"][pin]), function)
    env.arm().call("cgpio_set_out_fun", {"io": pin, "function": OUT_FUNCTIONS[function]})
    emit(env, {"pin": pin, "function": function}, lambda e, d: e.stdout.write(f"output {pin}: {function}\n"))


_add_triggered_outputs(controller, CTRL_PIN, _pin_name, "controller", "controller output PIN", (3, 9))


@controller.command("analog-at-position", context_settings=NUMBERS,
                    epilog="\b\nExample:\n  lite6 gpio controller analog-at-position 0 5 250 0 200 --radius 2")
@click.argument("channel", type=ANALOG_CHANNEL)
@click.argument("volts", type=NUMBER)
@click.argument("xyz", nargs=3, type=NUMBER, metavar="X Y Z")
@RADIUS
@json_option
@click.pass_obj
def ctrl_analog_at(env: Environment, channel: int, volts: float, xyz, radius: float) -> None:
    """Set AO<CHANNEL> to VOLTS when the TCP passes within RADIUS mm of X Y Z (armed in turn: after the
    moves queued before it)."""
    A.check(units.ANALOG_OUT_V, "VOLTS", volts)
    env.arm().set_analog_output_at(channel, volts, tuple(xyz), radius)
    emit(env, {"channel": f"AO{channel}", "volts": volts, "xyz": list(xyz), "radius": radius},
         lambda e, d: e.stdout.write(f"AO{channel} = {volts:g} V at {format_value(tuple(xyz))} "
                                     f"(+-{radius:g} mm)\n"))


@command.command("reset-on-stop", epilog="\b\nExample:\n  lite6 gpio reset-on-stop tool on")
@click.argument("which", type=click.Choice(["controller", "tool"]))
@click.argument("state", type=click.Choice(["on", "off"]))
@check_option
@json_option
@click.pass_obj
def reset_on_stop(env: Environment, which: str, state: str, check: bool) -> None:
    """Reset the controller's or the tool's outputs whenever the arm stops."""
    if check:
        def now() -> str:
            from ...protocol.reports import decode_report

            frame = env.arm().report_once("rich")
            rep = decode_report(frame) if frame else None
            on = getattr(rep, "cgpio_reset_on_stop" if which == "controller" else "tgpio_reset_on_stop", None)
            return "?" if on is None else "on" if on else "off"

        return _check(env, f"{which} outputs reset on stop", now, state)
    env.arm().call("set_io_stop_reset", {"io_type": 0 if which == "controller" else 1, "on": int(state == "on")})
    emit(env, {"io": which, "reset_on_stop": state == "on"},
         lambda e, d: e.stdout.write(f"{which} outputs reset on stop: {state}\n"))
