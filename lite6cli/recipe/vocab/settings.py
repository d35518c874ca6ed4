"""set: any `lite6 set` setting in the middle of a recipe (setup: uses the same reading)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .. import vocabulary
from ..actions import Context
from ..loader import Node, Scalar
from ..model import Op
from ..steps import settings as read_settings
from ..vocabulary import Action

if TYPE_CHECKING:
    from ..estimate import Predictor
    from ..validate import Expander, Frame


def read_set(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    built = read_settings(x, frame, node, "set")
    if built:
        x.emit(frame, Op("set", {"settings": built}, key.mark, "set " + ", ".join(s[0] for s in built)))


def settings(ctx: Context, op: Op) -> None:
    for _name, register, params, resets in op.args["settings"]:
        ctx.arm.call(register, params)
        if resets:  # the controller leaves state 5 after this setting: ready again
            ctx.arm.call("set_state", {"state": 0})


def estimate_set(m: Predictor, op: Op, scale: float) -> float:
    """No time, but a new TCP offset changes where later targets are."""
    for _name, register, params, _ in op.args["settings"]:
        if register == "set_tcp_offset":
            m.offset = list(params["offset"])
    return 0.0


def write_set(**values: Any) -> dict[str, Any]:
    """Settings by their recipe names (tcp_offset=[...], tcp_load={mass:, center:})."""
    return values


vocabulary.register(Action("set", read_set, settings, estimate_set, queued=False, motion=False, write=write_set))
