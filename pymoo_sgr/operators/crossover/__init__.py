"""Crossover operators."""

from pymoo_sgr.operators.crossover.blx import BLXAlphaCrossover

__all__ = ["BLXAlphaCrossover"]
