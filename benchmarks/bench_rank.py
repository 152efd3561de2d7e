"""Cost of Rank Partitioning: the pure function, the comparison and the pymoo Survival.

    python benchmarks/bench_rank.py [--repeat 200]

Prints the median time per call for N = 100 … 100 000 individuals (random objectives
shaped like SGRProblem's, half of them penalised).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from pymoo.core.population import Population

from pymoo_sgr.survival import RankPartitioning, rank_partitioning, rank_partitioning_better


def objectives(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    F = np.column_stack([
        rng.random(n) * 5, rng.integers(0, 20, n), rng.integers(0, 100, n),
        rng.integers(0, 20, n), 150 + 100 * rng.random(n),
    ])
    pen = np.where(rng.random(n) < 0.5, 100.0 * rng.integers(1, 5, n), 0.0)
    return F, pen


def median_time(fn, repeat: int) -> float:
    fn()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return float(np.median(times))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=200)
    args = ap.parse_args()
    print(f"{'N':>7} | {'rank_partitioning':>17} | {'better (N pairs)':>16} | "
          f"{'Survival.do':>11} | {'per N log2 N':>12}")
    for n in (100, 500, 1000, 10_000, 100_000):
        F, pen = objectives(n)
        rep = max(5, args.repeat // max(1, n // 1000))
        t_fn = median_time(lambda F=F, pen=pen: rank_partitioning(F, pen), rep)
        t_cmp = median_time(lambda F=F, pen=pen: rank_partitioning_better(
            F, F[::-1], pen, pen[::-1]), rep)
        if n <= 10_000:
            pop = Population.new("F", F)
            pop.set("sgr_penalty", pen)
            surv = RankPartitioning()
            t_surv = median_time(
                lambda pop=pop, n=n, surv=surv: surv.do(None, pop, n_survive=n // 2),
                max(5, rep // 10),
            )
            surv_txt = f"{t_surv * 1e3:9.3f}ms"
        else:
            surv_txt = f"{'-':>11}"
        print(f"{n:>7} | {t_fn * 1e3:15.3f}ms | {t_cmp * 1e3:14.3f}ms | {surv_txt} | "
              f"{t_fn / (n * np.log2(n)) * 1e9:10.2f}ns")
    print("Survival.do includes pymoo's per-individual Population.get/set (a Python loop).")


if __name__ == "__main__":
    main()
