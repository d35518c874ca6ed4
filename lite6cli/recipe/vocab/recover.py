"""recover: clear a controller error and make the arm ready again, when the operator allows it.

Meant for `on_error:` (after a collision: recover, retract, resume). `lite6 run`
refuses it unless started with --allow-recover: clearing an error is the
operator's decision; `recipe check` rehearses it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ...errors import ControllerError
from ..actions import Context
from ..loader import Node, Scalar, kind_of
from ..model import Op
from ..vocabulary import NOT_RECORDABLE, Action, instant, register

if TYPE_CHECKING:
    from ..validate import Expander, Frame


def read_recover(x: Expander, frame: Frame, node: Node, key: Scalar) -> None:
    if not (isinstance(node, Scalar) and node.value is None):
        x.problems.add(node.mark, f"recover takes no value, got {kind_of(node)}")
        return
    x.emit(frame, Op("recover", {}, key.mark, "recover"))


def recover(ctx: Context, op: Op) -> None:
    if not ctx.allow_recover:
        raise ControllerError("recover: clearing an error needs `lite6 run --allow-recover`",
                              hint="or recover by hand (`lite6 recover`) and --resume")
    ctx.arm.recover()
    ctx.arm.set_mode(0, ready=False)
    ctx.arm.enable()


# the shell's `recover` is the operator's own act, not a step to replay: nothing to record
register(Action("recover", read_recover, recover, instant, queued=False, motion=False, write=NOT_RECORDABLE,
                        recovers=True))
