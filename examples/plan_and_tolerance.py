"""From a design to a robot: the visiting plan and the tolerance of a small design.

A robot with a shared straight trunk (every genotype angle 0, links of 30 cm) reaches
four targets: two branch off at joint 3, two at joint 4, and a post stands 1 cm beside
the branch to target 2. The script prints the design, its visiting plan (in which order to reach
the targets, what to retract, re-steer and grow) and its tolerance (how far it misses
when cut and steered imprecisely), and draws both.

Usage: python examples/plan_and_tolerance.py [--samples 10000] [--seed 0] [--out building]
The pictures of docs/building.md come from ``--out docs/images``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from pymoo_sgr import (
    Cylinder,
    Design,
    SGRProblem,
    Target,
    Task,
    orientation_from_direction,
    tolerance,
)
from pymoo_sgr.plot import plot_design, plot_tolerance

LINK = 30.0  # cm, every link


def branch(node_z: float, offset: tuple[float, float, float]) -> Target:
    """A target at node (0, 0, node_z) + offset, approached along the branch from that
    node; its orientation segment runs through the node (so ε is that node)."""
    node = np.array([0.0, 0.0, node_z])
    t = node + np.asarray(offset, dtype=float)
    return Target(position=tuple(t.tolist()), orientation=orientation_from_direction(t - node),
                  segment_end=tuple((t + 1.25 * (node - t)).tolist()))


def trunk_design() -> Design:
    """The design: a straight trunk down from the home base, four branches."""
    task = Task(
        targets=(branch(60, (28, 0, 36)), branch(90, (0, 28, 36)),
                 branch(60, (-28, 0, 36)), branch(90, (0, -28, 36))),
        obstacles=(Cylinder(x=-7.0, y=14.0, z_base=150.0, radius=6.0, height=90.0),),
        name="trunk", n_links=6, length_bounds=(25.0, 40.0))
    problem = SGRProblem(task)
    x = np.zeros(problem.n_var)
    x[-task.n_links:] = LINK  # angles 0 (a straight trunk), then the link lengths
    return problem.decode(x)


def main(argv: list[str] | None = None) -> dict[str, Path]:
    """Run the example; returns the written pictures (name -> path)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=10_000, help="tolerance samples")
    ap.add_argument("--seed", type=int, default=0, help="tolerance seed")
    ap.add_argument("--out", type=Path, default=Path("building"), help="output folder")
    args = ap.parse_args(argv)

    design = trunk_design()
    print(design.summary())
    print(design.visiting_plan())
    result = tolerance(design, samples=args.samples, seed=args.seed)
    print(result)
    print(f"P(every target within 2 cm) = {result.p_within(2.0):.4f}")

    args.out.mkdir(parents=True, exist_ok=True)
    out = {"plan": args.out / "building_plan.png",
           "tolerance": args.out / "building_tolerance.png"}
    plot_design(design, visit_order=True).savefig(out["plan"], dpi=90)
    plot_tolerance(result).savefig(out["tolerance"], dpi=90)
    for name, path in out.items():
        print(f"{name}: {path}")
    return out


if __name__ == "__main__":
    main()
