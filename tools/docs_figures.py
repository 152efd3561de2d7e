"""The pictures of the documentation, drawn by the package: ``python tools/docs_figures.py``
writes them into ``docs/figures/`` (committed, so that a clone and the repository's page
show them too) and the README's picture ``docs/images/task1_design.png``;
``tests/test_docs_figures.py`` fails when a committed picture is no longer what the code
draws (then run this script again and commit the pictures).

From a stored run of ``pymoo-sgr optimize paper:1 -a ga`` (``docs/data/paper-task-1/``:
its design file and convergence log) and the paper's tasks: the design, its drawing, the
convergence, the three tasks, and the concepts page's figure; the README's from a stored
run of the default, ``pymoo-sgr optimize paper:1`` (the search:
``docs/data/paper-task-1-search/``). PNGs are saved without metadata (no version or date),
so the same drawing gives the same bytes.
"""

from __future__ import annotations

import io
import sys
from collections.abc import Callable
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
RUN = ROOT / "docs" / "data" / "paper-task-1"
SEARCH_RUN = ROOT / "docs" / "data" / "paper-task-1-search"


def _png(fig: Figure, dpi: int = 100) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    return buf.getvalue()


def design_png(run: Path = RUN) -> bytes:
    from pymoo_sgr import load_design
    from pymoo_sgr.plot import plot_design

    return _png(plot_design(load_design(run / "design.json"), visit_order=True), dpi=90)


def drawing_svg() -> bytes:
    from pymoo_sgr import load_design
    from pymoo_sgr.export import drawing_svg as svg

    return svg(load_design(RUN / "design.json"), scale=0.1).encode()


def convergence_png() -> bytes:
    from pymoo_sgr.plot import plot_convergence

    return _png(plot_convergence(RUN / "log.csv", title="paper:1, GA, N = 500, seed 1"))


def tasks_png() -> bytes:
    from pymoo_sgr import paper_task
    from pymoo_sgr.plot.scene import draw_scene

    fig = Figure(figsize=(15, 5), layout="constrained")
    for k in (1, 2, 3):
        ax = fig.add_subplot(1, 3, k, projection="3d")
        draw_scene(ax, paper_task(k), view="iso")
        ax.set_title(f"paper:{k}")
    return _png(fig, dpi=80)


def concepts_png() -> bytes:
    """Frames and approach directions (z down), and one configuration's words."""
    from pymoo_sgr import approach_direction, load_design

    fig = Figure(figsize=(15, 5.2), layout="constrained")
    axes = fig.subplots(1, 3)
    # 1 and 2: approach directions u for some (rx, ry), in the x–z and y–z planes
    for ax, plane, examples in (
            (axes[0], (0, "x"), [(0, 0), (0, 45), (0, 90), (0, -45), (180, 0)]),
            (axes[1], (1, "y"), [(0, 0), (-45, 0), (-90, 0), (45, 0)])):
        k, name = plane
        ax.set_title(f"approach direction u for (rx, ry), seen in the {name}–z plane")
        for ori in examples:
            u = approach_direction(ori)
            ax.annotate("", xy=(u[k], u[2]), xytext=(0, 0),
                        arrowprops={"arrowstyle": "-|>", "lw": 2, "color": "#1f77b4"})
            ax.text(1.18 * u[k], 1.18 * u[2], f"({ori[0]:g}, {ori[1]:g})", ha="center",
                    va="center", fontsize=9)
        ax.plot(0, 0, "k*", ms=14)
        ax.set_xlim(-1.5, 1.5)
        ax.set_ylim(1.5, -1.5)  # z down
        ax.set_aspect("equal")
        ax.set_xlabel(f"{name}")
        ax.set_ylabel("z (down)")
        ax.grid(alpha=0.3)
        ax.text(-1.45, -1.35, "ceiling: the home base hangs here", fontsize=8, color="grey")
        ax.text(-1.45, 1.4, "floor (z = 150 cm in the paper's tasks)", fontsize=8, color="grey")
    # 3: one configuration of the stored design, side view, with ε, n̄, l_n̄, IK
    d = load_design(RUN / "design.json")
    c = d.configurations[0]
    ax = axes[2]
    q = np.asarray(c.nodes)[: c.n_bar + 1]
    seg = np.asarray(c.segment)
    ax.plot(seg[:, 0], seg[:, 2], "--", color="#ff7f0e", lw=2, label="orientation segment")
    ax.plot(q[:, 0], q[:, 2], "-o", color="#1f77b4", lw=2.2, ms=5, label="everted links")
    for j, p in enumerate(q[:-1]):
        ax.text(p[0] + 2, p[2] - 2, f"{j + 1}", fontsize=9, color="#1f77b4")
    e = q[c.eps - 1]
    ax.plot(*e[[0, 2]], "o", ms=13, mfc="none", mec="red", mew=2)
    ax.annotate(f"joint ε = {c.eps}: nearest the segment,\nre-aimed at the target "
                f"(IK = {c.ik:.2f} cm away)", xy=(e[0], e[2]), xytext=(e[0] - 95, e[2] + 45),
                arrowprops={"arrowstyle": "->", "color": "red"}, color="red", fontsize=9)
    mid = (q[-2] + q[-1]) / 2
    ax.annotate(f"link n̄ = {c.n_bar}, everted l_n̄ = {c.l_cut:.1f} cm", xy=(mid[0], mid[2]),
                xytext=(mid[0] - 75, mid[2] - 45), arrowprops={"arrowstyle": "->"},
                fontsize=9)
    ax.plot(*np.asarray(d.task.targets[0].position)[[0, 2]], "*", ms=16, color="#ff7f0e",
            mec="black", label="target")
    ax.plot(0, 0, "ks", ms=8, label="home base (joint 1)")
    ax.set_ylim(160, -20)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("z (cm, down)")
    ax.set_title("target 1 of a design for paper:1, side view")
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(alpha=0.3)
    return _png(fig)


def readme_png() -> bytes:
    return design_png(SEARCH_RUN)


#: Path under docs/ -> function drawing it.
FIGURES: dict[str, Callable[[], bytes]] = {
    "figures/task1_design.png": design_png,
    "figures/task1_drawing.svg": drawing_svg,
    "figures/task1_convergence.png": convergence_png,
    "figures/paper_tasks.png": tasks_png,
    "figures/concepts.png": concepts_png,
    "images/task1_design.png": readme_png,
}


if __name__ == "__main__":
    for path, draw in FIGURES.items():
        out = ROOT / "docs" / path
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_bytes(draw())
        print(f"wrote {out}", file=sys.stderr)
