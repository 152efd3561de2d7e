"""Drawing primitives of the task scene in 3D matplotlib axes, shared by every scene view.

Frame: the task frame (cm), right-handed with **z pointing down**. The axes show it
without mirroring: the z axis is inverted (the floor at the bottom) and so is the y axis
(x, −y, −z is a rotation of x, y, z, so a left-right swap never creeps into the picture).
Every artist gets a ``gid`` (``"obstacle-K"``, ``"target-I"``, ``"segment-I"``,
``"approach-I"``, ``"label-I"``, ``"home"``, ``"home-orientation"``, ``"configuration-I"``,
``"floor"``, ``"z-limit"``, ``"view-name"``; 0-based) so that callers and tests can find it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import MaxNLocator

from ..core.errors import SGRError
from ..design import Configuration
from ..model.geometry import approach_direction, orientation_segments
from ..task.model import Cylinder, HomeBase, Task
from . import _style

#: Named camera views: (elevation, azimuth) in degrees for ``Axes3D.view_init``.
VIEWS: dict[str, tuple[float, float]] = {
    "iso": (30.0, -60.0),
    "top": (90.0, -90.0),
    "front": (0.0, -90.0),
    "side": (0.0, 0.0),
}
#: The axis each flat view looks along (its ticks are hidden).
_LINE_OF_SIGHT = {"top": "z", "front": "y", "side": "x"}
#: The plane a flat view shows, written after its name in the picture.
_PLANE = {"top": "x–y", "front": "x–z", "side": "y–z"}


class PlotError(SGRError, ValueError):
    """A bad argument to a plotting function."""


def check_views(views: Sequence[str] | str) -> tuple[str, ...]:
    """The view names as a tuple; raises PlotError for an unknown or empty selection."""
    if isinstance(views, str):
        views = (views,)
    views = tuple(views)
    if not views:
        raise PlotError(f"views: expected at least one of {sorted(VIEWS)}, got none")
    for v in views:
        if v not in VIEWS:
            raise PlotError(f"views: unknown view {v!r}; expected one of {sorted(VIEWS)}")
    return views


def drawn_nodes(config: Configuration) -> np.ndarray:
    """The nodes that are drawn, (n̄+1, 3) cm: q_1 .. q_{n̄+1}; folded links are left out.

    The last segment is the partially everted link n̄, of length l_n̄ (``config.l_cut``).
    """
    return np.asarray(config.nodes, dtype=float)[: config.n_bar + 1]


def target_segments(task: Task,
                    configurations: Sequence[Configuration] | None = None) -> np.ndarray:
    """Orientation segments (|t|, 2, 3) cm: rows (target, far end b_i).

    Taken from the configurations of a design when given, else computed from the task with
    :func:`pymoo_sgr.model.geometry.orientation_segments` (the same function SGRProblem uses).
    """
    if configurations:
        return np.stack([np.asarray(c.segment, dtype=float) for c in configurations])
    ends = orientation_segments(task)
    starts = np.array([t.position for t in task.targets], dtype=float).reshape(-1, 3)
    return np.stack([starts, ends], axis=1)


#: The farthest point (cm from the origin) a picture draws: matplotlib's 3D projection
#: squares the coordinates, and beyond about 1e150 it overflows (a singular matrix).
MAX_DRAWN = 1e15


def scene_bounds(task: Task, configurations: Sequence[Configuration] = (),
                 pad: float = 0.05) -> np.ndarray:
    """(2, 3) lower / upper corner (cm) holding the whole scene, padded by ``pad``·size.

    Includes the home base, targets, orientation segments, obstacles, drawn nodes and the
    z limits (the floor).

    Raises:
        PlotError: if the scene reaches farther than :data:`MAX_DRAWN` cm (possible only
            with raised limits): no picture can show it.
    """
    pts = [np.asarray(task.home_base.position, dtype=float)[None]]
    pts.append(target_segments(task, configurations).reshape(-1, 3))
    for o in task.obstacles:
        z0, z1 = o.z_range
        pts.append(np.array([[o.x - o.radius, o.y - o.radius, z0],
                             [o.x + o.radius, o.y + o.radius, z1]]))
    pts.extend(drawn_nodes(c) for c in configurations)
    allp = np.concatenate(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    lo[2], hi[2] = min(lo[2], task.z_limits[0]), max(hi[2], task.z_limits[1])
    with np.errstate(over="ignore", invalid="ignore"):
        far = float(np.max(np.abs(allp), initial=0.0))
        margin = pad * float(np.max(hi - lo)) if np.max(hi - lo) > 0 else 1.0
    if not (np.isfinite(far) and far <= MAX_DRAWN and np.isfinite(margin)):
        raise PlotError(f"the scene reaches {far:g} cm from the origin; a picture can show at "
                        f"most {MAX_DRAWN:g} cm")
    return np.stack([lo - margin, hi + margin])


def arrow_length(bounds: np.ndarray) -> float:
    """Length (cm) of direction arrows in a scene with these bounds."""
    return _style.ARROW_FRACTION * float(np.max(bounds[1] - bounds[0]))


def setup_axes(ax: Axes, bounds: np.ndarray, view: str = "iso") -> None:
    """Limits, equal scaling (box aspect = data ranges), inverted y and z, cm labels, view."""
    if view not in VIEWS:
        raise PlotError(f"view: unknown view {view!r}; expected one of {sorted(VIEWS)}")
    elev, azim = VIEWS[view]
    lo, hi = bounds
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(hi[1], lo[1])  # inverted: see the module docstring
    ax.set_zlim(hi[2], lo[2])  # inverted: z points down, the floor at the bottom
    flat = _LINE_OF_SIGHT.get(view)  # the axis along the line of sight of a flat view
    ax.set_box_aspect(tuple(hi - lo), zoom=1.0 if flat is None else 1.2)
    ax.set_proj_type("ortho")
    ax.view_init(elev=elev, azim=azim)
    for axis, name in zip((ax.xaxis, ax.yaxis, ax.zaxis), "xyz", strict=True):
        if name == flat:
            axis.set_ticks([])
            axis.set_label_text("")
        else:
            axis.set_label_text(f"{name} (cm{', down' if name == 'z' else ''})")
            # few round ticks, so that labels such as "100" "125" "150" do not run together
            axis.set_major_locator(MaxNLocator(nbins=4, steps=[1, 2, 2.5, 5, 10]))
    name = f"{view} ({_PLANE[view]})" if view in _PLANE else view
    ax.text2D(0.0, 0.0, name, transform=ax.transAxes, fontsize="medium", va="bottom",
              gid="view-name")


def draw_cylinder(ax: Axes, cyl: Cylinder, *, gid: str | None = None, n: int = 36,
                  color: str = _style.OBSTACLE_COLOR,
                  alpha: float = _style.OBSTACLE_ALPHA) -> list:
    """A vertical cylinder as a side surface, two caps and two rims; returns the artists."""
    z_top, z_base = cyl.z_range
    th = np.linspace(0.0, 2.0 * np.pi, n)
    cx, cy = cyl.x + cyl.radius * np.cos(th), cyl.y + cyl.radius * np.sin(th)
    kw = {"color": color, "alpha": alpha, "linewidth": 0, "edgecolor": "none",
          "antialiased": False, "shade": True}
    side = ax.plot_surface(np.stack([cx, cx]), np.stack([cy, cy]),
                           np.stack([np.full(n, z_top), np.full(n, z_base)]), **kw)
    rr = np.array([0.0, cyl.radius])[:, None]
    caps = [ax.plot_surface(cyl.x + rr * np.cos(th), cyl.y + rr * np.sin(th),
                            np.full((2, n), z), **kw) for z in (z_top, z_base)]
    rims = [ax.plot(cx, cy, np.full(n, z), color=color, linewidth=0.8)[0]
            for z in (z_top, z_base)]
    artists = [side, *caps, *rims]
    for a in artists:
        a.set_gid(gid)
    return artists


def draw_obstacles(ax: Axes, task: Task) -> list:
    """Every obstacle of the task (gids ``obstacle-K``) and, when the task keeps a
    collision margin d (body radius + clearance), the grown cylinder the collision checks
    use as dotted rims and edges (gids ``margin-K``)."""
    artists = [a for k, o in enumerate(task.obstacles)
               for a in draw_cylinder(ax, o, gid=f"obstacle-{k}")]
    d = task.collision_margin
    if d:
        th = np.linspace(0.0, 2.0 * np.pi, 36)
        for k, o in enumerate(task.obstacles):
            z_top, z_base = o.z_range
            cx, cy = o.x + (o.radius + d) * np.cos(th), o.y + (o.radius + d) * np.sin(th)
            for z in (z_top - d, z_base + d):
                line, = ax.plot(cx, cy, np.full(th.size, z), color=_style.OBSTACLE_COLOR,
                                linestyle=":", linewidth=0.8, gid=f"margin-{k}")
                artists.append(line)
    return artists


def draw_targets(ax: Axes, task: Task, segments: np.ndarray, arrow: float, *,
                 numbered: bool = True, order: Sequence[int] | None = None) -> None:
    """Targets as stars with their approach direction u (an arrow ending at the target)
    and orientation segment (dashed, target to far end b); each in its target's colour.
    ``order`` (0-based target indices in visiting order) adds each target's place in it
    to its label ("T3 · visit 1")."""
    visit = {int(i): k for k, i in enumerate(order, start=1)} if order is not None else {}
    for i, target in enumerate(task.targets):
        col = _style.config_color(i)
        t, b = segments[i]
        ax.plot(*np.stack([t, b]).T, color=col, gid=f"segment-{i}", **_style.SEGMENT_STYLE)
        u = approach_direction(target.orientation)
        ax.quiver(*t, *u, length=arrow, normalize=True, pivot="tip", color=col,
                  arrow_length_ratio=0.35, linewidth=1.5).set_gid(f"approach-{i}")
        ax.scatter(*t, marker="*", s=160, color=col, edgecolors="black", linewidths=0.6,
                   depthshade=False, gid=f"target-{i}")
        if numbered:
            text = f"  T{i + 1}" + (f" · visit {visit[i]}" if i in visit else "")
            ax.text(*t, text, color=col, fontsize="small", fontweight="bold",
                    gid=f"label-{i}")


def draw_home(ax: Axes, home: HomeBase, arrow: float) -> None:
    """The home base: a square and an arrow along its orientation R_0·e_z."""
    p = np.asarray(home.position, dtype=float)
    ax.scatter(*p, marker="s", s=60, color=_style.HOME_COLOR, depthshade=False, gid="home")
    u = approach_direction(home.orientation)
    ax.quiver(*p, *u, length=arrow, normalize=True, color=_style.HOME_COLOR,
              arrow_length_ratio=0.35, linewidth=1.5).set_gid("home-orientation")


def draw_floor(ax: Axes, task: Task, bounds: np.ndarray) -> None:
    """The floor z = z_max (a light plane) and the upper z limit (a dotted outline)."""
    (x0, y0, _), (x1, y1, _) = bounds
    zmin, zmax = task.z_limits
    xx, yy = np.meshgrid([x0, x1], [y0, y1])
    ax.plot_surface(xx, yy, np.full_like(xx, zmax), color=_style.FLOOR_COLOR, alpha=0.12,
                    linewidth=0, shade=False, gid="floor")
    ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], np.full(5, zmin),
            color=_style.FLOOR_COLOR, linestyle=":", linewidth=0.8, gid="z-limit")


def draw_configuration(ax: Axes, config: Configuration, *, color: str,
                       label: str | None = None, joint_numbers: bool = False):
    """One configuration: its everted links as a polyline with the nodes marked.

    Folded links (after n̄) are not drawn; link n̄ ends at its everted length l_n̄.
    ``joint_numbers``: write each everted joint's number (1 at the home base) beside its
    node (gid ``joint-I-J``, J 1-based). Returns the Line3D (gid ``configuration-I``,
    I = the target index).
    """
    nodes = drawn_nodes(config)
    xs, ys, zs = nodes.T
    (line,) = ax.plot(xs, ys, zs, "-o", color=color, linewidth=2.2, markersize=4,
                      markeredgecolor="black", markeredgewidth=0.4, label=label,
                      gid=f"configuration-{config.target}")
    if joint_numbers:
        for j, p in enumerate(nodes[:-1]):  # joints 1..n̄; the last node is the tip
            ax.text(*p, f" {j + 1}", color=color, fontsize="x-small", va="bottom",
                    gid=f"joint-{config.target}-{j + 1}")
    return line


def draw_scene(ax: Axes, task: Task, configurations: Sequence[Configuration] = (), *,
               view: str = "iso", bounds: np.ndarray | None = None,
               numbered: bool = True, order: Sequence[int] | None = None,
               joint_numbers: bool = False) -> list:
    """The whole scene in one 3D axes; returns the configurations' Line3D artists.
    ``order``: the visiting order to number the targets by (see ``draw_targets``);
    ``joint_numbers``: number each everted joint (see ``draw_configuration``)."""
    configurations = tuple(configurations)
    if bounds is None:
        bounds = scene_bounds(task, configurations)
    arrow = arrow_length(bounds)
    draw_floor(ax, task, bounds)
    draw_obstacles(ax, task)
    draw_home(ax, task.home_base, arrow)
    draw_targets(ax, task, target_segments(task, configurations), arrow, numbered=numbered,
                 order=order)
    lines = [draw_configuration(ax, c, color=_style.config_color(c.target),
                                label=configuration_label(c), joint_numbers=joint_numbers)
             for c in configurations]
    setup_axes(ax, bounds, view)
    return lines


def configuration_label(config: Configuration) -> str:
    """Legend text of a configuration: target, ε, n̄ and l_n̄ (cm), how far the tip ends
    from the target (cm) and the approach error (degrees)."""
    text = (f"target {config.target + 1}: ε={config.eps}, n̄={config.n_bar}, "
            f"l_n̄={config.l_cut:.1f} cm, tip {config.tip_distance:.2f} cm / "
            f"{config.approach_error:.1f}° off")
    if not config.reached:
        text += ", unreachable"
    if not config.feasible:
        text += ", infeasible"
    return text


def scene_figure(task: Task, configurations: Sequence[Configuration] = (), *,
                 views: Sequence[str] | str = ("iso", "top"), title: str | None = None,
                 figsize: tuple[float, float] | None = None, fig: Figure | None = None,
                 numbered: bool = True, order: Sequence[int] | None = None,
                 joint_numbers: bool = False) -> Figure:
    """One 3D axes per view, side by side, sharing the bounds; a legend below them.

    ``fig``: draw into this (empty) figure, e.g. ``plt.figure()`` for an interactive
    window; by default a new :class:`matplotlib.figure.Figure` not managed by pyplot.
    ``order``: number the targets in this visiting order (0-based indices).
    """
    views = check_views(views)
    configurations = tuple(configurations)
    if figsize is None:
        figsize = (5.5 * len(views), 6.0)
    if fig is None:
        fig = Figure(figsize=figsize, layout="constrained")
    elif not isinstance(fig, Figure):
        raise PlotError(f"fig: expected a matplotlib Figure, got {type(fig).__name__}")
    elif fig.axes:
        raise PlotError("fig: expected an empty figure, it already has axes")
    bounds = scene_bounds(task, configurations)
    for k, view in enumerate(views):
        ax = fig.add_subplot(1, len(views), k + 1, projection="3d")
        draw_scene(ax, task, configurations, view=view, bounds=bounds, numbered=numbered,
                   order=order, joint_numbers=joint_numbers)
    fig.legend(handles=legend_handles(task, configurations), loc="outside lower center",
               ncols=min(3, len(task.targets) + 2), fontsize="small", frameon=False)
    if title:
        fig.suptitle(title, parse_math=False)  # a task's name is shown as written ($ too)
    if numbered:
        declutter_labels(fig)
    return fig


def _renderer(fig: Figure):
    """A renderer of ``fig`` after laying it out (the figure drawn once, nothing shown)."""
    fig.draw_without_rendering()
    return fig.canvas.get_renderer() if hasattr(fig.canvas, "get_renderer") else \
        fig._get_renderer()


def text_box(text, renderer):
    """The display box of a text of a (3D) axes as last drawn: a 3D text is measured at
    its projected position (matplotlib's own extent of a 3D text ignores the projection)."""
    from matplotlib.text import Text
    from mpl_toolkits.mplot3d import proj3d
    from mpl_toolkits.mplot3d.art3d import Text3D

    if not isinstance(text, Text3D):
        return text.get_window_extent(renderer)
    x, y, _ = proj3d.proj_transform(*text.get_position_3d(), text.axes.M)
    flat = Text(float(x), float(y), text.get_text(), fontproperties=text.get_fontproperties(),
                horizontalalignment=text.get_horizontalalignment(),
                verticalalignment=text.get_verticalalignment(),
                transform=text.get_transform())
    flat.set_figure(text.figure)
    return flat.get_window_extent(renderer)


def axes_texts(ax: Axes) -> tuple[list, list]:
    """(the visible tick labels, the target labels) of a scene axes."""
    ticks = [t for axis in (ax.xaxis, ax.yaxis, ax.zaxis) for t in axis.get_ticklabels()
             if t.get_visible() and t.get_text()]
    labels = [t for t in ax.texts if str(t.get_gid()).startswith("label-")]
    return ticks, labels


def declutter_labels(fig: Figure, rounds: int = 3) -> None:
    """Move target labels that would overlap a tick label or another target label (in a
    flat view, targets in line with the eye share a spot) up or down by whole lines, so
    that every label can be read at the figure's size."""
    from matplotlib.transforms import ScaledTranslation

    for _ in range(rounds):
        renderer = _renderer(fig)
        moved = False
        for ax in fig.axes:
            if not hasattr(ax, "zaxis"):
                continue
            ticks, labels = axes_texts(ax)
            placed = [text_box(t, renderer) for t in ticks]
            for t in labels:
                box = text_box(t, renderer)
                step = box.height / fig.dpi  # one line, inches
                base = t.get_transform()
                k = 0
                for k in (0, -1, 1, -2, 2, -3, 3, -4, 4, -5, 5, -6, 6):
                    shifted = box.translated(0, k * box.height)
                    if not any(shifted.overlaps(b) for b in placed):
                        break
                if k:
                    t.set_transform(base + ScaledTranslation(0, k * step, fig.dpi_scale_trans))
                    moved = True
                placed.append(box.translated(0, k * box.height))
        if not moved:
            return


def legend_handles(task: Task, configurations: Sequence[Configuration] = ()) -> list:
    """Proxy artists for the legend: home base, obstacles, each target / configuration."""
    handles = [
        Line2D([], [], marker="s", color=_style.HOME_COLOR, linestyle="none",
               label="home base (arrow: orientation)"),
        Patch(facecolor=_style.OBSTACLE_COLOR, alpha=0.6, label="obstacles"),
    ]
    by_target = {c.target: c for c in configurations}
    if by_target:
        handles.append(Line2D([], [], marker="*", markersize=11, color="white",
                              markeredgecolor="black", linestyle="--", linewidth=1.0,
                              label="target (arrow: approach, dashed: orientation segment)"))
    for i, target in enumerate(task.targets):
        col = _style.config_color(i)
        if i in by_target:
            handles.append(Line2D([], [], color=col, marker="o", markersize=4, linewidth=2.2,
                                  markeredgecolor="black", markeredgewidth=0.4,
                                  label=configuration_label(by_target[i])))
        else:
            pos = ", ".join(f"{v:g}" for v in target.position)
            rot = ", ".join(f"{v:g}" for v in target.orientation)
            handles.append(Line2D([], [], marker="*", markersize=11, color=col,
                                  markeredgecolor="black", linestyle="--", linewidth=1.0,
                                  label=f"T{i + 1} ({pos}) cm, ({rot}) deg"))
    return handles
