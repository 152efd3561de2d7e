"""Survival operators of pymoo_sgr."""

from pymoo_sgr.survival.rank_partitioning import (
    Ranking,
    RankPartitioning,
    RankPartitioningError,
    first_partition_size,
    rank_partitioning,
    rank_partitioning_better,
    ranking_spec,
    static_penalty,
)

__all__ = [
    "RankPartitioning",
    "RankPartitioningError",
    "Ranking",
    "first_partition_size",
    "rank_partitioning",
    "rank_partitioning_better",
    "ranking_spec",
    "static_penalty",
]
