"""Opening the arm for a command: target resolution, transport, handshake, --trace, --dry-run.

The composition root: the one module above sim/ that may name both client/ and sim/
(docs/ARCHITECTURE.md §1). Everything else reaches a simulator over the bytes.
"""

from __future__ import annotations

from collections.abc import Mapping

from ..client.arm import Arm
from ..client.connection import Connection
from ..client.targets import Target, resolve_target
from ..client.transport import DryRunTransport, EmbeddedTransport, TcpTransport
from ..errors import BadInput
from .env import Environment

TYPE_CHECKING = False
if TYPE_CHECKING:
    from ..client.transport import Transport


def open_transport(target: Target, timeout: float, environ: Mapping[str, str] | None = None,
                   warn=None, speed: float | None = None) -> Transport:
    """TCP to a controller, or the embedded simulator for `sim` / `sim://NAME`."""
    if target.kind == "sim":
        from ..sim.embedded import EmbeddedSim

        try:
            sim = EmbeddedSim(target.name, speed=speed, environ=environ, warn=warn)
        except ValueError as exc:
            raise BadInput(str(exc)) from None
        return EmbeddedTransport(sim)
    return TcpTransport(target.host, target.port, timeout)


def trace_printer(env: Environment):
    from ..protocol.describe import describe_request, describe_response
    from .output import format_value

    def show(direction: str, frame: bytes) -> None:
        arrow = "->" if direction == "send" else "<-"
        try:
            d = describe_request(frame) if direction == "send" else describe_response(frame)
            fields = " ".join(f"{f.name}={format_value(f.value)}" for f in d.fields)
            flags = ",".join(d.header.get("flags", [])) if direction != "send" else ""
            text = f"{d.name}{' [' + flags + ']' if flags else ''} {fields}".rstrip()
            if d.notes:
                text += "  (" + "; ".join(d.notes) + ")"
        except Exception as exc:  # a trace must never break the command
            text = f"(undecoded: {exc})"
        env.stderr.write(f"{arrow} {frame.hex(' ')}  {text}\n")

    return show


def open_arm(env: Environment) -> Arm:
    tracer = trace_printer(env) if env.trace else None
    if env.dry_run:
        show = trace_printer(env)
        transport = DryRunTransport(lambda frame: show("send", frame))
        return Arm(Connection(transport, env.timeout), dry_run=True).connect()
    target = resolve_target(env.robot, env.environ, env.config)
    speed = env.config.get("sim_speed") if "LITE6_SIM_SPEED" not in env.environ else None
    transport = open_transport(target, env.timeout, env.environ, env.warn, speed=speed)
    arm = Arm(Connection(transport, env.timeout, tracer=tracer))
    try:
        arm.connect()
    except BaseException:
        arm.conn.close()
        raise
    arm.target = target
    return arm
