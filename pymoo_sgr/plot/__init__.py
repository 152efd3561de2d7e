"""Pictures of tasks, designs and runs (matplotlib, headless-safe; plotly optional).

Every function returns a :class:`matplotlib.figure.Figure` (not registered with pyplot);
save it as PNG, SVG or PDF with ``fig.savefig(path)``. Units: cm; z points down.
"""

from .convergence import plot_convergence, read_log
from .design import design_caption, design_png, plot_design
from .html import design_html, scene_plotly
from .scene import VIEWS, PlotError, drawn_nodes, target_segments
from .task import plot_task
from .tolerance import plot_tolerance

__all__ = [
    "VIEWS",
    "PlotError",
    "design_caption",
    "design_html",
    "design_png",
    "drawn_nodes",
    "plot_convergence",
    "plot_design",
    "plot_task",
    "plot_tolerance",
    "read_log",
    "scene_plotly",
    "target_segments",
]
