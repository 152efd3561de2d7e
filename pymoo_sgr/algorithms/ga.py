"""The paper's genetic algorithm on pymoo's GA class."""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.algorithms.soo.nonconvex.ga import GA as PymooGA
from pymoo.core.population import Population
from pymoo.operators.sampling.rnd import FloatRandomSampling

from pymoo_sgr.algorithms._base import RankedMixin, algorithm_ranking
from pymoo_sgr.core.options import check_options
from pymoo_sgr.operators import BLXAlphaCrossover, RandomResetMutation, RankTournamentSelection
from pymoo_sgr.output import SGROutput
from pymoo_sgr.survival.rank_partitioning import Ranking, RankPartitioning


class GA(RankedMixin, PymooGA):
    """pymoo's GA with the paper's operators and (μ+λ) Rank Partitioning survival.

    Defaults: binary tournament on rank, BLX-α crossover (``alpha``, p_c = 1), random
    mutation with ``prob_mut`` per individual (a number or ``"dynamic"``: 1.0 falling to 0
    over the run), Rank Partitioning survival with the static penalty, no duplicate
    elimination, :class:`~pymoo_sgr.output.SGROutput` for ``verbose=True``. Any operator
    can be replaced by passing it. The paper's 12 settings are ``alpha`` in {0.5, 0.419,
    0.381} × ``prob_mut`` in {0.2, 0.4, 0.6, "dynamic"}, with ``pop_size=500`` (pymoo's
    default 100 is kept here). The run equals pymoo's own ``GA`` given the same operators
    and ``eliminate_duplicates=False``; only the reported optimum differs.

    ``ranking`` (a :class:`~pymoo_sgr.Ranking`: priorities, bins, penalty mode) is what
    the survival, the tournament, the best-so-far and the output ask; by default the
    survival's, or the paper's.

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
        ranking: Ranking | None = None,
        **kwargs: Any,
    ) -> None:
        check_options(pop_size=pop_size, alpha=alpha, prob_mut=prob_mut,
                      n_offsprings=n_offsprings)
        kwargs.setdefault("return_least_infeasible", True)
        termination = kwargs.pop("termination", None)
        ranking = algorithm_ranking(ranking, survival)
        super().__init__(
            pop_size=pop_size,
            sampling=FloatRandomSampling() if sampling is None else sampling,
            selection=RankTournamentSelection() if selection is None else selection,
            crossover=BLXAlphaCrossover(alpha=alpha) if crossover is None else crossover,
            mutation=RandomResetMutation(prob=prob_mut) if mutation is None else mutation,
            survival=RankPartitioning(ranking) if survival is None else survival,
            eliminate_duplicates=eliminate_duplicates,
            n_offsprings=n_offsprings,
            output=SGROutput() if output is None else output,
            **kwargs,
        )
        self.ranking = ranking
        # pymoo's GA forces its single-objective default termination; keep the caller's
        self.termination = termination

    def _candidate_best(self, pop: Population) -> int:
        rank = pop.get("rank")
        if isinstance(self.survival, RankPartitioning) and rank.dtype != object:
            return int(np.argmin(rank))  # ranked by the survival just now
        return super()._candidate_best(pop)
