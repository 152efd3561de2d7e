"""Rank Partitioning as a pymoo :class:`~pymoo.core.survival.Survival` (SPEC §9)."""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.core.population import Population
from pymoo.core.survival import Survival

from pymoo_sgr.survival.rank_partitioning.ranker import Ranking


class RankPartitioning(Survival):
    """Rank Partitioning survival: the population best-first, truncated to ``n_survive``.

    Sets each individual's ``rank`` to its 0-based position in the order (0 = best, as in
    pymoo's own survivals; the SPEC's 1-based rank is ``rank + 1``) and reports the best
    to the ranking (which adapts λ under the adaptive penalty, once per generation).

    ``RankPartitioning(ranking=Ranking(...))`` uses the given :class:`Ranking`; otherwise
    the keywords build one (``priority``, ``bins``, ``penalty``, ``R``, ``lambda0``,
    ``window``, ``beta_feasible``, ``beta_infeasible``: see :class:`Ranking`).
    """

    def __init__(self, ranking: Ranking | None = None, **kwargs: Any) -> None:
        super().__init__(filter_infeasible=False)
        if ranking is not None and kwargs:
            raise TypeError("give either a ranking or its keywords, not both")
        if ranking is not None and not isinstance(ranking, Ranking):
            raise TypeError(f"ranking must be a Ranking, got {type(ranking).__name__}")
        self.ranking = Ranking(**kwargs) if ranking is None else ranking

    def _do(self, problem: Any, pop: Population, *args: Any, n_survive: int | None = None,
            algorithm: Any = None, **kwargs: Any) -> Population:
        order = self.ranking.order(problem, pop)
        ranks = np.empty(len(pop), dtype=int)
        ranks[order] = np.arange(len(pop))
        pop.set("rank", ranks)
        self.ranking.observe(problem, pop[order[0]], getattr(algorithm, "n_gen", None))
        return pop[order[:n_survive]]
