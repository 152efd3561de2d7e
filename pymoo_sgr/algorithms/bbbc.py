"""Big Bang–Big Crunch under Rank Partitioning."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from pymoo.core.population import Population

from pymoo_sgr.algorithms._base import RankedAlgorithm
from pymoo_sgr.core.options import AlgorithmSettingsError, check_choice
from pymoo_sgr.survival.rank_partitioning import Ranking

CENTRES = ("best", "mass")
RESCALES = ("all", "variable", "individual")
NOISES = ("textbook", "original")
#: The original's angle range for the big bang's scatter (deg): it ignores the joint bounds.
ORIGINAL_ANGLE_RANGE = (-179.0, 180.0)
#: The original's scatter of an angle gene (deg); a length gene scatters by its upper bound.
ORIGINAL_ANGLE_SCATTER = 180.0


def rescaled_noise(
    shape: tuple[int, int], random_state: np.random.Generator, rescale: str = "all"
) -> NDArray[np.float64]:
    """Standard normal noise min–max rescaled to [−1, 1] over the whole matrix (``"all"``,
    like MATLAB's ``rescale(randn(N, n), -1, 1)``), per variable (column) or per individual
    (row)."""
    check_choice("rescale", rescale, RESCALES)
    z = random_state.standard_normal(shape)
    axis = {"all": None, "variable": 0, "individual": 1}[rescale]
    lo, hi = z.min(axis=axis, keepdims=True), z.max(axis=axis, keepdims=True)
    span = np.where(hi > lo, hi - lo, 1.0)
    return 2.0 * (z - lo) / span - 1.0


def _length_genes(problem: Any) -> NDArray[np.bool_]:
    """Which genes of x are link lengths (the others are joint angles)."""
    if not hasattr(problem, "psi_from_x"):
        raise AlgorithmSettingsError("noise: 'original' needs an SGRProblem: it scatters the "
                                     "joint angles and the link lengths of a design "
                                     "differently")
    is_length = np.zeros(problem.n_var, dtype=bool)
    # the last row of ψ holds the link lengths: map x's column numbers through ψ
    is_length[problem.psi_from_x(np.arange(problem.n_var, dtype=float))[-1].astype(int)] = True
    return is_length


def original_big_bang(
    centre: NDArray[np.float64], problem: Any, k: int, n: int,
    random_state: np.random.Generator,
) -> NDArray[np.float64]:
    """``n`` individuals scattered around ``centre`` as the original's code did it.

    Per gene c + s·u/k with u ~ U(−1, 1): an angle scatters by s = 180° and is clipped to
    [−179°, 180°] — not to the joint bounds —, a link length scatters by its upper bound
    lmax and is clipped to the length bounds; a fixed gene (collapsed bounds xl = xu, the
    fixed first joint kept in x) keeps its value. ``problem`` must be an
    :class:`~pymoo_sgr.problem.SGRProblem` (it tells the angle genes from the lengths).
    """
    xl, xu = np.asarray(problem.xl, dtype=float), np.asarray(problem.xu, dtype=float)
    is_length = _length_genes(problem)
    scale = np.where(is_length, xu, ORIGINAL_ANGLE_SCATTER)
    lo = np.where(is_length, xl, ORIGINAL_ANGLE_RANGE[0])
    hi = np.where(is_length, xu, ORIGINAL_ANGLE_RANGE[1])
    u = random_state.uniform(-1.0, 1.0, (n, problem.n_var))
    X = np.clip(centre[None, :] + scale[None, :] * u / k, lo, hi)
    fixed = xl == xu
    X[:, fixed] = centre[fixed]
    return X


class BBBC(RankedAlgorithm):
    """Big Bang–Big Crunch: crunch the population to a centre, then scatter around it.

    Big crunch: ``centre="best"`` (the paper's) takes the Rank-Partitioning rank-1
    individual of the current population; ``"mass"`` the centre of mass weighted by
    1/f1', f1' = IK + penalty (the ranking's adaptive factor included; f1' ≤ 0 is
    treated as 1e-12). Big bang: x = c + (xu − xl)·r̃/k clipped to the bounds, with r̃
    from :func:`rescaled_noise` (``rescale``) and k the number of the big bang (1 for the
    first offspring, i.e. generation 2; k = n_gen − 1).

    ``noise="original"``: the big bang of the original's code instead (see
    :func:`original_big_bang`: angles scatter by 180° and may leave the joint bounds,
    lengths by lmax); it needs an :class:`~pymoo_sgr.problem.SGRProblem` and ignores
    ``rescale``. The default ``"textbook"`` is the scatter above.

    ``elitist=False`` (the paper's): the big bang replaces the population; the best so
    far is the optimum. ``elitist=True``: (μ+λ) Rank Partitioning survival.
    """

    def __init__(
        self,
        pop_size: int = 100,
        centre: str = "best",
        rescale: str = "all",
        noise: str = "textbook",
        sampling: Any = None,
        survival: Any = None,
        elitist: bool = False,
        output: Any = None,
        ranking: Ranking | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(pop_size, sampling, survival, elitist, output, ranking, **kwargs)
        self.centre = check_choice("centre", centre, CENTRES)
        self.rescale = check_choice("rescale", rescale, RESCALES)
        self.noise = check_choice("noise", noise, NOISES)

    def _setup(self, problem: Any, **kwargs: Any) -> None:
        if self.noise == "original":
            _length_genes(problem)  # refuse a problem it cannot scatter, before any work
        super()._setup(problem, **kwargs)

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
        if self.noise == "original":
            return Population.new(X=original_big_bang(c, problem, k, self.pop_size,
                                                      self.random_state))
        r = rescaled_noise((self.pop_size, problem.n_var), self.random_state, self.rescale)
        X = c[None, :] + (problem.xu - problem.xl)[None, :] * r / k
        return Population.new(X=np.clip(X, problem.xl, problem.xu))
