"""Time SGRProblem's evaluation: paper tasks at N = 500 / 100, and a scaling table.

Prints the median wall time of ``problem.evaluate`` on populations of random genotypes,
on one core (numba kernels; first-call compilation excluded). Issue target: Task 3,
N = 500 ≤ 15 ms. Run: ``python benchmarks/bench_evaluate.py [--repeat 21]``.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from pymoo_sgr import SGRProblem, Task, paper_task, wall  # noqa: E402


def median_ms(problem: SGRProblem, n: int, repeat: int, seed: int = 0) -> float:
    X = np.random.default_rng(seed).uniform(problem.xl, problem.xu, (n, problem.n_var))
    problem.evaluate(X[:2])  # compile / load the cached kernels
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        problem.evaluate(X)
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times))


def scaled_task(base: Task, n_targets: int, n_links: int, n_obstacles: int) -> Task:
    """Task 3 with |t|, n and |o| changed (targets and obstacles repeated / cut)."""
    targets = (base.targets * 4)[:n_targets]
    extra = wall((-150.0, -150.0), (-150.0, 150.0), radius=5.0, height=150.0)
    obstacles = (base.obstacles + extra * 8)[:n_obstacles]
    return Task(targets=targets, obstacles=obstacles, name=f"scaled-{n_targets}-{n_links}",
                n_links=n_links, length_bounds=base.length_bounds,
                angle_bounds_x=base.angle_bounds_x, angle_bounds_y=base.angle_bounds_y,
                z_limits=base.z_limits)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=21)
    args = ap.parse_args()
    print("paper tasks: median time of one evaluate() of N random genotypes (ms)")
    print(f"{'task':>6} {'|t|':>4} {'|o|':>4} {'n_var':>6} {'N=100':>8} {'N=500':>8}"
          f" {'µs/config':>10}")
    for k in (1, 2, 3):
        p = SGRProblem(paper_task(k))
        t100 = median_ms(p, 100, args.repeat)
        t500 = median_ms(p, 500, args.repeat)
        per = 1e3 * t500 / (500 * p.n_targets)
        print(f"{k:>6} {p.n_targets:>4} {len(p.task.obstacles):>4} {p.n_var:>6} "
              f"{t100:>8.2f} {t500:>8.2f} {per:>10.2f}")
    base = paper_task(3)
    print("\nscaling (Task 3 geometry, extra obstacles in a far wall): ms per evaluate(),"
          " ratio to the first row, and the ratio linear growth would give")
    print(f"{'N':>6} {'|t|':>4} {'n':>4} {'|o|':>4} {'ms':>8} {'ratio':>6} {'linear':>7}")
    rows = [(500, 4, 20, 16), (250, 4, 20, 16), (1000, 4, 20, 16), (500, 8, 20, 16),
            (500, 4, 40, 16), (500, 4, 20, 32), (500, 4, 20, 64)]
    ref = None
    for N, T, n, o in rows:
        p = SGRProblem(scaled_task(base, T, n, o))
        ms = median_ms(p, N, max(5, args.repeat // 3))
        ref = ref or ms
        linear = (N / 500) * (T / 4) * (n / 20) * (o / 16)
        print(f"{N:>6} {T:>4} {n:>4} {o:>4} {ms:>8.2f} {ms / ref:>6.2f} {linear:>7.2f}")


if __name__ == "__main__":
    main()
