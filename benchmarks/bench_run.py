"""One paper-scale run per algorithm and task (N = G = 500, as in the paper's study), against
a zero-cost problem.

    python benchmarks/bench_run.py [--algorithms GA PSO DE BBBC] [--tasks 1 2 3]
        [--pop 500] [--gen 500] [--seed 1] [--threads 1] [--repeat 3]

The algorithms run with their paper defaults (DE: best/1); GA rows carry the targets.

For each task: the wall time of ``minimize(SGRProblem(paper_task(k)), GA(pop_size=N),
("n_gen", G), seed=...)`` on one core (numba kernels compiled beforehand; ``--threads
2`` lets the evaluation use two numba threads, SGRProblem(threads=2)), the best design's
IK / LtS / UND / LoS / LEN / feasibility, and the ratio of the wall time to the same GA on
a problem of the same shape whose evaluation costs nothing (the cost of pymoo and the
operators). Targets: Task 3 ≤ 40 s; ratio ≤ 1.5. "eval s" is the time the shortest run
spent inside the problem's evaluation, measured in that run: on a noisy machine (±10 %
per run here) it tells the evaluation's share more steadily than the ratio of two runs.
The best designs are printed next to the paper's rank-1 designs (IK, LtS, UND, LoS, LEN).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

_THREADS = sys.argv[sys.argv.index("--threads") + 1] if "--threads" in sys.argv else "1"
os.environ.setdefault("NUMBA_NUM_THREADS", _THREADS)
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from pymoo.core.problem import Problem  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402

from pymoo_sgr.algorithms import BBBC, DE, GA, PSO  # noqa: E402
from pymoo_sgr.problem import SGRProblem  # noqa: E402
from pymoo_sgr.task import paper_task  # noqa: E402

#: The paper's rank-1 designs: IK (cm), LtS, UND (%), LoS, LEN (cm).
PAPER = {1: (0.25, 6, 25, 4, 197.57), 2: (0.26, 12, 31, 6, 224.87), 3: (0.31, 27, 52, 21, 301.99)}


class ZeroCostProblem(Problem):
    """Same n_var, bounds, n_obj and n_ieq_constr as ``like``; evaluation returns zeros.

    Like SGRProblem inside an optimisation, it returns F, G and ``sgr_penalty`` (the
    outputs pymoo's Evaluator stores on each individual), so the ratio isolates the cost
    of the evaluation kernels.
    """

    def __init__(self, like: Problem) -> None:
        super().__init__(n_var=like.n_var, n_obj=like.n_obj, n_ieq_constr=like.n_ieq_constr,
                         xl=like.xl, xu=like.xu)
        self.R = getattr(like, "R", 100.0)

    def _evaluate(self, x, out, *args, **kwargs):
        n = len(x)
        out["F"] = np.zeros((n, self.n_obj))
        out["G"] = np.zeros((n, self.n_ieq_constr))
        out["sgr_penalty"] = np.zeros(n)


def original_runs(reference: Path, k: int, algorithm: str) -> str | None:
    """Best and median (by Rank Partitioning) of the original's stored runs of one algorithm
    on task k, if ../shared/reference is present (GA is certain; the other algorithms are the
    reference's best guess from the stored parameter indices)."""
    path = reference / f"stored_runs_task{k}.npz"
    if not path.exists():
        return None
    from pymoo_sgr.survival import rank_partitioning

    d = np.load(path, allow_pickle=True)
    mine = d["elitist"].astype(bool) if algorithm == "GA" else (
        (d["algorithm_guess"] == algorithm) & ~d["elitist"].astype(bool))
    if not mine.any():
        return None
    F = np.column_stack([d["ik_raw"] + d["penalty"], d["lts"], d["und"], d["los"],
                         d["length"]])[mine]
    F = F[rank_partitioning(F)]

    def fmt(f):
        return f"{f[0]:.2f} / {f[1]:.0f} / {f[2]:.0f}% / {f[3]:.0f} / {f[4]:.2f}"

    return (f"original {algorithm} ({len(F)} runs, G = 350): best {fmt(F[0])}, "
            f"median {fmt(F[len(F) // 2])}  (IK includes the penalty)")


#: Algorithm factories by name (paper defaults; DE as best/1).
ALGORITHMS = {
    "GA": lambda pop: GA(pop_size=pop),
    "PSO": lambda pop: PSO(pop_size=pop),
    "DE": lambda pop: DE(pop_size=pop, variant="best/1"),
    "BBBC": lambda pop: BBBC(pop_size=pop),
}


class EvalClock:
    """Seconds spent in ``problem._evaluate`` (the evaluation proper) since ``reset``."""

    def __init__(self, problem: Problem) -> None:
        self.seconds = 0.0
        inner = problem._evaluate

        def timed(*args, **kwargs):
            t = time.perf_counter()
            try:
                return inner(*args, **kwargs)
            finally:
                self.seconds += time.perf_counter() - t

        problem._evaluate = timed  # the instance attribute shadows the method

    def reset(self) -> None:
        self.seconds = 0.0


def timed_run(problem: Problem, pop: int, gen: int, seed: int, algorithm: str = "GA"):
    """(wall time, result) of one run."""
    t = time.perf_counter()
    res = minimize(problem, ALGORITHMS[algorithm](pop), ("n_gen", gen), seed=seed)
    return time.perf_counter() - t, res


def timed_pair(problem: Problem, baseline: Problem | None, pop: int, gen: int, seed: int,
               algorithm: str, repeat: int):
    """(shortest wall time of the real runs, its evaluation seconds, shortest wall time of
    the baseline runs, the result).

    The runs are deterministic, so the shortest is the run least disturbed by the rest
    of the machine; real and baseline runs alternate, so that a machine whose speed
    drifts over the minutes of a measurement disturbs both alike.
    """
    clock = EvalClock(problem)
    wall = zero = evaluation = float("inf")
    for _ in range(repeat):
        clock.reset()
        w, res = timed_run(problem, pop, gen, seed, algorithm)
        if w < wall:
            wall, evaluation = w, clock.seconds
        if baseline is not None:
            zero = min(zero, timed_run(baseline, pop, gen, seed, algorithm)[0])
    return wall, evaluation, (zero if baseline is not None else float("nan")), res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--algorithms", nargs="+", default=["GA"], choices=list(ALGORITHMS))
    ap.add_argument("--tasks", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--pop", type=int, default=500)
    ap.add_argument("--gen", type=int, default=500)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=3,
                    help="runs per measurement; the shortest counts (default 3)")
    ap.add_argument("--threads", type=int, default=1,
                    help="numba threads for the evaluation (default 1: one core)")
    ap.add_argument("--no-baseline", action="store_true", help="skip the zero-cost runs")
    ap.add_argument("--reference", type=Path,
                    default=Path(__file__).resolve().parents[2] / "shared" / "reference",
                    help="directory of the original's stored_runs_task*.npz (optional)")
    args = ap.parse_args()

    cores = "one core" if args.threads == 1 else f"evaluation on {args.threads} threads"
    print(f"N = {args.pop}, G = {args.gen}, seed = {args.seed}, {cores}, shortest of "
          f"{args.repeat} runs, real and zero-cost alternating "
          f"(NUMBA_NUM_THREADS={os.environ['NUMBA_NUM_THREADS']})")
    head = (f"{'alg':>4} | {'task':>4} | {'wall s':>7} | {'zero s':>7} | {'ratio':>5} | "
            f"{'eval s':>6} | "
            f"{'IK':>6} | "
            f"{'LtS':>3} | {'UND':>4} | {'LoS':>3} | {'LEN':>7} | {'feas':>4} || paper rank 1")
    print(head)
    print("-" * len(head))
    for alg, k in ((a, k) for a in args.algorithms for k in args.tasks):
        problem = SGRProblem(paper_task(k), threads=args.threads)
        problem.evaluate(np.random.default_rng(0).uniform(problem.xl, problem.xu,
                                                          (2, problem.n_var)))  # compile
        baseline = None if args.no_baseline else ZeroCostProblem(problem)
        wall, evaluation, zero, res = timed_pair(problem, baseline, args.pop, args.gen,
                                                 args.seed, alg, args.repeat)
        ratio = wall / zero
        ik, lts, und, los, length = res.F
        feas = "yes" if res.CV[0] <= 0 else "no"
        p = PAPER.get(k)
        paper = (f"{p[0]:.2f} / {p[1]} / {p[2]}% / {p[3]} / {p[4]:.2f}" if p else "-")
        print(f"{alg:>4} | {k:>4} | {wall:7.1f} | {zero:7.1f} | {ratio:5.2f} | "
              f"{evaluation:6.1f} | "
              f"{ik:6.3f} | {lts:3.0f} | "
              f"{und:3.0f}% | {los:3.0f} | {length:7.2f} | {feas:>4} || {paper}", flush=True)
    for alg, k in ((a, k) for a in args.algorithms for k in args.tasks):
        line = original_runs(args.reference, k, alg)
        if line:
            print(f"task {k}: {line}")
    print("ratio = wall / the same run on a zero-cost problem of the same shape; "
          "eval s = of the wall time, the time inside the problem's evaluation")


if __name__ == "__main__":
    main()
