"""Optimisation algorithms of pymoo_sgr."""

from pymoo_sgr.algorithms.bbbc import BBBC
from pymoo_sgr.algorithms.de import DE, DE_VARIANTS, de_mutant
from pymoo_sgr.algorithms.ga import GA, current_best, rank_partitioning_best
from pymoo_sgr.algorithms.pso import PSO
from pymoo_sgr.algorithms.settings import (
    Setting,
    algorithm_label,
    extra_settings,
    known_settings,
    paper_settings,
)

__all__ = [
    "BBBC",
    "DE",
    "DE_VARIANTS",
    "GA",
    "PSO",
    "Setting",
    "algorithm_label",
    "current_best",
    "de_mutant",
    "extra_settings",
    "known_settings",
    "paper_settings",
    "rank_partitioning_best",
]
