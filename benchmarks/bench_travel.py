"""Does trunk sharing give shorter visiting plans at the same rank on the paper's five
objectives? The paper's GA with and without the trunk-sharing mutation, with and without
TRAVEL as a sixth objective, on the paper's tasks.

Variants (each run from the same seed; the GA is the paper's: α = 0.5, the dynamic random
mutation, μ+λ Rank Partitioning, the static penalty):

* ``base``   GA on the five objectives (the paper's run);
* ``op``     GA whose mutation is followed by trunk sharing (``TrunkSharingMutation``);
* ``travel`` GA on six objectives: TRAVEL ranked after LEN;
* ``both``   the two together;
* ``early``  the two together, TRAVEL ranked third (IK, LtS, TRAVEL, UND, LoS, LEN): what
  a shorter plan costs when it may outrank UND.

Per task, seed and variant: the best design's five objectives and feasibility; how it
compares with the base run of the same seed by the paper's Rank Partitioning of the five
objectives — ``same`` (the same partition: equal IK bin (0.5 cm, penalty included), LtS,
UND, LoS and LEN bin (5 cm)), ``better`` or ``worse`` (and the first objective that
decides); its plan's total (TRAVEL, cm, the open plan of ``Design.visiting_plan``, for
every variant); how many of its moves keep more than joint 1 (a shared trunk); the wall
time. Then per task and variant: the median TRAVEL relative to the base run, and how
many seeds gave a shorter plan at the same rank or better.

    python benchmarks/bench_travel.py [--tasks 1 2 3] [--seeds 1 2 3 4 5] [--pop 200]
        [--gen 200] [--prob 0.5] [--max-depth 5] [--pairing random|nearest]
        [--variants base op travel both early] [--json results.json]

Runs one after another on one thread each; the wall times are what the machine gave.
"""

from __future__ import annotations

import argparse
import json
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402

from pymoo_sgr import GA, OBJECTIVES, Ranking, SGRProblem, paper_task  # noqa: E402
from pymoo_sgr.operators import TrunkSharingMutation  # noqa: E402
from pymoo_sgr.survival.rank_partitioning import ranking_spec  # noqa: E402

#: name: (trunk-sharing operator, TRAVEL objective, ranking priority (None: the default))
VARIANTS = {"base": (False, False, None), "op": (True, False, None),
            "travel": (False, True, None), "both": (True, True, None),
            "early": (True, True, ("IK", "LtS", "TRAVEL", "UND", "LoS", "LEN"))}
_PAPER = ranking_spec()  # the paper's five objectives, bins IK 0.5 cm, LEN 5 cm
_N_BINNED = len(OBJECTIVES)  # the keys of the five objectives at their bins


def run(task: int, seed: int, variant: str, args: argparse.Namespace) -> dict:
    op, travel, priority = VARIANTS[variant]
    problem = SGRProblem(paper_task(task), travel=travel)
    mutation = TrunkSharingMutation(prob=args.prob, max_depth=args.max_depth,
                                    pairing=args.pairing) if op else None
    algorithm = GA(pop_size=args.pop, mutation=mutation, ranking=Ranking(priority=priority))
    t0 = time.perf_counter()
    res = minimize(problem, algorithm, ("n_gen", args.gen), seed=seed)
    wall = time.perf_counter() - t0
    design = problem.decode(res.X)
    plan = design.visiting_plan()
    trunk = sum(1 for s in plan.steps[1:] if all(j.joint > 2 for j in s.joints))
    return {"task": task, "seed": seed, "variant": variant,
            "F": [design.objectives[k] for k in OBJECTIVES], "penalty": design.penalty,
            "feasible": design.feasible, "travel": plan.total, "trunk_moves": trunk,
            "moves": len(plan.steps) - 1, "wall_s": wall}


def compare(row: dict, base: dict) -> str:
    """'same', 'better (K)' or 'worse (K)': the row against the base run by the paper's
    Rank Partitioning at its bins; K the first objective that decides."""
    ka, kb = (_PAPER.keys(np.array(r["F"]), r["penalty"])[0, :_N_BINNED] for r in (row, base))
    diff = np.flatnonzero(ka != kb)
    if diff.size == 0:
        return "same"
    k = int(diff[0])
    return f"{'better' if ka[k] < kb[k] else 'worse'} ({OBJECTIVES[_PAPER.columns[k]]})"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--pop", type=int, default=200)
    ap.add_argument("--gen", type=int, default=200)
    ap.add_argument("--prob", type=float, default=0.5,
                    help="probability of trunk sharing per offspring")
    ap.add_argument("--max-depth", type=int, default=5, help="deepest shared joint")
    ap.add_argument("--pairing", default="random", choices=("random", "nearest"),
                    help="which configurations take the donor's trunk")
    ap.add_argument("--variants", nargs="+", default=["base", "op", "travel", "both"],
                    choices=list(VARIANTS))
    ap.add_argument("--json", help="also write every row to this file")
    args = ap.parse_args()
    if "base" not in args.variants:
        args.variants.insert(0, "base")
    print(f"paper GA, N = {args.pop}, G = {args.gen}; trunk sharing p = {args.prob}, "
          f"joints up to {args.max_depth}, pairing {args.pairing}; load average "
          f"{os.getloadavg()[0]:.1f}")
    head = (f"{'task':>4} {'seed':>4} {'variant':>7} {'IK':>8} {'LtS':>4} {'UND':>4} "
            f"{'LoS':>4} {'LEN':>7} {'feas':>5} {'vs base (5 obj.)':>17} {'TRAVEL':>8} "
            f"{'trunk':>6} {'wall s':>7}")
    print(head)
    rows: list[dict] = []
    for task in args.tasks:
        for seed in args.seeds:
            base = None
            for variant in args.variants:
                row = run(task, seed, variant, args)
                base = row if variant == "base" else base
                row["vs_base"] = compare(row, base)
                rows.append(row)
                ik, lts, und, los, length = row["F"]
                print(f"{task:>4} {seed:>4} {variant:>7} {ik:>8.3f} {lts:>4.0f} {und:>4.0f} "
                      f"{los:>4.0f} {length:>7.2f} {'yes' if row['feasible'] else 'no':>5} "
                      f"{row['vs_base']:>17} {row['travel']:>8.1f} "
                      f"{row['trunk_moves']:>2}/{row['moves']:<3} {row['wall_s']:>7.1f}",
                      flush=True)
    print("\nper task and variant, over the seeds: TRAVEL / base TRAVEL (median, range); "
          "rank on the five objectives against base; shorter plan at the same rank or "
          "better; mean wall time")
    print(f"{'task':>4} {'variant':>7} {'TRAVEL ratio':>22} {'better/same/worse':>18} "
          f"{'shorter & not worse':>20} {'wall s':>7}")
    for task in args.tasks:
        base = {r["seed"]: r for r in rows if r["task"] == task and r["variant"] == "base"}
        for variant in args.variants:
            mine = [r for r in rows if r["task"] == task and r["variant"] == variant]
            ratio = np.array([r["travel"] / base[r["seed"]]["travel"] for r in mine])
            verdict = [r["vs_base"].split()[0] for r in mine]
            counts = "/".join(str(verdict.count(v)) for v in ("better", "same", "worse"))
            wins = sum(r["travel"] < base[r["seed"]]["travel"] and not v == "worse"
                       for r, v in zip(mine, verdict, strict=True))
            print(f"{task:>4} {variant:>7} {np.median(ratio):>8.3f} "
                  f"({ratio.min():.3f}-{ratio.max():.3f}) {counts:>18} "
                  f"{wins:>14}/{len(mine):<5} {np.mean([r['wall_s'] for r in mine]):>7.1f}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"settings": vars(args), "rows": rows}, fh, indent=1)


if __name__ == "__main__":
    main()
