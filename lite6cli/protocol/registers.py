"""THE register table of the controller's private protocol.

Every register of docs/registers.yaml (140, grouped as there). The YAML is the one source:
docs/gen_registers.py writes it out as register_table.py (plain data, cheap to import: no YAML
parser on the start-up path, docs/ARCHITECTURE.md §2) and this module makes a `Register` of
each row. Each entry gives the number, snake_case name, group, a one-line description, the
request parameters (after the register byte) and response parameters (after the state byte),
other accepted layouts (older firmware, flags) and, for motion registers, the modes that accept
them.

This table is the single source of layouts: the codec, the simulator's dispatch,
`lite6 registers`, `lite6 raw` and frame tracing all read it. Field types and byte order are
explained in fields.py; tests/protocol/test_registers_yaml.py fails when register_table.py is
not what the generator writes from the YAML.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from .errors import CodecError, UnknownRegister
from .fields import Field as F
from .fields import Layout
from .register_table import ROWS

TYPE_CHECKING = False  # annotations only: importing typing costs a one-off command ~3 ms
if TYPE_CHECKING:
    from typing import Any


class Register:
    """One register: number, name, group, layouts of its request and response.

    `modes`: the modes that accept this motion register (None: not a motion);
    `sdk_only`: absent from the manual, known from the vendor SDK. Compared by identity.
    """

    __slots__ = ("number", "name", "group", "description", "request", "response",
                 "request_variants", "response_variants", "modes", "sdk_only")

    def __init__(self, number: int, name: str, group: str, description: str, request: Layout,
                 response: Layout, request_variants: tuple[Layout, ...] = (),
                 response_variants: tuple[Layout, ...] = (), modes: tuple[int, ...] | None = None,
                 sdk_only: bool = False):
        self.number = number
        self.name = name
        self.group = group
        self.description = description
        self.request = request
        self.response = response
        self.request_variants = request_variants
        self.response_variants = response_variants
        self.modes = modes
        self.sdk_only = sdk_only

    def __repr__(self) -> str:
        return f"Register({self.number}, {self.name!r})"

    @property
    def hex(self) -> str:
        return f"0x{self.number:02X}"

    @property
    def is_motion(self) -> bool:
        return self.modes is not None

    @property
    def request_layouts(self) -> tuple[Layout, ...]:
        return (self.request, *self.request_variants)

    @property
    def response_layouts(self) -> tuple[Layout, ...]:
        return (self.response, *self.response_variants)

    def layouts(self, direction: str) -> tuple[Layout, ...]:
        """All layouts of 'request' or 'response', the main one first."""
        return self.request_layouts if direction == "request" else self.response_layouts

    def layout_for_size(self, direction: str, size: int) -> Layout:
        """The layout a payload of `size` bytes is in: fixed layouts win over variable ones."""
        layouts = self.layouts(direction)
        if len(layouts) == 1 and layouts[0].match(size) is not None:
            return layouts[0]
        for layout in sorted(layouts, key=lambda lay: not lay.fixed):
            if layout.match(size) is not None:
                return layout
        sizes = "; ".join(lay.describe_sizes() for lay in layouts)
        raise CodecError(
            f"register {self.number} ({self.name}): {size} {direction} parameter bytes "
            f"fit no layout (sizes {sizes})"
        )

    def layout_for_values(self, direction: str, values: Mapping[str, Any]) -> Layout:
        """The layout whose fields are exactly the given values (the main one if it fits)."""
        layouts = self.layouts(direction)
        if len(layouts) == 1:
            return layouts[0]
        for layout in layouts:
            if layout.accepts(values):
                return layout
        return layouts[0]  # encoding with it names what is missing or unknown

    def decode(self, direction: str, payload: bytes | memoryview, offset: int = 0) -> dict[str, Any]:
        size = len(payload) - offset
        layouts = self.request_layouts if direction == "request" else self.response_layouts
        for layout in layouts:  # the common case: the main layout matches
            plan = layout.match(size)
            if plan is not None and layout.fixed:
                return plan.unpack_from(payload, offset)
            break
        return self.layout_for_size(direction, size).decode(payload, offset)

    def reply_layout(self, request_index: int) -> Layout | None:
        """The response layout that answers request layout `request_index`, when the table pairs
        them (as many response as request layouts, e.g. get_joint_pos with `num`); else None."""
        if self.response_variants and len(self.response_variants) == len(self.request_variants):
            return self.response_layouts[request_index]
        return None

    def decode_reply(self, payload: bytes | memoryview, offset: int = 0,
                     layout: Layout | None = None) -> tuple[dict[str, Any], int]:
        """Response parameters and how many bytes they used: liberal in what the controller sends.

        One rule for every register (docs/PROTOCOL.md §15.16): a payload that is exactly one of
        the layouts decodes as that layout; a longer one decodes as the layout that uses the
        most of it, and the bytes after it are left over (the caller keeps them, `--trace` shows
        them); a payload shorter than every layout is a CodecError that says so. `layout`
        restricts the choice to the one the request asked for.
        """
        size = len(payload) - offset
        main = self.response if layout is None else layout
        plan = main.match(size)
        if plan is not None and main.fixed:  # the common case: exactly the main layout
            return plan.unpack_from(payload, offset), size
        layouts = self.response_layouts if layout is None else (layout,)
        for lay in sorted(layouts, key=lambda lay: not lay.fixed):
            plan = lay.match(size)
            if plan is not None:
                return plan.unpack_from(payload, offset), size
        best = None
        for lay in sorted(layouts, key=lambda lay: not lay.fixed):  # a tie: fixed, then main first
            plan = lay.match_prefix(size)
            if plan is not None and (best is None or plan.size > best.size):
                best = plan
        if best is None:
            sizes = "; ".join(lay.describe_sizes() for lay in layouts)
            raise CodecError(
                f"register {self.number} ({self.name}): a reply of {size} parameter bytes is "
                f"shorter than any form it has (sizes {sizes})"
            )
        return best.unpack_from(payload, offset), best.size

    def encode(
        self, direction: str, values: Mapping[str, Any] | None = None, variant: int | None = None
    ) -> bytes:
        """Encode parameters; `variant` picks a layout by index (0 = main), else the values do."""
        values = values or {}
        try:
            if variant is not None:
                layouts = self.layouts(direction)
                if not 0 <= variant < len(layouts):
                    raise CodecError(f"no layout variant {variant} (0..{len(layouts) - 1})")
                return layouts[variant].encode(values)
            return self.layout_for_values(direction, values).encode(values)
        except CodecError as exc:
            raise CodecError(f"register {self.number} ({self.name}) {direction}: {exc}") from None


def R(
    number: int,
    name: str,
    group: str,
    description: str,
    request: Iterable[F] = (),
    response: Iterable[F] = (),
    request_variants: tuple[Layout, ...] = (),
    response_variants: tuple[Layout, ...] = (),
    modes: tuple[int, ...] | None = None,
    sdk_only: bool = False,
) -> Register:
    return Register(
        number, name, group, description, Layout(request), Layout(response),
        request_variants, response_variants, modes, sdk_only,
    )


# generated from docs/registers.yaml (docs/gen_registers.py): edit the YAML, not register_table.py
REGISTERS: tuple[Register, ...] = tuple(R(*row) for row in ROWS)

GROUPS: tuple[str, ...] = tuple(dict.fromkeys(r.group for r in REGISTERS))
BY_NUMBER: dict[int, Register] = {r.number: r for r in REGISTERS}
BY_NAME: dict[str, Register] = {r.name: r for r in REGISTERS}


def lookup(key: int | str) -> Register:
    """A register by number (23, "23", "0x17") or name ("move_joint", "MOVE-JOINT")."""
    if isinstance(key, int):
        number = key
    else:
        text = key.strip()
        try:
            number = int(text, 0)
        except ValueError:
            name = text.lower().replace("-", "_")
            if name in BY_NAME:
                return BY_NAME[name]
            raise UnknownRegister(f"no register named {key!r}") from None
    try:
        return BY_NUMBER[number]
    except KeyError:
        raise UnknownRegister(f"no register {number}") from None
