"""BLX-α (blend) crossover."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from pymoo.core.crossover import Crossover

from pymoo_sgr.operators.schedule import operator_checks


class BLXAlphaCrossover(Crossover):
    """Blend crossover: two children per pair of parents, drawn independently.

    Per gene: γ = (1 + 2α)·u − α with u ~ U(0, 1), child = (1 − γ)·min + γ·max, clipped to
    the problem's bounds. ``prob`` is the per-mating crossover probability (paper: 1.0).
    """

    def __init__(self, alpha: float = 0.5, prob: float = 1.0, **kwargs: Any) -> None:
        p = operator_checks()
        alpha = p.number("alpha", alpha, minimum=0.0)
        prob = p.number("prob", prob, minimum=0.0, maximum=1.0)
        super().__init__(n_parents=2, n_offsprings=2, prob=prob, **kwargs)
        self.alpha = alpha

    def _do(
        self, problem: Any, X: NDArray, *args: Any, random_state: Any = None, **kwargs: Any
    ) -> NDArray:
        lo = np.minimum(X[0], X[1]).astype(float)
        hi = np.maximum(X[0], X[1]).astype(float)
        u = random_state.random((2, *lo.shape))
        gamma = (1.0 + 2.0 * self.alpha) * u - self.alpha
        Y = (1.0 - gamma) * lo + gamma * hi
        if problem.has_bounds():
            xl, xu = problem.bounds()
            Y = np.clip(Y, xl, xu)
        return Y
