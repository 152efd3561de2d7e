"""The comparison figure of a study with the original's stored runs (``study compare``).

One panel per task: for every algorithm, the pooled percentiles (0 = best of the pool) of
this study's runs (filled box) beside the original's (hatched box), best at the top.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from matplotlib.figure import Figure
from matplotlib.patches import Patch

from pymoo_sgr.plot.study import algorithm_color

__all__ = ["SIDE_NAMES", "comparison_boxplot"]

#: How the figure names the two sides.
SIDE_NAMES: Mapping[str, str] = {"study": "this study", "original": "original's stored runs"}


def comparison_boxplot(
    pooled: Sequence[Mapping[str, Any]],
    tasks: Sequence[tuple[str, str]],
    labels: Sequence[str],
    title: str | None = None,
) -> Figure:
    """Box plots of pooled percentiles per algorithm and side, one panel per task.

    ``pooled``: rows with ``task``, ``label`` (the algorithm as compared), ``algorithm``
    (its family, for the colour), ``side`` ("study" or "original") and ``percentile``;
    ``tasks``: (task key, panel title) in panel order; ``labels``: algorithms in box order.
    The original's box of a label is that of its family (its BBBC beside each of ours).
    """
    fig = Figure(figsize=(max(6.0, 1.3 * len(labels) + 2.0), 3.4 * len(tasks)),
                 layout="constrained")
    axes = fig.subplots(len(tasks), 1, squeeze=False)[:, 0]
    family = {r["label"]: r["algorithm"] for r in pooled}
    for ax, (key, panel) in zip(axes, tasks, strict=True):
        rows = [r for r in pooled if r["task"] == key]
        ticks, names = [], []
        for n, label in enumerate(labels):
            color = algorithm_color(family.get(label, label))
            for side, dx, hatch in (("study", -0.2, None), ("original", 0.2, "///")):
                # the original's runs of the algorithm family (its BBBC beside both of ours)
                want = label if side == "study" else family.get(label, label)
                values = [r["percentile"] for r in rows
                          if r["label"] == want and r["side"] == side]
                if not values:
                    continue
                box = ax.boxplot([values], positions=[n + dx], widths=0.34,
                                 patch_artist=True, showfliers=True,
                                 flierprops={"markersize": 2.5, "alpha": 0.5},
                                 medianprops={"color": "black"})
                patch = box["boxes"][0]
                patch.set_facecolor(color if hatch is None else "white")
                patch.set_edgecolor(color if hatch is not None else "black")
                patch.set_alpha(0.85)
                if hatch:
                    patch.set_hatch(hatch)
            ticks.append(n)
            names.append(label.replace(" (", "\n("))
        ax.set_xticks(ticks, names)
        ax.set_xlim(-0.6, len(labels) - 0.4)
        ax.set_ylim(103, -3)  # 0 = best of the pool, at the top
        ax.set_ylabel("pooled percentile\n(0 = best)")
        ax.set_title(panel, fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    fig.legend(handles=[Patch(facecolor="0.6", edgecolor="black", label=SIDE_NAMES["study"]),
                        Patch(facecolor="white", edgecolor="0.4", hatch="///",
                              label=SIDE_NAMES["original"])],
               loc="outside upper center", ncols=2, fontsize=8)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig
