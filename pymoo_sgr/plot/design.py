"""The solution figure (the paper's): a design in its task, isometric and top views."""

from __future__ import annotations

import io
from collections.abc import Sequence

from matplotlib.figure import Figure

from ..core.output_text import shown
from ..design import APPROACH_TOL_DEG, REACH_TOL_CM, Design
from ..weight import has_statics
from .scene import PlotError, scene_figure
from .statics import draw_moment_ratios


def design_caption(design: Design, reach_tol: float = REACH_TOL_CM,
                   approach_tol: float = APPROACH_TOL_DEG) -> str:
    """Two lines: the task and feasibility (and the body radius when material lost in
    bends is modelled, and the targets missed by more than ``reach_tol`` cm /
    ``approach_tol`` degrees), then the objectives (cm, %; and the extra ones, as
    :meth:`Design.objectives_text` shows them); a third, when the task gives a
    pressure or masses, with the statics (``Statics.text``)."""
    state = "feasible" if design.feasible else f"INFEASIBLE (penalty {design.penalty:g})"
    missed = [c for c in design.configurations if c.miss(reach_tol, approach_tol)]
    if missed:
        state += (", MISSES " + ", ".join(f"T{c.target + 1}" for c in missed)
                  + f" (tip > {reach_tol:g} cm or approach > {approach_tol:g}° off: legend)")
    if design.task.body_radius:
        state += f", material lost in bends (body radius {design.task.body_radius:g} cm)"
    return (f"{shown(design.task.name)}: {state}\n{design.objectives_text()}"
            + (f"\n{design.statics().text()}" if has_statics(design.task) else ""))


def plot_design(design: Design, *, views: Sequence[str] | str = ("iso", "top", "front"),
                title: str | None = None, figsize: tuple[float, float] | None = None,
                fig: Figure | None = None, visit_order: bool = False,
                joint_numbers: bool = True, reach_tol: float = REACH_TOL_CM,
                approach_tol: float = APPROACH_TOL_DEG) -> Figure:
    """The design in its task: one 3D view per name in ``views`` (see ``scene.VIEWS``;
    by default isometric, top (x–y) and side (x–z, ``"front"``)).

    Obstacles, targets (approach arrow, orientation segment), the home base and every
    configuration's everted links (nodes marked, folded links hidden, link n̄ at its
    everted length l_n̄) in the target's colour, each joint numbered (1 at the home base;
    ``joint_numbers=False`` leaves the numbers out); equal scaling, z down. The title is
    ``title`` above the caption (objectives and feasibility). Returns the Figure (not
    registered with pyplot unless ``fig`` is a pyplot figure): save it with
    ``fig.savefig("design.png")`` (or .svg, .pdf). With ``visit_order`` the targets are
    numbered in the order of the design's visiting plan (``design.visiting_plan()``),
    which the caption spells out with its total retract + grow length. A target missed
    by more than ``reach_tol`` cm or ``approach_tol`` degrees is named in the caption;
    the legend gives every target's tip distance and approach error. When the task gives
    a ``pressure``, each everted link is also banded in the colour of its root node's
    bending moment over the wrinkling moment (:func:`pymoo_sgr.statics`), with a colour
    bar, and the caption says whether the design holds its weight.
    """
    if not isinstance(design, Design):
        raise PlotError(f"design: expected a pymoo_sgr Design, got {type(design).__name__}")
    if not isinstance(visit_order, bool):
        raise PlotError(f"visit_order: expected True or False, got {visit_order!r}")
    caption = design_caption(design, reach_tol, approach_tol)
    order = None
    if visit_order:
        plan = design.visiting_plan()
        order = plan.order
        caption += ("\nvisiting order " + " → ".join(f"T{i + 1}" for i in order)
                    + f" ({plan.total:.2f} cm of retract + grow)")
    fig = scene_figure(design.task, design.configurations, views=views,
                       title=f"{title}\n{caption}" if title else caption,
                       figsize=figsize, fig=fig, order=order, joint_numbers=joint_numbers)
    if design.task.checks_wrinkling:
        draw_moment_ratios(fig, design, design.statics())
    return fig


def design_png(design: Design, dpi: int = 80) -> bytes:
    """:func:`plot_design` as PNG bytes (the picture a notebook shows for a Design)."""
    buf = io.BytesIO()
    plot_design(design).savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    return buf.getvalue()
