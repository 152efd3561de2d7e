"""The ranking: the one object that decides which individual is better.

A :class:`Ranking` holds Rank Partitioning's settings (priority, bins), its penalty mode
and, for the adaptive penalty, the factor λ it carries from one generation to the next.
The survival, the tournament, the best-so-far, the output columns and the callback all
ask the algorithm's ranking (:func:`ranking_of`); nothing else orders individuals.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray
from pymoo.core.population import Population

from pymoo_sgr.model.objectives import objective_names
from pymoo_sgr.survival.rank_partitioning.penalty import (
    PENALTY_KEY,
    PENALTY_MODES,
    AdaptivePenalty,
    objective_matrix,
    static_penalty,
)
from pymoo_sgr.survival.rank_partitioning.ranking import (
    Bins,
    Priority,
    RankingSpec,
    RankPartitioningError,
    missing_hint,
    objective_name,
    partition_size,
    ranking_spec,
    rows_better,
)


class Ranking:
    """Rank Partitioning of pymoo populations under one penalty mode.

    Args:
        priority: objectives, most important first: names (IK, LtS, UND, LoS, LEN,
            TRAVEL, a plugin's) or F columns. Default: the problem's objectives in column
            order, IK > LtS > UND > LoS > LEN, then its extra objectives (TRAVEL with
            ``SGRProblem(task, travel=True)``, those of ``objectives=(...)``); e.g.
            ``("IK", "LtS", "TRAVEL", "UND", "LoS", "LEN")`` ranks TRAVEL third.
        bins: bin sizes per objective, merged over the defaults {IK: 0.5, LEN: 5.0} and
            the extra objectives' registered bins (TRAVEL is not binned unless given,
            e.g. ``{"TRAVEL": 10.0}``).
        penalty: ``"static"`` (the paper's: f1' = IK + R·Σ terms), ``"adaptive"`` (the
            original's default: f1' = IK + max(1, λ)·static, λ adapted over the last
            ``window`` generations' best individuals, see :class:`AdaptivePenalty`), or
            ``"feasibility"`` (pymoo's CV-first order, then Rank Partitioning without
            penalty among equal CV).
        R: penalty factor. None uses the problem's own static penalty (``sgr_penalty``,
            SGRProblem's option ``R``, default 100); a number rescales it. Problems without
            ``sgr_penalty`` are penalised with R·CV (R = 100 when None).
        lambda0: the adaptive factor's start λ₀ (50); λ never drops below 1.
        window: generations of best individuals the adaptive rule looks at (10).
        beta_feasible: λ ← λ / beta_feasible when the window's bests are all feasible (1.75).
        beta_infeasible: λ ← beta_infeasible · λ when they are all infeasible (1.05).
            The four are used only with ``penalty="adaptive"``.

    Every ordering is Rank Partitioning's sort (ties keep the population's order), so
    ``order``, ``best``, ``better`` and ``first_partition_size`` always agree.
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
        if not isinstance(penalty, str) or penalty not in PENALTY_MODES:
            raise RankPartitioningError(
                f"unknown penalty mode {penalty!r}; use one of {PENALTY_MODES}"
            )
        if R is not None and (isinstance(R, bool) or not isinstance(R, int | float | np.number)
                              or not (math.isfinite(R) and R >= 0)):
            raise RankPartitioningError(f"R must be a finite number >= 0, got {R!r}")
        self.spec: RankingSpec = ranking_spec(priority, bins)  # validates; five columns
        self._settings = (priority, bins)
        self._specs: dict[int, RankingSpec] = {}
        self.penalty = penalty
        self.R = None if R is None else float(R)
        adaptive = AdaptivePenalty(lambda0, window, beta_feasible, beta_infeasible)
        self.adaptive: AdaptivePenalty | None = adaptive if penalty == "adaptive" else None

    def __repr__(self) -> str:
        priority = self._settings[0]
        columns = ("every column in order" if priority is None else self.spec.columns)
        return (f"Ranking(columns={columns}, bins={self.spec.sizes}, "
                f"penalty={self.penalty!r}, R={self.R})")

    # ------------------------------------------------------------------ penalty
    @property
    def multiplier(self) -> float:
        """The factor applied to the static penalty now (1 unless adaptive)."""
        return 1.0 if self.adaptive is None else self.adaptive.factor

    def reset(self) -> None:
        """Forget the adaptive state (a new run starts)."""
        if self.adaptive is not None:
            self.adaptive.reset()

    def penalties(self, problem: Any, pop: Population) -> NDArray[np.float64]:
        """The penalty added to IK now: static penalty × :attr:`multiplier`."""
        return static_penalty(problem, pop, self.R) * self.multiplier

    def observe(self, problem: Any, best: Any, generation: int | None = None) -> None:
        """Report a generation's best individual (the adaptive rule; a no-op otherwise)."""
        if self.adaptive is not None:
            feasible = static_penalty(problem, Population.create(best), self.R)[0] <= 0.0
            self.adaptive.observe(bool(feasible), generation)

    # ------------------------------------------------------------------ order
    def spec_for(self, n_obj: int, names: tuple[str, ...] | None = None) -> RankingSpec:
        """The settings resolved for an F with ``n_obj`` columns (the default priority
        ranks them all, in column order) named ``names`` (a problem's
        ``objective_names``; None: the registry's order after LEN)."""
        key = (n_obj, names)
        spec = self._specs.get(key)
        if spec is None:
            spec = self._specs[key] = ranking_spec(*self._settings, n_obj=n_obj, names=names)
        return spec

    @staticmethod
    def _names(problem: Any, width: int) -> tuple[str, ...] | None:
        """The problem's objective names when they name F's ``width`` columns."""
        names = getattr(problem, "objective_names", None)
        if names is None or len(names) != width:
            return None
        return tuple(names)

    def check_problem(self, problem: Any) -> None:
        """Raise RankPartitioningError, before any evaluation, if the priority names an
        objective the problem does not have (e.g. TRAVEL without ``travel=True``)."""
        n_obj = getattr(problem, "n_obj", None)
        if getattr(problem, "rank_key", False) is True:  # F is one number; five are ranked
            n_obj = len(objective_names(problem))
        if not isinstance(n_obj, int | np.integer):
            return
        names = self._names(problem, int(n_obj))
        spec = self.spec_for(int(n_obj), names)
        missing = [objective_name(c, names) for c in spec.columns if c >= n_obj]
        if missing:
            has = ", ".join(objective_names(problem)[:n_obj])
            raise RankPartitioningError(
                f"priority: ranks {', '.join(missing)}, but the problem has {n_obj} "
                f"objectives ({has})" + missing_hint(missing))

    def keys(self, problem: Any, pop: Population) -> NDArray[np.float64]:
        """Sort keys of ``pop`` (N, k), most significant first."""
        F = objective_matrix(problem, pop)
        if F.dtype == object:
            raise RankPartitioningError("population is not evaluated (F missing)")
        width = F.shape[1] if F.ndim == 2 else 0
        spec = self.spec_for(width, self._names(problem, width))
        if self.penalty == "feasibility":
            return spec.keys(F, None, pop.get("CV").astype(float).reshape(-1))
        return spec.keys(F, self.penalties(problem, pop))

    def order(self, problem: Any, pop: Population) -> NDArray[np.intp]:
        """Indices of ``pop`` best-first."""
        K = self.keys(problem, pop)
        return np.lexsort(K.T[::-1]) if len(K) else np.empty(0, dtype=np.intp)

    def ranks(self, problem: Any, pop: Population) -> NDArray[np.int_]:
        """Each individual's 0-based rank (0 = best; the paper's rank is this + 1)."""
        order = self.order(problem, pop)
        out = np.empty(len(pop), dtype=int)
        out[order] = np.arange(len(pop))
        return out

    def best(self, problem: Any, pop: Population) -> int:
        """Index of the best individual of ``pop`` (the first of equals)."""
        return int(self.order(problem, pop)[0])

    def better(self, problem: Any, a: Population, b: Population) -> NDArray[np.bool_]:
        """Row-wise: is ``a[i]`` strictly better than ``b[i]``? Ties keep ``b``."""
        return rows_better(self.keys(problem, a), self.keys(problem, b))

    def best_so_far(self, problem: Any, incumbent: Population | None,
                    candidate: Population) -> Population:
        """The better of a single ``incumbent`` and a single ``candidate`` (the incumbent
        wins ties); the candidate when there is no single incumbent."""
        if incumbent is None or len(incumbent) != 1:
            return candidate
        both = Population.merge(incumbent, candidate)
        return both[[self.best(problem, both)]]

    def first_partition_size(self, problem: Any, pop: Population) -> int:
        """How many individuals of ``pop`` share the best one's first key (IK bin; with
        ``penalty="feasibility"`` also its CV)."""
        j = 2 if self.penalty == "feasibility" else 1
        return partition_size(self.keys(problem, pop), j)


def scored(F: Any, penalty: Any) -> Population:
    """A Population of already-scored designs, for a :class:`Ranking` to compare: F (N, k)
    or (k,) and their static penalties (N,) or a number (the ``sgr_penalty`` SGRProblem
    writes; 0 for a feasible design)."""
    F = np.atleast_2d(np.asarray(F, dtype=float))
    pop = Population.new(F=F)
    pop.set(PENALTY_KEY, np.broadcast_to(np.asarray(penalty, dtype=float), (len(F),)).copy())
    return pop


#: The ranking of algorithms that do not carry one: the paper's (static penalty).
PAPER_RANKING = Ranking()


def ranking_of(algorithm: Any) -> Ranking:
    """The ranking an algorithm uses: its own ``ranking``, else its survival's (a
    :class:`~pymoo_sgr.RankPartitioning` in a third-party algorithm), else the paper's."""
    for holder in (algorithm, getattr(algorithm, "survival", None)):
        r = getattr(holder, "ranking", None)
        if isinstance(r, Ranking):
            return r
    return PAPER_RANKING


def current_best(algorithm: Any) -> Any:
    """The individual reported as "best" now: the optimum when it is a single individual
    (as in pymoo_sgr's algorithms), else the ranking's best of the population."""
    opt = getattr(algorithm, "opt", None)
    if opt is not None and len(opt) == 1:
        return opt[0]
    pop = algorithm.pop
    return pop[ranking_of(algorithm).best(algorithm.problem, pop)]
