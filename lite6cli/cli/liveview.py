"""The page `lite6 view [RECIPE]` and `recipe check --view` serve: one way to serve it.

The arm moves on the page with the develop stream (100 Hz, at most --fps sent); the status
(state, mode, error, joints, pose) and the TCP offset come from the rich stream, 5 Hz. With a
rehearsed path, the same thread polls the record a `lite6 run` of that recipe file on the same
target keeps (app/runrecord.py), and the page highlights the step the run is on. Nothing here
moves the arm or listens for anything but the page.
"""

from __future__ import annotations

import ipaddress
import threading
import time
import webbrowser
from collections.abc import Callable, Mapping
from typing import IO, TYPE_CHECKING, Any

from ..app import runrecord
from ..app.env import Environment
from ..app.values import angle_unit, joints_from_wire, pose_from_wire
from ..errors import BadInput, Lite6Error
from ..protocol import codes
from ..protocol.reports import decode_report

if TYPE_CHECKING:
    from ..plot.viewscene import PathView
    from ..plot.viewserver import View

STATUS_PERIOD = 0.2  # s: the status (error, warning, TCP offset) comes from the rich stream, 5 Hz


def status_fields(env: Environment, rep: Any, err: int | None, warn: int | None) -> list[tuple[str, str]]:
    """The status beside the arm: state, mode, error, warning, joints and pose, as `monitor`."""
    unit = angle_unit(env.units)
    state = codes.STATES.get(rep.state, codes.STATES[4])
    mode = codes.MODES.get(rep.mode)
    rows = [("state", f"{rep.state} {state.name}"), ("mode", f"{rep.mode} {mode.name if mode else '?'}"),
            ("error", f"{err} {codes.error(err).meaning}" if err else "none"),
            ("warning", f"{warn} {codes.warning(warn).meaning}" if warn else "none"),
            (f"joints ({unit})", "  ".join(f"{v:.2f}" for v in joints_from_wire(env.units, rep.joints[:6]))),
            (f"pose (mm, {unit})", "  ".join(f"{v:.2f}" for v in pose_from_wire(env.units, rep.pose)))]
    return rows


def address(bind: str) -> str:
    """--bind as an IP address (BadInput otherwise: nothing is served)."""
    try:
        return str(ipaddress.ip_address(bind))
    except ValueError:
        raise BadInput(f"--bind {bind!r} is not an IP address", hint="e.g. --bind 127.0.0.1") from None


def run_markdown(data: Mapping[str, Any] | None, digest: str, target: str) -> tuple[str, int | None]:
    """What the page says of the run of its recipe on its target, and the step (0-based) to
    highlight: the one whose end the arm is going to, or last reached (None: no run going)."""
    if data is None:
        return f"**run**: none of this recipe on {target} yet (`lite6 run` it there: this page follows it)", None
    if data.get("digest") != digest:
        return ("**run**: a run of another version of this recipe (its text changed since this page "
                "rehearsed it): its steps are not highlighted"), None
    steps = data.get("steps")
    step = data.get("step")
    where = f"step {step} of {steps}: {data.get('label', '')} ({data.get('path') or data.get('where')})" \
        if isinstance(step, int) else "starting"
    state = data.get("state")
    if state == "running":
        if not runrecord.running(data):
            return f"**run**: pid {data['pid']} ended without a word (killed?) at {where}", None
        at = data.get("at")
        return f"**running** (pid {data['pid']}): {where}", at - 1 if isinstance(at, int) and at >= 1 else None
    if state == "completed":
        return f"**run**: the last run completed ({data.get('steps_run', '?')} steps run)", None
    if state == "stopped":
        return f"**run**: the last run stopped at {where}: {data.get('reason', '')}", None
    return f"**run**: the last run ended at {where}", None


def serve(env: Environment, port: int, bind: str, open_browser: bool, fps: float, seconds: float | None,
          path: PathView | None = None, recipe: str | None = None, digest: str = "",
          out: IO[str] | None = None) -> None:
    """Serve the page until `seconds` or Ctrl-C: the arm live, the scene in force, and `path`
    (a rehearsal of the recipe file `recipe`, whose runs the page follows); the URL goes to
    `out` (stdout)."""
    from ..plot import viewscene
    from ..plot.viewserver import View, load_viser

    host = address(bind)
    load_viser()
    arm = env.arm()
    target = str(arm.target)
    view = View(host, port, target)
    try:
        scene = env.scene()
        view.show_scene(viewscene.scene_meshes(scene))
        if scene is not None and scene.tool_radius is not None:
            view.tool_radius = scene.tool_radius
        watch = None
        if path is not None:
            view.show_path(path)
            if recipe is not None:
                watch = runrecord.Watcher(runrecord.record_path(env.environ, recipe, target))
                view.show_run(*run_markdown(None, digest, target))
        out = out or env.stdout
        out.write(f"lite6 view: {view.url} (read-only; Ctrl-C to stop)\n")
        out.flush()
        if open_browser:
            webbrowser.open(view.url)
        _follow(env, view, fps, seconds, watch, lambda data: run_markdown(data, digest, target))
    except KeyboardInterrupt:
        pass  # leaving the view moves nothing
    finally:
        view.close()


def _follow(env: Environment, view: View, fps: float, seconds: float | None,
            watch: runrecord.Watcher | None,
            say: Callable[[Mapping[str, Any] | None], tuple[str, int | None]]) -> None:
    """Move the page's arm with the develop stream (100 Hz, at most `fps` sent) and refresh the
    status (and the run's step, from `watch`) from the rich stream in a second thread; until
    `seconds` or Ctrl-C."""
    from ..plot.viewscene import status_markdown

    arm = env.arm()
    deadline = None if seconds is None else time.monotonic() + seconds
    latest: dict = {}
    failure: list[BaseException] = []
    stop = threading.Event()

    def rich() -> None:
        try:
            for frame in arm.reports("rich", interval=STATUS_PERIOD):
                rep = decode_report(frame)
                latest["rich"] = rep
                view.show_status(status_markdown(status_fields(env, rep, rep.error_code, rep.warn_code)))
                # a running record is read again when its pid may have gone, even if unchanged
                if watch is not None and (watch.poll() or watch.data is not None):
                    view.show_run(*say(watch.data))
                if stop.is_set():
                    return
        except Lite6Error as exc:
            failure.append(exc)

    thread = threading.Thread(target=rich, name="lite6-view-status", daemon=True)
    thread.start()
    period = 1.0 / fps
    due, last_joints = 0.0, None  # the time the next pose may go: `fps` on average, 100 Hz frames in
    try:
        for frame in arm.reports("develop"):
            if failure:
                raise failure[0]
            now = time.monotonic()
            if deadline is not None and now >= deadline:
                return
            if now < due:
                continue
            rep = decode_report(frame)
            tcp = latest["rich"].tcp_offset if "rich" in latest else None
            if rep.joints != last_joints or (tcp is not None and tcp != view.tcp_offset):
                view.show_arm(rep.joints[:6], rep.pose, tcp)
                last_joints = rep.joints
                due = max(due + period, now - period)
    finally:
        stop.set()
