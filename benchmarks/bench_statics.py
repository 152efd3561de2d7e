"""Do the searches return designs that hold their weight when the pressure is tight?

Per task (the paper's three and the shelf of examples/custom_task.py, not tuned on), with
a 2.5 cm tube of 0.1 g/cm and a 5 g tip: first without a pressure, the pressure the
default search's design (budget ``tiny``, seed 1) needs, p0; then with the pressure set
to ``--factor`` × p0 (default 0.98: the check is active for that design), the default
search (seeds 1..S) and the paper's GA (setting 1, N = 100, G = 100, seeds 1..S): how many
return a feasible design that holds, and the pressures their designs need.
Run: ``python benchmarks/bench_statics.py [--seeds 3] [--factor 0.98]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

from pymoo.optimize import minimize  # noqa: E402

from pymoo_sgr import SGRProblem, design_robot, paper_settings, paper_task, statics  # noqa: E402

sys.path.insert(0, str(Path(__file__).parents[1] / "examples"))
from custom_task import shelf_task  # noqa: E402

BODY = {"body_radius": 2.5, "body_mass": 0.1, "tip_mass": 5.0}


def _ga(task, seed: int):
    p = SGRProblem(task)
    res = minimize(p, paper_settings()[0].build(pop_size=100), ("n_gen", 100), seed=seed)
    return p.decode(res.X)


def _search(task, seed: int):
    return design_robot(task, seed=seed, workers=1, budget="tiny").design


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--factor", type=float, default=0.98)
    args = ap.parse_args()
    tasks = [(f"paper {k}", paper_task(k)) for k in (1, 2, 3)] + [("shelf", shelf_task())]
    print(f"{'task':>8} {'p0 kPa':>7} {'p kPa':>7} {'method':>7} {'hold':>5} "
          "pressures needed (kPa) / violations")
    for name, base in tasks:
        free = dataclasses.replace(base, **BODY)
        p0 = statics(_search(free, 1)).max_pressure_needed
        p = round(args.factor * p0, 3)
        task = dataclasses.replace(free, pressure=p)
        for method, run in (("search", _search), ("GA", _ga)):
            needs, ok = [], 0
            for seed in range(1, args.seeds + 1):
                d = run(task, seed)
                s = statics(d)
                good = d.feasible and bool(s.holds_all)
                ok += good
                needs.append(f"{s.max_pressure_needed:.3f}" + ("" if good else "*"))
            print(f"{name:>8} {p0:>7.3f} {p:>7.3f} {method:>7} {ok:>2}/{args.seeds} "
                  + " ".join(needs), flush=True)
    print("(* = infeasible or wrinkles)")


if __name__ == "__main__":
    main()
