"""log: a line in the progress output and a JSON event."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ...errors import Lite6Error
from .. import fields as F
from ..actions import Context
from ..control import check_reads
from ..expr import ExprError
from ..loader import Node, Scalar, kind_of
from ..model import Op
from ..vocabulary import NOT_RECORDABLE, Action, instant, register

if TYPE_CHECKING:
    from ..validate import Expander, Frame


def read_log(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    """log: "text with {expressions}"; an expression may read the arm ("z = {pose(3)} mm")."""
    if not isinstance(node, Scalar) or node.value is None:
        x.problems.add(node.mark, f"log: expected text, got {kind_of(node)}")
        return
    parts = F.template(x.problems, node, frame.scope, reads=True,
                       check=lambda expr, offset: check_reads(x, node, offset, expr.tree, frame.scope))
    if parts is None:
        return
    if all(isinstance(part, str) for part in parts):
        message = "".join(parts)
        x.emit(frame, Op("log", {"message": message}, key.mark, f"log {message}"))
    else:
        shown = "".join(part if isinstance(part, str) else "{" + part[0].source + "}" for part in parts)
        x.emit(frame, Op("log", {"parts": parts}, key.mark, f"log {shown}"))


def log(ctx: Context, op: Op) -> None:
    a = op.args
    if "message" in a:
        ctx.log(op, a["message"])
        return
    try:
        text = "".join(part if isinstance(part, str) else F.show(part[0].evaluate(part[1], ctx.reads))
                       for part in a["parts"])
    except ExprError as exc:
        raise Lite6Error(f"{op.mark}: {exc}") from None
    a["message"] = text  # what was said, for the step's JSON event
    ctx.log(op, text)


# the shell prints its own lines: nothing to record
register(Action("log", read_log, log, instant, queued=False, motion=False, write=NOT_RECORDABLE,
                message="message"))
