"""The keep-out scene in a picture: its solids, the arm as its capsules, contacts as red points.

`recipe plot` adds the scene in force and the contacts the rehearsal made (recipe/pathplot.py);
`lite6 scene plot` draws the scene with the arm standing at some joints. The shapes are the keep-out
check's own (kinematics/solids.py, kinematics/contact.py; meshes from plot/viewscene.py), so the
picture shows what the check tests. A picture is in the user frame (the TCP path is), the scene in
the base frame: everything drawn from the scene is moved by the world offset (user = W . base,
docs/PROTOCOL.md §15.15).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .scene import Marker, Point, Rod, Scene, Solid

MM_PER_M = 1000.0


def _frame(world: Sequence[float] | None) -> np.ndarray:
    """The 4x4 taking base-frame points to the picture's (user) frame."""
    if world is None or not any(world):
        return np.eye(4)
    from ..kinematics.rotations import pose_to_matrix

    return np.asarray(pose_to_matrix(list(world)[:6]), dtype=float)


def _moved(T: np.ndarray, points: np.ndarray) -> np.ndarray:
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    return pts @ T[:3, :3].T + T[:3, 3]


def _point(xyz: Any) -> Point:
    return (float(xyz[0]), float(xyz[1]), float(xyz[2]))


def solids(scene: Any, world: Sequence[float] | None = None, touched: Sequence[str] = ()) -> list[Solid]:
    """Every object of a keep-out scene (kinematics.keepout.Scene) as the picture draws it."""
    from .viewscene import solid_mesh

    T = _frame(world)
    out = []
    for ob in scene.objects if scene is not None else ():
        verts, faces = solid_mesh(ob.solid)
        mm = _moved(T, np.asarray(verts, dtype=float) * MM_PER_M)
        out.append(Solid(ob.name, [_point(p) for p in mm], [(int(a), int(b), int(c)) for a, b, c in faces],
                         allowed=ob.allow_tool, touched=ob.name in touched))
    return out


def arm(joints: Sequence[float], tcp_offset: Sequence[float] | None, tool_radius: float | None = None,
        world: Sequence[float] | None = None, touching: Sequence[str] = ()) -> list[Rod]:
    """The arm at `joints` (rad) as its capsules, base first, the tool last (a tool of no length
    is left out: there is nothing to draw)."""
    from ..kinematics import solids as capsules

    T = _frame(world)
    seg = capsules.segments(np.asarray(joints, dtype=float)[None, :], tcp_offset)[0]
    radii = capsules.radii(tool_radius)
    out = []
    for name, (a, b), r in zip(capsules.NAMES, seg, radii):
        if name == "tool" and np.linalg.norm(b - a) < 1e-6:
            continue
        (pa, pb) = _moved(T, np.array([a, b]))
        out.append(Rod(name, _point(pa), _point(pb), float(r), touching=name in touching))
    return out


def contact_label(contact: Any, where: str = "") -> str:
    """'forearm / post' (the link, the object), with `where` (the step) after it."""
    text = f"{contact.link} / {contact.obstacle}"
    return f"{text}, {where}" if where else text


def contact_marker(contact: Any, world: Sequence[float] | None = None, where: str = "") -> Marker:
    """A contact (kinematics.keepout.Contact) as a red point where the link is nearest the object."""
    (p,) = _moved(_frame(world), np.asarray(contact.point, dtype=float))
    return Marker("contact", _point(p), contact_label(contact, where))


def standing(keepout: Any, joints: Sequence[float], tcp_offset: Sequence[float] | None,
             contacts: Sequence[Any], title: str, world: Sequence[float] | None = None) -> Scene:
    """`lite6 scene plot`: the scene with the arm at `joints` (rad) and what it touches there."""
    out = Scene(title=title, fit_solids=True)
    out.solids = solids(keepout, world, touched=[c.obstacle for c in contacts])
    out.arm = arm(joints, tcp_offset, keepout.tool_radius, world, touching=[c.link for c in contacts])
    out.markers = [contact_marker(c, world) for c in contacts]
    if contacts:
        out.notes.append(f"{len(contacts)} contact{'s' if len(contacts) != 1 else ''} (red): "
                         + "; ".join(c.describe(along=False) for c in contacts))
    else:
        out.notes.append(f"the arm is clear of every object by more than the {keepout.margin:g} mm margin")
    return out
