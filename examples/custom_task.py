"""Design a robot for your own task: a shelf behind a wall with a window.

Builds the task in Python (a target on a pillar, a wall of pillars with a window in
front of it), saves it as a task file, reloads and validates it, optimises with the
paper's GA and writes design.json, cutlist.csv, design.png and task.png into --out.

Usage: python examples/custom_task.py [--pop 200] [--gen 100] [--seed 1] [--out shelf_design]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from pymoo.optimize import minimize  # noqa: E402

from pymoo_sgr import (  # noqa: E402
    GA,
    Cylinder,
    SGRProblem,
    Target,
    Task,
    load_task,
    save_design,
    save_task,
    wall_with_hole,
    write_cutlist,
)
from pymoo_sgr.plot import plot_design, plot_task  # noqa: E402


def shelf_task() -> Task:
    """One target on a pillar at (140, 0, 90) cm, approached horizontally along +x; a wall
    of 8-cm pillars at x = 90 cm with a 40 cm wide window at z 40–100 cm in front of it."""
    wall = wall_with_hole(start_xy=(90, -70), end_xy=(90, 70), radius=8, height=150,
                          hole_center_xy=(90, 0), hole_width=40, hole_z=(40, 100))
    return Task(
        name="shelf", description="a target behind a wall with a window",
        targets=(Target(position=(140.0, 0.0, 90.0), orientation=(0.0, 90.0)),),
        obstacles=(*wall, Cylinder(x=140.0, y=0.0, z_base=150.0, radius=10.0, height=55.0)),
        n_links=12,
    )


def main(argv: list[str] | None = None) -> Path:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pop", type=int, default=200)
    ap.add_argument("--gen", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path("shelf_design"))
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)

    task_file = save_task(shelf_task(), args.out / "shelf.yaml")  # validates, then writes
    task = load_task(task_file)                                    # and reads it back
    plot_task(task).savefig(args.out / "task.png", dpi=100)

    problem = SGRProblem(task)
    res = minimize(problem, GA(pop_size=args.pop), ("n_gen", args.gen), seed=args.seed)
    design = problem.decode(res.X)
    print(design.summary())
    save_design(design, args.out / "design.json")
    write_cutlist(design, args.out / "cutlist.csv")
    plot_design(design).savefig(args.out / "design.png", dpi=100)
    print(f"wrote {args.out}/: shelf.yaml, task.png, design.json, cutlist.csv, design.png")
    return args.out


if __name__ == "__main__":
    main()
