"""Pin the algorithms' behaviour: short seeded runs whose results a refactor must keep.

Run from the repository root::

    python tests/tools/build_regression_runs.py     # rewrites tests/data/regression_runs.json

Every case is a short ``minimize`` of one algorithm configuration on a paper task; the
file stores the final optimum (a digest of x; F exact as float hex) and a digest of the
convergence log. ``tests/test_regression_runs.py`` replays the
cases and compares bit for bit. Regenerate only on purpose (a change that is meant to
move the numbers), and say so in the commit message.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "tests" / "data" / "regression_runs.json"

#: (case name, algorithm class name, constructor keywords, ranking keywords or None)
CASES: list[tuple[str, str, dict[str, Any], dict[str, Any] | None]] = [
    ("ga", "GA", {}, None),
    ("ga_pm02_a0419", "GA", {"alpha": 0.419, "prob_mut": 0.2}, None),
    ("ga_adaptive", "GA", {}, {"penalty": "adaptive", "window": 3}),
    ("ga_feasibility", "GA", {}, {"penalty": "feasibility"}),
    ("pso", "PSO", {"w": 0.6, "c1": 2.5, "c2": 0.5}, None),
    ("pso_default", "PSO", {}, None),
    ("pso_elitist", "PSO", {"elitist": True}, None),
    ("pso_random_v", "PSO", {"initial_velocity": "random", "max_velocity_rate": 0.1}, None),
    ("pso_adaptive", "PSO", {}, {"penalty": "adaptive", "window": 3}),
    ("de_rand1", "DE", {"variant": "rand/1"}, None),
    ("de_best1", "DE", {"variant": "best/1", "F": 1.0}, None),
    ("de_rand2", "DE", {"variant": "rand/2", "F": 0.75}, None),
    ("de_best2", "DE", {"variant": "best/2"}, None),
    ("de_ctb1", "DE", {"variant": "current-to-best/1", "F": 1.0}, None),
    ("de_ctr1", "DE", {"variant": "current-to-rand/1"}, None),
    ("de_ctr1_kF", "DE", {"variant": "current-to-rand/1", "K": "F", "CR": 0.9}, None),
    ("de_elitist", "DE", {"elitist": True}, None),
    ("de_adaptive", "DE", {}, {"penalty": "adaptive", "window": 3}),
    ("de_feasibility", "DE", {"variant": "best/1"}, {"penalty": "feasibility"}),
    ("bbbc", "BBBC", {}, None),
    ("bbbc_mass", "BBBC", {"centre": "mass"}, None),
    ("bbbc_variable", "BBBC", {"rescale": "variable"}, None),
    ("bbbc_elitist", "BBBC", {"elitist": True}, None),
    ("bbbc_adaptive", "BBBC", {"centre": "mass"}, {"penalty": "adaptive", "window": 3}),
]
TASKS = (1, 3)
POP, GEN, SEED = 24, 12, 7


def digest(a: Any) -> str:
    arr = np.ascontiguousarray(np.asarray(a, dtype=np.float64))
    return hashlib.sha256(arr.tobytes()).hexdigest()[:16]


def run_case(task: int, alg: str, kwargs: dict[str, Any],
             ranking: dict[str, Any] | None) -> dict[str, Any]:
    from pymoo.optimize import minimize

    import pymoo_sgr
    from pymoo_sgr import ConvergenceCallback, Ranking, SGRProblem, paper_task

    cls = getattr(pymoo_sgr, alg)
    extra = {} if ranking is None else {"ranking": Ranking(**ranking)}
    problem = SGRProblem(paper_task(task))
    algorithm = cls(pop_size=POP, **kwargs, **extra)
    res = minimize(problem, algorithm, ("n_gen", GEN), seed=SEED,
                   callback=ConvergenceCallback())
    log = res.algorithm.callback.data
    cols = ("IK", "LtS", "UND", "LoS", "LEN", "penalty", "first_partition_size",
            "penalty_multiplier")
    return {
        "x": digest(np.ravel(res.X)),
        "F": [float(v).hex() for v in np.ravel(res.F)],
        "log": digest(np.array([log[c] for c in cols], dtype=float)),
    }


def build() -> dict[str, Any]:
    out: dict[str, Any] = {"pop_size": POP, "n_gen": GEN, "seed": SEED, "cases": []}
    for task in TASKS:
        for name, alg, kwargs, ranking in CASES:
            out["cases"].append({"task": task, "name": name, "algorithm": alg,
                                 "kwargs": kwargs, "ranking": ranking,
                                 **run_case(task, alg, kwargs, ranking)})
    return out


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    OUT.write_text(json.dumps(build(), indent=1) + "\n")
    print(f"wrote {OUT}")
