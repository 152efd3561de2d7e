"""Rank Partitioning (SPEC §9): pure ranking, pairwise comparison and a pymoo Survival."""

from pymoo_sgr.survival.rank_partitioning.classes import (
    PENALTY_MODES,
    RankPartitioning,
    static_penalty,
)
from pymoo_sgr.survival.rank_partitioning.ranking import (
    DEFAULT_BINS,
    DEFAULT_PRIORITY,
    OBJECTIVES,
    RankingSpec,
    RankPartitioningError,
    first_partition_size,
    rank_partitioning,
    rank_partitioning_better,
    ranking_spec,
)

__all__ = [
    "DEFAULT_BINS",
    "DEFAULT_PRIORITY",
    "OBJECTIVES",
    "PENALTY_MODES",
    "RankPartitioning",
    "RankPartitioningError",
    "RankingSpec",
    "first_partition_size",
    "rank_partitioning",
    "rank_partitioning_better",
    "ranking_spec",
    "static_penalty",
]
