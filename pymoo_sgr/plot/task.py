"""The task alone, for checking a task file before optimising."""

from __future__ import annotations

from collections.abc import Sequence

from matplotlib.figure import Figure

from ..core.output_text import shown
from ..task.model import Task
from .scene import PlotError, scene_figure


def plot_task(task: Task, *, views: Sequence[str] | str = ("iso", "top"),
              title: str | None = None, figsize: tuple[float, float] | None = None,
              fig: Figure | None = None) -> Figure:
    """The task in 3D views: numbered targets with approach arrow and orientation segment,
    obstacles, home base and its orientation, the floor (z_max) and upper z limit.

    Equal scaling, z down (cm). Returns the Figure (see :func:`plot_design`).
    """
    if not isinstance(task, Task):
        raise PlotError(f"task: expected a pymoo_sgr Task, got {type(task).__name__}")
    head = title or shown(task.name)
    sub = (f"{task.n_targets} targets, {len(task.obstacles)} obstacles, "
           f"n = {task.n_links} links of {task.length_bounds[0]:g}–{task.length_bounds[1]:g}"
           f" cm, z limits {task.z_limits[0]:g}..{task.z_limits[1]:g} cm")
    return scene_figure(task, (), views=views, title=f"{head}\n{sub}", figsize=figsize,
                        fig=fig)
