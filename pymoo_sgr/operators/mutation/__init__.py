"""Mutation operators."""

from pymoo_sgr.operators.mutation.random_reset import RandomResetMutation
from pymoo_sgr.operators.mutation.trunk import TrunkSharingMutation, share_trunks

__all__ = ["RandomResetMutation", "TrunkSharingMutation", "share_trunks"]
