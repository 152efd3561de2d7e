"""Design a robot for one of the paper's tasks with the paper's GA and print the design.

Usage: python examples/quickstart.py [--task 1] [--pop 200] [--gen 150] [--seed 1]
(the paper's budget is --pop 500 --gen 500; the defaults finish in well under a minute).
"""

from __future__ import annotations

import argparse

from pymoo.optimize import minimize

from pymoo_sgr import GA, RankPartitioning, SGRProblem, paper_task


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", type=int, default=1, choices=(1, 2, 3))
    ap.add_argument("--pop", type=int, default=200)
    ap.add_argument("--gen", type=int, default=150)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--quiet", action="store_true", help="no per-generation table")
    args = ap.parse_args(argv)

    problem = SGRProblem(paper_task(args.task))
    res = minimize(problem, GA(pop_size=args.pop, survival=RankPartitioning()),
                   ("n_gen", args.gen), seed=args.seed, verbose=not args.quiet)
    design = problem.decode(res.X)
    print(design.summary())
    print(f"({args.gen} generations of {args.pop}, {res.exec_time:.1f} s)")


if __name__ == "__main__":
    main()
