"""The default search against the paper's best designs, and its cost in paper GA runs.

    python benchmarks/bench_quality.py [--tasks 1 2 3] [--seeds 1 2 3] [--workers auto]
        [--budget default] [--body-radius R]
    python benchmarks/bench_quality.py --random K --seed S [--task-seeds T ...]

For each paper task: one paper GA run, ``pymoo-sgr optimize paper:K --setting 4`` (α =
0.5, dynamic mutation, N = G = 500, seed 1), timed before and after the task's search
rows; then, per seed, the default search, ``pymoo-sgr optimize paper:K --seed S``. Both
are timed as the user runs them: the whole command in a new process (start-up, the work,
writing design.json, cutlist.csv and log.csv; ``--no-plot`` leaves the picture out of
both). Each row shows the design found (IK, LtS, UND, LoS, LEN; feasibility), whether
Rank Partitioning ranks it at or above the paper's rank-1 design of the task (the
paper's IK includes the penalty: its designs are feasible), the search's wall time and
the ratio to the shorter of the task's two GA runs. Targets, on every row: at or above
the paper, ratio ≤ 5. The machine's load average (1 min) is printed with every row:
timings taken while other work runs are not comparable.

With ``--body-radius R`` (cm) the tasks are the paper's with material lost in bends
(``body_radius: R``, written to a task file). The paper has no designs for them, so each
search row is compared with the task's GA run instead: both designs are printed, and
"≥ GA run" says whether Rank Partitioning ranks the search's design at or above the GA
run's (seed 1; the better-ranked of the two GA commands' designs, which are the same).

With ``--random K --seed S`` the tasks are K generated ones (``pymoo-sgr tasks random
--seed T`` for T = S, S + 1, …, S + K − 1; or the seeds given by ``--task-seeds``), and
on each, in one process and one after the other, one paper GA run (setting 4, N = G =
500, seed 1) and the search with ``--workers`` (default here 1; seed 1), each timed
around the call alone (both evaluate on one numba thread, so each side uses one core;
the two alternate, so the machine's load weighs on both alike). Per task: both designs,
which Rank Partitioning ranks higher (">=" when the GA's is not ranked above the
search's), the wall-time ratio (search / GA) and the load; at the end the share of tasks
where the search ranks at or above the GA and the worst ratio. Targets: at or above the
GA on all but at most one task in 30, ratio <= 3 on every task.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from bench_run import PAPER  # noqa: E402

from pymoo_sgr import OBJECTIVES, paper_task, rank_partitioning_better  # noqa: E402
from pymoo_sgr.task import dumps_task  # noqa: E402

#: The ratio the search must stay within: wall time over one paper GA run.
MAX_RATIO = 5.0
#: On generated tasks (workers=1 against one GA run on one core): at most this ratio.
MAX_RANDOM_RATIO = 3.0


def timed_cli(*argv: str) -> tuple[float, dict]:
    """(wall time, design.json) of ``pymoo-sgr optimize ...`` run in a new process."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        cmd = [sys.executable, "-m", "pymoo_sgr.cli", "optimize", *argv, "--out", str(out),
               "--no-plot", "--display", "none"]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        return wall, json.loads((out / "design.json").read_text())


def at_or_above_paper(objectives: dict, penalty: float, paper: tuple) -> bool:
    """Rank Partitioning does not rank the paper's row strictly above the design."""
    ours = [objectives[k] for k in OBJECTIVES]
    return not rank_partitioning_better(list(paper), ours, 0.0, penalty)


def design_cells(d: dict) -> str:
    """IK | LtS | UND | LoS | LEN | feasible of a design.json, as table cells."""
    o = d["objectives"]
    return (f"{o['IK']:.3f} | {o['LtS']:.0f} | {o['UND']:.0f} % | {o['LoS']:.0f} | "
            f"{o['LEN']:.2f} | {'yes' if d['feasible'] else 'no'}")


def _objectives(d: dict) -> tuple[list[float], float]:
    return [d["objectives"][k] for k in OBJECTIVES], float(d["penalty"])


def body_radius_rows(args: argparse.Namespace) -> bool:
    """The search against one paper GA run on the paper tasks with body radius R."""
    print(f"cores: {os.cpu_count()}, search: --workers {args.workers} --budget "
          f"{args.budget}; the paper's tasks with body_radius {args.body_radius:g} cm")
    print("| task | seed | design | IK | LtS | UND | LoS | LEN | feasible | ≥ GA run | wall | "
          "ratio | load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        for task in args.tasks:
            path = Path(tmp) / f"paper-{task}-r{args.body_radius:g}.yaml"
            path.write_text(dumps_task(replace(paper_task(task), name=path.stem,
                                               body_radius=args.body_radius)))
            load_ga = os.getloadavg()[0]
            ga_before, ga = timed_cli(str(path), "--setting", "4", "--seed", "1")
            rows = []
            for seed in args.seeds:
                load = os.getloadavg()[0]
                wall, d = timed_cli(str(path), "--seed", str(seed), "--workers",
                                    args.workers, "--budget", args.budget)
                rows.append((seed, wall, d, load))
            ga_after, ga2 = timed_cli(str(path), "--setting", "4", "--seed", "1")
            if _objectives(ga) != _objectives(ga2):  # a seeded run is deterministic
                print(f"warning: the two GA runs of task {task} differ")
            ga_wall = min(ga_before, ga_after)
            ga_F, ga_pen = _objectives(ga)
            for seed, wall, d, load in rows:
                F, pen = _objectives(d)
                above = not rank_partitioning_better(ga_F, F, ga_pen, pen)
                ok &= above
                print(f"| {task} | {seed} | search | {design_cells(d)} | "
                      f"{'yes' if above else 'NO'} | {wall:.1f} s | {wall / ga_wall:.2f} | "
                      f"{load:.2f} |", flush=True)
            print(f"| {task} | 1 | GA run (setting 4) | {design_cells(ga)} |  | "
                  f"{ga_before:.1f} / {ga_after:.1f} s |  | {load_ga:.2f} |", flush=True)
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")
    print("every search row at or above the GA run: " + ("yes" if ok else "NO"))
    return ok


def _design_text(d) -> str:
    o = d.objectives
    state = "feasible" if d.feasible else f"INFEASIBLE (penalty {d.penalty:.4g})"
    return (f"{o['IK']:.3f} / {o['LtS']:.0f} / {o['UND']:.0f} % / {o['LoS']:.0f} / "
            f"{o['LEN']:.2f} {state}")


def random_rows(args: argparse.Namespace) -> bool:
    """The search against one paper GA run on generated tasks (see the module docstring)."""
    from pymoo.optimize import minimize

    from pymoo_sgr.algorithms import known_settings
    from pymoo_sgr.cli.tasks import describe
    from pymoo_sgr.problem import SGRProblem
    from pymoo_sgr.search import design_robot
    from pymoo_sgr.task.random import random_task

    seeds = args.task_seeds or list(range(args.seed, args.seed + args.random))
    workers = 1 if args.workers == "auto" else int(args.workers)
    print(f"cores: {os.cpu_count()}, search: workers={workers} budget={args.budget} seed 1; "
          f"GA: setting 4, N = G = 500, seed 1; task seeds {seeds}")
    # compile / load the numba kernels once, outside the timings
    design_robot("paper:1", seed=1, workers=1, budget="tiny")
    warm = SGRProblem(random_task(seeds[0]))
    minimize(warm, known_settings()[4].build(pop_size=10), ("n_gen", 2), seed=1)
    print(f"uptime at the start: {os.popen('uptime').read().strip()}", flush=True)
    at_or_above, ratios = 0, []
    for ts in seeds:
        task = random_task(ts)
        problem = SGRProblem(task)
        load = os.getloadavg()[0]
        t0 = time.perf_counter()
        res = minimize(problem, known_settings()[4].build(pop_size=500), ("n_gen", 500), seed=1)
        ga_wall = time.perf_counter() - t0
        ga = problem.decode(res.X)
        t0 = time.perf_counter()
        result = design_robot(task, seed=1, workers=workers, budget=args.budget)
        wall = time.perf_counter() - t0
        d = result.design
        F, G = ([x.objectives[k] for k in OBJECTIVES] for x in (d, ga))
        ga_better = rank_partitioning_better(G, F, ga.penalty, d.penalty)
        search_better = rank_partitioning_better(F, G, d.penalty, ga.penalty)
        at_or_above += not ga_better
        ratios.append(wall / ga_wall)
        fb = result.provenance["fallback"]
        note = ("fallback GA chosen" if fb.get("chosen") else "fallback GA ran"
                if fb.get("ran") else "")
        print(f"task seed {ts}: {describe(task)}\n"
              f"    GA     {_design_text(ga)}  {ga_wall:.1f} s\n"
              f"    search {_design_text(d)}  {wall:.1f} s  {note}\n"
              f"    {'search > GA' if search_better else 'NO: GA > search' if ga_better else 'tie'}"
              f"  ratio {wall / ga_wall:.2f}  load {load:.1f}", flush=True)
    n = len(seeds)
    print(f"search at or above the GA: {at_or_above} of {n} ({100 * at_or_above / n:.0f} %); "
          f"worst ratio {max(ratios):.2f}")
    print(f"uptime at the end: {os.popen('uptime').read().strip()}")
    return at_or_above >= n - n // 30 and max(ratios) <= MAX_RANDOM_RATIO


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tasks", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--workers", default="auto")
    ap.add_argument("--budget", default="default")
    ap.add_argument("--body-radius", type=float, default=0.0, metavar="R",
                    help="the paper's tasks with this body radius (cm), compared with "
                         "one paper GA run")
    ap.add_argument("--random", type=int, metavar="K", default=0,
                    help="K generated tasks instead of the paper's (see the docstring)")
    ap.add_argument("--seed", type=int, default=1, metavar="S",
                    help="first task seed of --random (default 1)")
    ap.add_argument("--task-seeds", type=int, nargs="+", metavar="T",
                    help="the generated tasks' seeds, instead of S .. S + K - 1")
    args = ap.parse_args()
    if args.random or args.task_seeds:
        return 0 if random_rows(args) else 1
    if not args.body_radius >= 0.0:  # NaN too
        ap.error(f"--body-radius: expected a radius >= 0 cm, got {args.body_radius:g}")

    # compile / load the numba caches once, outside the timings
    timed_cli("paper:1", "--budget", "tiny", "--workers", "1")
    timed_cli("paper:1", "-a", "ga", "--pop", "10", "--gen", "2")
    if args.body_radius > 0.0:
        return 0 if body_radius_rows(args) else 1

    print(f"cores: {os.cpu_count()}, search: --workers {args.workers} --budget {args.budget}")
    print("| task | seed | IK | LtS | UND | LoS | LEN | feasible | ≥ paper rank 1 | wall | "
          "GA run | ratio | load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    ok = True
    for task in args.tasks:
        ga_before, _ = timed_cli(f"paper:{task}", "--setting", "4", "--seed", "1")
        rows = []
        for seed in args.seeds:
            load = os.getloadavg()[0]
            wall, d = timed_cli(f"paper:{task}", "--seed", str(seed), "--workers",
                                args.workers, "--budget", args.budget)
            rows.append((seed, wall, d, load))
        ga_after, _ = timed_cli(f"paper:{task}", "--setting", "4", "--seed", "1")
        ga = min(ga_before, ga_after)
        for seed, wall, d, load in rows:
            o, pen = d["objectives"], float(d["penalty"])
            feasible = bool(d["feasible"])
            above = at_or_above_paper(o, pen, PAPER[task])
            ratio = wall / ga
            ok &= above and ratio <= MAX_RATIO
            print(f"| {task} | {seed} | {o['IK']:.3f} | {o['LtS']:.0f} | {o['UND']:.0f} % | "
                  f"{o['LoS']:.0f} | {o['LEN']:.2f} | {'yes' if feasible else 'no'} | "
                  f"{'yes' if above else 'NO'} | {wall:.1f} s | {ga:.1f} s | {ratio:.2f} | "
                  f"{load:.2f} |", flush=True)
        print(f"|   | paper | {PAPER[task][0]:.2f} | {PAPER[task][1]} | {PAPER[task][2]} % | "
              f"{PAPER[task][3]} | {PAPER[task][4]:.2f} | yes | rank 1 of 2 900 |  | "
              f"{ga_before:.1f} / {ga_after:.1f} s |  |  |", flush=True)
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")
    print("every row at or above the paper, ratio <= 5: " + ("yes" if ok else "NO"))
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
