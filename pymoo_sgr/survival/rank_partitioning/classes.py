"""Rank Partitioning as a pymoo :class:`~pymoo.core.survival.Survival` (SPEC §8–9)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from pymoo.core.population import Population
from pymoo.core.survival import Survival

from pymoo_sgr.survival.rank_partitioning.ranking import (
    Bins,
    Priority,
    RankingSpec,
    RankPartitioningError,
    ranking_spec,
)

PENALTY_MODES = ("static", "adaptive", "feasibility")
#: Key under which SGRProblem stores the static penalty R·Σ terms on each individual.
PENALTY_KEY = "sgr_penalty"
#: Key of ``algorithm.data`` where the survival leaves its per-generation summary.
INFO_KEY = "sgr_rank_partitioning"
_STATE_KEY = "sgr_adaptive_penalty"


def static_penalty(problem: Any, pop: Population, R: float | None = None) -> NDArray[np.float64]:
    """The static penalty of each individual (SPEC §8).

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


def _first_partition(K: NDArray, penalty: str, best: int | None = None) -> int:
    if len(K) == 0:
        return 0
    if best is None:
        best = int(np.lexsort(K.T[::-1])[0])
    j = 2 if penalty == "feasibility" else 1  # (CV and) the first Rank Partitioning key
    return int(np.count_nonzero(np.all(K[:, :j] == K[best, :j], axis=1)))


class RankPartitioning(Survival):
    """Rank Partitioning survival: the population best-first, truncated to ``n_survive``.

    Sets each individual's ``rank`` to its 0-based position in the order (0 = best, as in
    pymoo's own survivals; the SPEC's 1-based rank is ``rank + 1``).

    Args:
        priority: objectives, most important first (default IK > LtS > UND > LoS > LEN).
        bins: bin sizes per objective, merged over the defaults {IK: 0.5, LEN: 5.0}.
        penalty: ``"static"`` (the paper's: f1' = IK + R·Σ terms), ``"adaptive"`` (the
            original's default: f1' = IK + max(1, λ)·static, λ adapted over the last
            ``window`` generations' best individuals), or ``"feasibility"`` (pymoo's
            CV-first order, then Rank Partitioning without penalty among equal CV).
        R: penalty factor. None uses the problem's own static penalty (``sgr_penalty``,
            SGRProblem's option ``R``, default 100); a number rescales it. Problems without
            ``sgr_penalty`` are penalised with R·CV (R = 100 when None).
        lambda0: initial adaptive-penalty factor λ₀ (SPEC §8: 50); λ never drops below 1.
        window: generations of best individuals the adaptive rule looks at (10).
        beta_feasible: λ ← λ / beta_feasible when the window's bests are all feasible (1.75).
        beta_infeasible: λ ← beta_infeasible · λ when they are all infeasible (1.05).
    """

    def __init__(
        self,
        priority: Priority = None,
        bins: Bins = None,
        penalty: str = "static",
        R: float | None = None,
        lambda0: float = 50.0,
        window: int = 10,
        beta_feasible: float = 1.75,
        beta_infeasible: float = 1.05,
    ) -> None:
        super().__init__(filter_infeasible=False)
        if penalty not in PENALTY_MODES:
            raise RankPartitioningError(
                f"unknown penalty mode {penalty!r}; use one of {PENALTY_MODES}"
            )
        if R is not None and not (np.isfinite(R) and R >= 0):
            raise RankPartitioningError(f"R must be a finite number >= 0, got {R}")
        if not (np.isfinite(lambda0) and lambda0 > 0):
            raise RankPartitioningError(f"lambda0 must be positive, got {lambda0}")
        if int(window) != window or window < 1:
            raise RankPartitioningError(f"window must be a positive integer, got {window}")
        if not (beta_feasible > 1 and beta_infeasible > 1):
            raise RankPartitioningError("beta_feasible and beta_infeasible must be > 1")
        self.spec: RankingSpec = ranking_spec(priority, bins)
        self.penalty = penalty
        self.R = R
        self.lambda0 = float(lambda0)
        self.window = int(window)
        self.beta_feasible = float(beta_feasible)
        self.beta_infeasible = float(beta_infeasible)
        self._state: dict[str, Any] = self._new_state()

    # ---------------------------------------------------------------- penalty state
    def _new_state(self) -> dict[str, Any]:
        return {"lambda": self.lambda0, "window": [], "last_gen": None}

    def _get_state(self, algorithm: Any | None) -> dict[str, Any]:
        """Adaptive state: per run in ``algorithm.data`` when an algorithm is known."""
        if algorithm is None or not isinstance(getattr(algorithm, "data", None), dict):
            return self._state
        return algorithm.data.setdefault(_STATE_KEY, self._new_state())

    def penalty_multiplier(self, algorithm: Any | None = None) -> float:
        """The factor applied to the static penalty now (1 unless adaptive)."""
        if self.penalty != "adaptive":
            return 1.0
        return max(1.0, self._get_state(algorithm)["lambda"])

    def _update_adaptive(self, feasible_best: bool, algorithm: Any | None) -> None:
        st = self._get_state(algorithm)
        gen = getattr(algorithm, "n_gen", None)
        if gen is not None and gen == st["last_gen"]:
            return  # at most one update per generation
        st["last_gen"] = gen
        win = st["window"]
        win.append(bool(feasible_best))
        if len(win) <= self.window:  # the original first fills its window
            return
        del win[0]
        if all(win):
            st["lambda"] = max(1.0, st["lambda"] / self.beta_feasible)
        elif not any(win):
            st["lambda"] = st["lambda"] * self.beta_infeasible

    # ---------------------------------------------------------------- ranking
    def keys(self, problem: Any, pop: Population, algorithm: Any | None = None) -> NDArray:
        """Sort keys of ``pop`` under this survival's settings (no state change)."""
        F = pop.get("F")
        if F.dtype == object:
            raise RankPartitioningError("population is not evaluated (F missing)")
        if self.penalty == "feasibility":
            cv = pop.get("CV").astype(float).reshape(-1)
            return self.spec.keys(F, None, cv)
        pen = static_penalty(problem, pop, self.R) * self.penalty_multiplier(algorithm)
        return self.spec.keys(F, pen)

    def order(self, problem: Any, pop: Population, algorithm: Any | None = None) -> NDArray:
        """Indices of ``pop`` best-first (no state change)."""
        K = self.keys(problem, pop, algorithm)
        return np.lexsort(K.T[::-1]) if len(K) else np.empty(0, dtype=np.intp)

    def first_partition_size(
        self, problem: Any, pop: Population, algorithm: Any | None = None
    ) -> int:
        """How many individuals of ``pop`` share the best one's first key (IK bin)."""
        return _first_partition(self.keys(problem, pop, algorithm), self.penalty)

    def _do(
        self,
        problem: Any,
        pop: Population,
        *args: Any,
        n_survive: int | None = None,
        random_state: Any = None,
        algorithm: Any = None,
        **kwargs: Any,
    ) -> Population:
        K = self.keys(problem, pop, algorithm)
        I = np.lexsort(K.T[::-1])  # noqa: E741
        rank = np.empty(len(pop), dtype=int)
        rank[I] = np.arange(len(pop))
        pop.set("rank", rank)
        best = I[0]
        first = _first_partition(K, self.penalty, best)
        first = min(first, len(pop) if n_survive is None else n_survive)  # among survivors
        if self.penalty == "adaptive":
            feasible = static_penalty(problem, pop[[best]], self.R)[0] <= 0.0
            self._update_adaptive(bool(feasible), algorithm)
        if algorithm is not None and isinstance(getattr(algorithm, "data", None), dict):
            algorithm.data[INFO_KEY] = {
                "n_gen": getattr(algorithm, "n_gen", None),
                "first_partition_size": first,
                "penalty_multiplier": self.penalty_multiplier(algorithm),
            }
        return pop[I[:n_survive]]
