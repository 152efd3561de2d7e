"""What every pymoo_sgr algorithm shares: one :class:`Ranking`, a single best-so-far
optimum and a 1-D result; and the population-based Algorithm that PSO, DE and BBBC
build on."""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.core.algorithm import Algorithm
from pymoo.core.initialization import Initialization
from pymoo.core.population import Population
from pymoo.core.result import Result
from pymoo.operators.sampling.rnd import FloatRandomSampling

from pymoo_sgr.core.options import AlgorithmSettingsError, check_options
from pymoo_sgr.output import SGROutput
from pymoo_sgr.survival.rank_partitioning import Ranking, RankPartitioning


def algorithm_ranking(ranking: Ranking | None, survival: Any) -> Ranking:
    """The ranking an algorithm built with ``ranking`` and ``survival`` holds: the given
    one, else its Rank Partitioning survival's, else a new paper ranking."""
    own = getattr(survival, "ranking", None) if isinstance(survival, RankPartitioning) else None
    if ranking is not None:
        if not isinstance(ranking, Ranking):
            raise AlgorithmSettingsError(f"ranking: expected a Ranking, got "
                                         f"{type(ranking).__name__}")
        if own is not None and own is not ranking:
            raise AlgorithmSettingsError("ranking: the survival's ranking differs from "
                                         "`ranking`: give one of them")
        return ranking
    return own if own is not None else Ranking()


def single_optimum_result(res: Result) -> Result:
    """Make ``res.X``, ``res.F``, ... 1-D when the optimum is a single individual."""
    if res.opt is not None and len(res.opt) == 1 and np.ndim(res.X) == 2:
        res.X, res.F, res.CV, res.G, res.H = (
            None if v is None else v[0] for v in (res.X, res.F, res.CV, res.G, res.H)
        )
    return res


class RankedMixin:
    """A single best-so-far optimum by the algorithm's :attr:`ranking`, and a 1-D result.

    ``self.opt`` is one individual: the better (by the ranking; the incumbent wins ties)
    of the previous optimum and the best of :meth:`_optimum_candidates`, so it is kept
    under non-elitist replacement too.
    """

    ranking: Ranking

    def _setup(self, problem: Any, **kwargs: Any) -> None:
        self.ranking.check_problem(problem)  # e.g. TRAVEL ranked but not an objective
        super()._setup(problem, **kwargs)  # type: ignore[misc]
        self.ranking.reset()

    def _optimum_candidates(self) -> Population:
        return self.pop  # type: ignore[attr-defined]

    def _candidate_best(self, pop: Population) -> int:
        return self.ranking.best(self.problem, pop)  # type: ignore[attr-defined]

    def _set_optimum(self) -> None:
        pop = self._optimum_candidates()
        best = pop[[self._candidate_best(pop)]]
        self.opt = self.ranking.best_so_far(self.problem, self.opt, best)  # type: ignore

    def result(self) -> Result:
        return single_optimum_result(super().result())  # type: ignore[misc]


class RankedAlgorithm(RankedMixin, Algorithm):
    """Population-based pymoo Algorithm under Rank Partitioning; subclasses implement
    ``_infill`` (the offspring of one generation).

    The population is kept best-first by a :class:`RankPartitioning` survival with the
    algorithm's ranking. ``elitist=True``: (μ+λ) survival of population and offspring;
    ``False``: the offspring replace the population and only the optimum (``res.X`` /
    ``res.F``: one individual, the best so far) is kept.
    """

    def __init__(
        self,
        pop_size: int = 100,
        sampling: Any = None,
        survival: Any = None,
        elitist: bool = False,
        output: Any = None,
        ranking: Ranking | None = None,
        **kwargs: Any,
    ) -> None:
        check_options(pop_size=pop_size, elitist=elitist)
        kwargs.setdefault("return_least_infeasible", True)
        super().__init__(output=SGROutput() if output is None else output, **kwargs)
        self.pop_size = int(pop_size)
        self.initialization = Initialization(
            FloatRandomSampling() if sampling is None else sampling
        )
        self.ranking = algorithm_ranking(ranking, survival)
        self.survival = RankPartitioning(self.ranking) if survival is None else survival
        self.elitist = elitist

    def _survive(self, pop: Population, n_survive: int | None = None, **kwargs: Any) -> Any:
        """The survival's choice of ``pop`` (a Population, or indices with
        ``return_indices=True``)."""
        return self.survival.do(self.problem, pop, n_survive=n_survive, algorithm=self,
                                random_state=self.random_state, **kwargs)

    def _initialize_infill(self) -> Population:
        return self.initialization.do(
            self.problem, self.pop_size, algorithm=self, random_state=self.random_state
        )

    def _initialize_advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        self.pop = self._survive(infills)

    def _advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        if infills is None:
            raise ValueError(f"{type(self).__name__} uses ask-and-tell: tell it the "
                             "evaluated offspring")
        if self.elitist:
            self.pop = self._survive(Population.merge(self.pop, infills), self.pop_size)
        else:
            self.pop = self._survive(infills)
