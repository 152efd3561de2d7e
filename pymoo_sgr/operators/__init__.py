"""The paper's genetic operators as pymoo operators, and trunk sharing (an option beside
them)."""

from pymoo_sgr.operators.crossover import BLXAlphaCrossover
from pymoo_sgr.operators.mutation import RandomResetMutation, TrunkSharingMutation
from pymoo_sgr.operators.schedule import LinearDecay, OperatorSettingsError, max_generations
from pymoo_sgr.operators.selection import (
    RankTournamentSelection,
    compare_by_rank,
    population_rank,
)

__all__ = [
    "BLXAlphaCrossover",
    "LinearDecay",
    "OperatorSettingsError",
    "RandomResetMutation",
    "RankTournamentSelection",
    "TrunkSharingMutation",
    "compare_by_rank",
    "max_generations",
    "population_rank",
]
