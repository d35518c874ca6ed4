"""The bottom status bar and the prompt, live from the report stream.

A poller thread keeps a `StatusModel` fresh while the prompt is shown: the
embedded simulator's report is generated on demand; a TCP controller's rich
report stream is read on its own socket. Tool IO (gripper) is read over the
control connection about once a second. While a command runs the poller is
paused, so the command's frames (and its --trace) are its own.

The formatters return prompt-toolkit "formatted text" as plain
(style, text) lists, so this module does not import prompt-toolkit.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ..errors import Lite6Error
from ..protocol import codes

if TYPE_CHECKING:
    from ..client.arm import Arm
    from .session import ShellSession

Fragments = list[tuple[str, str]]
TOOL_IO_EVERY = 1.0  # s between tool IO reads over the control connection
RECONNECT_EVERY = 2.0  # s between reconnection attempts while the prompt is shown


@dataclass
class StatusModel:
    target: str = ""
    connected: bool = False
    problem: str = ""  # e.g. "connection lost"
    state: int | None = None
    mode: int | None = None
    error: int = 0
    warning: int = 0
    cmdnum: int = 0
    joints: tuple[float, ...] = ()  # rad
    pose: tuple[float, ...] = ()  # mm, rad
    tool_outputs: tuple[int, ...] | None = None
    tool_inputs: tuple[int, ...] | None = None
    controller_do: int | None = None
    controller_di: int | None = None
    tcp_offset: tuple[float, ...] | None = None  # mm, rad (normal and rich reports)
    tcp_load: tuple[float, ...] | None = None  # kg, mm
    show_pose: bool = False
    updated: float = field(default_factory=time.monotonic)

    def update(self, report) -> None:
        self.connected, self.problem = True, ""
        self.state, self.mode, self.cmdnum = report.state, report.mode, report.cmdnum
        self.error = report.error_code or 0
        self.warning = report.warn_code or 0
        self.joints, self.pose = tuple(report.joints[:6]), tuple(report.pose)
        if report.do_configurable is not None:
            self.controller_do, self.controller_di = report.do_configurable, report.di_configurable
        if report.tcp_offset is not None:
            self.tcp_offset, self.tcp_load = tuple(report.tcp_offset), tuple(report.tcp_load or ())
        self.updated = time.monotonic()


class StatusPoller:
    def __init__(self, session: ShellSession, model: StatusModel, interval: float = 0.2):
        self.session, self.model, self.interval = session, model, interval
        self._active = threading.Event()
        self._stopped = threading.Event()
        self._busy = threading.Lock()
        self._last_io = 0.0
        self._stream_arm: Arm | None = None
        self._io_arm: tuple[Arm, Arm] | None = None  # (session arm, bare Arm over its connection)
        self._next_reconnect = 0.0
        self._thread = threading.Thread(target=self._run, name="lite6-status", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def stop(self) -> None:
        self._stopped.set()
        self._active.set()
        self._thread.join(2)

    def resume(self) -> None:
        self._active.set()

    def pause(self) -> None:
        """Stop polling, and wait for a poll in flight to finish."""
        self._active.clear()
        with self._busy:
            pass

    def refresh_now(self) -> None:
        """One synchronous update (before a prompt is drawn, so it shows the latest)."""
        with self._busy:
            self._poll(force_io=True)

    def _run(self) -> None:
        while not self._stopped.is_set():
            if not self._active.wait(0.5) or self._stopped.is_set():
                continue
            with self._busy:
                if self._active.is_set():
                    self._poll()
            self._stopped.wait(self.interval)

    def _poll(self, force_io: bool = False) -> None:
        session, model = self.session, self.model
        arm = session.link.current_arm()
        if arm is None and session.link.lost and time.monotonic() >= self._next_reconnect:
            self._next_reconnect = time.monotonic() + RECONNECT_EVERY
            try:  # says "lost ... reconnecting" and "reconnected" above the prompt
                arm = session.link.arm()
            except Lite6Error:
                arm = None
        if arm is None:
            model.connected = False
            model.problem = "connection lost: reconnecting" if session.link.lost else "not connected"
            return
        try:
            self._read_report(arm)
            now = time.monotonic()
            if force_io or now - self._last_io >= TOOL_IO_EVERY:
                self._last_io = now
                self._read_tool_io(arm)
        except Lite6Error as exc:
            model.connected = False
            model.problem = "connection lost: reconnecting"
            session.link.mark_lost(str(exc))

    def _read_report(self, arm: Arm) -> None:
        from ..protocol.reports import decode_report

        if arm.conn.transport.reports_on_demand:  # embedded: one made now, under the transport's lock
            self.model.update(decode_report(arm.report_once("rich")))
        elif self._stream_arm is not arm:
            self._stream_arm = arm
            threading.Thread(target=self._follow_stream, args=(arm,), name="lite6-reports", daemon=True).start()

    def _follow_stream(self, arm: Arm) -> None:
        """A TCP controller's rich report stream, for as long as this arm is the session's."""
        from ..protocol.reports import decode_report

        while not self._stopped.is_set() and self._stream_arm is arm:
            try:
                for frame in arm.reports("rich"):
                    if self._stopped.is_set() or self._stream_arm is not arm:
                        return
                    self.model.update(decode_report(frame))
            except Exception:  # the control connection's health is checked by the tool IO reads
                self._stopped.wait(1.0)

    def _read_tool_io(self, arm: Arm) -> None:
        from ..client.arm import Arm as ArmClass

        if self._io_arm is None or self._io_arm[0] is not arm:
            # a bare Arm over the same connection: its error bookkeeping is not the session arm's
            self._io_arm = (arm, ArmClass(arm.conn))
        try:
            io = self._io_arm[1].tool_io()
        except Lite6Error as exc:
            if exc.kind in ("connection", "timeout"):
                raise
            return
        self.model.tool_outputs, self.model.tool_inputs = tuple(io["outputs"]), tuple(io["inputs"])


# -- rendering ---------------------------------------------------------------------------------------
def _gripper(outputs: tuple[int, ...] | None) -> str:
    if outputs is None:
        return "gripper ?"
    from ..protocol.codes import gripper_state

    return f"gripper {gripper_state(outputs[0], outputs[1])}"


def _numbers(values, radians: bool, start: int = 0) -> str:
    out = []
    for i, v in enumerate(values):
        angle = i >= start
        out.append(f"{v:.3f}" if angle and radians else f"{math.degrees(v) if angle else v:.1f}")
    return " ".join(out)


def toolbar(model: StatusModel, *, radians: bool = False, recording: str | None = None,
            stop_key: str = "F2", json: bool = False, width: int | None = None) -> Fragments:
    """The bar's fields in order; when they do not fit in `width` columns (the terminal's), the
    least important go first: payload, TCP offset, json, queue, IO, then the joints or pose."""
    groups: list[tuple[int, Fragments]] = [(10, [("class:toolbar.target", f" {model.target} ")])]
    if not model.connected:
        groups.append((9, [("class:toolbar.error", f" {model.problem or 'not connected'} ")]))
    elif model.state is not None:
        state = codes.STATES.get(model.state)
        mode = codes.MODES.get(model.mode or 0)
        state_style = "class:toolbar.moving" if model.state == 1 else "class:toolbar.state"
        groups.append((9, [(state_style, f"state {model.state} {state.name if state else '?'}")]))
        mode_style = "class:toolbar.warning" if model.mode == 2 else "class:toolbar.mode"
        groups.append((7, [(mode_style, f"mode {model.mode} {mode.name if mode else '?'}")]))
        codes_: Fragments = []
        if model.error:
            codes_.append(("class:toolbar.error", f" ERROR {model.error} {codes.error(model.error).name} "))
        else:
            codes_.append(("class:toolbar", "err 0"))
        codes_.append(("class:toolbar", " "))
        if model.warning:
            codes_.append(("class:toolbar.warning", f" WARN {model.warning} {codes.warning(model.warning).name} "))
        else:
            codes_.append(("class:toolbar", "warn 0"))
        groups.append((9, codes_))
        unit = "rad" if radians else "deg"
        if model.show_pose and model.pose:
            groups.append((6, [("class:toolbar.values", f"pose (mm,{unit}) {_numbers(model.pose, radians, start=3)}")]))
        elif model.joints:
            groups.append((6, [("class:toolbar.values", f"J ({unit}) {_numbers(model.joints, radians)}")]))
        io = _gripper(model.tool_outputs)
        if model.tool_inputs is not None:
            io += f" TI {''.join(map(str, model.tool_inputs))}"
        if model.controller_do is not None:
            io += f" DO {model.controller_do:04X} DI {model.controller_di or 0:04X}"
        groups.append((5, [("class:toolbar.io", io)]))
        if model.cmdnum:
            groups.append((4, [("class:toolbar", f"queued {model.cmdnum}")]))
        if model.tcp_offset is not None:
            groups.append((2, [("class:toolbar", f"TCP {_numbers(model.tcp_offset, radians, start=3)}")]))
        if model.tcp_load:
            m, *c = model.tcp_load[:4]
            groups.append((1, [("class:toolbar", f"load {m:g} kg @{' '.join(f'{v:g}' for v in c)}")]))
    if recording:
        groups.append((8, [("class:toolbar.error", f" REC {recording} ")]))
    if json:
        groups.append((3, [("class:toolbar", "json")]))
    groups.append((10, [("class:toolbar.key", f"{stop_key} stop ")]))
    if width is not None:
        def length(gs) -> int:
            return sum(len(t) for _, frags in gs for _, t in frags) + 3 * (len(gs) - 1)

        while length(groups) > width:
            least = min(range(len(groups)), key=lambda i: (groups[i][0], -i))
            if groups[least][0] >= 9:
                break  # the target, the state, the codes and the stop key always show
            del groups[least]
    sep = ("class:toolbar.sep", " | ")
    out: Fragments = []
    for k, (_, frags) in enumerate(groups):
        if k:
            out.append(sep)
        out += frags
    return out


def prompt(model: StatusModel) -> Fragments:
    if not model.connected:
        state, style = "offline", "class:prompt.error"
    elif model.error:
        state, style = f"error {model.error}", "class:prompt.error"
    else:
        c = codes.STATES.get(model.state) if model.state is not None else None
        state, style = (c.name if c else "?"), ("class:prompt.moving" if model.state == 1 else "class:prompt.state")
    return [("class:prompt.target", model.target), ("", " "), (style, state), ("class:prompt", "> ")]


STYLE = {
    "bottom-toolbar": "noreverse bg:#262626 #d0d0d0",
    "toolbar": "",
    "toolbar.sep": "#707070",
    "toolbar.target": "bold",
    "toolbar.state": "#87d787",
    "toolbar.moving": "#ffd75f bold",
    "toolbar.mode": "",
    "toolbar.values": "#87afd7",
    "toolbar.io": "",
    "toolbar.key": "#a0a0a0",
    "toolbar.error": "bg:#d70000 #ffffff bold",
    "toolbar.warning": "bg:#d7af00 #000000 bold",
    "prompt.target": "#5fafd7 bold",
    "prompt.state": "#87d787",
    "prompt.moving": "#ffd75f",
    "prompt.error": "#ff5f5f bold",
    "prompt": "",
}
