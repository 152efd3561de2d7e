"""Tournament selection on Rank Partitioning rank."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from pymoo.core.population import Population
from pymoo.operators.selection.tournament import TournamentSelection

from pymoo_sgr.operators.schedule import operator_checks
from pymoo_sgr.survival.rank_partitioning import ranking_of


def population_rank(pop: Population, algorithm: Any = None) -> NDArray[np.int_]:
    """Each individual's 0-based rank (0 = best).

    Uses the ``rank`` set by a survival when every individual has one; otherwise ranks
    ``pop`` now with the algorithm's ranking (:func:`~pymoo_sgr.survival.rank_partitioning.
    ranking_of`). (pymoo's GA does not run the survival on the initial population, so the
    first tournament needs this.)
    """
    rank = pop.get("rank")
    if rank.dtype != object and len(rank) == len(pop):
        return rank.astype(int).reshape(-1)
    return ranking_of(algorithm).ranks(getattr(algorithm, "problem", None), pop)


def compare_by_rank(
    pop: Population, P: NDArray, random_state: Any = None, algorithm: Any = None, **kwargs: Any
) -> NDArray[np.int_]:
    """Tournament comparison: the competitor of lowest rank wins; P (n, k) -> (n, 1)."""
    rank = population_rank(pop, algorithm)
    winner = np.argmin(rank[P], axis=1)
    return P[np.arange(len(P)), winner][:, None]


class RankTournamentSelection(TournamentSelection):
    """Tournament selection on rank (paper: binary, ``pressure=2``)."""

    def __init__(self, pressure: int = 2, **kwargs: Any) -> None:
        pressure = operator_checks().integer("pressure", pressure, 1, integral_float=True)
        super().__init__(func_comp=compare_by_rank, pressure=pressure, **kwargs)
