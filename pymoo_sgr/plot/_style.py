"""Colours and sizes shared by the matplotlib and plotly scene views."""

from __future__ import annotations

#: One colour per configuration / target (matplotlib's tab10), cycled.
PALETTE: tuple[str, ...] = (
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf",
)
OBSTACLE_COLOR = "#8c8c8c"
OBSTACLE_ALPHA = 0.35
HOME_COLOR = "black"
SEGMENT_STYLE = {"linestyle": "--", "linewidth": 1.0}
FLOOR_COLOR = "#b0b0b0"
INFEASIBLE_COLOR = "#d62728"
#: Arrows (approach direction, home base orientation) as a fraction of the scene size.
ARROW_FRACTION = 0.12


def config_color(i: int) -> str:
    """Colour of configuration / target ``i`` (0-based)."""
    return PALETTE[i % len(PALETTE)]
