"""Big Bang–Big Crunch under Rank Partitioning."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from pymoo.core.population import Population

from pymoo_sgr.algorithms._base import RankedAlgorithm
from pymoo_sgr.survival.rank_partitioning import Ranking

CENTRES = ("best", "mass")
RESCALES = ("all", "variable", "individual")


def rescaled_noise(
    shape: tuple[int, int], random_state: np.random.Generator, rescale: str = "all"
) -> NDArray[np.float64]:
    """Standard normal noise min–max rescaled to [−1, 1] over the whole matrix (``"all"``,
    like MATLAB's ``rescale(randn(N, n), -1, 1)``), per variable (column) or per individual
    (row)."""
    if rescale not in RESCALES:
        raise ValueError(f"rescale must be one of {RESCALES}, got {rescale!r}")
    z = random_state.standard_normal(shape)
    axis = {"all": None, "variable": 0, "individual": 1}[rescale]
    lo, hi = z.min(axis=axis, keepdims=True), z.max(axis=axis, keepdims=True)
    span = np.where(hi > lo, hi - lo, 1.0)
    return 2.0 * (z - lo) / span - 1.0


class BBBC(RankedAlgorithm):
    """Big Bang–Big Crunch: crunch the population to a centre, then scatter around it.

    Big crunch: ``centre="best"`` (the paper's) takes the Rank-Partitioning rank-1
    individual of the current population; ``"mass"`` the centre of mass weighted by
    1/f1', f1' = IK + penalty (the ranking's adaptive factor included; f1' ≤ 0 is
    treated as 1e-12). Big bang: x = c + (xu − xl)·r̃/k clipped to the bounds, with r̃
    from :func:`rescaled_noise` (``rescale``) and k the number of the big bang (1 for the
    first offspring, i.e. generation 2; k = n_gen − 1).

    ``elitist=False`` (the paper's): the big bang replaces the population; the best so
    far is the optimum. ``elitist=True``: (μ+λ) Rank Partitioning survival.
    """

    def __init__(
        self,
        pop_size: int = 100,
        centre: str = "best",
        rescale: str = "all",
        sampling: Any = None,
        survival: Any = None,
        elitist: bool = False,
        output: Any = None,
        ranking: Ranking | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(pop_size, sampling, survival, elitist, output, ranking, **kwargs)
        if centre not in CENTRES:
            raise ValueError(f"centre must be one of {CENTRES}, got {centre!r}")
        if rescale not in RESCALES:
            raise ValueError(f"rescale must be one of {RESCALES}, got {rescale!r}")
        self.centre, self.rescale = centre, rescale

    def big_crunch(self, pop: Population) -> NDArray[np.float64]:
        """The centre c of ``pop``."""
        X = pop.get("X")
        if self.centre == "best":
            return X[self.ranking.best(self.problem, pop)].copy()
        pen = self.ranking.penalties(self.problem, pop)
        f1 = np.maximum(pop.get("F")[:, 0] + pen, 1e-12)
        w = 1.0 / f1
        return (w[:, None] * X).sum(axis=0) / w.sum()

    def _infill(self) -> Population:
        problem = self.problem
        k = self.n_iter - 1
        c = self.big_crunch(self.pop)
        r = rescaled_noise((self.pop_size, problem.n_var), self.random_state, self.rescale)
        X = c[None, :] + (problem.xu - problem.xl)[None, :] * r / k
        return Population.new(X=np.clip(X, problem.xl, problem.xu))
