"""`lite6 raw REGISTER [HEX]`: any register, raw parameter bytes, decoded reply."""

from __future__ import annotations

import click

from ...app.env import Environment
from ...app.output import emit, print_table
from ...errors import BadInput
from ...protocol.describe import describe_response, parse_hex
from ...protocol.errors import CodecError, UnknownRegister
from ...protocol.frame import encode_response_payload
from ...protocol.registers import lookup
from ..options import complete_register_names, json_option


@click.command(epilog="\b\nExamples:\n  lite6 raw 13                 # GET_STATE\n"
               "  lite6 raw get_error\n  lite6 raw motion_en 08 01\n  lite6 --trace raw 0x2A")
@click.argument("register", shell_complete=complete_register_names)
@click.argument("hex_bytes", nargs=-1, metavar="[HEX...]")
@click.option("--force", is_flag=True, help="Send even if the bytes fit no known layout of the register.")
@json_option
@click.pass_obj
def command(env: Environment, register: str, hex_bytes: tuple[str, ...], force: bool) -> None:
    """Send REGISTER (number, 0x-hex or name) with parameter bytes HEX; show the decoded reply."""
    try:
        spec = lookup(register)
        payload = parse_hex(" ".join(hex_bytes)) if hex_bytes else b""
    except (UnknownRegister, CodecError) as exc:
        raise BadInput(str(exc)) from None
    try:
        spec.layout_for_size("request", len(payload))
    except CodecError as exc:
        if not force:
            raise BadInput(f"{exc}; --force sends it anyway") from None
    rsp = env.arm().conn.request_payload(spec, payload)
    frame = encode_response_payload(rsp.register, rsp.payload, tid=rsp.tid, protocol=rsp.protocol, state=rsp.state)
    try:
        decoded = describe_response(frame).as_dict()
    except CodecError as exc:
        decoded = {"register": rsp.register, "state": rsp.state, "hex": rsp.payload.hex(" "), "error": str(exc)}
    emit(env, decoded, lambda e, d: print_table(
        e, ("field", "value"), [("register", f"{spec.number} {spec.name}"), ("state byte", d.get("state")),
                                ("flags", ",".join(d.get("flags", [])) or "-")]
        + [(k, v["value"] if isinstance(v, dict) else v) for k, v in d.get("fields", {}).items()]))
