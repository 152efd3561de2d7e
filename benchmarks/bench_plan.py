"""Time the visiting plan: one design (exact up to 12 targets, the heuristic beyond) and
the batched totals of a whole population (what a TRAVEL objective would cost).

    python benchmarks/bench_plan.py [--repeat 21]

Robots: n = 20 links, joint 1 fixed at 0, the others' as-built angles -1, 0 or 1 degree
so that many configurations share a trunk (random continuous angles would share only
joint 1), one partial link per configuration. Compilation (first call) is excluded.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).parent))

import numpy as np  # noqa: E402
from bench_rank import median_time  # noqa: E402

from pymoo_sgr import SGRProblem, paper_task  # noqa: E402
from pymoo_sgr.model.phenotype import as_built  # noqa: E402
from pymoo_sgr.model.plan import plan_totals, plan_visits  # noqa: E402


def robot(T: int, n: int = 20, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    A = np.round(rng.uniform(-1.5, 1.5, (T, n, 2)))
    A[:, 0] = 0.0  # the fixed mount
    E = np.tile(rng.uniform(25, 70, n), (T, 1))
    nbar = rng.integers(n // 2, n, T)
    for i, k in enumerate(nbar):
        E[i, k] *= 0.5
        E[i, k + 1:] = 0.0
        A[i, k + 1:] = 0.0
    return A, E


def median_ms(fn, repeat: int) -> float:
    """Median milliseconds of ``fn()`` over ``repeat`` calls after one warm-up call."""
    return 1e3 * median_time(fn, repeat)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=21)
    args = ap.parse_args()
    print("one design: Design.visiting_plan's work (ms, median)")
    print(f"{'|t|':>4} {'method':>32} {'ms':>9} {'total (cm)':>11}")
    for T in (4, 8, 10, 12, 13, 20, 50):
        A, E = robot(T)
        plan = plan_visits(A, E)
        ms = median_ms(lambda A=A, E=E: plan_visits(A, E), args.repeat if T < 50 else 3)
        print(f"{T:>4} {plan.method:>32} {ms:>9.3f} {plan.total:>11.1f}")
    print("\nheuristic against exact (same robots): total / exact total")
    for T in (8, 10, 12):
        gaps = []
        for seed in range(20):
            A, E = robot(T, seed=seed)
            gaps.append(plan_visits(A, E, method="heuristic").total / plan_visits(A, E).total)
        print(f"{T:>4} targets: mean {np.mean(gaps):.4f}, worst {np.max(gaps):.4f} (20 robots)")
    print("\na population of paper Task 3 (|t| = 8): as_built + plan_totals (ms), and "
          "evaluate_psi for scale")
    print("  random genotypes share only the fixed joint 1 (closed form); 'trunk' copies "
          "joints 2-5 of target 1 into every configuration (Held-Karp each)")
    problem = SGRProblem(paper_task(3))
    T = problem.n_targets
    for N in (100, 500):
        X = np.random.default_rng(1).uniform(problem.xl, problem.xu, (N, problem.n_var))
        for kind in ("random", "trunk"):
            psi = problem.psi_from_x(X)
            if kind == "trunk":
                psi[:, 2:2 * T:2, 1:5] = psi[:, 0:1, 1:5]
                psi[:, 3:2 * T:2, 1:5] = psi[:, 1:2, 1:5]
            ev = problem.evaluate_psi(psi, nodes=False)

            def totals(psi=psi, ev=ev):
                return plan_totals(*as_built(psi, ev.eps, ev.theta_eps, ev.nbar, ev.l_cut))

            def evaluate(psi=psi):
                return problem.evaluate_psi(psi, nodes=False)

            reps = max(3, args.repeat // 3)
            print(f"  N = {N:>3} {kind:>6}: plan {median_ms(totals, reps):6.2f} ms, "
                  f"evaluation {median_ms(evaluate, reps):6.2f} ms")


if __name__ == "__main__":
    main()
