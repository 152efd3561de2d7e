"""The best design by Rank Partitioning among every design a run evaluated."""

from __future__ import annotations

from typing import Any

import numpy as np

from pymoo_sgr.survival.rank_partitioning import (
    OBJECTIVES_KEY,
    PENALTY_KEY,
    rank_partitioning,
)


class BestEvaluated:
    """A pymoo Problem ``callback`` (``Problem(callback=...)``, called with X and the
    outputs of every evaluation) that keeps the best design by Rank Partitioning with the
    static penalty among all it saw (the first of equals).

    A study gives it to the problem of every setting from a settings file, so that a
    run's result is the best design it evaluated, whatever its algorithm keeps in
    ``res.X``; ``n_seen`` counts the designs.
    """

    def __init__(self) -> None:
        self.x: np.ndarray | None = None
        self.F: np.ndarray | None = None
        self.penalty = np.inf
        self.n_seen = 0

    def __call__(self, X: Any, out: dict[str, Any]) -> None:
        F = out.get(OBJECTIVES_KEY, out.get("F"))
        if F is None or PENALTY_KEY not in out:
            return
        X = np.atleast_2d(np.asarray(X, dtype=float))
        F = np.atleast_2d(np.asarray(F, dtype=float))
        pen = np.asarray(out[PENALTY_KEY], dtype=float).reshape(-1)
        self.n_seen += len(X)
        if self.x is not None:  # the incumbent first: it wins ties
            X = np.vstack([self.x[None], X])
            F = np.vstack([self.F[None], F])
            pen = np.concatenate([[self.penalty], pen])
        i = int(rank_partitioning(F, pen)[0])
        self.x, self.F, self.penalty = X[i].copy(), F[i].copy(), float(pen[i])
