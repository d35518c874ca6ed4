"""`lite6 proto NAME [--FIELD VALUE...]`: every register of the table as a subcommand.

Built from the register table itself (nothing is declared twice): one
subcommand per register, one option per request field, in wire units (mm,
rad). Motion values are still checked against the arm's ranges first.
"""

from __future__ import annotations

import math
from typing import Any

import click

from ...app.env import Environment
from ...app.output import emit, format_value, print_table
from ...errors import BadInput
from ...protocol import units
from ...protocol.fields import Field
from ...protocol.registers import BY_NAME, REGISTERS, Register
from ..options import NUMBER, SuggestingGroup, accept_global_options

_UNIT_RANGES = {
    "mm/s": units.TCP_SPEED, "mm/s^2": units.TCP_ACC, "mm/s^3": units.TCP_JERK,
    "rad/s": units.JOINT_SPEED_DEG.scaled(units.DEG, "rad/s"),
    "rad/s^2": units.JOINT_ACC_DEG.scaled(units.DEG, "rad/s^2"),
    "rad/s^3": units.JOINT_JERK_DEG.scaled(units.DEG, "rad/s^3"),
}


def _option_name(f: Field) -> str:
    return "--" + f.name.replace("_", "-").lower()


def _param(f: Field) -> click.Option:
    help_ = f"{f.type}{'' if f.count == 1 else f'[{f.count}]'}" + (f" ({f.unit})" if f.unit else "")
    if f.note:
        help_ += f"; {f.note}"
    if f.type in ("str", "bytes"):
        return click.Option([_option_name(f), f.name], type=str, required=not f.optional,
                            help=help_ + ("; hex" if f.type == "bytes" else ""))
    # an fp32 field takes a finite number of sane size, as every command does (no nan, no inf, no 1e29)
    kind = NUMBER if f.type == "fp32" else int
    if f.variable:
        return click.Option([_option_name(f), f.name], type=kind, multiple=True, help=help_ + "; repeat the option")
    return click.Option([_option_name(f), f.name], type=kind, nargs=int(f.count), required=not f.optional,
                        default=None, help=help_)


def _check(spec: Register, values: dict[str, Any]) -> None:
    if spec.modes is None:
        return
    for name, value in values.items():
        f = next(x for x in spec.request.fields + sum((v.fields for v in spec.request_variants), ())
                 if x.name == name)
        seq = value if isinstance(value, tuple) else (value,)
        if f.name == "joints" and f.unit == "rad":
            for i, (q, rng) in enumerate(zip(seq, units.JOINT_LIMITS_RAD)):
                if not (math.isinf(q) or rng.low - 1e-3 <= q <= rng.high + 1e-3):
                    raise BadInput(f"--joints J{i + 1} = {q:g} is outside the allowed range {rng.describe()}")
        rng = _UNIT_RANGES.get(f.unit or "")
        if rng is not None and name in ("speed", "acc", "jerk"):
            for v in seq:
                if not rng.low <= v <= rng.high:
                    raise BadInput(f"{_option_name(f)} = {v:g} is outside the allowed range {rng.describe()}")


def _make(spec: Register) -> click.Command:
    fields = {f.name: f for layout in spec.request_layouts for f in layout.fields}

    def run(variant: int | None, **kwargs: Any) -> None:
        env: Environment = click.get_current_context().obj
        values = {}
        for name, v in kwargs.items():
            if v is None or v == ():
                continue
            f = fields[name]
            values[name] = bytes.fromhex(v) if f.type == "bytes" else v
        _check(spec, values)
        arm = env.arm()
        try:
            params = arm.call(spec, values, motion=spec.is_motion, variant=variant)
        except ValueError as exc:  # the codec: a missing or wrong-sized field
            raise BadInput(str(exc)) from None
        rsp_fields = {f.name: f for layout in spec.response_layouts for f in layout.fields}
        emit(env, {"register": spec.number, "name": spec.name, "response": params},
             lambda e, d: print_table(e, ("field", "value", "unit"), [
                 (k, format_value(v), rsp_fields[k].unit or "") for k, v in d["response"].items()])
             if d["response"] else e.stdout.write(f"{spec.name}: ok\n"))

    params: list[click.Parameter] = [_param(f) for f in fields.values()]
    if spec.request_variants:
        params.append(click.Option(["--variant"], type=click.IntRange(0, len(spec.request_variants)),
                                   help="Layout: 0 main, 1.. the variants (`lite6 registers NAME`)."))
    else:
        params.append(click.Option(["--variant"], hidden=True, type=int, default=None))
    for p in params:
        if isinstance(p, click.Option) and p.name != "variant":
            p.required = False  # which fields are needed depends on the layout; the codec says
    return click.Command(spec.name, params=params, callback=run,
                         help=f"{spec.description} (register {spec.number}, {spec.hex})",
                         short_help=spec.description,
                         context_settings={"ignore_unknown_options": True})


class ProtoGroup(SuggestingGroup):
    def list_commands(self, ctx):
        return [r.name for r in REGISTERS]

    def get_command(self, ctx, name):
        spec = BY_NAME.get(name.replace("-", "_"))
        return accept_global_options(_make(spec)) if spec else None


@click.group(cls=ProtoGroup, epilog="\b\nExamples:\n  lite6 proto get_state\n"
             "  lite6 proto get_fk --joints 0 0.2 0.5 0 0.3 0 0\n  lite6 proto move_joint --help")
def command() -> None:
    """Every protocol register as a subcommand, fields as options, in wire units (mm, rad)."""
