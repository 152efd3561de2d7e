"""Optimise a design briefly and save its pictures: design.png, task.png, convergence.png.

Usage: python examples/plot_design.py [--task 1] [--pop 100] [--gen 60] [--seed 1]
[--out plots]; --task is 1, 2, 3, paper:K or a task file (YAML / JSON).
Runs headless (the figures are not tied to a GUI backend); add --html for an interactive design.html
(needs plotly: pip install "pymoo-sgr[html]").
"""

from __future__ import annotations

import argparse
from pathlib import Path

from pymoo.optimize import minimize

from pymoo_sgr import GA, ConvergenceCallback, RankPartitioning, SGRProblem, resolve_task
from pymoo_sgr.plot import design_html, plot_convergence, plot_design, plot_task


def main(argv: list[str] | None = None) -> dict[str, Path]:
    """Run the example; returns the written files (name -> path)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="1", help="1, 2, 3, paper:K or a task file")
    ap.add_argument("--pop", type=int, default=100, help="population size N")
    ap.add_argument("--gen", type=int, default=60, help="generations G")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path("plots"), help="output folder")
    ap.add_argument("--html", action="store_true", help="also write design.html (plotly)")
    args = ap.parse_args(argv)

    task = resolve_task(f"paper:{args.task}" if args.task.isdigit() else args.task)
    problem = SGRProblem(task)
    log = ConvergenceCallback(args.out / "log.csv")
    res = minimize(problem, GA(pop_size=args.pop, survival=RankPartitioning()),
                   ("n_gen", args.gen), seed=args.seed, callback=log)
    design = problem.decode(res.X)
    print(design.summary())

    out = {"design": args.out / "design.png", "task": args.out / "task.png",
           "convergence": args.out / "convergence.png", "log": args.out / "log.csv"}
    plot_design(design).savefig(out["design"], dpi=120)
    plot_task(task).savefig(out["task"], dpi=120)
    plot_convergence(out["log"]).savefig(out["convergence"], dpi=120)
    if args.html:
        out["html"] = args.out / "design.html"
        design_html(design, out["html"])
    for name, path in out.items():
        print(f"{name}: {path}")
    return out


if __name__ == "__main__":
    main()
