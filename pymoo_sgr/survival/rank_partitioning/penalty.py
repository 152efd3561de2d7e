"""Constraint handling for the ranking: the static penalty of a population and
the adaptive factor λ that the original multiplies it with."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from pymoo.core.population import Population

from pymoo_sgr.survival.rank_partitioning.ranking import RankPartitioningError

#: How the ranking handles constraints: the paper's static penalty, the original's
#: adaptive one, or pymoo's feasibility-first order (CV, then Rank Partitioning).
PENALTY_MODES = ("static", "adaptive", "feasibility")
#: Key under which SGRProblem stores the static penalty R·Σ terms on each individual.
PENALTY_KEY = "sgr_penalty"
#: Key under which ``SGRProblem(task, rank_key=True)`` stores the five objectives on each
#: individual (its F is then Rank Partitioning's one-number key).
OBJECTIVES_KEY = "sgr_objectives"


def objective_matrix(problem: Any, pop: Population) -> NDArray[Any]:
    """The objectives (N, k) Rank Partitioning ranks: F, or the five objectives stored as
    ``sgr_objectives`` when the problem's F is the one-number key (``rank_key=True``)."""
    return pop.get(OBJECTIVES_KEY if getattr(problem, "rank_key", False) is True else "F")


def static_penalty(problem: Any, pop: Population, R: float | None = None) -> NDArray[np.float64]:
    """The static penalty of each individual.

    SGRProblem stores R·Σ terms as ``sgr_penalty`` (with the problem's own R); ``R`` given
    here rescales it to ``R / problem.R``. A third-party problem without ``sgr_penalty``
    gets ``R · CV`` (R = 100 when not given); an unconstrained one gets 0.
    """
    pen = pop.get(PENALTY_KEY)
    if len(pen) and pen.dtype != object:
        pen = pen.astype(float).reshape(len(pop))
        if R is not None:
            r_problem = getattr(problem, "R", None)
            if r_problem is None:
                raise RankPartitioningError(
                    "R given but the problem does not expose its own penalty factor `R`"
                )
            pen = pen * (float(R) / float(r_problem))
        return pen
    cv = pop.get("CV")
    if cv.dtype == object or cv.size != len(pop):
        return np.zeros(len(pop))
    return (100.0 if R is None else float(R)) * np.maximum(cv.astype(float).reshape(-1), 0.0)


def _positive(name: str, v: Any, above: float = 0.0) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float | np.integer | np.floating) \
            or not math.isfinite(v) or v <= above:
        raise RankPartitioningError(f"{name} must be a finite number > {above:g}, got {v!r}")
    return float(v)


@dataclass
class AdaptivePenalty:
    """The original's adaptive penalty factor λ and its state over a run.

    f1' = IK + max(1, λ)·static penalty. λ starts at ``lambda0``; each generation the
    feasibility of its best individual joins a window of the last ``window`` bests (the
    window first fills up, as in the original): all feasible → λ ← λ / ``beta_feasible``
    (not below 1), all infeasible → λ ← ``beta_infeasible``·λ, mixed → unchanged.
    """

    lambda0: float = 50.0
    window: int = 10
    beta_feasible: float = 1.75
    beta_infeasible: float = 1.05
    value: float = field(init=False)
    history: list[bool] = field(init=False)
    last_generation: int | None = field(init=False)

    def __post_init__(self) -> None:
        self.lambda0 = _positive("lambda0", self.lambda0)
        w = self.window
        if isinstance(w, bool) or not isinstance(w, int | np.integer) or w < 1:
            raise RankPartitioningError(f"window must be a positive integer, got {w!r}")
        self.window = int(w)
        self.beta_feasible = _positive("beta_feasible", self.beta_feasible, 1.0)
        self.beta_infeasible = _positive("beta_infeasible", self.beta_infeasible, 1.0)
        self.reset()

    def reset(self) -> None:
        """Back to the start of a run (λ = λ₀, empty window)."""
        self.value = self.lambda0
        self.history = []
        self.last_generation = None

    @property
    def factor(self) -> float:
        """The factor applied to the static penalty now: max(1, λ)."""
        return max(1.0, self.value)

    def observe(self, feasible_best: bool, generation: int | None = None) -> None:
        """Take the feasibility of a generation's best; at most once per ``generation``."""
        if generation is not None and generation == self.last_generation:
            return
        self.last_generation = generation
        win = self.history
        win.append(bool(feasible_best))
        if len(win) <= self.window:  # the original first fills its window
            return
        del win[0]
        if all(win):
            self.value = max(1.0, self.value / self.beta_feasible)
        elif not any(win):
            self.value = self.value * self.beta_infeasible
