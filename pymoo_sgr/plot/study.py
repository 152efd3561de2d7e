"""Study figures: global-rank box plots and the critical-difference diagram.

matplotlib only, no pyplot state: every function builds and returns a
:class:`matplotlib.figure.Figure` (save it with ``fig.savefig("x.png")``; works headless).
Rank tables are sequences of mappings with at least ``task_key``, ``algorithm``,
``setting_id`` and ``rank`` (as :func:`pymoo_sgr.study.analysis.global_ranks` returns).
Rank axes put rank 1 (the best) at the top; the critical-difference axis puts it on the left.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from numpy.typing import ArrayLike

from pymoo_sgr.algorithms.registry import ALGORITHM_REGISTRY
from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.names import algorithm_order
from pymoo_sgr.core.output_text import shown

__all__ = [
    "ALGORITHM_COLORS",
    "StudyPlotError",
    "algorithm_color",
    "critical_difference_diagram",
    "rank_boxplot_by_algorithm",
    "rank_boxplot_by_setting",
]

#: Colours of the paper's algorithms (their registrations' ``colour``); others take their
#: registration's colour, else the remaining tab10 colours in turn.
ALGORITHM_COLORS: Mapping[str, str] = {e.name: e.colour for e in ALGORITHM_REGISTRY.builtins()
                                       if e.colour}
_OTHER_COLORS = ("tab:purple", "tab:brown", "tab:pink", "tab:gray", "tab:olive", "tab:cyan")


class StudyPlotError(SGRError, ValueError):
    """Bad input to a study figure (no rows for the task, mismatched lengths, bad CD)."""


def algorithm_color(name: str, others: Sequence[str] = ()) -> str:
    """The colour of algorithm ``name``; unknown ones by their position in ``others``."""
    if name in ALGORITHM_COLORS:
        return ALGORITHM_COLORS[name]
    entry = ALGORITHM_REGISTRY.get(name)
    if entry is not None and entry.colour:
        return entry.colour
    extra = [a for a in dict.fromkeys(others) if a not in ALGORITHM_COLORS]
    n = extra.index(name) if name in extra else 0
    return _OTHER_COLORS[n % len(_OTHER_COLORS)]


def _task_rows(ranks_table: Sequence[Mapping[str, Any]], task: str) -> list[Mapping[str, Any]]:
    rows = [r for r in ranks_table if r["task_key"] == task]
    if not rows:
        have = sorted({str(r["task_key"]) for r in ranks_table})
        raise StudyPlotError(f"task {task!r}: no ranked runs (tasks in the table: {have})")
    return rows


def _boxes(ax: Any, data: list[list[float]], colors: list[str], labels: list[str]) -> None:
    bp = ax.boxplot(data, patch_artist=True, widths=0.6,
                    medianprops={"color": "black"}, flierprops={"markersize": 3})
    for patch, c in zip(bp["boxes"], colors, strict=True):
        patch.set_facecolor(c)
        patch.set_alpha(0.75)
    ax.set_xticks(range(1, len(labels) + 1))
    ax.set_xticklabels(labels)
    ax.invert_yaxis()
    ax.grid(axis="y", alpha=0.3)


def rank_boxplot_by_algorithm(
    ranks_table: Sequence[Mapping[str, Any]], task: str, *, title: str | None = None
) -> Figure:
    """The paper's rank figure: one box of global ranks per algorithm (GA, PSO, DE, BBBC).

    ``task``: a task key; y = global rank within the task, 1 = best at the top.
    """
    rows = _task_rows(ranks_table, task)
    algs = algorithm_order([r["algorithm"] for r in rows])
    data = [[float(r["rank"]) for r in rows if r["algorithm"] == a] for a in algs]
    fig = Figure(figsize=(6.0, 4.5), layout="constrained")
    ax = fig.add_subplot()
    _boxes(ax, data, [algorithm_color(a, algs) for a in algs],
           [f"{a}\n(n = {len(d)})" for a, d in zip(algs, data, strict=True)])
    total = max(int(r.get("total", 0) or 0) for r in rows) or len(rows)
    ax.set_ylabel(f"global rank of the run's best design (1 = best, of {total})")
    ax.set_title(title or f"task {shown(task)}: global ranks per algorithm", parse_math=False)
    return fig


def rank_boxplot_by_setting(
    ranks_table: Sequence[Mapping[str, Any]], task: str, *, title: str | None = None
) -> Figure:
    """One box of global ranks per setting (x = setting id), coloured by algorithm."""
    rows = _task_rows(ranks_table, task)
    sids = sorted({int(r["setting_id"]) for r in rows})
    alg_of = {int(r["setting_id"]): r["algorithm"] for r in rows}
    algs = algorithm_order([alg_of[s] for s in sids])
    data = [[float(r["rank"]) for r in rows if int(r["setting_id"]) == s] for s in sids]
    fig = Figure(figsize=(max(6.0, 0.2 * len(sids) + 2.0), 4.5), layout="constrained")
    ax = fig.add_subplot()
    _boxes(ax, data, [algorithm_color(alg_of[s], algs) for s in sids], [str(s) for s in sids])
    if len(sids) > 30:
        for lab in ax.get_xticklabels():
            lab.set_fontsize(7)
            lab.set_rotation(90)
    ax.set_xlabel("setting id")
    total = max(int(r.get("total", 0) or 0) for r in rows) or len(rows)
    ax.set_ylabel(f"global rank (1 = best, of {total})")
    ax.set_title(title or f"task {shown(task)}: global ranks per setting", parse_math=False)
    ax.legend(handles=[Patch(facecolor=algorithm_color(a, algs), alpha=0.75, label=a)
                       for a in algs], loc="best", fontsize=8)
    return fig


def _cliques(r_sorted: np.ndarray, cd: float) -> list[tuple[int, int]]:
    """Maximal runs (i, j) of sorted mean ranks with r_j − r_i <= cd (not significant)."""
    out: list[tuple[int, int]] = []
    last = -1
    for i in range(r_sorted.size):
        j = int(np.searchsorted(r_sorted, r_sorted[i] + cd, side="right")) - 1
        if j > i and j > last:
            out.append((i, j))
            last = j
    return out


def _lanes(bars: list[tuple[float, float]], gap: float) -> list[int]:
    ends: list[float] = []
    lane_of = []
    for a, b in bars:
        for n, e in enumerate(ends):
            if a > e + gap:
                ends[n] = b
                lane_of.append(n)
                break
        else:
            ends.append(b)
            lane_of.append(len(ends) - 1)
    return lane_of


def critical_difference_diagram(
    mean_ranks: ArrayLike,
    names: Sequence[str],
    cd: float,
    algorithms: Sequence[str] | None = None,
    *,
    n_best: int = 10,
    n_worst: int = 5,
    title: str | None = None,
) -> Figure:
    """Demšar-style critical-difference diagram of Friedman mean ranks.

    The axis of mean ranks runs left (best, rank 1) to right; every setting is a tick on the
    axis (coloured by its algorithm when ``algorithms`` is given). Thick bars under the axis
    join maximal groups whose mean ranks span at most ``cd`` (no pair inside a bar differs
    significantly). To stay legible with many settings only the ``n_best`` best (left) and
    ``n_worst`` worst (right) get text labels; with k <= n_best + n_worst all are labelled.
    """
    r = np.asarray(mean_ranks, dtype=float)
    if r.ndim != 1 or r.size < 2:
        raise StudyPlotError(f"mean_ranks must be 1-D with >= 2 entries, got shape {r.shape}")
    if not np.all(np.isfinite(r)):
        raise StudyPlotError("mean_ranks: every entry must be finite")
    if len(names) != r.size:
        raise StudyPlotError(f"names: expected {r.size} labels, got {len(names)}")
    if algorithms is not None and len(algorithms) != r.size:
        raise StudyPlotError(f"algorithms: expected {r.size} entries, got {len(algorithms)}")
    if isinstance(cd, bool) or not isinstance(cd, int | float) or not (
        math.isfinite(cd) and cd > 0
    ):
        raise StudyPlotError(f"cd must be a positive finite number, got {cd!r}")
    if n_best < 0 or n_worst < 0:
        raise StudyPlotError(f"n_best and n_worst must be >= 0, got {n_best}, {n_worst}")
    k = r.size
    order = np.argsort(r, kind="stable")
    rs = r[order]
    algs = list(algorithms) if algorithms is not None else None
    col = ([algorithm_color(a, algs) for a in algs] if algs is not None else ["black"] * k)
    if k <= n_best + n_worst:
        left, right = list(order[: (k + 1) // 2]), list(order[(k + 1) // 2:])
    else:
        left, right = list(order[:n_best]), list(order[k - n_worst:])

    lo = math.floor(rs[0])
    hi = max(math.ceil(rs[-1]), lo + 1)
    cliques = _cliques(rs, float(cd))
    span = hi - lo
    bars = [(float(rs[i]), float(rs[j])) for i, j in cliques]
    lanes = _lanes(bars, gap=0.02 * span)
    n_lanes = max(lanes, default=-1) + 1
    lane_dy, row_dy = 0.45, 1.0
    y_rows = 0.8 + n_lanes * lane_dy
    n_rows = max(len(left), len(right), 1)
    y_bottom = y_rows + n_rows * row_dy
    height = 1.6 + 0.22 * y_bottom
    fig = Figure(figsize=(11.0, height))
    fig.subplots_adjust(left=0.3, right=0.75, top=1 - 0.9 / height, bottom=0.25 / height)
    ax = fig.add_subplot()
    ax.set_xlim(lo, hi)
    ax.set_ylim(y_bottom, -1.6)
    ax.axis("off")

    # the axis of mean ranks with integer ticks
    ax.plot([lo, hi], [0, 0], color="black", lw=1.2)
    step = max(1, math.ceil(span / 15))
    for t in range(lo, hi + 1, step):
        ax.plot([t, t], [0, -0.25], color="black", lw=1)
        ax.text(t, -0.35, str(t), ha="center", va="bottom", fontsize=8)
    ax.text(lo, -1.0, "mean rank (1 = best, left)", ha="left", va="bottom", fontsize=8)
    # the critical difference as a scale bar
    x0 = hi - float(cd)
    if x0 >= lo:
        ax.plot([x0, hi], [-1.1, -1.1], color="black", lw=2)
        ax.text(hi, -1.2, f"CD = {cd:.2f}", ha="right", va="bottom", fontsize=8)
    else:
        ax.text(hi, -1.2, f"CD = {cd:.2f} (wider than the axis)", ha="right", va="bottom",
                fontsize=8)
    # every setting as a coloured tick
    for idx in range(k):
        ax.plot([r[idx], r[idx]], [-0.12, 0.12], color=col[idx], lw=1.5)
    # groups not significantly different
    for (a, b), lane in zip(bars, lanes, strict=True):
        y = 0.5 + lane * lane_dy
        ax.plot([a - 0.004 * span, b + 0.004 * span], [y, y], color="black", lw=3,
                solid_capstyle="butt")
    # labels: best on the left, worst on the right (outermost row nearest the axis)
    for n, idx in enumerate(left):
        y = y_rows + n * row_dy
        ax.plot([r[idx], r[idx], lo - 0.02 * span], [0, y, y], color=col[idx], lw=0.8,
                clip_on=False)
        ax.text(lo - 0.03 * span, y, f"{shown(names[idx])} ({r[idx]:.2f})", ha="right",
                va="center", fontsize=7.5, color=col[idx], clip_on=False, parse_math=False)
    for n, idx in enumerate(reversed(right)):
        y = y_rows + n * row_dy
        ax.plot([r[idx], r[idx], hi + 0.02 * span], [0, y, y], color=col[idx], lw=0.8,
                clip_on=False)
        ax.text(hi + 0.03 * span, y, f"({r[idx]:.2f}) {shown(names[idx])}", ha="left",
                va="center", fontsize=7.5, color=col[idx], clip_on=False, parse_math=False)
    unlabelled = k - len(left) - len(right)
    notes = []
    if unlabelled:
        notes.append(f"{unlabelled} settings between them are ticks only")
    notes.append(f"{len(cliques)} bar(s) join groups within CD")
    ax.text(0.5 * (lo + hi), y_bottom, "; ".join(notes), ha="center", va="bottom", fontsize=7,
            color="dimgray")
    if algs is not None:
        handles = [Patch(color=algorithm_color(a, algs), label=a) for a in algorithm_order(algs)]
        fig.legend(handles=handles, loc="upper left", fontsize=8, frameon=False)
    if title:
        fig.suptitle(title, fontsize=10, parse_math=False)
    return fig
