"""`lite6 traj record start|stop|seconds`, `save NAME`, `load NAME`, `play`, `status`, `speeding`; `list`, `length NAME`
and `delete NAME` through the controller's Studio HTTP service, as the SDK does (docs/PROTOCOL.md §17)."""

from __future__ import annotations

from collections.abc import Callable

import click

from ...app import trajectory as T
from ...app import values as A
from ...app.env import Environment
from ...app.output import emit, print_table
from ...app.waiting import finish, wait_for_motion
from ...client.arm import Arm
from ...errors import EXIT_OTHER, ControllerError
from ...protocol.common import TRAJ_SPEEDING_RATES, TRAJ_SPEEDING_RESULTS
from ..options import json_option, motion_options


@click.group(epilog="\b\nExamples:\n  lite6 traj record start\n  lite6 traj record stop\n"
             "  lite6 traj save pick.traj\n  lite6 traj load pick.traj && lite6 traj play --times 2\n"
             "  lite6 traj list\n\n"
             "list, length and delete use the controller's Studio HTTP service (port 18333), as the\n"
             "vendor SDK does: not the arm's protocol, and only where Studio runs.")
def command() -> None:
    """Trajectory recording (in teach mode or during motion), saving, loading and playback."""


@command.command("record", epilog="\b\nExamples:\n  lite6 traj record start\n  lite6 traj record stop && lite6 traj save pick.traj\n"
                                 "  lite6 traj record seconds")
@click.argument("action", type=click.Choice(["start", "stop", "seconds"]))
@json_option
@click.pass_obj
def record(env: Environment, action: str) -> None:
    """Start or stop recording joint samples; `seconds`: how long the recording is, during it and
    after it (before saving), as the controller counts it (common info 50)."""
    if action == "seconds":
        seconds = T.record_seconds(env.arm())
        emit(env, {"seconds": seconds}, lambda e, d: e.stdout.write(f"{d['seconds']:.2f} s recorded\n"))
        return
    T.record(env.arm(), action == "start")
    emit(env, {"recording": action == "start"}, lambda e, d: e.stdout.write("recording started\n" if d["recording"] else "recording stopped\n"))


def _by_name(verb: str, done: str, op: Callable[[Arm, str], int], doc: str, example: str) -> None:
    """`traj save NAME` and `traj load NAME`: one name checked, one request, its status said."""

    @command.command(verb, help=doc, epilog=f"\b\nExample:\n  {example}")
    @click.argument("name")
    @json_option
    @click.pass_obj
    def run(env: Environment, name: str) -> None:
        name = T.file_name(name)  # before connecting: a bad name sends nothing; `.traj` added as the SDK adds it
        status = op(env.arm(), name)
        emit(env, {done: name, "status": T.STATUS.get(status)}, lambda e, d: e.stdout.write(f"{done} {name}\n"))


_by_name("save", "saved", T.save, "Save the recording under NAME (`.traj` added unless it ends so, as the SDK).", "lite6 traj save pick.traj")
_by_name("load", "loaded", T.load, "Load the trajectory NAME (`.traj` added unless it ends so) for playback.",
         "lite6 traj load pick.traj && lite6 traj status")


@command.command("play", epilog="\b\nExample:\n  lite6 traj load pick.traj && lite6 traj play --times 2 --speed 2")
@click.option("--times", type=click.IntRange(1, 1000), default=1, show_default=True)
@click.option("--speed", type=click.Choice(["1", "2", "4"]), default="1", show_default=True,
              help="Playback speed factor.")
@motion_options
@click.pass_obj
def play(env: Environment, times: int, speed: str, wait: bool, wait_timeout: float | None) -> None:
    """Play the loaded trajectory (the arm is in mode 11 meanwhile; after waiting, back in position mode)."""
    arm = env.arm()
    T.play(arm, times, int(speed))
    if wait and not arm.dry_run:
        wait_for_motion(env, arm, timeout=wait_timeout)
        arm.set_mode(0)  # playback leaves the arm in mode 11; the SDK returns to 0 too (docs/PROTOCOL.md §15.13)
    finish(env, "traj play", wait, wait_timeout, extra={"times": times, "speed": int(speed)})


@command.command("status", epilog="\b\nExample:\n  lite6 traj status   # load ok, saving, ...")
@json_option
@click.pass_obj
def status(env: Environment) -> None:
    """Load/save status."""
    s = env.arm().call("get_traj_rw_status")["status"]
    emit(env, {"status": s, "name": T.STATUS.get(s, "?")}, lambda e, d: e.stdout.write(f"{d['name']}\n"))


def _listed(env: Environment) -> list[dict]:
    return env.arm().trajectories()


@command.command("list", epilog="\b\nExamples:\n  lite6 traj list\n  lite6 --json traj list")
@json_option
@click.pass_obj
def list_(env: Environment) -> None:
    """The trajectories saved on the controller, with their lengths (Studio HTTP service)."""
    items = _listed(env)

    def human(e: Environment, d: dict) -> None:
        if not d["trajectories"]:
            e.stdout.write("no trajectories saved\n" if not env.dry_run else "dry run: nothing was asked\n")
            return
        print_table(e, ("name", "length (s)"), [(t["name"], f"{t['seconds']:g}") for t in d["trajectories"]])

    emit(env, {"trajectories": items, **({"dry_run": True} if env.dry_run else {})}, human)


@command.command("length", epilog="\b\nExample:\n  lite6 traj length pick.traj")
@click.argument("name")
@json_option
@click.pass_obj
def length(env: Environment, name: str) -> None:
    """How long the saved trajectory NAME plays, in seconds (its 100 Hz samples / 100, as Studio lists it)."""
    T.check_name(name)
    if env.dry_run:
        emit(env, {"name": name, "dry_run": True}, lambda e, d: e.stdout.write("dry run: nothing was asked\n"))
        return
    found = [t for t in _listed(env) if t["name"] == name]
    if not found:
        raise ControllerError(f"no trajectory named {name!r} on the controller", hint="`lite6 traj list`")
    t = found[0]
    emit(env, {"name": name, "seconds": t["seconds"], "samples": t["samples"]},
         lambda e, d: e.stdout.write(f"{d['seconds']:g} s\n"))


@command.command("delete", epilog="\b\nExample:\n  lite6 traj save old.traj && lite6 traj delete old.traj")
@click.argument("name")
@json_option
@click.pass_obj
def delete(env: Environment, name: str) -> None:
    """Delete the saved trajectory NAME from the controller (Studio HTTP service)."""
    T.check_name(name)  # checked before anything connects
    env.arm().delete_trajectory(name)
    emit(env, {"deleted": name, **({"dry_run": True} if env.dry_run else {})},
         lambda e, d: e.stdout.write(f"deleted {name}\n" if not env.dry_run else "dry run: nothing was sent\n"))


@command.command("speeding", epilog="\b\nExamples:\n  lite6 traj load pick.traj && lite6 traj speeding\n"
                                    "  lite6 traj speeding --speed 1 --json   # exit 1 when a joint would overspeed")
@click.option("--speed", "rate", type=click.Choice([str(r) for r in TRAJ_SPEEDING_RATES]), default="1",
              show_default=True, help="The playback speed factor to check (as `traj play --speed`).")
@json_option
@click.pass_obj
def speeding(env: Environment, rate: str) -> int:
    """Whether the loaded trajectory, played at --speed times, would overspeed a joint
    (GET_TRAJ_SPEEDING, 230, as the SDK's get_traj_speeding). Exits 1 when one would."""
    arm = env.arm()
    rsp = arm.call("get_traj_speeding", {"rate": int(rate)})
    result = rsp["value1"]
    if result > 0:
        raise ControllerError(f"the controller could not check the trajectory: "
                              f"{TRAJ_SPEEDING_RESULTS.get(result, f'result {result}')}",
                              hint="load one first: `lite6 traj load NAME`" if result == 1 else None)
    data: dict = {"rate": int(rate), "result": result, "overspeeds": result == -1}
    if result == -1:
        data["joint"] = rsp["value2"]
        data["speed"] = round(A.angle_from_wire(env.units, rsp["speed"]), 4)
    unit = A.angle_unit(env.units)
    emit(env, {**data, "units": {"speed": f"{unit}/s"}}, lambda e, d: e.stdout.write(
        f"at {d['rate']}x: J{d['joint']} would reach {d['speed']:g} {unit}/s, over its limit\n" if d["overspeeds"]
        else f"at {d['rate']}x: no joint overspeeds\n"))
    return EXIT_OTHER if result == -1 and not arm.dry_run else 0
