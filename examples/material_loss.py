"""Design for a robot whose bends take material (body radius 2 cm), and see why it matters.

Optimises the paper's Task 1 twice with the paper's GA: once as the paper does (no
material lost in bends) and once with ``body_radius`` set. Prints where the first
design's tip really ends when it is built with that body (its cut list and joint angles
as designed), then the second design's summary, and writes its design.json, cutlist.csv
(material lengths, plus how far each link reaches) and design.png into --out.

Usage: python examples/material_loss.py [--radius 2] [--pop 100] [--gen 100] [--seed 1]
       [--out material_loss_design]
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402

from pymoo_sgr import SGRProblem, paper_settings, paper_task, save_design, write_cutlist  # noqa: E402
from pymoo_sgr.model.material_loss import built_nodes  # noqa: E402
from pymoo_sgr.plot import plot_design  # noqa: E402


def main(argv: list[str] | None = None) -> Path:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--radius", type=float, default=2.0, help="body radius (cm)")
    ap.add_argument("--pop", type=int, default=100)
    ap.add_argument("--gen", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path("material_loss_design"))
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    ga = paper_settings()[0]  # GA α = 0.5, p_m = 0.2

    # 1. the paper's model: links reach as far as their material
    plain = SGRProblem(paper_task(1))
    res = minimize(plain, ga.build(pop_size=args.pop), ("n_gen", args.gen), seed=args.seed)
    today = plain.decode(res.X)
    print(f"Without material loss: IK {today.objectives['IK']:.3f} cm. Built with a "
          f"{args.radius:g} cm body, as cut and steered:")
    for c in today.configurations:
        tip = built_nodes(c.joint_angles, c.everted_lengths, args.radius)[c.n_bar]
        miss = np.linalg.norm(tip - np.asarray(today.task.targets[c.target].position))
        print(f"  target {c.target + 1}: the tip misses by {miss:.2f} cm")

    # 2. the same task with the body radius: the optimiser plans for the lost material
    task = dataclasses.replace(paper_task(1), body_radius=args.radius)
    problem = SGRProblem(task)
    res = minimize(problem, ga.build(pop_size=args.pop), ("n_gen", args.gen),
                   seed=args.seed)
    design = problem.decode(res.X)
    print(design.summary())
    save_design(design, args.out / "design.json")
    write_cutlist(design, args.out / "cutlist.csv")
    plot_design(design).savefig(args.out / "design.png", dpi=100)
    print(f"wrote design.json, cutlist.csv, design.png to {args.out}")
    return args.out


if __name__ == "__main__":
    main()
