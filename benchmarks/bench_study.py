"""Study throughput on local dask workers, and the wall time of the paper's full study.

    python benchmarks/bench_study.py [--pop 250] [--gen 80] [--runs 4] [--gens 10 30]
        [--all-settings] [--no-estimate] [--no-check]

1. Throughput: a small grid (paper tasks 1 and 3 × settings 1, 13, 40, 58 × ``--runs``
   runs at N = ``--pop``, G = ``--gen``) run by :func:`run_study` on a warm LocalCluster of
   1 and of 2 workers; runs/minute and the scaling efficiency
   throughput₂ / (2 · throughput₁) (target ≥ 0.9).
2. Estimate of the paper's study (58 settings × 50 runs × 3 tasks, N = 500, G = 500): each
   sampled setting is run once per task at N = 500 for G₁ and G₂ generations (``--gens``,
   in this process, kernels loaded beforehand, the study's own :func:`run_one` with its
   callback), t(G) = a + b·G is fitted through the two points and extrapolated to G = 500.
   By default one setting per cost class is sampled (GA p_m 0.2 and dynamic, one PSO, each
   DE variant at F = 0.5, BBBC) and stands for the settings of its class; ``--all-settings``
   times all 58. The sum over all 8 700 runs divided by (workers × efficiency) estimates
   the wall time on this machine (target ≤ 48 h; the original used 121 computers).
   ``--no-check`` skips the check of the extrapolation against one full G = 500 run.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

for _k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_k] = "1"

from pymoo_sgr import paper_settings, paper_task  # noqa: E402
from pymoo_sgr.study import StudySpec, iter_records, run_study  # noqa: E402
from pymoo_sgr.study.cluster import local_cluster  # noqa: E402
from pymoo_sgr.study.runner import run_one  # noqa: E402
from pymoo_sgr.task import task_to_dict  # noqa: E402

PAPER_RUNS, PAPER_N, PAPER_G = 50, 500, 500
GRID_TASKS = ("paper:1", "paper:3")
GRID_SETTINGS = (1, 13, 40, 58)
#: setting id -> the sampled setting that stands for it (same algorithm / DE variant)
SAMPLES = (1, 4, 13, 40, 43, 46, 49, 52, 55, 58)


def _warm() -> bool:
    """Import the package and load the numba kernels in a worker."""
    from pymoo_sgr import SGRProblem

    p = SGRProblem(paper_task(1))
    p.evaluate((p.xl + p.xu)[None] / 2)
    return True


def throughput(workers: int, spec: StudySpec, root: Path) -> tuple[float, float]:
    """(runs per minute, mean run wall time in s) of ``spec`` on ``workers`` warm workers."""
    from distributed import Client

    with local_cluster(workers, dashboard_address=":0") as cluster, Client(cluster) as client:
        client.wait_for_workers(workers)
        client.run(_warm)
        start = time.perf_counter()
        summary = run_study(root / f"w{workers}", spec, scheduler=cluster.scheduler_address,
                            progress=False)
        elapsed = time.perf_counter() - start
    assert summary.ok, summary
    walls = [r["wall_time"] for r in iter_records(root / f"w{workers}")]
    return 60.0 * spec.n_total / elapsed, statistics.fmean(walls)


def raw_throughput(workers: int, spec: StudySpec) -> float:
    """Runs per minute of the same runs in a plain process pool (no dask, no records): the
    machine's own parallel ceiling, to tell its contention from the study driver's cost."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from pymoo_sgr.study.runner import job_arguments

    args = [job_arguments(job, spec) for job in spec.jobs()]
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(workers, mp_context=ctx, initializer=_warm) as pool:
        list(pool.map(_noop, range(workers)))  # start (and warm) every process
        start = time.perf_counter()
        results = list(pool.map(_run_kwargs, args))
        elapsed = time.perf_counter() - start
    assert all(r["status"] == "ok" for r in results)
    return 60.0 * len(args) / elapsed


def _noop(i: int) -> int:
    return i


def _run_kwargs(kwargs: dict) -> dict:
    return run_one(**kwargs)


def run_time(task: int, setting, n_gen: int, pop: int = PAPER_N) -> float:
    """Wall time (s) of one study run (the record's own ``wall_time``)."""
    rec = run_one(task_to_dict(paper_task(task)), f"paper:{task}", f"paper-{task}", "",
                  setting, 1, 12345, pop, n_gen)
    assert rec["status"] == "ok", rec.get("error")
    return float(rec["wall_time"])


def representative(setting) -> int:
    """The sampled setting standing for ``setting``."""
    s = setting
    if s.algorithm == "GA":
        return 4 if s.params.get("prob_mut") == "dynamic" else 1
    if s.algorithm == "PSO":
        return 13
    if s.algorithm == "DE":
        variants = ("rand/1", "best/1", "rand/2", "best/2", "current-to-best/1",
                    "current-to-rand/1")
        return 40 + 3 * variants.index(s.params["variant"])
    return 58


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--pop", type=int, default=250, help="N of the throughput grid")
    ap.add_argument("--gen", type=int, default=80, help="G of the throughput grid")
    ap.add_argument("--runs", type=int, default=4, help="runs per cell of the grid")
    ap.add_argument("--gens", type=int, nargs=2, default=(10, 30), metavar=("G1", "G2"),
                    help="the two short budgets timed at N = 500 (default: 10 30)")
    ap.add_argument("--all-settings", action="store_true", help="time all 58 settings")
    ap.add_argument("--no-estimate", action="store_true",
                    help="only measure the throughput (part 1)")
    ap.add_argument("--no-check", action="store_true",
                    help="skip the full G = 500 run that checks the extrapolation")
    args = ap.parse_args()
    cores = os.cpu_count() or 1

    # 1. throughput and scaling ---------------------------------------------------------
    spec = StudySpec(tasks=list(GRID_TASKS), settings=list(GRID_SETTINGS), runs=args.runs,
                     pop_size=args.pop, n_gen=args.gen)
    print(f"throughput grid: tasks {', '.join(GRID_TASKS)} × settings {GRID_SETTINGS} × "
          f"{args.runs} runs = {spec.n_total} runs, N = {args.pop}, G = {args.gen}; "
          f"{cores} cores")
    with tempfile.TemporaryDirectory() as tmp:
        t1, w1 = throughput(1, spec, Path(tmp))
        t2, w2 = throughput(2, spec, Path(tmp))
    r1, r2 = raw_throughput(1, spec), raw_throughput(2, spec)
    eff = t2 / (2 * t1)
    print("| workers | study runs/min | mean run wall [s] | plain process pool runs/min |")
    print("|---|---|---|---|")
    print(f"| 1 | {t1:.1f} | {w1:.2f} | {r1:.1f} |")
    print(f"| 2 | {t2:.1f} | {w2:.2f} | {r2:.1f} |")
    print(f"scaling efficiency throughput2 / (2 · throughput1) = {eff:.3f} (target ≥ 0.9); "
          f"the same runs in a plain process pool: {r2 / (2 * r1):.3f} (this machine's "
          f"ceiling); study / plain pool at 2 workers: {t2 / r2:.3f}\n")
    if args.no_estimate:
        return

    # 2. the paper's study ----------------------------------------------------------------
    g1, g2 = args.gens
    settings = paper_settings()
    by_id = {s.id: s for s in settings}
    sampled = [s.id for s in settings] if args.all_settings else list(SAMPLES)
    run_time(1, by_id[1], 2, pop=20)  # load the kernels (not timed)
    t500: dict[tuple[int, int], float] = {}
    print(f"per-run time at N = {PAPER_N}: timed at G = {g1} and {g2}, "
          f"t(G) = a + b·G extrapolated to G = {PAPER_G}")
    print("| task | setting | t(G1) [s] | t(G2) [s] | ms/gen | t(500) [s] |")
    print("|---|---|---|---|---|---|")
    for k in (1, 2, 3):
        for sid in sampled:
            a1 = run_time(k, by_id[sid], g1)
            a2 = run_time(k, by_id[sid], g2)
            slope = max(0.0, (a2 - a1) / (g2 - g1))
            t500[k, sid] = a1 + slope * (PAPER_G - g1)
            print(f"| {k} | {sid} {by_id[sid].name} | {a1:.3f} | {a2:.3f} | {1e3 * slope:.1f} "
                  f"| {t500[k, sid]:.1f} |")

    rows = []
    total = 0.0
    for k in (1, 2, 3):
        for alg in ("GA", "PSO", "DE", "BBBC"):
            members = [s for s in settings if s.algorithm == alg]
            times = [t500[k, s.id if args.all_settings else representative(s)] for s in members]
            cpu = PAPER_RUNS * sum(times)
            total += cpu
            rows.append((k, alg, len(members), statistics.fmean(times), cpu))
    print(f"\nthe paper's study: 58 settings × {PAPER_RUNS} runs × 3 tasks = 8700 runs, "
          f"N = {PAPER_N}, G = {PAPER_G}")
    print("| task | algorithm | settings | s/run | runs | CPU h |")
    print("|---|---|---|---|---|---|")
    for k, alg, n, mean, cpu in rows:
        print(f"| {k} | {alg} | {n} | {mean:.1f} | {n * PAPER_RUNS} | {cpu / 3600:.2f} |")
    workers = cores
    wall = total / (workers * min(1.0, eff))
    print(f"| all | | 58 | {total / 8700:.1f} | 8700 | {total / 3600:.1f} |")
    print(f"\nestimated wall time on {workers} workers at efficiency {min(1.0, eff):.3f}: "
          f"{wall / 3600:.1f} h (target ≤ 48 h; the original used 121 computers)")

    if not args.no_check:
        full = run_time(3, by_id[1], PAPER_G)
        ratio = full / t500[3, 1]
        print(f"check: one full run (task 3, setting 1, G = {PAPER_G}): {full:.1f} s, "
              f"extrapolated {t500[3, 1]:.1f} s (ratio {ratio:.2f}); the estimate scaled by "
              f"that ratio: {ratio * wall / 3600:.1f} h")


if __name__ == "__main__":
    main()
