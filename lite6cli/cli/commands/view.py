"""`lite6 view [RECIPE]`: the arm live in 3D in a browser, read-only (an optional extra, viser)."""

from __future__ import annotations

import ipaddress
import threading
import time
import webbrowser

import click

from ...app.env import Environment
from ...app.values import angle_unit, joints_from_wire, pose_from_wire
from ...errors import BadInput, Lite6Error
from ...protocol import codes
from ...protocol.reports import decode_report
from ..options import number

STATUS_PERIOD = 0.2  # s: the status (error, warning, TCP offset) comes from the rich stream, 5 Hz


def status_fields(env: Environment, rep, err: int | None, warn: int | None) -> list[tuple[str, str]]:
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


def _address(bind: str) -> str:
    try:
        return str(ipaddress.ip_address(bind))
    except ValueError:
        raise BadInput(f"--bind {bind!r} is not an IP address", hint="e.g. --bind 127.0.0.1") from None


@click.command(epilog="\b\nExamples:\n  lite6 view --port 8080\n"
               "  lite6 view recipes/pick_and_place.yaml --port 8081")
@click.argument("recipe", required=False, type=click.Path(dir_okay=False, exists=True), metavar="[RECIPE]")
@click.option("--port", type=click.IntRange(1, 65535), default=8080, show_default=True,
              help="The page's port (the next free one if taken; the URL printed says which).")
@click.option("--bind", default="127.0.0.1", show_default=True, metavar="ADDRESS",
              help="The address to serve on; anything but loopback shows the arm to the network.")
@click.option("--open", "open_browser", is_flag=True, help="Open the page in the default browser.")
@click.option("--fps", type=number(1, 100), default=50.0, show_default=True,
              help="At most this many arm poses sent to the page per second.")
@click.option("--seconds", type=number(0, min_open=True), default=None, metavar="S",
              help="Stop after S seconds (default: until Ctrl-C).")
@click.pass_obj
def command(env: Environment, recipe: str | None, port: int, bind: str, open_browser: bool, fps: float,
            seconds: float | None) -> None:
    """Serve a page showing the arm live in 3D: the links as the keep-out check's capsules,
    the TCP frame, the scene's solids (--scene) and the status (state, mode, error, joints,
    pose), from the target's report streams. Several browsers may watch at once. With
    RECIPE, also its rehearsed path (as `recipe check` rehearses it, from the target's
    joints): the steps as labelled points, a failing step in red, and a ghost arm on a
    slider along the rehearsal. The view is read-only: it never moves the arm. Needs
    viser: pip install 'lite6cli[view]'.
    """
    from ...plot import viewscene
    from ...plot.viewserver import View, load_viser

    host = _address(bind)
    load_viser()  # before anything else: a missing extra is said at once, nothing opened
    path = None
    if recipe is not None:
        from ...app.startpoint import from_target, say_not_copied
        from ...recipe.pathview import view as path_of
        from ...recipe.simcheck import check as simulate
        from ...recipe.validate import display_path, load_plan

        plan = load_plan(recipe)
        start = from_target(env, plan.robot)
        result = simulate(plan, trace=True, start=start)
        say_not_copied(env, start)
        path = path_of(plan, result, display_path(plan.path))
        if result.failure is not None:
            env.stderr.write(f"lite6: warning: {path.notes[0] if path.notes else result.failure} "
                             "(drawn in red)\n")
    arm = env.arm()
    view = View(host, port, arm.target)
    try:
        scene = env.scene()
        view.show_scene(viewscene.scene_meshes(scene))
        if scene is not None and scene.tool_radius is not None:
            view.tool_radius = scene.tool_radius
        if path is not None:
            view.show_path(path)
        env.stdout.write(f"lite6 view: {view.url} (read-only; Ctrl-C to stop)\n")
        env.stdout.flush()
        if open_browser:
            webbrowser.open(view.url)
        _follow(env, view, fps, seconds)
    except KeyboardInterrupt:
        pass  # leaving the view moves nothing
    finally:
        view.close()


def _follow(env: Environment, view, fps: float, seconds: float | None) -> None:
    """Move the page's arm with the develop stream (100 Hz, at most `fps` sent) and refresh the
    status from the rich stream in a second thread; until `seconds` or Ctrl-C."""
    from ...plot.viewscene import status_markdown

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

