"""Time the tolerance analysis: 10 000 samples of a paper Task-3 design.

    python benchmarks/bench_tolerance.py [--repeat 5] [--samples 10000]

The design comes from a short seeded GA run on Task 3 (N = 100, G = 100, seed 1), so its
configurations are as long as an optimised design's. Prints the median wall time of
``pymoo_sgr.tolerance`` (one core; numba's first-call compilation excluded) and the
result. Target: well under a second.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402

from pymoo_sgr import GA, SGRProblem, paper_task, tolerance  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--samples", type=int, default=10_000)
    args = ap.parse_args()
    problem = SGRProblem(paper_task(3))
    res = minimize(problem, GA(pop_size=100), ("n_gen", 100), seed=1)
    design = problem.decode(res.X)
    print(design.summary())
    tolerance(design, samples=10)  # compile / load the cached kernel
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        result = tolerance(design, samples=args.samples)
        times.append(time.perf_counter() - t0)
    per = 1e6 * np.median(times) / (args.samples * problem.n_targets)
    print(f"\ntolerance: {args.samples} samples x {problem.n_targets} targets: median "
          f"{1e3 * np.median(times):.0f} ms over {args.repeat} runs ({per:.2f} µs per "
          "configuration)")
    print(result)


if __name__ == "__main__":
    main()
