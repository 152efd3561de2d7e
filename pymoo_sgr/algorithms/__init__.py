"""Optimisation algorithms of pymoo_sgr."""

from pymoo_sgr.algorithms.bbbc import BBBC
from pymoo_sgr.algorithms.de import DE, DE_VARIANTS, de_mutant
from pymoo_sgr.algorithms.ga import GA
from pymoo_sgr.algorithms.pso import PSO
from pymoo_sgr.algorithms.registry import (
    ALGORITHM_REGISTRY,
    AlgorithmEntry,
    register_algorithm,
)
from pymoo_sgr.algorithms.settings import (
    ALGORITHMS,
    Setting,
    algorithm_label,
    extra_settings,
    known_settings,
    paper_settings,
)

__all__ = [
    "ALGORITHMS",
    "ALGORITHM_REGISTRY",
    "AlgorithmEntry",
    "BBBC",
    "DE",
    "DE_VARIANTS",
    "GA",
    "PSO",
    "Setting",
    "algorithm_label",
    "de_mutant",
    "extra_settings",
    "known_settings",
    "paper_settings",
    "register_algorithm",
]
