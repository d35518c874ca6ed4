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


@command.command(epilog="\b\nExamples:\n  lite6 scene check recipes/data/cell_scene.yaml\n"
                 "  lite6 scene check recipes/data/cell_scene.yaml --joints 0 10 40 0 30 0")
@click.argument("file", required=False, type=click.Path(dir_okay=False))
@click.option("--joints", nargs=6, type=NUMBER, default=None, metavar="J1..J6",
              help="Check these joint angles instead of where the arm is now.")
@json_option
@click.pass_obj
def check(env: Environment, file: str | None, joints: tuple[float, ...] | None) -> int | None:
    """Is the arm (as it stands now, or at --joints) clear of every object? Exit 1 if not."""
    from ...app.calibration import current_offsets
    from ...app.values import joints_to_wire

    scene = _scene(env, file)
    given = joints_to_wire(env.units, joints) if joints is not None else None  # checked before connecting
    if env.dry_run:
        raise BadInput("a dry run reads nothing: there is no arm to check; nothing was sent")
    arm = env.arm()
    q = given if given is not None else list(arm.joints()[:6])
    tcp, _ = current_offsets(arm)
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
