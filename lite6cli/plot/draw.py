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
           "fail": ("X", "red", "fails here"), "contact": ("o", "red", "contact with the scene")}
SOLID_COLOURS = {False: "0.55", True: "tab:green"}  # a keep-out object; one the tool may enter
ARM_COLOUR = "tab:orange"
NEAR_PATH = 150.0  # mm: a solid this near the path (and no larger than SMALL_SOLID) widens the views
SMALL_SOLID = 700.0  # mm: a larger one (the table) is drawn where the views already reach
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


def _hull(points):
    """The convex hull (counter-clockwise, (K, 2)) of 2-D points: a convex solid's outline in a view."""
    import numpy as np

    pts = sorted(set(map(tuple, np.round(np.asarray(points, dtype=float), 6).tolist())))
    if len(pts) < 3:
        return np.asarray(pts, dtype=float).reshape(-1, 2)

    def cross(o, a, b) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    upper: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.asarray(lower[:-1] + upper[:-1], dtype=float)


def _clipped(poly, xlim, ylim):
    """A convex polygon cut to the view's rectangle (Sutherland-Hodgman): where its label goes."""
    out = [tuple(p) for p in poly]
    for axis, bound, keep_above in ((0, xlim[0], True), (0, xlim[1], False), (1, ylim[0], True), (1, ylim[1], False)):
        if not out:
            break
        src, out = out, []
        for k, cur in enumerate(src):
            prev = src[k - 1]
            inside_cur = (cur[axis] >= bound) if keep_above else (cur[axis] <= bound)
            inside_prev = (prev[axis] >= bound) if keep_above else (prev[axis] <= bound)
            if inside_cur != inside_prev:
                t = (bound - prev[axis]) / (cur[axis] - prev[axis])
                out.append((prev[0] + t * (cur[0] - prev[0]), prev[1] + t * (cur[1] - prev[1])))
            if inside_cur:
                out.append(cur)
    return out


def _stadium(a, b, radius: float):
    """A capsule's outline in a view: the hull of the discs about its two projected ends."""
    import numpy as np

    t = np.linspace(0.0, 2.0 * np.pi, 24, endpoint=False)
    ring = radius * np.stack([np.cos(t), np.sin(t)], axis=1)
    return _hull(np.concatenate([ring + np.asarray(a, dtype=float), ring + np.asarray(b, dtype=float)]))


def _solid_box(solid):
    import numpy as np

    v = np.asarray(solid.vertices, dtype=float).reshape(-1, 3)
    return v.min(axis=0), v.max(axis=0)


def _fitted(scene: Scene, extent):
    """The extent of the path and markers, widened to the arm and to the solids the views take in:
    the small ones (near the path, or anywhere with fit_solids); a table is drawn where the views
    reach, it does not shrink the path or the arm to a dot."""
    import numpy as np

    boxes = []
    for r in scene.arm:
        ends = np.array([r.a, r.b], dtype=float)
        boxes.append((ends.min(axis=0) - r.radius, ends.max(axis=0) + r.radius))
    base = extent
    for lo, hi in boxes:
        base = (lo, hi) if base is None else (np.minimum(base[0], lo), np.maximum(base[1], hi))
    for solid in scene.solids:
        lo, hi = _solid_box(solid)
        if base is not None and (hi - lo).max() > SMALL_SOLID:
            continue
        if not scene.fit_solids and (base is None or ((lo > base[1] + NEAR_PATH) | (hi < base[0] - NEAR_PATH)).any()):
            continue
        base = (lo, hi) if base is None else (np.minimum(base[0], lo), np.maximum(base[1], hi))
    return base


def _draw_solids(ax, scene: Scene, i: int, j: int) -> None:
    """The solids as translucent outlines (named where they show), then the arm's capsules."""
    import numpy as np
    from matplotlib.patches import Polygon

    xlim, ylim = ax.get_xlim(), ax.get_ylim()
    for solid in scene.solids:
        v = np.asarray(solid.vertices, dtype=float).reshape(-1, 3)
        outline = _hull(v[:, [i, j]])
        colour = SOLID_COLOURS[solid.allowed]
        ax.add_patch(Polygon(outline, closed=True, facecolor=colour, alpha=0.25, edgecolor=colour, lw=1.0,
                             zorder=0.5, gid=f"lite6-solid:{solid.name}"))
        ax.add_patch(Polygon(outline, closed=True, fill=False, edgecolor="red" if solid.touched else colour,
                             lw=1.4 if solid.touched else 0.8, zorder=0.6))
        seen = _clipped(outline, xlim, ylim)
        if len(seen) >= 3:
            u = sum(p[0] for p in seen) / len(seen)
            w = sum(p[1] for p in seen) / len(seen)
            ax.text(u, w, solid.name, fontsize=7, color="0.25", style="italic", ha="center", va="center",
                    zorder=0.7, gid=f"lite6-solid-name:{solid.name}")
    for rod in scene.arm:
        outline = _stadium((rod.a[i], rod.a[j]), (rod.b[i], rod.b[j]), rod.radius)
        ax.add_patch(Polygon(outline, closed=True, facecolor=ARM_COLOUR, alpha=0.45,
                             edgecolor="red" if rod.touching else ARM_COLOUR, lw=1.2 if rod.touching else 0.6,
                             zorder=1.5, gid=f"lite6-arm:{rod.name}"))
    ax.set_xlim(xlim)
    ax.set_ylim(ylim)


def _draw_solids_3d(ax3d, scene: Scene) -> None:
    import numpy as np
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # type: ignore[import-untyped]

    # a 3D view clips nothing: each corner is held inside the view's box (exact for a box along
    # the axes, as a table is; near enough for a picture otherwise)
    lo = np.array([ax3d.get_xlim3d()[0], ax3d.get_ylim3d()[0], ax3d.get_zlim3d()[0]])
    hi = np.array([ax3d.get_xlim3d()[1], ax3d.get_ylim3d()[1], ax3d.get_zlim3d()[1]])
    for solid in scene.solids:
        v = np.clip(np.asarray(solid.vertices, dtype=float).reshape(-1, 3), lo, hi)
        colour = SOLID_COLOURS[solid.allowed]
        ax3d.add_collection3d(Poly3DCollection(v[np.asarray(solid.faces, dtype=int)], facecolor=colour,
                                               alpha=0.18, edgecolor="none", gid=f"lite6-solid:{solid.name}"))
    for rod in scene.arm:
        ax3d.plot(*zip(rod.a, rod.b), color="red" if rod.touching else ARM_COLOUR, lw=5, solid_capstyle="round")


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
        if not m.label or m.kind not in ("pose", "fail", "io", "contact"):
            continue
        key = (round(m.at[i]), round(m.at[j]))
        texts, failing = out.get(key, ([], False))
        if m.label not in texts:
            texts.append(m.label)
        out[key] = (texts, failing or m.kind in ("fail", "contact"))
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
    extent = _fitted(scene, _extent(lines, markers) if lines or markers else None)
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
            ax.plot([m.at[i]], [m.at[j]], marker=shape, color=colour, ms=7 if m.kind != "fail" else 11, ls="",
                    zorder=3, gid=f"lite6-{m.kind}" if m.kind == "contact" else None)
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
        if scene.solids or scene.arm:
            _draw_solids(ax, scene, i, j)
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
    path = _fitted(scene, _extent(lines, []) if lines else None)
    lo, hi = path if path is not None else ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    span = max(float(hi[k] - lo[k]) for k in range(3)) / 2 or 50.0
    for k, setter in enumerate((ax3d.set_xlim, ax3d.set_ylim, ax3d.set_zlim)):
        mid = float(hi[k] + lo[k]) / 2
        setter(mid - span * 1.1, mid + span * 1.1)
    _draw_solids_3d(ax3d, scene)
    # one legend for the figure: line styles and marker kinds
    from matplotlib.lines import Line2D

    handles: list[Any] = [Line2D([], [], ls=style, color=colour, label=label) for _, style, colour, label in lines]
    handles += [Line2D([], [], marker=MARKERS[k][0], color=MARKERS[k][1], ls="", label=MARKERS[k][2])
                for k in dict.fromkeys(m.kind for m in markers)]
    if reach_seen:
        handles.append(Line2D([], [], ls=":", color="gray", label="reach (wrist centre)"))
    if scene.fence:
        handles.append(Line2D([], [], ls="--", color="tab:red", label="safety boundary"))
    from matplotlib.patches import Patch

    for allowed, label in ((False, "keep-out object"), (True, "keep-out object the tool may enter")):
        if any(o.allowed == allowed for o in scene.solids):
            handles.append(Patch(facecolor=SOLID_COLOURS[allowed], alpha=0.4, label=label))
    if scene.arm:
        handles.append(Patch(facecolor=ARM_COLOUR, alpha=0.45, label="the arm (the check's capsules)"))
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
                 color="red" if any(m.kind in ("fail", "contact") for m in scene.markers) else "black")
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
    from ..paths import open_private

    try:
        with open_private(path, "wb") as fh:  # 0600, as every file written for the user
            fig.savefig(fh, format=fmt, metadata=metadata)
    except OSError as exc:
        raise BadInput(f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        plt.close(fig)
    return fmt
