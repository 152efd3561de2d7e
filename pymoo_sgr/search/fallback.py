"""The search's safety net: one run of the paper's GA on the whole problem, when the
search's own design is infeasible or leaves a target off its segment.

The search's runs build every configuration by landing a node on its target's segment.
A target that no node can land on (out of reach of the links before it, or only within
reach through an obstacle) leaves them with an unlanded configuration, and a task
without any feasible design leaves them comparing infeasible ones — the ground where the
paper's GA, searching every angle at once, does well. So when the best design of the
runs is infeasible or has IK > 0, the search also runs the paper's GA (study setting 4:
α = 0.5, dynamic mutation; N = ``fallback_pop``, G = ``fallback_gen``) with the search's
own seed — at the default budget the very run ``pymoo-sgr optimize TASK --setting 4
--seed S`` makes — and keeps the better design by Rank Partitioning (the runs' on a tie).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pymoo.optimize import minimize

from pymoo_sgr.algorithms import known_settings
from pymoo_sgr.problem import SGRProblem
from pymoo_sgr.search.budget import FALLBACK_SETTING, SearchBudget
from pymoo_sgr.survival.rank_partitioning import PENALTY_KEY


@dataclass(frozen=True)
class FallbackResult:
    """The fallback GA's best design: x, F (5,), penalty, and the designs it evaluated."""

    x: np.ndarray
    F: np.ndarray
    penalty: float
    designs: int


def needs_fallback(F: np.ndarray, penalty: float, feasible: bool) -> bool:
    """Is a design of the runs one the fallback GA should try to beat: infeasible, or
    with a target off its segment (IK > 0)?"""
    return (not feasible) or penalty > 0.0 or float(F[0]) > 0.0


def run_fallback(problem: SGRProblem, seed: int, budget: SearchBudget) -> FallbackResult:
    """One run of the paper's GA (setting 4) on ``problem`` with ``seed`` and the
    budget's fallback population and generations (``budget.fallback_gen`` >= 1)."""
    algorithm = known_settings()[FALLBACK_SETTING].build(pop_size=budget.fallback_pop)
    res = minimize(problem, algorithm, ("n_gen", budget.fallback_gen), seed=int(seed))
    best = res.opt[0]
    return FallbackResult(x=np.asarray(best.X, float), F=np.asarray(best.F, float),
                          penalty=float(best.get(PENALTY_KEY)),
                          designs=int(res.algorithm.evaluator.n_eval))
