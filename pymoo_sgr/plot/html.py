"""An interactive 3D view of the same scene with plotly (the optional ``html`` extra)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.colors import to_hex

from ..core.output_text import html_text, shown
from ..design import Design
from ..model.geometry import approach_direction
from ..task.model import Cylinder, Task
from . import _style
from .design import design_caption
from .scene import (
    PlotError,
    arrow_length,
    configuration_label,
    drawn_nodes,
    scene_bounds,
    target_segments,
)
from .statics import RATIO_MAX, link_ratios, ratio_color, ratio_colorscale, ratio_label


def _plotly() -> Any:
    try:
        import plotly.graph_objects as go
    except ImportError:
        raise PlotError('the HTML view needs plotly: pip install "pymoo-sgr[html]"') from None
    return go


def _cylinder_mesh(go: Any, cyl: Cylinder, name: str, first: bool, n: int = 36) -> Any:
    """A closed cylinder (side and both caps) as one Mesh3d."""
    z_top, z_base = cyl.z_range
    th = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    cx, cy = cyl.x + cyl.radius * np.cos(th), cyl.y + cyl.radius * np.sin(th)
    x = np.concatenate([cx, cx, [cyl.x, cyl.x]])
    y = np.concatenate([cy, cy, [cyl.y, cyl.y]])
    z = np.concatenate([np.full(n, z_top), np.full(n, z_base), [z_top, z_base]])
    k = np.arange(n)
    k1 = (k + 1) % n
    tri = np.concatenate([
        np.stack([k, k1, n + k], axis=1), np.stack([k1, n + k1, n + k], axis=1),  # side
        np.stack([np.full(n, 2 * n), k1, k], axis=1),  # top cap
        np.stack([np.full(n, 2 * n + 1), n + k, n + k1], axis=1),  # bottom cap
    ])
    return go.Mesh3d(x=x, y=y, z=z, i=tri[:, 0], j=tri[:, 1], k=tri[:, 2], name=name,
                     color=_style.OBSTACLE_COLOR, opacity=0.45, flatshading=True,
                     legendgroup="obstacles", showlegend=first)


def _moment_traces(go: Any, design: Design) -> list[Any]:
    """Each everted link j of configuration I as a wide band in the colour of its root
    node's moment ratio (name ``"moment ratio I-J"``, 1-based), and the root nodes as
    markers on the same scale carrying the colour bar (name ``"moment ratios"``); its
    legend entry toggles them all."""
    st = design.statics()
    group = "moment ratios"
    bands, roots, values, labels = [], [], [], []
    for c, ratios in zip(design.configurations, link_ratios(design, st), strict=True):
        q = drawn_nodes(c)
        for j, r in enumerate(ratios):
            label = f"T{c.target + 1} link {j + 1}: bending / wrinkling moment {r:.2f}"
            xs, ys, zs = q[j:j + 2].T
            bands.append(go.Scatter3d(
                x=xs, y=ys, z=zs, mode="lines", name=f"moment ratio {c.target + 1}-{j + 1}",
                legendgroup=group, showlegend=False, opacity=0.5, hoverinfo="text",
                hovertext=label, line={"color": to_hex(ratio_color(r)), "width": 16}))
            roots.append(q[j])
            values.append(float(r))
            labels.append(label)
    xs, ys, zs = np.reshape(roots, (-1, 3)).T
    bar = go.Scatter3d(
        x=xs, y=ys, z=zs, mode="markers", name=group, legendgroup=group, hoverinfo="text",
        hovertext=labels, marker={"size": 5, "color": values, "cmin": 0.0, "cmax": RATIO_MAX,
                                  "colorscale": ratio_colorscale(), "showscale": True,
                                  "colorbar": {"title": {"text": ratio_label(st),
                                                         "side": "right"},
                                               "x": 0.0, "xanchor": "left", "len": 0.6}})
    return [*bands, bar]


def scene_plotly(design_or_task: Design | Task) -> Any:
    """The scene as a plotly Figure: obstacles, floor, home base, targets with approach
    cone and orientation segment, and one trace per configuration (name
    ``"configuration I"``, 1-based). When a design's task gives a ``pressure``, each
    everted link is also banded in the colour of its root node's bending moment over the
    wrinkling moment (the scale of the matplotlib picture), with a colour bar. Equal
    aspect (``aspectmode="data"``), z (and y) reversed as in the matplotlib views (see
    ``pymoo_sgr.plot.scene``), cm.
    """
    go = _plotly()
    if isinstance(design_or_task, Design):
        task, configs = design_or_task.task, design_or_task.configurations
        title = "<br>".join(map(html_text, design_caption(design_or_task).split("\n")))
    elif isinstance(design_or_task, Task):
        task, configs, title = design_or_task, (), html_text(shown(design_or_task.name))
    else:
        raise PlotError("design_or_task: expected a pymoo_sgr Design or Task, got "
                        f"{type(design_or_task).__name__}")
    bounds = scene_bounds(task, configs)
    arrow = arrow_length(bounds)
    traces = [_cylinder_mesh(go, o, f"obstacle {k + 1}", k == 0)
              for k, o in enumerate(task.obstacles)]
    (x0, y0, _), (x1, y1, _) = bounds
    traces.append(go.Surface(x=[x0, x1], y=[y0, y1], z=np.full((2, 2), task.z_limits[1]),
                             name="floor", showscale=False, opacity=0.15, hoverinfo="name",
                             colorscale=[[0, _style.FLOOR_COLOR], [1, _style.FLOOR_COLOR]]))
    home = np.asarray(task.home_base.position, dtype=float)
    u_h = approach_direction(task.home_base.orientation)
    traces.append(go.Scatter3d(x=[home[0]], y=[home[1]], z=[home[2]], mode="markers",
                               name="home base", marker={"symbol": "square", "size": 5,
                                                         "color": _style.HOME_COLOR}))
    traces.append(go.Cone(x=[home[0]], y=[home[1]], z=[home[2]], u=[u_h[0]], v=[u_h[1]],
                          w=[u_h[2]], anchor="tail", sizemode="absolute", sizeref=arrow / 3,
                          showscale=False, name="home orientation", hoverinfo="name",
                          colorscale=[[0, _style.HOME_COLOR], [1, _style.HOME_COLOR]]))
    for i, (target, (t, b)) in enumerate(zip(task.targets, target_segments(task, configs),
                                             strict=True)):
        col = _style.config_color(i)
        u = approach_direction(target.orientation)
        traces.append(go.Scatter3d(x=[t[0]], y=[t[1]], z=[t[2]], mode="markers+text",
                                   text=[f"T{i + 1}"], name=f"target {i + 1}",
                                   marker={"symbol": "diamond", "size": 6, "color": col}))
        traces.append(go.Scatter3d(x=[t[0], b[0]], y=[t[1], b[1]], z=[t[2], b[2]],
                                   mode="lines", name=f"orientation segment {i + 1}",
                                   line={"color": col, "dash": "dash", "width": 3}))
        traces.append(go.Cone(x=[t[0]], y=[t[1]], z=[t[2]], u=[u[0]], v=[u[1]], w=[u[2]],
                              anchor="tip", sizemode="absolute", sizeref=arrow / 3,
                              showscale=False, name=f"approach {i + 1}", hoverinfo="name",
                              colorscale=[[0, col], [1, col]]))
    for c in configs:
        xs, ys, zs = drawn_nodes(c).T
        traces.append(go.Scatter3d(
            x=xs, y=ys, z=zs, mode="lines+markers", name=f"configuration {c.target + 1}",
            hovertext=configuration_label(c), line={"color": _style.config_color(c.target),
                                                    "width": 6},
            marker={"size": 3, "color": _style.config_color(c.target)}))
    if isinstance(design_or_task, Design) and task.checks_wrinkling:
        traces += _moment_traces(go, design_or_task)
    axis = {"x": "x (cm)", "y": "y (cm)", "z": "z (cm, down)"}
    scene = {f"{a}axis": {"title": {"text": t}} for a, t in axis.items()}
    scene["yaxis"]["autorange"] = "reversed"
    scene["zaxis"]["autorange"] = "reversed"
    scene["aspectmode"] = "data"
    scene["camera"] = {"eye": {"x": -1.4, "y": 1.4, "z": 0.9}}
    return go.Figure(data=traces, layout={"title": {"text": title}, "scene": scene,
                                          "margin": {"l": 0, "r": 0, "t": 60, "b": 0}})


def design_html(design_or_task: Design | Task, path: str | Path | None = None, *,
                include_plotlyjs: str | bool = True) -> str:
    """A standalone HTML page with the interactive 3D scene; written to ``path`` if given.

    By default plotly.js is embedded (``include_plotlyjs=True``): the file, about 5 MB,
    opens in any browser without a network connection. ``include_plotlyjs="cdn"`` keeps
    it small (tens of kB) but loads plotly.js from the internet when the page is opened.
    Requires plotly (``pip install "pymoo-sgr[html]"``). Returns the HTML text.
    """
    fig = scene_plotly(design_or_task)
    html = fig.to_html(full_html=True, include_plotlyjs=include_plotlyjs)
    if path is not None:
        from pymoo_sgr.core._atomic import write_text_atomic

        write_text_atomic(path, html)  # the old file, or the whole new one
    return html
