"""The simulator's admin channel from above sim/: one request to the simulator behind a target.

`lite6 sim fault` and `lite6 sim input|object|guide|script` (and any front end) send their
requests through `admin_call`; a served simulator answers on its admin port (sim/admin.py,
client side sim/admin_client.py: no model, no numpy), the in-process one in place.
"""

from __future__ import annotations

from typing import Any

from ..errors import BadInput, ConnectionFailed, ControllerError
from .env import Environment


def sim_name(target: str) -> str:
    """`sim` / `sim://NAME` / NAME: the simulator's name."""
    if target == "sim":
        return "default"
    if target.startswith("sim://"):
        return target[len("sim://"):] or "default"
    return target


def admin_port(port: int, request: dict[str, Any]) -> dict[str, Any]:
    """One request to the admin port of the loopback simulator serving control `port`."""
    from ..sim.admin_client import admin_request

    try:
        return admin_request("127.0.0.1", port, request)
    except (OSError, ValueError) as exc:
        raise ConnectionFailed(f"the simulator on port {port} does not answer its admin port: {exc}") from None


def checked_name(name: str) -> str:
    """The simulator's name, refused (BadInput) when it could not be a state file's name."""
    from ..sim.store import state_path

    name = sim_name(name)
    try:
        state_path(name)
    except ValueError as exc:
        raise BadInput(str(exc)) from None
    return name


# requests that need the simulator's clock to keep running after the command returns
TIMED = ("after", "script")


def admin_call(env: Environment, target: str | None, request: dict[str, Any], verb: str) -> dict[str, Any]:
    """One admin request (sim/admin.py) to the simulator behind `target`; its reply.

    The one place that maps a target to a simulator's admin channel: `tcp://HOST:PORT` is a
    served simulator's admin port (a controller without one is refused: it is no simulator);
    `sim` / `sim://NAME` is the default target's background simulator (started if need be), or
    with LITE6_SIM_INPROCESS the in-process one. None is the command's target (-r, LITE6_ROBOT,
    config).
    A request the simulator refuses raises ControllerError.
    """
    if target is None:
        from ..client.targets import resolve_target

        target = str(resolve_target(env.robot, env.environ, env.config))
    target = normal_target(target)
    if target.startswith("tcp://"):
        reply = _admin(target, request, verb)
    else:
        reply = _sim_admin(env, checked_name(target), request, verb)
    if not reply.get("ok"):
        raise ControllerError(f"the simulator refused: {reply.get('error', 'no reason given')}")
    return reply


def normal_target(target: str) -> str:
    """`sim`, `sim://NAME`, `tcp://HOST:PORT` or a bare HOST[:PORT], written out in full."""
    from ..client.targets import parse_target

    return str(parse_target(target))


def _sim_admin(env: Environment, name: str, request: dict[str, Any], verb: str) -> dict[str, Any]:
    """The default target's simulator NAME: over its admin port (started if need be), or, in
    process, on the arm this command (or the shell) has open."""
    from ..client.targets import Target, resolve_target
    from . import simhost

    port = None
    if not simhost.in_process(env.environ, env.config):
        port = simhost.ensure(name, env.environ, env.config, env.warn)
    if port is not None:
        return admin_port(port, request)
    own = resolve_target(env.robot, env.environ, env.config)
    held = own.kind == "sim" and own.name == name and env.arm_outlives_command  # the shell's own arm
    if request.get("fault") in ("drop", "delay", "silence") or (any(k in request for k in TIMED) and not held):
        raise BadInput(f"`{verb}` needs a served simulator (a running simulator, whose clock goes on after "
                       "the command; the in-process one stops with it): unset LITE6_SIM_INPROCESS, or "
                       "--target tcp://HOST:PORT")
    try:
        if own.kind == "sim" and own.name == name:
            return env.arm().conn.transport.admin(request)
        from .connect import in_process_transport

        transport = in_process_transport(Target("sim", name=name), env.environ, env.warn, None)
        try:
            return transport.admin(request)
        finally:
            transport.close()
    except (ValueError, TypeError) as exc:  # what the admin channel answers with {"ok": false}
        return {"ok": False, "error": str(exc)}


def _admin(target: str, request: dict[str, Any], verb: str = "sim") -> dict[str, Any]:
    import socket

    from ..protocol.ports import shifted
    from ..sim.admin_client import admin_request

    host, _, port_text = target[len("tcp://"):].rpartition(":")
    if not host or not port_text.isdigit():
        raise BadInput(f"target {target!r} needs tcp://HOST:PORT")
    port = int(port_text)
    admin_port = shifted(port)["admin"]
    try:
        return admin_request(host, port, request)
    except (OSError, OverflowError, ValueError) as exc:
        why = exc
    try:  # is it a controller without an admin port (a real arm), or is nothing there at all?
        socket.create_connection((host, port), timeout=1.0).close()
    except OSError:
        raise ConnectionFailed(f"nothing answers at {host}:{port}: {why}",
                               hint="start one with `lite6 sim serve --port PORT`") from None
    raise BadInput(f"{target} is not a lite6 simulator (no admin port answers at {host}:{admin_port}); "
                   f"`{verb}` works only on a simulator, never on a real arm") from None
