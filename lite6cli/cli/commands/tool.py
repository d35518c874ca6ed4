"""`lite6 tool rs485 baud|timeout|send` and `lite6 tool modbus read-*|write-*`: the tool's RS-485
(baud, timeout and send also the control box's, `--control-box`).

Modbus-RTU frames are built, CRC-checked and decoded by protocol/modbus_rtu.py and sent by
client/rs485.py over the registers the vendor SDK uses (docs/PROTOCOL.md §6.15).
"""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit
from ...client import rs485
from ...errors import BadInput, ControllerError
from ...protocol import common as C
from ...protocol import modbus_rtu as M
from ..options import NUMBERS, json_option

TABLES = {M.READ_HOLDING: "holding", M.READ_INPUT: "input", M.READ_COILS: "coil", M.READ_DISCRETE: "discrete"}


class Integer(click.ParamType):
    """A whole number, decimal or 0x-hex, within [low, high]."""

    name = "integer"

    def __init__(self, low: int, high: int):
        self.low, self.high = low, high

    def convert(self, value, param, ctx):
        if isinstance(value, int):
            n = value
        else:
            text = str(value).strip().lower()
            try:
                n = int(text, 16) if text.startswith("0x") else int(text, 10)
            except ValueError:
                self.fail(f"{value!r} is not a whole number (decimal or 0x-hex).", param, ctx)
        if not self.low <= n <= self.high:
            self.fail(f"{value} is not in the range {self.low}-{self.high}.", param, ctx)
        return n


ADDRESS = Integer(0, 0xFFFF)
WORD = Integer(0, 0xFFFF)
UNIT = Integer(*M.UNITS)


def _box_option(fn):
    return click.option("--control-box", "box", is_flag=True,
                        help="The control box's RS-485 (host 11; the SDK's target='control_box') instead "
                             "of the tool's.")(fn)


def _port(box: bool) -> tuple[str, str]:
    """The client's name of the port and the one shown."""
    port = "box" if box else "tool"
    return port, rs485.SHOWN[port]


def _unit_option(fn):
    fn = click.option("--unit", "-u", type=UNIT, default=1, show_default=True,
                      help="The device's slave address (1-247).")(fn)
    return click.option("--transparent", is_flag=True,
                        help="Send through transparent transmission (register 241): the CRC is added "
                             "and checked here, not by the controller.")(fn)


@click.group(epilog="\b\nExamples:\n  lite6 tool rs485 baud\n  lite6 tool modbus read-holding 0 4\n"
                    "  lite6 tool modbus write-single 0 1234")
def command() -> None:
    """The tool's RS-485 port: its baud rate and timeout, raw frames, and Modbus-RTU requests."""


# -- lite6 tool rs485 ------------------------------------------------------------------------------

@command.group("rs485", epilog="\b\nExamples:\n  lite6 tool rs485 baud\n  lite6 tool rs485 baud 2000000\n"
                               "  lite6 tool rs485 timeout 100\n  lite6 tool rs485 send 01 03 00 00 00 02")
def rs485_group() -> None:
    """The tool's RS-485 port (or the control box's, --control-box): baud rate, timeout, raw frames."""


@rs485_group.command("baud", epilog="\b\nExamples:\n  lite6 tool rs485 baud\n  lite6 tool rs485 baud 2000000\n"
                                    "  lite6 tool rs485 baud 115200 --control-box")
@click.argument("rate", type=int, required=False)
@_box_option
@json_option
@click.pass_obj
def baud(env: Environment, rate: int | None, box: bool) -> None:
    """Show the tool's RS-485 baud rate, or set it to RATE bit/s (4800 ... 2500000).

    Setting it writes the rate's index and soft-reboots the end board, as the vendor SDK does
    (the control box's, --control-box: the index alone, no reboot).
    """
    port, shown = _port(box)
    if rate is not None:
        M.baud_index(rate, f"the {shown}'s RS-485")  # an unsupported rate is refused before connecting
    arm = env.arm()
    if rate is None:
        now = rs485.baud(arm, port)
        data = {"baud": now, "index": None if now is None else M.BAUD_RATES.index(now), "port": shown}
        emit(env, data, lambda e, d: e.stdout.write(f"{shown} RS-485: {d['baud']} bit/s\n"))
        return
    changed = rs485.set_baud(arm, rate, port)
    data = {"baud": rate, "index": M.BAUD_RATES.index(rate), "changed": changed, "port": shown}
    emit(env, data, lambda e, d: e.stdout.write(
        f"{shown} RS-485: {rate} bit/s{'' if changed else ' (unchanged)'}\n"))


@rs485_group.command("timeout", epilog="\b\nExamples:\n  lite6 tool rs485 timeout\n"
                                       "  lite6 tool rs485 timeout 100\n  lite6 tool rs485 timeout 50 --transparent\n"
                                       "  lite6 tool rs485 timeout 200 --control-box")
@click.argument("ms", type=Integer(1, M.MAX_TIMEOUT_MS), required=False)
@click.option("--transparent", is_flag=True,
              help="The transparent-transmission timeout (240; the control box's: common parameter 25) "
                   "instead of Modbus-RTU's (123; 24).")
@_box_option
@json_option
@click.pass_obj
def timeout(env: Environment, ms: int | None, transparent: bool, box: bool) -> None:
    """Show the tool's RS-485 reply timeout, or set it to MS milliseconds (1-65535)."""
    channel = "transparent" if transparent else "rtu"
    port, shown = _port(box)
    arm = env.arm()
    if ms is not None:
        rs485.set_timeout(arm, ms, channel, port)
    else:
        ms = rs485.timeout(arm, channel, port)
    emit(env, {"timeout_ms": ms, "channel": channel, "port": shown},
         lambda e, d: e.stdout.write(f"{shown} RS-485 {channel} timeout: {d['timeout_ms']} ms\n"))


@rs485_group.command("send", context_settings=NUMBERS,
                     epilog="\b\nExamples:\n  lite6 tool rs485 send 01 03 00 00 00 02\n"
                            "  lite6 tool rs485 send --no-crc 01 03 00 00 00 02 c4 0b\n"
                            "  lite6 tool rs485 send --rtu 01 03 00 00 00 02\n"
                            "  lite6 tool rs485 send --rtu --min-reply 7 01 03 00 00 00 02\n"
                            "  lite6 --dry-run tool rs485 send --control-box 01 03 00 00 00 02")
@click.argument("hex_bytes", nargs=-1, required=True, metavar="HEX...")
@click.option("--no-crc", is_flag=True, help="Send the bytes as typed (they carry their own CRC).")
@click.option("--rtu", is_flag=True,
              help="Through the controller's Modbus-RTU channel (124) instead: it adds the CRC and checks "
                   "the reply's itself (the SDK's set_rs485_data default).")
@_box_option
@click.option("--min-reply", type=Integer(0, 0xFFFF), default=0, metavar="N",
              help="Fail (exit 4) when the reply has fewer than N bytes (the SDK's min_res_len).")
@json_option
@click.pass_obj
def send(env: Environment, hex_bytes: tuple[str, ...], no_crc: bool, rtu: bool, box: bool, min_reply: int) -> None:
    """Send raw bytes on the tool's RS-485 (transparent transmission) and show the reply.

    The Modbus CRC is appended unless --no-crc; the reply's CRC is checked. With --rtu the
    controller frames the bytes (a Modbus-RTU request without its CRC) and its reply. With
    --control-box they go out on the control box's RS-485 instead.
    """
    if rtu and no_crc:
        raise BadInput("--rtu sends no CRC already (the controller adds it); drop --no-crc")
    frame = M.parse_hex(hex_bytes)
    if not no_crc and not rtu:
        frame = M.with_crc(frame)
    arm = env.arm()
    port, shown = _port(box)
    reply = rs485.exchange(arm, frame, transparent=not rtu, port=port, min_reply=min_reply)
    data = {"port": shown, "sent": M.hexs(frame), "reply": None if arm.dry_run else M.hexs(reply),
            "crc_ok": None if arm.dry_run or not reply or rtu else M.crc_ok(reply)}

    def human(e: Environment, d: dict) -> None:
        e.stdout.write(f"sent  {d['sent']}\n")
        if d["reply"] is not None:
            check = "" if d["crc_ok"] is None else ("  (CRC ok)" if d["crc_ok"] else "  (CRC does NOT match)")
            e.stdout.write(f"reply {d['reply'] or '(none)'}{check}\n")

    emit(env, data, human)


@rs485_group.command("params", epilog="\b\nExamples:\n  lite6 tool rs485 params\n"
                                      "  lite6 tool rs485 params 1 115200\n"
                                      "  lite6 tool rs485 params 2 9600 --stop-bits 2 --parity 1")
@click.argument("slave_id", type=Integer(*C.SLAVE_IDS), required=False)
@click.argument("baud_rate", type=int, required=False, metavar="[BAUD]")
@click.option("--stop-bits", type=click.Choice([str(v) for v in C.STOP_BITS]), help="Stop bits (with SLAVE_ID BAUD; default 1).")
@click.option("--parity", type=click.Choice([str(v) for v in C.PARITIES]),
              help="Parity, as the SDK numbers it: 0 none (the default); the SDK does not name 1 and 2.")
@json_option
@click.pass_obj
def params(env: Environment, slave_id: int | None, baud_rate: int | None, stop_bits: str | None,
           parity: str | None) -> None:
    """Show the controller's Modbus-RTU parameters, or set them: SLAVE_ID (0-247), BAUD, stop bits
    and parity (the vendor SDK's get_/set_modbusrtu_params, common parameter 26).

    The tool's own bus rate is `lite6 tool rs485 baud`; which port these four apply to, the SDK
    does not say (docs/PROTOCOL.md §6.15).
    """
    if slave_id is None and (stop_bits or parity):
        raise BadInput("--stop-bits and --parity go with SLAVE_ID BAUD (nothing was sent)")
    if slave_id is not None:
        if baud_rate is None:
            raise BadInput("give the baud rate after the slave id, e.g. `lite6 tool rs485 params 1 115200`")
        M.baud_index(baud_rate, "Modbus-RTU")  # an unsupported rate is refused before connecting
        rs485.set_params(env.arm(), slave_id, baud_rate, int(stop_bits or 1), int(parity or 0))
        data = {"slave_id": slave_id, "baud": baud_rate, "baud_index": M.BAUD_RATES.index(baud_rate),
                "stop_bits": int(stop_bits or 1), "parity": int(parity or 0), "set": True}
    else:
        data = {**rs485.params(env.arm()), "set": False}
    emit(env, data, lambda e, d: e.stdout.write(
        f"Modbus-RTU: slave {d['slave_id']}, {d['baud']} bit/s, {d['stop_bits']} stop bit(s), "
        f"parity {d['parity']}{' (set)' if d['set'] else ''}\n"))


# -- lite6 tool modbus ------------------------------------------------------------------------------

@command.group("modbus", epilog="\b\nExamples:\n  lite6 tool modbus read-holding 0 4\n"
                                "  lite6 tool modbus read-coils 0 8 --unit 1\n  lite6 tool modbus write-holding 0 10 20 30")
def modbus_group() -> None:
    """Modbus-RTU requests to a device on the tool's RS-485, framed and decoded for you."""


def _run(env: Environment, unit: int, transparent: bool, request: bytes, count: int, **extra) -> None:
    arm = env.arm()
    function, address = request[1], int.from_bytes(request[2:4], "big")
    sent = M.with_crc(request) if transparent else request
    data = {"unit": unit, "function": function, "address": address, "count": count, **extra,
            "channel": "transparent" if transparent else "rtu", "request": M.hexs(sent)}
    reply = rs485.modbus(arm, request, transparent)
    if reply is None:  # a dry run: the frame only
        emit(env, {**data, "dry_run": True}, lambda e, d: e.stdout.write(f"would send {d['request']}\n"))
        return
    if reply.exception is not None:
        name, meaning = M.exception_info(reply.exception)
        raise ControllerError(
            f"unit {unit} refused {M.FUNCTION_NAMES[function]} at {address}: Modbus exception "
            f"{reply.exception} ({name}): {meaning}",
            hint="the device's manual lists its register map and functions",
            details=[{"exception": reply.exception, "name": name, "meaning": meaning}])
    emit(env, {**data, "values": reply.values}, _human_reply)


def _human_reply(e: Environment, d: dict) -> None:
    fn, values = d["function"], d["values"]
    if fn == M.MASK_WRITE:
        e.stdout.write(f"unit {d['unit']} holding[{d['address']}] masked: AND 0x{values[0]:04x} "
                       f"OR 0x{values[1]:04x}\n")
        return
    if fn == M.READ_WRITE:
        e.stdout.write(f"unit {d['unit']} holding[{d['write_address']}..] written: "
                       f"{' '.join(str(v) for v in d['written'])}\n")
    table = TABLES.get(fn) or ("coil" if fn in (M.WRITE_COIL, M.WRITE_COILS) else "holding")
    verb = "" if fn in TABLES or fn == M.READ_WRITE else " written"
    for i, v in enumerate(values):
        shown = str(v) if table in ("coil", "discrete") else f"{v} (0x{v:04x})"
        e.stdout.write(f"unit {d['unit']} {table}[{d['address'] + i}]{verb} = {shown}\n")


def _read(name: str, function: int, what: str, limit: int, example: str):
    @modbus_group.command(name, epilog=f"\b\nExamples:\n  {example}")
    @click.argument("address", type=ADDRESS)
    @click.argument("count", type=Integer(1, limit), default=1, required=False)
    @_unit_option
    @json_option
    @click.pass_obj
    def run(env: Environment, address: int, count: int, unit: int, transparent: bool) -> None:
        _run(env, unit, transparent, M.read_request(unit, function, address, count), count)

    run.help = f"Read COUNT {what} from ADDRESS on (function {function}; COUNT 1-{limit}, default 1)."
    return run


_read("read-holding", M.READ_HOLDING, "holding registers", M.MAX_READ_REGISTERS, "lite6 tool modbus read-holding 0 4")
_read("read-input", M.READ_INPUT, "input registers", M.MAX_READ_REGISTERS, "lite6 tool modbus read-input 0 8")
_read("read-coils", M.READ_COILS, "coils", M.MAX_READ_BITS, "lite6 tool modbus read-coils 0 8 --unit 1")
_read("read-discrete", M.READ_DISCRETE, "discrete inputs", M.MAX_READ_BITS, "lite6 tool modbus read-discrete 0 4")


@modbus_group.command("write-holding", context_settings=NUMBERS,
                      epilog="\b\nExamples:\n  lite6 tool modbus write-holding 0 10 20 30\n"
                             "  lite6 tool modbus write-holding 2 0xffff --unit 1")
@click.argument("address", type=ADDRESS)
@click.argument("values", type=WORD, nargs=-1, required=True)
@_unit_option
@json_option
@click.pass_obj
def write_holding(env: Environment, address: int, values: tuple[int, ...], unit: int, transparent: bool) -> None:
    """Write VALUES (0-65535 each) to holding registers from ADDRESS on (function 16)."""
    if len(values) > M.MAX_WRITE_REGISTERS:
        raise BadInput(f"at most {M.MAX_WRITE_REGISTERS} registers in one write, not {len(values)}")
    _run(env, unit, transparent, M.write_multiple_request(unit, address, list(values)), len(values))


@modbus_group.command("write-single", epilog="\b\nExamples:\n  lite6 tool modbus write-single 0 1234")
@click.argument("address", type=ADDRESS)
@click.argument("value", type=WORD)
@_unit_option
@json_option
@click.pass_obj
def write_single(env: Environment, address: int, value: int, unit: int, transparent: bool) -> None:
    """Write VALUE (0-65535) to the holding register at ADDRESS (function 6)."""
    _run(env, unit, transparent, M.write_single_request(unit, address, value), 1)


@modbus_group.command("write-coil", epilog="\b\nExamples:\n  lite6 tool modbus write-coil 3 on")
@click.argument("address", type=ADDRESS)
@click.argument("level", type=click.Choice(["on", "off", "1", "0"]))
@_unit_option
@json_option
@click.pass_obj
def write_coil(env: Environment, address: int, level: str, unit: int, transparent: bool) -> None:
    """Switch the coil at ADDRESS on or off (function 5)."""
    _run(env, unit, transparent, M.write_coil_request(unit, address, level in ("on", "1")), 1)


@modbus_group.command("write-coils", epilog="\b\nExamples:\n  lite6 tool modbus write-coils 0 on off on\n"
                                           "  lite6 tool modbus write-coils 4 1 1 --unit 1")
@click.argument("address", type=ADDRESS)
@click.argument("levels", type=click.Choice(["on", "off", "1", "0"]), nargs=-1, required=True, metavar="LEVEL...")
@_unit_option
@json_option
@click.pass_obj
def write_coils(env: Environment, address: int, levels: tuple[str, ...], unit: int, transparent: bool) -> None:
    """Switch the coils from ADDRESS on, one LEVEL (on/off) each (function 15; 1-1968 coils)."""
    bits = [int(level in ("on", "1")) for level in levels]  # more than 1968: refused by the request's check
    _run(env, unit, transparent, M.write_coils_request(unit, address, bits), len(bits))


@modbus_group.command("mask-write", epilog="\b\nExamples:\n  lite6 tool modbus mask-write 0 0x00f2 0x0025\n"
                                           "  lite6 tool modbus mask-write 3 0xfffe 0   # clear bit 0")
@click.argument("address", type=ADDRESS)
@click.argument("and_mask", type=WORD, metavar="AND_MASK")
@click.argument("or_mask", type=WORD, metavar="OR_MASK")
@_unit_option
@json_option
@click.pass_obj
def mask_write(env: Environment, address: int, and_mask: int, or_mask: int, unit: int, transparent: bool) -> None:
    """Change bits of the holding register at ADDRESS (function 22).

    The register becomes (value AND AND_MASK) OR (OR_MASK AND NOT AND_MASK): AND_MASK keeps bits,
    OR_MASK sets the others.
    """
    _run(env, unit, transparent, M.mask_write_request(unit, address, and_mask, or_mask), 1)


@modbus_group.command("read-write", context_settings=NUMBERS,
                      epilog="\b\nExamples:\n  lite6 tool modbus read-write 0 4 2 7 8\n"
                             "  lite6 tool modbus read-write 4 2 4 0xffff --unit 1")
@click.argument("read_address", type=ADDRESS)
@click.argument("count", type=Integer(1, M.MAX_READ_REGISTERS))
@click.argument("write_address", type=ADDRESS)
@click.argument("values", type=WORD, nargs=-1, required=True)
@_unit_option
@json_option
@click.pass_obj
def read_write(env: Environment, read_address: int, count: int, write_address: int, values: tuple[int, ...],
               unit: int, transparent: bool) -> None:
    """Write VALUES to holding registers from WRITE_ADDRESS on, then read COUNT from READ_ADDRESS
    (function 23: one request; the device writes first)."""
    if len(values) > M.MAX_READ_WRITE_WRITES:
        raise BadInput(f"at most {M.MAX_READ_WRITE_WRITES} registers written in one read-write, not {len(values)}")
    request = M.read_write_request(unit, read_address, count, write_address, list(values))
    _run(env, unit, transparent, request, count, write_address=write_address, written=list(values))
