"""`lite6 modbus ...`: the controller's own standard Modbus-TCP server (docs/MODBUS_TCP.md).

By name from the map (protocol/modbus_tcp.py: `get robot-state`, `set user-register 256 7`)
or by address with the ten requests the vendor SDK's Modbus-TCP entries send. `lite6 tool
modbus` is another thing: Modbus-RTU to a device on the tool's RS-485.
"""

from __future__ import annotations

from typing import Any

import click

from ...app.env import Environment
from ...app.output import emit, print_table
from ...errors import BadInput, ControllerError
from ...protocol import codes
from ...protocol import modbus_tcp as mb
from ..options import NUMBERS, check_option, json_option


def _int(text: str, what: str, low: int = 0, high: int = 0xFFFF) -> int:
    t = text.strip().lower()
    try:
        n = int(t, 16) if t.startswith(("0x", "-0x")) else int(t, 10)
    except ValueError:
        raise BadInput(f"{what} {text!r} is not a whole number (decimal or 0x-hex)") from None
    if not low <= n <= high:
        raise BadInput(f"{what} {n} is not in {low}-{high}")
    return n


def _number(text: str) -> float:
    import math

    try:
        v = float(int(text, 16)) if text.lower().startswith("0x") else float(text)
    except ValueError:
        raise BadInput(f"{text!r} is not a number") from None
    if not math.isfinite(v):
        raise BadInput(f"{text!r} is not a finite number")
    return v


def _exchange(env: Environment, pdu: bytes) -> list[int] | None:
    """Send one request PDU; the values of the reply (None for a write or a dry run)."""
    reply = env.arm().conn.modbus(pdu)
    if env.dry_run:
        return None
    try:
        return mb.parse_reply(pdu, reply)
    except mb.ModbusException as exc:
        raise ControllerError(str(exc), code=exc.code,
                              hint="exception 2: an address the map reserves (`lite6 modbus map`); "
                                   "3: a value the register cannot take" if exc.code in (2, 3) else None) from None
    except ValueError as exc:
        raise ControllerError(f"malformed Modbus-TCP reply: {exc}") from None


def _shown(block: mb.Block, start: int, values: list[float | int]) -> str:
    if block.name == "robot-state" and values:
        c = codes.STATES.get(int(values[0]))
        return f"{values[0]} {c.name}" if c else str(values[0])
    if block.name == "robot-mode" and values:
        c = codes.MODES.get(int(values[0]))
        return f"{values[0]} {c.name}" if c else str(values[0])
    text = " ".join(f"{v:g}" if isinstance(v, float) else str(v) for v in values)
    return f"{text} {block.unit}".rstrip()


@click.group(epilog="\b\nExamples:\n  lite6 modbus get robot-state\n  lite6 modbus get tcp-pose\n"
                    "  lite6 modbus set user-register 256 7\n  lite6 modbus read-input 32 4\n"
                    "  lite6 modbus map")
def command() -> None:
    """The controller's standard Modbus-TCP server (the PLC's view): by name or by address."""


@command.command("map", epilog="\b\nExamples:\n  lite6 modbus map\n  lite6 modbus map --json")
@json_option
@click.pass_obj
def show_map(env: Environment) -> None:
    """The address map: every block's table, addresses, name, scale and meaning."""
    rows = [{"table": b.table, "start": b.start, "end": b.stop - 1, "name": b.name,
             "scale": list(b.scale) if isinstance(b.scale, tuple) else b.scale, "unit": b.unit,
             "writable": b.writable, "meaning": b.meaning} for b in mb.MAP]
    emit(env, rows, lambda e, d: print_table(
        e, ("table", "addresses", "name", "rw", "scale", "meaning"),
        [(r["table"], f"{r['start']}-{r['end']}" if r["end"] != r["start"] else str(r["start"]), r["name"],
          "rw" if r["writable"] else "r", r["scale"], r["meaning"]) for r in d]))


def _complete_names(ctx, param, incomplete: str):
    return [n for n in mb.BY_NAME if n.startswith(incomplete)]


@command.command("get", epilog="\b\nExamples:\n  lite6 modbus get robot-state\n  lite6 modbus get tcp-pose\n"
                               "  lite6 modbus get joints\n  lite6 modbus get user-register 256")
@click.argument("name", shell_complete=_complete_names)
@click.argument("address", required=False)
@json_option
@click.pass_obj
def get(env: Environment, name: str, address: str | None) -> None:
    """Read block NAME of the map (all of it, or the one ADDRESS), in its units."""
    try:
        block, start, pdu = mb.get_request(name, None if address is None else _int(address, "address"))
    except ValueError as exc:
        raise BadInput(str(exc)) from None
    raw = _exchange(env, pdu)
    if raw is None:
        emit(env, {"dry_run": True, "pdu": pdu.hex(" ")}, lambda e, d: None)
        return
    values = mb.values_of(block, raw, start - block.start)
    data = {"name": block.name, "table": block.table, "address": start, "raw": raw, "values": values,
            "unit": block.unit}
    emit(env, data, lambda e, d: e.stdout.write(f"{block.name}: {_shown(block, start, values)}\n"))


@command.command("set", context_settings=NUMBERS,
                 epilog="\b\nExamples:\n  lite6 modbus set user-register 256 7\n"
                        "  lite6 modbus set controller-output 2 1\n  lite6 modbus set analog-output 3 2.5\n"
                        "  lite6 modbus set robot-state 0\n"
                        "  lite6 modbus set user-register 256 7 --check   # would it change? nothing written")
@click.argument("name", shell_complete=_complete_names)
@click.argument("args", nargs=-1, required=True, metavar="[ADDRESS] VALUE...")
@check_option
@json_option
@click.pass_obj
def set_(env: Environment, name: str, args: tuple[str, ...], check: bool) -> None:
    """Write VALUE(s), in the block's units, to block NAME from ADDRESS (a one-address block takes
    no ADDRESS). Coils take 0 or 1; robot-mode and robot-state take effect as `mode set` / `state set`."""
    try:
        block = mb.lookup(name)
    except ValueError as exc:
        raise BadInput(str(exc)) from None
    needs_address = block.count > 1 and block.name not in mb.TASK_BLOCKS
    address = _int(args[0], "address") if needs_address else None
    values = [_number(a) for a in (args[1:] if needs_address else args)]
    try:
        block, start, pdu = mb.set_request(name, address, values)
    except ValueError as exc:
        raise BadInput(str(exc)) from None
    if check:
        return _check_set(env, block, start, values)
    _exchange(env, pdu)
    emit(env, {"name": block.name, "table": block.table, "address": start, "values": values,
               "function": pdu[0], "dry_run": env.dry_run or None},
         lambda e, d: e.stdout.write(f"{block.name} {start}: {' '.join(f'{v:g}' for v in values)} written\n"))


def _check_set(env: Environment, block: mb.Block, start: int, values: list[float]) -> None:
    """--check: the addresses read now (a read request of the same table) against the values
    the write would put there; nothing written."""
    from ...app.converge import emit_check

    before = None
    if not env.dry_run:
        whole = block.words > 1  # one number in several registers: read it whole, as `get` does
        first, count = (block.start, block.count) if whole else (start, len(values))
        raw = _exchange(env, mb.read_pdu(mb.READ_FUNCTION[block.table], first, count))
        before = mb.values_of(block, raw or [], first - block.start)
    emit_check(env, f"{block.name} {start}", before, [int(v) if float(v).is_integer() else v for v in values])


# -- the ten requests by address, as the vendor SDK's entries send them ------------------------------

def _show_values(env: Environment, what: str, address: int, values: list[int] | None, signed: bool = False) -> None:
    if values is None:
        emit(env, {"dry_run": True}, lambda e, d: None)
        return
    if signed:
        values = [mb.to_signed(v) for v in values]
    emit(env, {"table": what, "address": address, "values": values},
         lambda e, d: print_table(e, ("address", what), [(address + i, v) for i, v in enumerate(values)]))


def _reader(cmd: str, function: int, what: str, signed_option: bool, sdk: str):
    most = mb.MAX_READ_BITS if function in (mb.READ_COILS, mb.READ_DISCRETE) else mb.MAX_READ_REGISTERS

    def run(env: Environment, address: str, count: str, signed: bool = False) -> None:
        a, n = _int(address, "address"), _int(count, "count", 1, most)
        _show_values(env, what, a, _exchange(env, mb.read_pdu(function, a, n)), signed)

    run.__doc__ = f"Read COUNT {what}s from ADDRESS (function {function}, the SDK's {sdk})."
    run.__name__ = cmd.replace("-", "_")
    fn: Any = json_option(click.pass_obj(run))
    if signed_option:
        fn = click.option("--signed", is_flag=True, help="Show the registers as signed 16-bit numbers.")(fn)
    fn = click.argument("count")(fn)
    fn = click.argument("address")(fn)
    command.command(cmd, epilog=f"\b\nExamples:\n  lite6 modbus {cmd} 0 8")(fn)


_reader("read-coils", mb.READ_COILS, "coil", False, "read_coil_bits")
_reader("read-discrete", mb.READ_DISCRETE, "discrete input", False, "read_input_bits")
_reader("read-holding", mb.READ_HOLDING, "holding register", True, "read_holding_registers")
_reader("read-input", mb.READ_INPUT, "input register", True, "read_input_registers")


def _written(env: Environment, data: dict) -> None:
    emit(env, {**data, "dry_run": env.dry_run or None},
         lambda e, d: e.stdout.write(f"written from {d['address']}\n"))


@command.command("write-coil", epilog="\b\nExamples:\n  lite6 modbus write-coil 256 1")
@click.argument("address")
@click.argument("value", type=click.Choice(["0", "1"]))
@json_option
@click.pass_obj
def write_coil(env: Environment, address: str, value: str) -> None:
    """Write one coil (function 5, the SDK's write_single_coil_bit)."""
    a = _int(address, "address")
    _exchange(env, mb.write_coil_pdu(a, value == "1"))
    _written(env, {"address": a, "values": [int(value)]})


@command.command("write-coils", epilog="\b\nExamples:\n  lite6 modbus write-coils 256 1 0 1")
@click.argument("address")
@click.argument("bits", nargs=-1, required=True, type=click.Choice(["0", "1"]))
@json_option
@click.pass_obj
def write_coils(env: Environment, address: str, bits: tuple[str, ...]) -> None:
    """Write consecutive coils from ADDRESS (function 15, the SDK's write_multiple_coil_bits)."""
    a = _int(address, "address")
    if len(bits) > mb.MAX_WRITE_BITS:
        raise BadInput(f"at most {mb.MAX_WRITE_BITS} coils in one request")
    _exchange(env, mb.write_coils_pdu(a, [int(b) for b in bits]))
    _written(env, {"address": a, "values": [int(b) for b in bits]})


@command.command("write-single", context_settings=NUMBERS,
                 epilog="\b\nExamples:\n  lite6 modbus write-single 256 7")
@click.argument("address")
@click.argument("value")
@json_option
@click.pass_obj
def write_register(env: Environment, address: str, value: str) -> None:
    """Write one holding register, 0-65535 or -32768..-1 (function 6, the SDK's write_single_holding_register)."""
    a, v = _int(address, "address"), _int(value, "value", -0x8000, 0xFFFF)
    _exchange(env, mb.write_register_pdu(a, mb.to_unsigned(v)))
    _written(env, {"address": a, "values": [v]})


@command.command("write-holding", context_settings=NUMBERS,
                 epilog="\b\nExamples:\n  lite6 modbus write-holding 256 1 2 3")
@click.argument("address")
@click.argument("values", nargs=-1, required=True)
@json_option
@click.pass_obj
def write_registers(env: Environment, address: str, values: tuple[str, ...]) -> None:
    """Write consecutive holding registers from ADDRESS (function 16, the SDK's write_multiple_holding_registers)."""
    a = _int(address, "address")
    regs = [_int(v, "value", -0x8000, 0xFFFF) for v in values]
    if len(regs) > mb.MAX_WRITE_REGISTERS:
        raise BadInput(f"at most {mb.MAX_WRITE_REGISTERS} registers in one request")
    _exchange(env, mb.write_registers_pdu(a, [mb.to_unsigned(r) for r in regs]))
    _written(env, {"address": a, "values": regs})


@command.command("mask-write", epilog="\b\nExamples:\n  lite6 modbus mask-write 256 0x00f0 0x0005")
@click.argument("address")
@click.argument("and_mask")
@click.argument("or_mask")
@json_option
@click.pass_obj
def mask_write(env: Environment, address: str, and_mask: str, or_mask: str) -> None:
    """Register := (register AND and_mask) OR (or_mask AND NOT and_mask) (function 22, the SDK's
    mask_write_holding_register)."""
    a = _int(address, "address")
    _exchange(env, mb.mask_write_pdu(a, _int(and_mask, "and-mask"), _int(or_mask, "or-mask")))
    _written(env, {"address": a, "and_mask": _int(and_mask, "and-mask"), "or_mask": _int(or_mask, "or-mask")})


@command.command("read-write", context_settings=NUMBERS,
                 epilog="\b\nExamples:\n  lite6 modbus read-write 256 2 256 5 6")
@click.argument("read_address")
@click.argument("read_count")
@click.argument("write_address")
@click.argument("values", nargs=-1, required=True)
@click.option("--signed", is_flag=True, help="Show the registers read as signed 16-bit numbers.")
@json_option
@click.pass_obj
def write_read(env: Environment, read_address: str, read_count: str, write_address: str,
               values: tuple[str, ...], signed: bool) -> None:
    """Write VALUES from WRITE_ADDRESS, then read READ_COUNT registers from READ_ADDRESS
    (function 23, the SDK's write_and_read_holding_registers)."""
    ra, rn = _int(read_address, "read address"), _int(read_count, "read count", 1, mb.MAX_READ_REGISTERS)
    wa = _int(write_address, "write address")
    regs = [_int(v, "value", -0x8000, 0xFFFF) for v in values]
    if len(regs) > mb.MAX_READWRITE_WRITE:
        raise BadInput(f"at most {mb.MAX_READWRITE_WRITE} registers written in one request")
    got = _exchange(env, mb.read_write_pdu(ra, rn, wa, [mb.to_unsigned(r) for r in regs]))
    _show_values(env, "holding register", ra, got, signed)
