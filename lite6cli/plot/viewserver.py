"""`lite6 view`'s page: viser (an optional extra) serving plot/viewscene.py's shapes.

viser runs its own web server and websocket in a thread and ships its 3D client inside the
wheel, so the page needs no network. Everything it draws comes from plot/viewscene.py; this
module only places handles and moves them. The page has no control that moves the arm: the
view is read-only (README.md, "The arm live in 3D").
"""

from __future__ import annotations

import contextlib
import io
import math
import threading
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import Lite6Error
from . import viewscene as vs

EXTRA = "pip install 'lite6cli[view]'"
# where every browser's camera starts (m, base frame; the vertical field of view): tests
# project the path with these to find it in a screenshot
CAMERA, LOOK_AT, FOV = (1.05, -1.05, 0.8), (0.1, 0.05, 0.18), math.radians(50.0)
READ_ONLY = "**Read-only view**: this page never moves the arm."


class MissingViewExtra(Lite6Error):
    """viser is not installed: the message names the extra that brings it."""

    exit_code = 2


def load_viser() -> Any:
    try:
        import viser
    except ImportError:
        raise MissingViewExtra("`lite6 view` needs viser, which is not installed",
                               hint=f"install the view extra: {EXTRA}") from None
    return viser


class View:
    """The page: the live arm, its TCP frame, the scene, the status; with a path, the rehearsal
    and a ghost arm on a slider. Methods may be called from any thread."""

    def __init__(self, host: str, port: int, title: str, tool_radius: float | None = None) -> None:
        viser = load_viser()
        with contextlib.redirect_stdout(io.StringIO()):  # viser's own banner: `lite6 view` prints the URL
            self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.port = self.server.get_port()
        self.tool_radius = tool_radius
        self._lock = threading.Lock()
        self._links: list[Any] = []
        self._lengths: list[float] = []
        self._ghost: list[Any] = []
        self._ghost_lengths: list[float] = []
        self.tcp_offset: tuple[float, ...] | None = None  # the last the rich stream gave
        self.frames_sent = 0  # pose updates pushed to the page (tests/bench/bench_view.py reads it)
        scene = self.server.scene
        scene.set_up_direction("+z")
        # no environment map (an HDRI: light from a picture): plain lights, colours as given
        scene.configure_environment_map(None)
        scene.add_light_ambient("/light/ambient", intensity=0.6)
        scene.add_light_directional("/light/key", intensity=2.0, position=(1.0, -1.0, 2.0),
                                    wxyz=vs.z_to((-1.0, 1.0, -2.0)))
        scene.add_grid("/grid", width=1.6, height=1.6, cell_size=0.1, section_size=0.5, plane="xy")
        self.tcp = scene.add_frame("/tcp", axes_length=0.06, axes_radius=0.004)
        self.server.gui.configure_theme(titlebar_content=None, control_layout="fixed",
                                        control_width="medium", show_logo=False, dark_mode=False,
                                        show_share_button=False)  # sharing would open a tunnel off the machine
        self.server.gui.add_markdown(f"### lite6 view: {title}\n\n{READ_ONLY}")
        self.status = self.server.gui.add_markdown("waiting for the first report ...")
        self._aim()
        self.slider: Any = None
        self._path: vs.PathView | None = None
        self._dots: list[Any] = []  # the steps' points and their labels, as show_path placed them
        self._labels: list[Any] = []
        self._lit: tuple[int | None, int | None] = (None, None)  # (point, step) shown as the run's
        self._lit_line: Any = None
        self.run_text: Any = None

    @property
    def url(self) -> str:
        return f"http://{self.server.get_host()}:{self.port}/"

    def _aim(self) -> None:
        """Every browser starts looking at the arm from the front right, a little above."""
        camera = self.server.initial_camera
        camera.position, camera.look_at, camera.fov = CAMERA, LOOK_AT, FOV

    def _place(self, handles: list[Any], lengths: list[float], prefix: str, rods: list[vs.Rod],
               color: tuple[int, int, int], opacity: float | None) -> None:
        """Move the link handles to `rods`; a link whose length changed (the tool, when the TCP
        offset changes) gets a new mesh."""
        for i, rod in enumerate(rods):
            if i >= len(handles) or abs(lengths[i] - rod.length) > 1e-4:
                verts, faces = vs.capsule_mesh(rod.length, rod.radius)
                handle = self.server.scene.add_mesh_simple(f"{prefix}/{i}_{rod.name.replace(' ', '_')}",
                                                           verts, faces, color=color, opacity=opacity,
                                                           position=rod.position, wxyz=rod.wxyz)
                if i < len(handles):
                    handles[i], lengths[i] = handle, rod.length
                else:
                    handles.append(handle)
                    lengths.append(rod.length)
            else:
                handles[i].position = rod.position
                handles[i].wxyz = rod.wxyz

    def show_arm(self, joints: Sequence[float], pose: Sequence[float],
                 tcp_offset: Sequence[float] | None = None) -> None:
        """The live arm at `joints` (rad) with its TCP at `pose` (mm, rad)."""
        with self._lock:
            if tcp_offset is not None:
                self.tcp_offset = tuple(tcp_offset)
            rods = vs.arm_rods(joints, self.tcp_offset, self.tool_radius)
            with self.server.atomic():
                self._place(self._links, self._lengths, "/arm", rods, vs.ARM, None)
                self.tcp.position, self.tcp.wxyz = vs.tcp_frame(pose)
            self.frames_sent += 1

    def show_status(self, markdown: str) -> None:
        self.status.content = markdown

    def show_scene(self, meshes: list[vs.Mesh]) -> None:
        for m in meshes:
            self.server.scene.add_mesh_simple(f"/scene/{m.name}", m.vertices, m.faces, color=m.color,
                                              opacity=0.6)
            self.server.scene.add_label(f"/scene/{m.name}_label", m.name,
                                        position=tuple(m.vertices.max(axis=0).tolist()))

    def show_path(self, path: vs.PathView) -> None:
        """The rehearsal: its path (red where a step fails), the steps as labelled points, and a
        ghost arm on a slider along the samples."""
        self._path = path
        scene = self.server.scene
        for failed, color, name in ((False, vs.PATH, "/path/ok"), (True, vs.FAILED, "/path/failed")):
            segs = path.segments(failed)
            if len(segs):
                scene.add_line_segments(name, segs.astype(np.float32), colors=color, line_width=3.0)
        for i, p in enumerate(path.points):
            self._dots.append(scene.add_icosphere(f"/steps/{i}", radius=0.008,
                                                  color=vs.FAILED if p.failed else vs.STEP, position=p.position))
            self._labels.append(scene.add_label(f"/step_labels/{i}", p.label,
                                                position=(p.position[0], p.position[1], p.position[2] + 0.02)))
        if path.notes:
            self.server.gui.add_markdown("\n\n".join(f"**{n}**" for n in path.notes))
        self.run_text = self.server.gui.add_markdown("")
        if len(path.joints):
            # the ghost starts where the rehearsal ends (or stops, at a failing step)
            last = len(path.joints) - 1
            self.slider = self.server.gui.add_slider("rehearsal", min=0, max=max(last, 1), step=1,
                                                     initial_value=last)
            self.step_text = self.server.gui.add_markdown("")
            self.slider.on_update(lambda _event: self._ghost_at(int(self.slider.value)))
            self._ghost_at(last)

    def _ghost_at(self, k: int) -> None:
        path = self._path
        if path is None or not len(path.joints):
            return
        k = max(0, min(k, len(path.joints) - 1))
        rods = vs.arm_rods(path.joints[k], self.tcp_offset, self.tool_radius)
        with self._lock, self.server.atomic():
            self._place(self._ghost, self._ghost_lengths, "/ghost", rods, vs.GHOST, 0.35)
        step = path.step_of_sample[k] if k < len(path.step_of_sample) else -1
        self.step_text.content = f"sample {k + 1} of {len(path.joints)}: " + \
            (f"step {step + 1}" if step >= 0 else "the start")

    def show_run(self, markdown: str, step: int | None) -> None:
        """The run the page follows (`lite6 run` of the recipe drawn): `markdown` beside the arm,
        and step `step` (0-based; None: no run) highlighted: its point larger, in its own colour,
        its label marked, the path it moves along drawn over in that colour."""
        path = self._path
        if path is None or self.run_text is None:
            return
        with self._lock:
            if markdown != self.run_text.content:
                self.run_text.content = markdown
            point = path.point_of(step) if step is not None else None
            if (point, step) == self._lit:
                return
            old, _ = self._lit
            with self.server.atomic():
                if old is not None:
                    p = path.points[old]
                    self._dots[old].color = vs.FAILED if p.failed else vs.STEP
                    self._dots[old].scale = 1.0
                    self._labels[old].text = p.label
                if point is not None:
                    self._dots[point].color = vs.CURRENT
                    self._dots[point].scale = 2.0
                    self._labels[point].text = f"> {path.points[point].label}"
                if self._lit_line is not None:
                    self._lit_line.remove()
                    self._lit_line = None
                segs = path.step_segments(step) if step is not None else np.zeros((0, 2, 3))
                if len(segs):
                    self._lit_line = self.server.scene.add_line_segments(
                        "/path/current", segs.astype(np.float32), colors=vs.CURRENT, line_width=6.0)
            self._lit = (point, step)

    def clients(self) -> int:
        return len(self.server.get_clients())

    def close(self) -> None:
        with contextlib.redirect_stdout(io.StringIO()):  # and its "Server stopped"
            self.server.stop()
