"""Rank Partitioning: the pure ranking function, the :class:`Ranking` that
algorithms ask which individual is better, its penalty modes, and a pymoo Survival."""

from pymoo_sgr.survival.rank_partitioning.penalty import (
    PENALTY_KEY,
    PENALTY_MODES,
    AdaptivePenalty,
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
    "PAPER_RANKING",
    "PENALTY_KEY",
    "PENALTY_MODES",
    "AdaptivePenalty",
    "RankPartitioning",
    "RankPartitioningError",
    "Ranking",
    "RankingSpec",
    "check_mating",
    "current_best",
    "first_partition_size",
    "rank_partitioning",
    "rank_partitioning_better",
    "ranking_of",
    "ranking_spec",
    "scored",
    "static_penalty",
]
