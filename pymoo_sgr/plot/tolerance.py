"""The tolerance figure: how far a built design misses its targets (see
:func:`pymoo_sgr.tolerance`)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ..core.output_text import shown
from ..robustness import Tolerance
from . import _style
from .scene import PlotError


def plot_tolerance(result: Tolerance, *, figsize: tuple[float, float] = (11.0, 4.2),
                   fig: Figure | None = None) -> Figure:
    """Two panels: the IK of each target over the samples (histograms, cm; the design's
    own IK dashed), and the share of samples whose every target is within a given IK
    (the worst target's IK, as a cumulative curve) with τ and P(all within τ) marked.
    The title gives P(no collision). Returns the Figure (save with ``fig.savefig``)."""
    if not isinstance(result, Tolerance):
        raise PlotError(f"result: expected a Tolerance, got {type(result).__name__}")
    if fig is None:
        fig = Figure(figsize=figsize, layout="constrained")
    elif not isinstance(fig, Figure) or fig.axes:
        raise PlotError("fig: expected an empty matplotlib Figure")
    ax, cum = fig.subplots(1, 2)
    ik = result.ik
    lo, hi = float(ik.min()), float(ik.max())
    bins = np.linspace(lo, hi if hi > lo else lo + 1.0, 61)
    for i in range(ik.shape[1]):
        col = _style.config_color(i)
        ax.hist(ik[:, i], bins=bins, histtype="step", color=col, linewidth=1.4,
                label=f"T{i + 1}", gid=f"ik-{i}")
        ax.axvline(result.nominal_ik[i], color=col, linestyle="--", linewidth=0.8)
    ax.set_xlabel("IK (cm): distance of node ε to the orientation segment")
    ax.set_ylabel("samples")
    ax.set_title("IK per target (dashed: as designed)", fontsize="medium")
    ax.legend(fontsize="small", ncols=2 if ik.shape[1] > 4 else 1)
    worst = np.sort(ik.max(axis=1))
    share = np.arange(1, worst.size + 1) / worst.size
    cum.step(worst, share, where="post", color="black", gid="worst-ik")
    p = result.p_within()
    cum.axvline(result.tau, color=_style.INFEASIBLE_COLOR, linestyle=":", linewidth=1.2)
    cum.plot([result.tau], [p], "o", color=_style.INFEASIBLE_COLOR, gid="tau",
             label=f"τ = {result.tau:g} cm: P(all within τ) = {p:.3f}")
    cum.set_xlabel("worst target's IK (cm)")
    cum.set_ylabel("share of samples")
    cum.set_ylim(0.0, 1.02)
    cum.set_title("every target within …", fontsize="medium")
    cum.legend(fontsize="small", loc="lower right")
    fig.suptitle(f"{shown(result.task_name)}: {result.samples} samples, σ_L = "
                 f"{result.sigma_length:g} cm, σ_θ = {result.sigma_angle:g} deg; "
                 f"P(no collision) = {result.p_collision_free:.3f}"
                 + ("" if result.p_holds is None else
                    f"; P(holds its weight at {result.pressure:g} kPa) = "
                    f"{result.p_holds:.3f}"), parse_math=False)
    return fig
