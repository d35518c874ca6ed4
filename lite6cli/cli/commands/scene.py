"""`lite6 scene show|check|plot`: the keep-out volumes in force, and whether the arm is clear of them."""

from __future__ import annotations

import math
from typing import Any

import click

from ...app import scene as scenes
from ...app.env import Environment
from ...app.output import emit
from ...errors import BadInput
from ..options import NUMBER, json_option

FORMAT = """\b
A scene is a YAML file of named solids in the base frame, mm and degrees:
  margin: 10                      # mm kept clear of every object (default 0)
  tool_radius: 25                 # the tool's capsule (default 20 mm)
  objects:
    table:   {box: {center: [0, 0, -20], size: [1200, 1200, 40]}}
    post:    {cylinder: {center: [250, 250, 0], radius: 40, height: 600}}
    lamp:    {sphere: {center: [0, -300, 400], radius: 60}}
    fixture: {box: {center: [300, -150, 50], size: [80, 80, 100], yaw: 30}, allow: tool}
A box is centred, turned `yaw` degrees about z; a cylinder stands on its base centre; `allow:
tool` lets the tool (not the links) in. What the base stands on is not a contact.
Give it with --scene FILE, LITE6_SCENE, the inventory's `lite6_scene: FILE` for an arm named
with -r NAME, or `scene: FILE` in the config file (the first of these that is given); every
move is then checked along its whole path before anything is sent.

\b
Examples:
  lite6 scene show recipes/data/cell_scene.yaml
  lite6 scene plot recipes/data/cell_scene.yaml --joints 0 10 40 0 30 0 -o cell.png
  lite6 --scene recipes/data/cell_scene.yaml move joint 0 10 40 0 30 0"""


@click.group(epilog=FORMAT)
def command() -> None:
    """Keep-out volumes: objects in the workspace that no move may hit."""


def _scene(env: Environment, file: str | None) -> Any:
    scene = scenes.load(file) if file else env.scene()
    if scene is None:
        raise BadInput("no scene is in force: give FILE, --scene FILE, LITE6_SCENE or `scene:` in the config")
    return scene


def _describe(ob: Any) -> dict[str, Any]:
    s = ob.solid
    out: dict[str, Any] = {"name": ob.name, "shape": s.kind, "center": list(s.center)}
    if s.kind == "box":
        out.update(size=list(s.size), yaw=round(math.degrees(s.yaw), 6))
    elif s.kind == "cylinder":
        out.update(radius=s.radius, height=s.height)
    else:
        out.update(radius=s.radius)
    if ob.allow_tool:
        out["allow"] = "tool"
    return out


@command.command(epilog="\b\nExample:\n  lite6 scene show recipes/data/cell_scene.yaml")
@click.argument("file", required=False, type=click.Path(dir_okay=False))
@json_option
@click.pass_obj
def show(env: Environment, file: str | None) -> None:
    """List the objects of FILE (or of the scene in force)."""
    scene = _scene(env, file)
    data = {"source": scene.source, "margin": scene.margin,
            "tool_radius": scene.tool_radius, "objects": [_describe(o) for o in scene.objects]}

    def human(e: Environment, d: dict) -> None:
        e.stdout.write(f"{d['source']}: {len(d['objects'])} object(s), {d['margin']:g} mm kept clear\n")
        for o in d["objects"]:
            at = ", ".join(f"{v:g}" for v in o["center"])
            if o["shape"] == "box":
                sx, sy, sz = o["size"]
                what = f"box {sx:g} x {sy:g} x {sz:g} mm centred at ({at})"
                what += f", turned {o['yaw']:g} deg" if o["yaw"] else ""
            elif o["shape"] == "cylinder":
                what = f"cylinder radius {o['radius']:g} mm, {o['height']:g} mm high, standing at ({at})"
            else:
                what = f"sphere radius {o['radius']:g} mm at ({at})"
            extra = "; the tool may enter" if o.get("allow") else ""
            e.stdout.write(f"  {o['name']}: {what}{extra}\n")

    emit(env, data, human)


def _standing(env: Environment, scene: Any, joints: tuple[float, ...] | None) -> tuple[list[float], list[float], list[float]]:
    """The joints to check (rad): --joints, checked before connecting, else where the arm is; and
    the TCP and world offsets in force on it."""
    from ...app.calibration import current_offsets
    from ...app.values import joints_to_wire

    given = joints_to_wire(env.units, joints) if joints is not None else None  # checked before connecting
    if env.dry_run:
        raise BadInput("a dry run reads nothing: there is no arm to check; nothing was sent")
    arm = env.arm()
    q = given if given is not None else list(arm.joints()[:6])
    tcp, world = current_offsets(arm)
    return q, tcp, world


JOINTS = click.option("--joints", nargs=6, type=NUMBER, default=None, metavar="J1..J6",
                      help="Check these joint angles instead of where the arm is now.")


@command.command(epilog="\b\nExamples:\n  lite6 scene check recipes/data/cell_scene.yaml\n"
                 "  lite6 scene check recipes/data/cell_scene.yaml --joints 0 10 40 0 30 0")
@click.argument("file", required=False, type=click.Path(dir_okay=False))
@JOINTS
@json_option
@click.pass_obj
def check(env: Environment, file: str | None, joints: tuple[float, ...] | None) -> int | None:
    """Is the arm (as it stands now, or at --joints) clear of every object? Exit 1 if not."""
    scene = _scene(env, file)
    q, tcp, _ = _standing(env, scene, joints)
    found = scenes.contacts_at(scene, q, tcp)
    data = {"source": scene.source, "clear": not found,
            "contacts": [{"link": c.link, "object": c.obstacle, "point": [round(v, 3) for v in c.point],
                          "clearance": round(c.clearance, 3)} for c in found]}

    def human(e: Environment, d: dict) -> None:
        if d["clear"]:
            e.stdout.write(f"the arm is clear of the {len(scene.objects)} object(s) of {scene.source} "
                           f"by more than {scene.margin:g} mm\n")
        for c in found:
            e.stdout.write(f"{c.describe(along=False)}\n")

    emit(env, data, human)
    return 1 if found else None


@command.command(epilog="\b\nExamples:\n  lite6 scene plot recipes/data/cell_scene.yaml -o cell.svg\n"
                 "  lite6 scene plot recipes/data/cell_scene.yaml --joints 0 10 40 0 30 0 -o cell.png")
@click.argument("file", required=False, type=click.Path(dir_okay=False))
@JOINTS
@click.option("-o", "--out", "output", default="scene.svg", show_default=True, type=click.Path(dir_okay=False),
              metavar="PICTURE", help="The picture to write: .svg, .png or .pdf.")
@json_option
@click.pass_obj
def plot(env: Environment, file: str | None, joints: tuple[float, ...] | None, output: str) -> int | None:
    """Draw the scene of FILE (or the one in force) with the arm as it stands now (or at --joints):
    top, front and side views and 3D, the objects translucent (green: the tool may enter), the
    arm as the check's capsules, each contact a red point named by link and object. Exit 1 when
    the arm touches an object (as `scene check`). Needs matplotlib: pip install 'lite6cli[plot]'."""
    from ...plot.draw import draw, format_of, load_matplotlib
    from ...plot.keepout import standing

    format_of(output)
    load_matplotlib()  # before connecting: a missing extra is said at once
    scene = _scene(env, file)
    q, tcp, world = _standing(env, scene, joints)
    found = scenes.contacts_at(scene, q, tcp)
    from ...app.values import joints_from_wire

    shown = ", ".join(f"{v:g}" for v in (round(a, 2) for a in joints_from_wire(env.units, q)))
    picture = standing(scene, q, tcp, found, f"{scene.source}: the arm at joints {shown}", world)
    draw(picture, output)
    data = {"source": scene.source, "picture": output, "clear": not found, "digest": picture.digest(),
            "objects": len(scene.objects),
            "contacts": [{"link": c.link, "object": c.obstacle, "point": [round(v, 3) for v in c.point]}
                         for c in found]}
    emit(env, data, lambda e, d: e.stdout.write(
        f"drew {d['objects']} object(s) and the arm to {output}"
        + (f"; {len(found)} contact(s), in red\n" if found else "; the arm is clear\n")))
    return 1 if found else None
