"""log: a line in the progress output and a JSON event."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .. import fields as F
from ..actions import Context
from ..loader import Node, Scalar, kind_of
from ..model import Op
from ..vocabulary import NOT_RECORDABLE, Action, instant, register

if TYPE_CHECKING:
    from ..validate import Expander, Frame


def read_log(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """log: "text with {expressions}"."""
    if not isinstance(node, Scalar) or node.value is None:
        x.problems.add(node.mark, f"log: expected text, got {kind_of(node)}")
        return
    message = F.interpolate(x.problems, node, frame.scope)
    if message is not None:
        x.emit(frame, Op("log", {"message": message}, key.mark, f"log {message}"))


def log(ctx: Context, op: Op) -> None:
    ctx.log(op, op.args["message"])


# the shell prints its own lines: nothing to record
register(Action("log", read_log, log, instant, queued=False, motion=False, write=NOT_RECORDABLE))
