"""Draw a Scene (plot/scene.py) to SVG, PNG or PDF with matplotlib, an optional extra.

The TCP path in top (x-y), front (x-z) and side (y-z) views and in 3D, with the
Lite 6's reach (the wrist centre's sphere, docs/KINEMATICS.md §2), the safety
boundary when it is on, markers, and any series (joint angles against their
limits, values over time) below. matplotlib is imported here only, when a picture
is drawn: `lite6 --help` and every other command never load it.
"""

from __future__ import annotations

from typing import Any

from ..errors import BadInput, Lite6Error
from .scene import KIND_NAMES, LINE_STYLES, Scene

EXTRA = "pip install 'lite6cli[plot]'"
FORMATS = ("svg", "png", "pdf")
DPI = 100
KIND_COLOURS = {"move_line": "tab:blue", "move_joint": "tab:green", "move_arc": "tab:purple",
                "move_circle": "tab:purple", "move_home": "tab:olive", "logged": "tab:orange"}
MARKERS = {"start": ("o", "tab:green", "start"), "end": ("s", "black", "end"),
           "pose": ("^", "tab:blue", "named pose"), "io": ("D", "tab:orange", "gripper / vacuum / IO switch"),
           "fail": ("X", "red", "fails here")}
NEAR_LIMIT = {"deg": 15.0, "rad": 0.26}  # a joint limit this close to the data is drawn
MIN_SPAN = {"deg": 5.0, "rad": 0.09}  # the least range of angles a joints panel shows
VIEWS = (("top (x-y)", 0, 1), ("front (x-z)", 0, 2), ("side (y-z)", 1, 2))
DIGEST_PREFIX = "lite6 path sha256:"


class MissingExtra(Lite6Error):
    """matplotlib is not installed: the message names the extra that brings it."""


def load_matplotlib():
    """matplotlib.pyplot on the file-only Agg backend, or MissingExtra naming the extra."""
    try:
        import matplotlib
    except ImportError:
        raise MissingExtra("drawing a picture needs matplotlib, which is not installed",
                           hint=f"install the plot extra: {EXTRA}") from None
    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "lite6"  # the same scene writes the same SVG
    matplotlib.rcParams["svg.fonttype"] = "none"  # text stays text: labels can be searched
    import matplotlib.pyplot as plt

    return plt


def format_of(path: str) -> str:
    ext = path.rsplit(".", 1)[-1].lower() if "." in path else ""
    if ext not in FORMATS:
        raise BadInput(f"-o {path}: the picture's format comes from its name: .svg, .png or .pdf")
    return ext


def _reach() -> tuple[float, float]:
    from ..kinematics import arm

    return arm.L2 + arm.L3, arm.D1  # radius about the shoulder, the shoulder's height


def _broken(scene: Scene, kind: str, failed: bool):
    """Every segment of one kind as one line with NaN breaks (x, y, z columns): one artist,
    however many moves."""
    import numpy as np

    parts = [np.asarray(s.points, dtype=float) for s in scene.segments
             if s.kind == kind and s.failed == failed and s.points]
    if not parts:
        return None
    gap = np.full((1, 3), np.nan)
    return np.concatenate([row for part in parts for row in (part, gap)]).T


def _lines(scene: Scene) -> list:
    out = []
    for kind in dict.fromkeys(s.kind for s in scene.segments):
        for failed in (False, True):
            data = _broken(scene, kind, failed)
            if data is not None:
                colour = "red" if failed else KIND_COLOURS.get(kind, "tab:gray")
                label = KIND_NAMES.get(kind, kind) + (" (failing step)" if failed else "")
                out.append((data, LINE_STYLES.get(kind, "-"), colour, label))
    return out


def _extent(lines: list, markers: list):
    """The lowest and highest x, y, z of everything drawn (None when nothing is)."""
    import numpy as np

    cols = [np.asarray(data, dtype=float) for data, *_ in lines]
    cols += [np.asarray([m.at for m in markers], dtype=float).reshape(-1, 3).T]
    allc = np.concatenate(cols, axis=1)
    allc = allc[:, ~np.isnan(allc).any(axis=0)]
    return (allc.min(axis=1), allc.max(axis=1)) if allc.size else None


def _unique_markers(scene: Scene):
    seen = set()
    for m in scene.markers:
        key = (m.kind, m.label, tuple(round(v) for v in m.at))
        if key not in seen:
            seen.add(key)
            yield m


def _merged_labels(markers: list, i: int, j: int) -> dict:
    """Labels of the markers at one point of a view (within 1 mm) as one text: "gripper open,
    gripper stop" once, not two texts drawn over each other. (u, v) -> (text, failing)."""
    out: dict = {}
    for m in markers:
        if not m.label or m.kind not in ("pose", "fail", "io"):
            continue
        key = (round(m.at[i]), round(m.at[j]))
        texts, failing = out.get(key, ([], False))
        if m.label not in texts:
            texts.append(m.label)
        out[key] = (texts, failing or m.kind == "fail")
    return {k: (", ".join(texts), failing) for k, (texts, failing) in out.items()}


def _circle_in_view(ax, centre, radius: float) -> bool:
    import numpy as np

    a = np.linspace(0, 2 * np.pi, 360)
    x, y = centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    return bool(((x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)).any())


def _place_labels(fig) -> None:
    """Move each marker label until its box overlaps no other text drawn before it (the
    renderer gives the boxes): up or down in steps of a line, right or left of its point."""
    renderer = fig.canvas.get_renderer()
    labels = [t for ax in fig.axes for t in ax.texts if t.get_gid() == "lite6-label"]
    placed: list[Any] = []
    for ann in labels:
        for dx, dy, ha in _offsets():
            ann.xyann = (dx, dy)
            ann.set_horizontalalignment(ha)
            box = ann.get_window_extent(renderer)
            if not any(box.overlaps(other) for other in placed):
                break
        placed.append(ann.get_window_extent(renderer))


def _offsets():
    yield 5, 4, "left"
    for k in range(1, 30):
        for dx, ha in ((5, "left"), (-5, "right")):
            yield dx, 4 + 10 * k, ha
            yield dx, 4 - 10 * k, ha


def _fence_edges(f: tuple[float, ...]):
    xmax, xmin, ymax, ymin, zmax, zmin = f
    corners = [(x, y, z) for x in (xmin, xmax) for y in (ymin, ymax) for z in (zmin, zmax)]
    for i, a in enumerate(corners):
        for b in corners[i + 1:]:
            if sum(u != v for u, v in zip(a, b)) == 1:
                yield a, b


def _draw_views(plt, fig, axes2d, ax3d, scene: Scene) -> None:
    from matplotlib.patches import Circle, Rectangle

    radius, shoulder = _reach()
    reach_seen = False  # the legend names the reach only where a view shows it
    markers = list(_unique_markers(scene))
    lines = _lines(scene)
    extent = _extent(lines, markers)
    for ax, (title, i, j) in zip(axes2d, VIEWS):
        ax.set_title(title)
        ax.set_xlabel("xyz"[i] + " (mm)")
        ax.set_ylabel("xyz"[j] + " (mm)")
        centre = (0.0, 0.0) if j != 2 else (0.0, shoulder)
        ax.add_patch(Circle(centre, radius, fill=False, ls=":", lw=0.8, color="gray",
                            label="reach (wrist centre)"))
        if scene.fence:
            f = scene.fence
            lo = (f[1], f[3], f[5])
            hi = (f[0], f[2], f[4])
            ax.add_patch(Rectangle((lo[i], lo[j]), hi[i] - lo[i], hi[j] - lo[j], fill=False, color="tab:red",
                                   ls="--", lw=1.0, label="safety boundary"))
        for cols, style, colour, label in lines:
            ax.plot(cols[i], cols[j], ls=style, color=colour, lw=1.2, label=label)
        for m in markers:
            shape, colour, _ = MARKERS[m.kind]
            ax.plot([m.at[i]], [m.at[j]], marker=shape, color=colour, ms=7 if m.kind != "fail" else 11, ls="")
        for (u, v), (text, failing) in _merged_labels(markers, i, j).items():
            ax.annotate(text, (u, v), textcoords="offset points", xytext=(5, 4), fontsize=7,
                        color="red" if failing else "black", gid="lite6-label",
                        arrowprops={"arrowstyle": "-", "color": "gray", "lw": 0.4, "shrinkA": 0, "shrinkB": 2})
        if extent is not None:  # the path fills the view; the reach and the boundary show where they are near
            (lo_i, lo_j), (hi_i, hi_j) = extent[0][[i, j]], extent[1][[i, j]]
            half = max(hi_i - lo_i, hi_j - lo_j) / 2 + max(60.0, 0.25 * max(hi_i - lo_i, hi_j - lo_j))
            ax.set_xlim((lo_i + hi_i) / 2 - half, (lo_i + hi_i) / 2 + half)
            ax.set_ylim((lo_j + hi_j) / 2 - half, (lo_j + hi_j) / 2 + half)
        ax.set_aspect("equal", adjustable="box")
        ax.grid(True, lw=0.3)
        reach_seen = reach_seen or _circle_in_view(ax, centre, radius)
    ax3d.set_title("3D")
    for (xs, ys, zs), style, colour, _label in lines:
        ax3d.plot(xs, ys, zs, ls=style, color=colour, lw=1.0)
    for m in markers:
        shape, colour, _ = MARKERS[m.kind]
        ax3d.plot([m.at[0]], [m.at[1]], [m.at[2]], marker=shape, color=colour, ls="")
    if scene.fence:
        for a, b in _fence_edges(scene.fence):
            ax3d.plot(*zip(a, b), color="tab:red", ls="--", lw=0.6)
    ax3d.set_xlabel("x (mm)")
    ax3d.set_ylabel("y (mm)")
    ax3d.set_zlabel("z (mm)")
    path = _extent(lines, [])
    lo, hi = path if path is not None else ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    span = max(float(hi[k] - lo[k]) for k in range(3)) / 2 or 50.0
    for k, setter in enumerate((ax3d.set_xlim, ax3d.set_ylim, ax3d.set_zlim)):
        mid = float(hi[k] + lo[k]) / 2
        setter(mid - span * 1.1, mid + span * 1.1)
    # one legend for the figure: line styles and marker kinds
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], ls=style, color=colour, label=label) for _, style, colour, label in lines]
    handles += [Line2D([], [], marker=MARKERS[k][0], color=MARKERS[k][1], ls="", label=MARKERS[k][2])
                for k in dict.fromkeys(m.kind for m in markers)]
    if reach_seen:
        handles.append(Line2D([], [], ls=":", color="gray", label="reach (wrist centre)"))
    if scene.fence:
        handles.append(Line2D([], [], ls="--", color="tab:red", label="safety boundary"))
    fig.legend(handles=handles, loc="upper right", fontsize=8)


def _draw_series(axes, scene: Scene) -> None:
    for ax, s in zip(axes, scene.series):
        if s.stacked:
            _draw_pins(ax, s)
            continue
        values = [float(v) for vs in s.lines.values() for v in vs if isinstance(v, (int, float))]
        lo, hi = (min(values), max(values)) if values else (0.0, 1.0)
        near = max(0.2 * (hi - lo), NEAR_LIMIT.get(s.unit, 0.0))  # a limit this close is shown
        for n, (name, vs) in enumerate(s.lines.items()):
            colour = f"C{n % 10}"
            if s.steps:
                ax.step(s.t, vs, where="post", color=colour, lw=1.0, label=name)
            else:
                ax.plot(s.t, vs, color=colour, lw=1.0, label=name)
        top, bottom = hi, lo
        for n, name in enumerate(s.lines):
            for v in s.limits.get(name, ()):
                if lo - near <= v <= hi + near:
                    ax.axhline(v, color=f"C{n % 10}", ls="--", lw=0.8, label=f"{name} limit")
                    top, bottom = max(top, v), min(bottom, v)
        least = MIN_SPAN.get(s.unit, 0.0)  # a joint standing still is a flat line, not its noise magnified
        if top - bottom < least:
            mid = (top + bottom) / 2
            bottom, top = mid - least / 2, mid + least / 2
        pad = 0.08 * (top - bottom) or 1.0  # scaled to the data (and the limits near it)
        ax.set_ylim(bottom - pad, top + pad)
        ax.set_ylabel(f"{s.title} ({s.unit})" if s.unit else s.title)
        ax.grid(True, lw=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0, fontsize=7,
                  ncol=1 + len(ax.get_legend_handles_labels()[0]) // 5)  # beside the data, never over it
    if axes:
        axes[-1].set_xlabel("time (s)")


def _draw_pins(ax, s) -> None:
    """One 0/1 step trace per pin, one above the other, each named on the axis (CI0, CO3)."""
    names = list(s.lines)
    for n, name in enumerate(names):
        ax.step(s.t, [n + 0.7 * float(v) for v in s.lines[name]], where="post", color=f"C{n % 10}", lw=1.2)
    ax.set_yticks([n + 0.35 for n in range(len(names))], names)
    ax.set_ylim(-0.3, len(names))
    ax.set_ylabel(f"{s.title} (high / low)")
    ax.grid(True, axis="x", lw=0.3)


def figure(scene: Scene, views: bool = True):
    """The picture as a matplotlib Figure (labels placed so that none overlaps another), and pyplot."""
    plt = load_matplotlib()
    n = len(scene.series)
    rows = (2 if views else 0) + n
    fig = plt.figure(figsize=(14, (9 if views else 0) + 2.4 * n), dpi=DPI)
    grid = fig.add_gridspec(rows, 2, height_ratios=[3] * (2 if views else 0) + [1] * n)
    if views:
        axes2d = [fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[1, 0])]
        ax3d = fig.add_subplot(grid[1, 1], projection="3d")
        _draw_views(plt, fig, axes2d, ax3d, scene)
    first = 2 if views else 0
    series_axes = [fig.add_subplot(grid[first + k, :]) for k in range(n)]
    _draw_series(series_axes, scene)
    fig.suptitle("\n".join([scene.title, *scene.notes]), fontsize=11, x=0.02, ha="left",
                 color="red" if any(m.kind == "fail" for m in scene.markers) else "black")
    fig.tight_layout(rect=(0, 0, 0.86 if views or n else 1, 0.95 - 0.02 * len(scene.notes)))
    _place_labels(fig)
    return fig, plt


def draw(scene: Scene, path: str, views: bool = True) -> str:
    """Write the picture to `path` (format from its extension); the digest kept in its metadata."""
    fmt = format_of(path)
    fig, plt = figure(scene, views)
    description = DIGEST_PREFIX + scene.digest()
    metadata = {"svg": {"Title": scene.title, "Description": description, "Creator": "lite6", "Date": None},
                "png": {"Title": scene.title, "Description": description, "Software": "lite6"},
                "pdf": {"Title": scene.title, "Subject": description, "Creator": "lite6",
                        "CreationDate": None}}[fmt]
    try:
        fig.savefig(path, format=fmt, metadata=metadata)
    except OSError as exc:
        raise BadInput(f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        plt.close(fig)
    return fmt
