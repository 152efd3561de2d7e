"""Rank Partitioning as a pymoo :class:`~pymoo.core.survival.Survival`, and the check that
an algorithm's mating can use it."""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.algorithms.soo.nonconvex.ga import comp_by_cv_and_fitness
from pymoo.core.population import Population
from pymoo.core.survival import Survival

from pymoo_sgr.survival.rank_partitioning.ranker import Ranking
from pymoo_sgr.survival.rank_partitioning.ranking import RankPartitioningError


class RankPartitioning(Survival):
    """Rank Partitioning survival: the population best-first, truncated to ``n_survive``.

    Sets each individual's ``rank`` to its 0-based position in the order (0 = best, as in
    pymoo's own survivals; the paper numbers ranks from 1, i.e. ``rank + 1``) and reports
    the best to the ranking (which adapts λ under the adaptive penalty, once per
    generation). In an algorithm that is not pymoo_sgr's own it also sets ``crowding`` to
    ``-rank``, so that a tournament that breaks ties by crowding distance (larger wins),
    as pymoo's NSGA2 does, prefers the better Rank Partitioning rank.

    ``RankPartitioning(ranking=Ranking(...))`` uses the given :class:`Ranking`; otherwise
    the keywords build one (``priority``, ``bins``, ``penalty``, ``R``, ``lambda0``,
    ``window``, ``beta_feasible``, ``beta_infeasible``: see :class:`Ranking`).
    """

    def __init__(self, ranking: Ranking | None = None, **kwargs: Any) -> None:
        super().__init__(filter_infeasible=False)
        if ranking is not None and kwargs:
            raise RankPartitioningError("ranking: give either a ranking or its keywords, "
                                        "not both")
        if ranking is not None and not isinstance(ranking, Ranking):
            raise RankPartitioningError(f"ranking: expected a Ranking, got "
                                        f"{type(ranking).__name__}")
        self.ranking = Ranking(**kwargs) if ranking is None else ranking

    def _do(self, problem: Any, pop: Population, *args: Any, n_survive: int | None = None,
            algorithm: Any = None, **kwargs: Any) -> Population:
        check_mating(algorithm)
        order = self.ranking.order(problem, pop)
        ranks = np.empty(len(pop), dtype=int)
        ranks[order] = np.arange(len(pop))
        pop.set("rank", ranks)
        if getattr(algorithm, "ranking", None) is None:  # a third-party algorithm
            pop.set("crowding", -ranks.astype(float))
        self.ranking.observe(problem, pop[order[0]], getattr(algorithm, "n_gen", None))
        return pop[order[:n_survive]]


def check_mating(algorithm: Any) -> None:
    """Raise RankPartitioningError, naming what to pass instead, when ``algorithm`` mates
    with a selection that cannot compare several objectives.

    pymoo's ``GA`` mates with a tournament (``comp_by_cv_and_fitness``) that compares two
    designs' whole objective vectors, which fails on the first pair of feasible designs
    with more than one objective. SGRProblem calls this before its first evaluation, and
    the survival on every call; any other algorithm passes.
    """
    if algorithm is None or not isinstance(getattr(algorithm, "survival", None),
                                           RankPartitioning):
        return
    selection = getattr(getattr(algorithm, "mating", None), "selection", None)
    if getattr(selection, "func_comp", None) is not comp_by_cv_and_fitness:
        return
    n_obj = getattr(getattr(algorithm, "problem", None), "n_obj", 2)
    if n_obj == 1:
        return
    raise RankPartitioningError(
        f"{type(algorithm).__name__}(survival=RankPartitioning()) mates with pymoo's "
        "tournament on whole objective vectors, which cannot compare several objectives: "
        "also pass selection=RankTournamentSelection() (from pymoo_sgr.operators), or use "
        "pymoo_sgr.GA, which has both")
