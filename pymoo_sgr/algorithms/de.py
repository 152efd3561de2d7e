"""Differential evolution with Rank Partitioning: six variants, clipped mutants,
binomial crossover, no polynomial mutation."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from pymoo.core.population import Population

from pymoo_sgr.algorithms._base import RankedAlgorithm
from pymoo_sgr.core.options import AlgorithmSettingsError, check_choice, check_options
from pymoo_sgr.survival.rank_partitioning import Ranking

#: The paper's variants and how many distinct random partners r1, r2, ... each needs.
DE_VARIANTS: dict[str, int] = {
    "rand/1": 3,
    "best/1": 2,
    "rand/2": 5,
    "best/2": 4,
    "current-to-best/1": 2,
    "current-to-rand/1": 3,
}


def normalize_variant(variant: str) -> str:
    """``"DE/rand/1/bin"``, ``"rand/1"`` → ``"rand/1"``; raises ValueError if unknown."""
    v = str(variant).strip().lower()
    v = v.removeprefix("de/").removesuffix("/bin")
    if v not in DE_VARIANTS:
        raise AlgorithmSettingsError(f"variant: unknown DE variant {variant!r}; use one of "
                                     f"{tuple(DE_VARIANTS)}")
    return v


def distinct_partners(n: int, k: int, random_state: np.random.Generator) -> NDArray[np.intp]:
    """(n, k) indices: row i holds k distinct individuals drawn uniformly, none equal to i."""
    if n < k + 1:
        raise AlgorithmSettingsError(f"pop_size: need a population of at least {k + 1} for "
                                     f"{k} partners, got {n}")
    keys = random_state.random((n, n))
    keys[np.arange(n), np.arange(n)] = np.inf
    return np.argsort(keys, axis=1)[:, :k]


def de_mutant(
    X: NDArray[np.float64],
    best: int,
    R: NDArray[np.intp],
    variant: str,
    F: float,
    K: NDArray[np.float64] | float | None = None,
) -> NDArray[np.float64]:
    """Donor vectors of a DE variant (unclipped), row i built from target ``X[i]``.

    ``best``: index of the rank-1 individual; ``R``: (N, ≥k) distinct partner indices
    r1, r2, ... per row; ``K``: per-row (or scalar) weight of current-to-rand/1.

    rand/1: x_r1 + F(x_r2 − x_r3); best/1: x_b + F(x_r1 − x_r2);
    rand/2: x_r1 + F(x_r2 − x_r3) + F(x_r4 − x_r5); best/2: x_b + F(x_r1 − x_r2) + F(x_r3 − x_r4);
    current-to-best/1: x_i + F(x_b − x_i) + F(x_r1 − x_r2);
    current-to-rand/1: x_i + K(x_r1 − x_i) + F(x_r2 − x_r3).
    """
    v = normalize_variant(variant)
    r = [X[R[:, j]] for j in range(DE_VARIANTS[v])]
    xb = X[best][None, :]
    if v == "rand/1":
        return r[0] + F * (r[1] - r[2])
    if v == "best/1":
        return xb + F * (r[0] - r[1])
    if v == "rand/2":
        return r[0] + F * (r[1] - r[2]) + F * (r[3] - r[4])
    if v == "best/2":
        return xb + F * (r[0] - r[1]) + F * (r[2] - r[3])
    if v == "current-to-best/1":
        return X + F * (xb - X) + F * (r[0] - r[1])
    Kc = np.reshape(np.asarray(F if K is None else K, dtype=float), (-1, 1))
    return X + Kc * (r[0] - X) + F * (r[1] - r[2])


class DE(RankedAlgorithm):
    """Differential evolution whose "best" is the Rank Partitioning rank-1 individual.

    Per generation, for every target x_i: donor by ``variant`` (see :func:`de_mutant`;
    partners r1, r2, ... distinct and ≠ i, drawn uniformly; the best individual may be a
    partner), clipped to the bounds, then binomial crossover with ``CR`` (one gene always
    from the donor; CR = 1, the original's, gives the donor itself). No polynomial
    mutation. ``K`` (current-to-rand/1 only): ``"random"`` (default) draws K ~ U(0, 1)
    per individual and generation; ``"F"`` uses K = F; a number fixes it.

    ``elitist=False`` (the paper's): the trials replace the population; the best so far
    is kept as the optimum by Rank Partitioning comparison. ``elitist=True``: (μ+λ) Rank
    Partitioning survival. Written as a vectorised Algorithm instead of reusing pymoo's
    DE/NSDE ``Variant``: that one lacks current-to-rand/1, repairs by random
    reinitialisation instead of clipping and always adds PM mutation.
    """

    def __init__(
        self,
        pop_size: int = 100,
        variant: str = "rand/1",
        F: float = 0.5,
        CR: float = 1.0,
        K: float | str = "random",
        sampling: Any = None,
        survival: Any = None,
        elitist: bool = False,
        output: Any = None,
        ranking: Ranking | None = None,
        **kwargs: Any,
    ) -> None:
        check_options(F=F, CR=CR)
        if isinstance(K, str):
            check_choice("K", K, ("random", "F"))
        else:
            check_options(K=K)
        super().__init__(pop_size, sampling, survival, elitist, output, ranking, **kwargs)
        self.variant = normalize_variant(variant)
        if self.pop_size < DE_VARIANTS[self.variant] + 1:
            raise AlgorithmSettingsError(
                f"pop_size: {self.variant} needs pop_size >= {DE_VARIANTS[self.variant] + 1}"
            )
        self.F, self.CR, self.K = float(F), float(CR), K

    def _infill(self) -> Population:
        problem, pop, rs = self.problem, self.pop, self.random_state
        X = pop.get("X")
        n, n_var = X.shape
        R = distinct_partners(n, DE_VARIANTS[self.variant], rs)
        K = None
        if self.variant == "current-to-rand/1":
            K = rs.random(n) if self.K == "random" else self.F if self.K == "F" else self.K
        donor = de_mutant(X, self.ranking.best(problem, pop), R, self.variant, self.F, K)
        donor = np.clip(donor, problem.xl, problem.xu)
        M = rs.random((n, n_var)) < self.CR
        M[np.arange(n), rs.integers(0, n_var, n)] = True
        return Population.new(X=np.where(M, donor, X))
