"""Links coloured by how close their root node is to wrinkling under the robot's weight."""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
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


def draw_moment_ratios(fig: Figure, design: Design, st: Statics) -> None:
    """Over every 3D axes of ``fig``: each everted link j of each configuration as a wide
    band in the colour of M_j / M_w (the moment about its root node over the wrinkling
    moment; gid ``moment-I-J``, I the target index, J the 1-based link), and one colour
    bar. ``st`` must have a pressure (``st.node_ratio`` not None)."""
    ratio = st.node_ratio
    assert ratio is not None
    cmap, norm = colormaps[RATIO_CMAP], ratio_norm()
    axes = [ax for ax in fig.axes if ax.name == "3d"]
    for ax in axes:
        for c in design.configurations:
            q = np.asarray(c.nodes)
            for j in range(c.n_bar):
                seg = q[j:j + 2].T
                ax.plot(*seg, color=cmap(norm(ratio[c.target, j])), linewidth=6.0,
                        alpha=0.55, solid_capstyle="butt", zorder=1,
                        gid=f"moment-{c.target}-{j + 1}")
    bar = fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes, shrink=0.6,
                       pad=0.02, extend="max")
    bar.set_label(f"bending moment / wrinkling moment at {st.pressure:g} kPa "
                  "(1 = wrinkles)")
