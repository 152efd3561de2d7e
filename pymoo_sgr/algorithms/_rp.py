"""Shared machinery of the Rank-Partitioning algorithms (PSO, DE, BBBC): survival,
elitist / non-elitist replacement, single best-so-far optimum, 1-D result."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from pymoo.core.algorithm import Algorithm
from pymoo.core.initialization import Initialization
from pymoo.core.population import Population
from pymoo.core.result import Result
from pymoo.operators.sampling.rnd import FloatRandomSampling

from pymoo_sgr.algorithms.ga import (
    keep_best_so_far,
    rank_partitioning_best,
    single_optimum_result,
)
from pymoo_sgr.options import check_options
from pymoo_sgr.survival.rank_partitioning import (
    RankPartitioning,
    rank_partitioning_better,
    static_penalty,
)


def rp_better(algorithm: Any, a: Population, b: Population) -> NDArray[np.bool_]:
    """Row-wise: is ``a[i]`` strictly better than ``b[i]`` under Rank Partitioning?

    Uses the algorithm's :class:`RankPartitioning` survival (priority, bins, penalty mode)
    when it has one, else static-penalty Rank Partitioning. Ties keep ``b``.
    """
    survival = getattr(algorithm, "survival", None)
    problem = algorithm.problem
    if isinstance(survival, RankPartitioning):
        Ka = survival.keys(problem, a, algorithm)
        Kb = survival.keys(problem, b, algorithm)
        diff = Ka != Kb
        first = np.argmax(diff, axis=1)
        rows = np.arange(len(Ka))
        return diff[rows, first] & (Ka[rows, first] < Kb[rows, first])
    out = rank_partitioning_better(
        a.get("F"), b.get("F"), static_penalty(problem, a), static_penalty(problem, b)
    )
    return np.atleast_1d(np.asarray(out, dtype=bool))


class RPMixin:
    """Rank Partitioning survival, best-so-far optimum and 1-D result for an Algorithm."""

    survival: Any
    elitist: bool
    pop_size: int

    def _survive(self, pop: Population, n_survive: int | None = None, **kwargs: Any) -> Any:
        """Run the survival (sets ``rank``; best-first population or, with
        ``return_indices=True``, indices)."""
        return self.survival.do(
            self.problem, pop, n_survive=n_survive, algorithm=self,
            random_state=self.random_state, **kwargs,
        )

    def _replace(self, off: Population) -> Population:
        """(μ+λ) survival when elitist, else the offspring replace the population."""
        if self.elitist:
            return self._survive(Population.merge(self.pop, off), self.pop_size)
        return self._survive(off)

    def _optimum_candidates(self) -> Population:
        return self.pop

    def _set_optimum(self) -> None:
        pop = self._optimum_candidates()
        self.opt = keep_best_so_far(self, pop[[rank_partitioning_best(self, pop)]])

    def result(self) -> Result:
        return single_optimum_result(super().result())  # type: ignore[misc]


class RPAlgorithm(RPMixin, Algorithm):
    """Population-based pymoo Algorithm under Rank Partitioning; subclasses implement
    ``_infill`` (the offspring of one generation).

    ``elitist=True``: (μ+λ) Rank Partitioning survival of population and offspring;
    ``False``: the offspring replace the population (ranked best-first) and only the
    optimum (``res.X``/``res.F``: one individual, the best so far) is kept.
    """

    def __init__(
        self,
        pop_size: int = 100,
        sampling: Any = None,
        survival: Any = None,
        elitist: bool = False,
        output: Any = None,
        **kwargs: Any,
    ) -> None:
        from pymoo_sgr.output import SGROutput

        check_options(pop_size=pop_size, elitist=elitist)
        kwargs.setdefault("return_least_infeasible", True)
        super().__init__(output=SGROutput() if output is None else output, **kwargs)
        self.pop_size = int(pop_size)
        self.initialization = Initialization(
            FloatRandomSampling() if sampling is None else sampling
        )
        self.survival = RankPartitioning() if survival is None else survival
        self.elitist = bool(elitist)

    def _initialize_infill(self) -> Population:
        return self.initialization.do(
            self.problem, self.pop_size, algorithm=self, random_state=self.random_state
        )

    def _initialize_advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        self.pop = self._survive(infills)

    def _advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        assert infills is not None, "ask-and-tell: infills must be provided"
        self.pop = self._replace(infills)
