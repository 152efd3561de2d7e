"""Rank Partitioning: the pure ranking function, the :class:`Ranking` that
algorithms ask which individual is better, its penalty modes, and a pymoo Survival."""

from pymoo_sgr.survival.rank_partitioning.key import RankKey
from pymoo_sgr.survival.rank_partitioning.penalty import (
    OBJECTIVES_KEY,
    PENALTY_KEY,
    PENALTY_MODES,
    AdaptivePenalty,
    objective_matrix,
    static_penalty,
)
from pymoo_sgr.survival.rank_partitioning.ranker import (
    PAPER_RANKING,
    Ranking,
    current_best,
    ranking_of,
    scored,
)
from pymoo_sgr.survival.rank_partitioning.ranking import (
    DEFAULT_BINS,
    DEFAULT_PRIORITY,
    RankingSpec,
    RankPartitioningError,
    first_partition_size,
    rank_partitioning,
    rank_partitioning_better,
    ranking_spec,
)
from pymoo_sgr.survival.rank_partitioning.survival import RankPartitioning, check_mating

__all__ = [
    "DEFAULT_BINS",
    "DEFAULT_PRIORITY",
    "OBJECTIVES_KEY",
    "PAPER_RANKING",
    "PENALTY_KEY",
    "PENALTY_MODES",
    "AdaptivePenalty",
    "RankPartitioning",
    "RankKey",
    "RankPartitioningError",
    "Ranking",
    "RankingSpec",
    "check_mating",
    "current_best",
    "first_partition_size",
    "objective_matrix",
    "rank_partitioning",
    "rank_partitioning_better",
    "ranking_of",
    "ranking_spec",
    "scored",
    "static_penalty",
]
