"""What the studio draws and tabulates, from the package's own views: the interactive 3D
scene (``pymoo_sgr.plot.scene_plotly``) with the joints numbered and the camera set to
the isometric, top or side view, the visiting plan played step by step, the objectives
and the per-target table, and the tolerance histogram (``pymoo_sgr.plot.plot_tolerance``).
"""

from __future__ import annotations

import base64
import io
from typing import Any

from pymoo_sgr.design import Design
from pymoo_sgr.model.objectives import OBJECTIVES
from pymoo_sgr.plot import drawn_nodes, scene_plotly
from pymoo_sgr.task import Task

#: Camera eyes of the 3D view's presets (the matplotlib views: isometric, top x–y, side
#: x–z).
CAMERAS: dict[str, dict[str, Any]] = {
    "iso": {"eye": {"x": -1.4, "y": 1.4, "z": 0.9}, "up": {"x": 0, "y": 0, "z": -1}},
    "top": {"eye": {"x": 0.0, "y": 0.0, "z": -2.2}, "up": {"x": 0, "y": -1, "z": 0}},
    "side": {"eye": {"x": 0.0, "y": 2.2, "z": 0.0}, "up": {"x": 0, "y": 0, "z": -1}},
}
VIEW_NAMES = {"iso": "isometric", "top": "top (x–y)", "side": "side (x–z)"}


def _joint_numbers(go: Any, design: Design, targets: set[int] | None = None) -> list[Any]:
    """One text trace per configuration: each drawn joint's number (1 at the home base)."""
    out = []
    for c in design.configurations:
        if targets is not None and c.target not in targets:
            continue
        nodes = drawn_nodes(c)[:-1]  # joint j sits at node j (the tip is no joint)
        out.append(go.Scatter3d(
            x=nodes[:, 0], y=nodes[:, 1], z=nodes[:, 2], mode="text",
            text=[str(j + 1) for j in range(len(nodes))], textposition="top center",
            textfont={"size": 10}, name=f"joints {c.target + 1}", showlegend=False,
            hoverinfo="skip"))
    return out


def scene(obj: Design | Task | None, view: str = "iso", height: int = 560) -> Any:
    """The 3D scene of a task or design (joints numbered), seen from ``view``; an empty
    figure with a note for None (an invalid task)."""
    import plotly.graph_objects as go

    if obj is None:
        fig = go.Figure(layout={"annotations": [{
            "text": "the scene is drawn once the task is valid", "showarrow": False,
            "x": 0.5, "y": 0.5, "xref": "paper", "yref": "paper"}],
            "xaxis": {"visible": False}, "yaxis": {"visible": False}})
    else:
        fig = scene_plotly(obj)
        if isinstance(obj, Design):
            fig.add_traces(_joint_numbers(go, obj))
        fig.update_layout(scene_camera=CAMERAS.get(view, CAMERAS["iso"]))
    fig.update_layout(height=height, uirevision=view, legend={"font": {"size": 10}})
    return fig


def plan_scene(design: Design, step: int, view: str = "iso", height: int = 460) -> Any:
    """The visiting plan at its ``step`` (1-based): the configurations reached so far
    faded, the one being reached drawn bold with its joints numbered."""
    import plotly.graph_objects as go

    plan = design.visiting_plan()
    step = max(1, min(step, len(plan.steps)))
    current = plan.steps[step - 1].target
    seen = set(plan.order[:step])
    fig = scene_plotly(design)
    for tr in fig.data:
        name = str(getattr(tr, "name", ""))
        if name.startswith("configuration "):
            k = int(name.split()[-1]) - 1
            if k == current:
                tr.line.width = 9
            elif k in seen:
                tr.opacity = 0.35
            else:
                tr.visible = "legendonly"
    fig.add_traces(_joint_numbers(go, design, {current}))
    fig.update_layout(height=height, scene_camera=CAMERAS.get(view, CAMERAS["iso"]),
                      uirevision=f"plan-{view}", showlegend=False,
                      title={"text": f"step {step} of {len(plan.steps)}: target {current + 1}"})
    return fig


def plan_step_text(design: Design, step: int) -> list[str]:
    """The plan's heading and the line of ``step`` (1-based), as the plan words them."""
    lines = design.visiting_plan().summary().splitlines()
    step = max(1, min(step, len(lines) - 1))
    return [lines[0], lines[step].strip()]


def objective_rows(design: Design) -> list[dict[str, Any]]:
    """The objectives as one table row (IK and LEN in cm, UND in %)."""
    o = design.objectives
    row = {k: (round(float(o[k]), 3) if k == "IK" else round(float(o[k]), 2) if k == "LEN"
               else int(round(float(o[k])))) for k in OBJECTIVES}
    row["feasible"] = "yes" if design.feasible else "NO"
    return [row]


TARGET_TABLE_COLUMNS = ("target", "ε", "n̄", "l_n̄ (cm)", "θε (deg)", "IK (cm)", "reached",
                        "constraints")


def target_rows(design: Design) -> list[dict[str, Any]]:
    """One row per target: ε, n̄, l_n̄, θε, IK, reached, the constraints it violates."""
    rows = []
    for c in design.configurations:
        th = c.theta_eps
        rows.append(dict(zip(TARGET_TABLE_COLUMNS, (
            c.target + 1, c.eps, c.n_bar, round(c.l_cut, 2),
            "— (ε is the tip)" if th is None else f"({th[0]:.2f}, {th[1]:.2f})",
            round(c.ik, 3), "yes" if c.reached else "NO",
            "ok" if c.feasible else ", ".join(v.split("_")[0] for v in c.violated)),
            strict=True)))
    return rows


def figure_png(fig: Any, dpi: int = 90) -> str:
    """A matplotlib Figure as a ``data:`` URL (PNG) for an image on the page."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")
