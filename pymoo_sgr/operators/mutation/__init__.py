"""Mutation operators."""

from pymoo_sgr.operators.mutation.random_reset import RandomResetMutation

__all__ = ["RandomResetMutation"]
