"""Optimisation algorithms of pymoo_sgr."""

from pymoo_sgr.algorithms.ga import GA, current_best, rank_partitioning_best

__all__ = ["GA", "current_best", "rank_partitioning_best"]
