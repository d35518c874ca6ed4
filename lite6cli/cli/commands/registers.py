"""`lite6 registers [REGISTER]`: the protocol's register table."""

from __future__ import annotations

from typing import Any

import click

from ...app.env import Environment
from ...app.output import emit, print_table
from ...errors import BadInput
from ...protocol.errors import UnknownRegister
from ...protocol.fields import Field, Layout
from ...protocol.registers import GROUPS, REGISTERS, Register, lookup
from ..options import complete_register_names, json_option

EPILOG = """\b
Examples:
  lite6 registers                 # the whole table
  lite6 registers --group motion  # one group
  lite6 registers 23              # one register, by number...
  lite6 registers move_joint      # ...or by name
"""


def _field_text(f: Field) -> str:
    count = "" if f.count == 1 else f"[{f.count}]"
    order = {"<": " le", ">": " be"}.get(f.order, "") if f.element_size > 1 else ""
    text = f"{f.name}:{f.type}{count}{order}"
    if f.unit:
        text += f" {f.unit}"
    return text + ("?" if f.optional else "")


def _layout_text(layout: Layout) -> str:
    return ", ".join(_field_text(f) for f in layout.fields) or "-"


def _field_dict(f: Field) -> dict[str, Any]:
    d: dict[str, Any] = {"name": f.name, "type": f.type, "count": f.count}
    if f.element_size > 1:
        d["byte_order"] = {"<": "le", ">": "be"}.get(f.order, "none")
    for key in ("unit", "when", "note"):
        if getattr(f, key):
            d[key] = getattr(f, key)
    if f.optional:
        d["optional"] = True
    return d


def _layout_dict(layout: Layout) -> dict[str, Any]:
    d: dict[str, Any] = {"fields": [_field_dict(f) for f in layout.fields], "sizes": list(layout.sizes)}
    if not layout.fixed:
        d["variable"] = True
    if layout.when:
        d["when"] = layout.when
    return d


def register_dict(r: Register) -> dict[str, Any]:
    d: dict[str, Any] = {
        "number": r.number, "hex": r.hex, "name": r.name, "group": r.group,
        "description": r.description,
        "request": _layout_dict(r.request), "response": _layout_dict(r.response),
    }
    if r.request_variants:
        d["request_variants"] = [_layout_dict(v) for v in r.request_variants]
    if r.response_variants:
        d["response_variants"] = [_layout_dict(v) for v in r.response_variants]
    if r.modes is not None:
        d["modes"] = list(r.modes)
    if r.sdk_only:
        d["sdk_only"] = True
    return d


@click.command(epilog=EPILOG)
@click.argument("register", required=False, shell_complete=complete_register_names)
@click.option("--group", type=click.Choice(GROUPS), help="Only the registers of this group.")
@json_option
@click.pass_obj
def command(env: Environment, register: str | None, group: str | None) -> None:
    """List the register table (number, hex, name, group, request and response fields).

    With REGISTER (a number, 0x-hex or a name), show that one register in detail.
    """
    if register is not None:
        try:
            reg = lookup(register)
        except UnknownRegister as exc:
            raise BadInput(f"{exc}; see 'lite6 registers' for the table") from None
        emit(env, register_dict(reg), lambda e, _: _render_one(e, reg))
        return
    regs = [r for r in REGISTERS if group is None or r.group == group]
    emit(env, [register_dict(r) for r in regs], lambda e, _: _render_all(e, regs))


def _render_all(env: Environment, regs: list[Register]) -> None:
    rows = [(r.number, r.hex, r.name, r.group, _layout_text(r.request), _layout_text(r.response))
            for r in regs]
    print_table(env, ("reg", "hex", "name", "group", "request", "response"), rows)


def _render_one(env: Environment, r: Register) -> None:
    out = env.stdout
    out.write(f"{r.number} ({r.hex}) {r.name}  [{r.group}]{'  SDK only' if r.sdk_only else ''}\n")
    out.write(f"  {r.description}\n")
    if r.modes is not None:
        out.write(f"  accepted in mode {', '.join(map(str, r.modes))}\n")
    for direction in ("request", "response"):
        for i, layout in enumerate(r.layouts(direction)):
            label = direction if i == 0 else f"{direction} variant ({layout.when})"
            sizes = layout.describe_sizes()
            out.write(f"\n{label}: {sizes} parameter bytes\n")
            if layout.fields:
                rows = [(f.name, f.type, f.count, {"<": "le", ">": "be"}.get(f.order, "")
                         if f.element_size > 1 else "", f.unit or "",
                         ("optional" + (f", {f.when}" if f.when else "")) if f.optional else "")
                        for f in layout.fields]
                print_table(env, ("field", "type", "count", "order", "unit", "presence"), rows)
            else:
                out.write("  (no parameters)\n")
