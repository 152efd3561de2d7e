"""Links coloured by how close their root node is to wrinkling under the robot's weight."""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize, to_hex
from matplotlib.figure import Figure

from ..design import Design
from ..weight import Statics

#: The colour map of the moment ratio (green: far from wrinkling, red: at or beyond).
RATIO_CMAP = "RdYlGn_r"
#: The ratio drawn at the red end (1 = the wrinkling moment, beyond it clipped).
RATIO_MAX = 1.25


def ratio_norm() -> Normalize:
    """The ratio scale of the link colours and the colour bar: 0..RATIO_MAX."""
    return Normalize(0.0, RATIO_MAX, clip=True)


def link_ratios(design: Design, st: Statics) -> list[np.ndarray]:
    """Per configuration of ``design`` (in its order), the (n̄,) ratios M_j / M_w of its
    everted links j = 1..n̄: each link's root node's moment over the wrinkling moment.
    ``st`` must have a pressure (``st.node_ratio`` not None)."""
    ratio = st.node_ratio
    assert ratio is not None
    return [ratio[c.target, :c.n_bar] for c in design.configurations]


def ratio_color(ratio: float) -> tuple[float, float, float, float]:
    """The RGBA colour of a moment ratio on the scale (clipped at ``RATIO_MAX``)."""
    return colormaps[RATIO_CMAP](ratio_norm()(ratio))


def ratio_colorscale(n: int = 11) -> list[list[float | str]]:
    """The ratio scale as a plotly colorscale (``n`` stops from 0 to ``RATIO_MAX``)."""
    return [[float(t), to_hex(ratio_color(t * RATIO_MAX))] for t in np.linspace(0.0, 1.0, n)]


def ratio_label(st: Statics) -> str:
    """The colour bar's title."""
    return f"bending moment / wrinkling moment at {st.pressure:g} kPa (1 = wrinkles)"


def draw_moment_ratios(fig: Figure, design: Design, st: Statics) -> None:
    """Over every 3D axes of ``fig``: each everted link j of each configuration as a wide
    band in the colour of M_j / M_w (the moment about its root node over the wrinkling
    moment; gid ``moment-I-J``, I the target index, J the 1-based link), and one colour
    bar. ``st`` must have a pressure (``st.node_ratio`` not None)."""
    cmap, norm = colormaps[RATIO_CMAP], ratio_norm()
    axes = [ax for ax in fig.axes if ax.name == "3d"]
    ratios = link_ratios(design, st)
    for ax in axes:
        for c, r in zip(design.configurations, ratios, strict=True):
            q = np.asarray(c.nodes)
            for j in range(c.n_bar):
                seg = q[j:j + 2].T
                ax.plot(*seg, color=ratio_color(r[j]), linewidth=6.0,
                        alpha=0.55, solid_capstyle="butt", zorder=1,
                        gid=f"moment-{c.target}-{j + 1}")
    bar = fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes, shrink=0.6,
                       pad=0.02, extend="max")
    bar.set_label(ratio_label(st))
