"""Selection operators."""

from pymoo_sgr.operators.selection.tournament import (
    RankTournamentSelection,
    compare_by_rank,
    population_rank,
)

__all__ = ["RankTournamentSelection", "compare_by_rank", "population_rank"]
