"""The paper's genetic algorithm (SPEC §10) on pymoo's GA class."""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.algorithms.soo.nonconvex.ga import GA as PymooGA
from pymoo.core.population import Population
from pymoo.core.result import Result
from pymoo.operators.sampling.rnd import FloatRandomSampling

from pymoo_sgr.operators import BLXAlphaCrossover, RandomResetMutation, RankTournamentSelection
from pymoo_sgr.options import check_options
from pymoo_sgr.survival.rank_partitioning import RankPartitioning, rank_partitioning, static_penalty


def rank_partitioning_best(algorithm: Any, pop: Population) -> int:
    """Index of the Rank-Partitioning-best individual of ``pop``.

    Uses the algorithm's :class:`RankPartitioning` survival (its penalty mode and current
    adaptive factor) when it has one, else static-penalty Rank Partitioning.
    """
    survival = getattr(algorithm, "survival", None)
    if isinstance(survival, RankPartitioning):
        return int(survival.order(algorithm.problem, pop, algorithm)[0])
    return int(rank_partitioning(pop.get("F"), static_penalty(algorithm.problem, pop))[0])


def keep_best_so_far(algorithm: Any, best: Population) -> Population:
    """The better of the algorithm's single optimum and ``best`` (the incumbent wins ties)."""
    if algorithm.opt is not None and len(algorithm.opt) == 1:
        both = Population.merge(algorithm.opt, best)
        best = both[[rank_partitioning_best(algorithm, both)]]
    return best


def single_optimum_result(res: Result) -> Result:
    """Make ``res.X``, ``res.F``, ... 1-D when the optimum is a single individual."""
    if res.opt is not None and len(res.opt) == 1 and np.ndim(res.X) == 2:
        res.X, res.F, res.CV, res.G, res.H = (
            None if v is None else v[0] for v in (res.X, res.F, res.CV, res.G, res.H)
        )
    return res


def current_best(algorithm: Any) -> Any:
    """The individual reported as "best" now: the optimum when it is a single individual
    (as in :class:`GA`), else the Rank-Partitioning-best of the population."""
    opt = getattr(algorithm, "opt", None)
    if opt is not None and len(opt) == 1:
        return opt[0]
    pop = algorithm.pop
    return pop[rank_partitioning_best(algorithm, pop)]


class GA(PymooGA):
    """pymoo's GA with the paper's operators and (μ+λ) Rank Partitioning survival.

    Defaults: binary tournament on rank, BLX-α crossover (``alpha``, p_c = 1), random
    mutation with ``prob_mut`` per individual (a number or ``"dynamic"``: 1.0 falling to 0
    over the run), Rank Partitioning survival with the static penalty, no duplicate
    elimination, :class:`~pymoo_sgr.output.SGROutput` for ``verbose=True``. Any operator
    can be replaced by passing it. The paper's 12 settings are ``alpha`` in {0.5, 0.419,
    0.381} × ``prob_mut`` in {0.2, 0.4, 0.6, "dynamic"}, with ``pop_size=500`` (pymoo's
    default 100 is kept here). The run equals pymoo's own ``GA`` given the same operators
    and ``eliminate_duplicates=False``; only the reported optimum differs.

    The optimum (``res.opt``, ``res.X``, ``res.F``, ...) is one individual: the best so far
    by Rank Partitioning (the previous optimum against the current population, so it is
    kept with non-elitist survivals too). ``res.X`` / ``res.F`` are 1-D, and an infeasible
    best is returned (``return_least_infeasible=True`` by default; check ``res.CV``).
    The termination goes to :func:`pymoo.optimize.minimize` (e.g. ``("n_gen", 500)``).
    """

    def __init__(
        self,
        pop_size: int = 100,
        sampling: Any = None,
        selection: Any = None,
        crossover: Any = None,
        mutation: Any = None,
        survival: Any = None,
        eliminate_duplicates: Any = False,
        n_offsprings: int | None = None,
        output: Any = None,
        alpha: float = 0.5,
        prob_mut: float | str = "dynamic",
        **kwargs: Any,
    ) -> None:
        from pymoo_sgr.output import SGROutput

        check_options(pop_size=pop_size, alpha=alpha, prob_mut=prob_mut)
        kwargs.setdefault("return_least_infeasible", True)
        termination = kwargs.pop("termination", None)
        super().__init__(
            pop_size=pop_size,
            sampling=FloatRandomSampling() if sampling is None else sampling,
            selection=RankTournamentSelection() if selection is None else selection,
            crossover=BLXAlphaCrossover(alpha=alpha) if crossover is None else crossover,
            mutation=RandomResetMutation(prob=prob_mut) if mutation is None else mutation,
            survival=RankPartitioning() if survival is None else survival,
            eliminate_duplicates=eliminate_duplicates,
            n_offsprings=n_offsprings,
            output=SGROutput() if output is None else output,
            **kwargs,
        )
        # pymoo's GA forces its single-objective default termination; keep the caller's
        self.termination = termination

    def _set_optimum(self) -> None:
        pop = self.pop
        rank = pop.get("rank")
        if isinstance(self.survival, RankPartitioning) and rank.dtype != object:
            best = pop[[int(np.argmin(rank))]]  # ranked by the survival just now
        else:
            best = pop[[rank_partitioning_best(self, pop)]]
        self.opt = keep_best_so_far(self, best)

    def result(self) -> Result:
        return single_optimum_result(super().result())
