"""Opening the arm for a command: target resolution, transport, handshake, --trace, --dry-run.

The composition root: the one module above sim/ that may name both client/ and sim/
(docs/ARCHITECTURE.md §1). Everything else reaches a simulator over the bytes.
"""

from __future__ import annotations

from collections.abc import Mapping

from ..client.arm import Arm
from ..client.connection import Connection
from ..client.targets import Target, parse_target, resolve_target
from ..client.transport import DryRunTransport, EmbeddedTransport, TcpTransport
from ..errors import BadInput, ConnectionFailed, SimulatorGone

TYPE_CHECKING = False
if TYPE_CHECKING:  # env.py opens the arm through this module: a run-time import back would be a cycle
    from ..client.transport import Transport
    from .env import Environment


def open_transport(target: Target, timeout: float, environ: Mapping[str, str] | None = None,
                   warn=None, speed: float | None = None, config: Mapping[str, object] | None = None,
                   retry: bool = False, start: bool = True) -> Transport:
    """TCP to a controller; for `sim` / `sim://NAME` TCP to NAME's simulator on loopback, started
    if need be (app/simhost.py), or the in-process one when asked for or when none can start.
    `retry`: the last connection to the recorded simulator failed; look again under the lock.
    `start=False` (a reconnection to stop the arm): a simulator that no longer runs is not
    started again; SimulatorGone says so."""
    if target.kind == "sim":
        from . import simhost

        environ = {} if environ is None else environ
        config = {} if config is None else config
        warn = warn or (lambda _m: None)
        if start and not retry:
            simhost.check_new_name(target.name, environ, warn)
        if not simhost.in_process(environ, config):
            record = None if retry else simhost.running(target.name, environ)
            if not start and (retry or record is None):
                raise SimulatorGone(f"simulator {target.name!r} was stopped meanwhile (e.g. by `lite6 sim stop`), "
                                    "and its arm with it; not starting another to finish this command")
            if record is not None:
                try:
                    transport = TcpTransport("127.0.0.1", int(record["port"]), timeout)
                    simhost.check_speed(target.name, record, environ, config, warn)
                    return transport
                except ConnectionFailed:
                    pass  # gone since it wrote its record, or exiting: look again under the lock
            port = simhost.ensure(target.name, environ, config, warn)
            if port is not None:
                transport = TcpTransport("127.0.0.1", port, timeout)
                record = simhost.running(target.name, environ)
                if record is not None:
                    simhost.check_speed(target.name, record, environ, config, warn)
                return transport
        return in_process_transport(target, environ, warn, speed)
    return TcpTransport(target.host, target.port, timeout)


def in_process_transport(target: Target, environ: Mapping[str, str], warn, speed: float | None) -> Transport:
    """The simulator NAME in this process: it replays the saved arm and saves it at exit."""
    from ..sim.embedded import EmbeddedSim

    try:
        sim = EmbeddedSim(target.name, speed=speed, environ=environ, warn=warn)
    except ValueError as exc:
        raise BadInput(str(exc)) from None
    return EmbeddedTransport(sim)


def trace_printer(env: Environment, stamps: bool = False):
    """Print each frame on stderr, hex and decoded; with `stamps` (--trace), when it went or came:
    the wall-clock time and the seconds since the first frame (monotonic)."""
    import time

    from ..protocol.describe import describe_request, describe_response
    from .output import format_value

    first: list[float] = []

    def private(direction: str, frame: bytes) -> str:
        d = describe_request(frame) if direction == "send" else describe_response(frame)
        fields = " ".join(f"{f.name}={format_value(f.value)}" for f in d.fields)
        flags = ",".join(d.header.get("flags", [])) if direction != "send" else ""
        text = f"{d.name}{' [' + flags + ']' if flags else ''} {fields}".rstrip()
        if d.notes:
            text += "  (" + "; ".join(d.notes) + ")"
        return text

    def show(direction: str, frame: bytes) -> None:
        arrow = "->" if direction == "send" else "<-"
        try:
            if len(frame) > 7 and frame[2] == frame[3] == 0:  # protocol 0: standard Modbus-TCP
                from ..protocol.modbus_tcp import describe

                text = describe(frame)
            else:
                text = private(direction, frame)
        except Exception as exc:  # a trace must never break the command
            text = f"(undecoded: {exc})"
        when = ""
        if stamps:
            now = time.monotonic()
            if not first:
                first.append(now)
            wall = time.time()
            when = f"  @{time.strftime('%H:%M:%S', time.localtime(wall))}.{int(wall % 1 * 1e6):06d} +{now - first[0]:.6f}s"
        env.stderr.write(f"{arrow} {frame.hex(' ')}  {text}{when}\n")

    return show


def open_arm(env: Environment, start: bool = True) -> Arm:
    tracer = trace_printer(env, stamps=True) if env.trace else None
    if env.dry_run:
        show = trace_printer(env)
        transport: Transport = DryRunTransport(lambda frame: show("send", frame))
        return _with_feedback(env, Arm(Connection(transport, env.timeout), dry_run=True).connect())
    from .inventory import lookup

    host = lookup(env.robot, env.inventory_option, env.environ, env.config)  # -r NAME: docs/AUTOMATION.md §1
    target = parse_target(host.target) if host is not None else resolve_target(env.robot, env.environ, env.config)
    settings = []
    if host is not None and start:
        from .hostvars import wanted

        settings = wanted(host)  # checked before connecting: a bad one is exit 2, nothing sent
    speed = env.config.get("sim_speed") if "LITE6_SIM_SPEED" not in env.environ else None
    for retry in (False, True):
        transport = open_transport(target, env.timeout, env.environ, env.warn, speed=speed,
                                   config=env.config, retry=retry, start=start)
        arm = Arm(Connection(transport, env.timeout, tracer=tracer))
        try:
            arm.connect()
            break
        except ConnectionFailed:
            arm.conn.close()
            # a simulator that exited idle just as this command connected: start it again, once
            if retry or target.kind != "sim" or isinstance(transport, EmbeddedTransport):
                raise
        except BaseException:
            arm.conn.close()
            raise
    arm.target = target
    if host is not None and host.serial is not None:
        check_serial(arm, host.name, host.serial)
    arm.motion_guard = _motion_guard(env, arm, host.serial if host is not None else None)
    _with_feedback(env, arm)
    if settings and host is not None:  # the inventory's TCP offset and payload (not on a reconnection to stop)
        from .hostvars import apply

        apply(env, arm, host, settings)
    return arm


def _with_feedback(env: Environment, arm: Arm) -> Arm:
    """`--feedback TYPES`: the mask set on this connection, first of all, and each frame shown
    on stderr as it is read (app/feedback.py)."""
    if env.feedback_mask:
        from .feedback import line

        arm.call("set_feedback_type", {"mask": env.feedback_mask})
        arm.conn.on_feedback = lambda fb: env.stderr.write(line(fb, env.json))
    return arm


def check_serial(arm: Arm, name: str, expected: str, by: str = "the inventory") -> None:
    """The inventory's `lite6_serial`: another arm at that address is refused (exit 3) before any
    request but the handshake and this read has gone to it."""
    found = arm.call("get_robot_sn")["sn"].split("\x00")[0].strip()
    if found != expected:
        arm.conn.close()
        raise ConnectionFailed(f"{name}: the arm at {arm.target or 'its target'} has serial {found}, "
                               f"{by} expects {expected}: refused, nothing was sent",
                               hint="is the inventory's address or lite6_serial out of date?")


def _motion_guard(env: Environment, arm: Arm, serial: str | None):
    """What every motion request passes before it is sent: the keep-out check (app/scene.py), then
    the arm's lease on this host (app/lease.py); either may refuse it, nothing sent."""
    from .lease import lease_guard

    scene = _scene_guard(env)
    lease = lease_guard(env, arm, serial)

    def check(arm: Arm, register: str, params: dict) -> None:
        scene(arm, register, params)
        lease()

    return check


def _scene_guard(env: Environment):
    """The keep-out check of every motion request (app/scene.py), loaded on the first one: a
    command that moves nothing imports and reads nothing for it."""
    guard = None

    def check(arm: Arm, register: str, params: dict) -> None:
        nonlocal guard
        if guard is None:
            from .scene import SceneGuard
            from .trajectory import loaded_samples

            guard = SceneGuard(env.scene, trajectory=loaded_samples)
        guard(arm, register, params)

    return check
