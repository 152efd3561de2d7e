"""Factories for settings files: pymoo's own algorithms and the package's search, ready
to name in a study's settings file (``factory: pymoo_sgr.study.factories:de``).

Each factory takes ``pop_size`` (the study's N unless the entry's ``params`` give one)
and keyword arguments passed on unchanged, and returns a pymoo Algorithm. Its
``sgr_problem`` attribute says which SGRProblem it runs on; an entry's ``problem`` field
overrides it:

* pymoo's single-objective algorithms (:func:`de`, :func:`pso`, :func:`cmaes`,
  :func:`ga`) run on ``SGRProblem(task, rank_key=True, constraints=False)``: F is Rank
  Partitioning's one-number key with the paper's static penalty, the penalty is the only
  constraint handling, as in the paper;
* :func:`nsga2` runs pymoo's NSGA2 with Rank Partitioning as its survival on the
  five-objective problem;
* :func:`search` runs the package's search.

Every setting of a study gets the same number of evaluations as a paper setting, N·G,
and its result is the best design by Rank Partitioning among all it evaluated.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.core.algorithm import Algorithm
from pymoo.core.population import Population

__all__ = ["SearchAlgorithm", "cmaes", "de", "ga", "nsga2", "pso", "search"]

#: The problem pymoo's single-objective algorithms see: Rank Partitioning as one number,
#: the static penalty the only constraint handling.
ONE_NUMBER = {"rank_key": True, "constraints": False}


def _problem(options: dict[str, Any]) -> Any:
    def mark(fn: Any) -> Any:
        fn.sgr_problem = dict(options)
        return fn
    return mark


@_problem(ONE_NUMBER)
def de(pop_size: int = 500, variant: str = "DE/best/1/bin", F: float = 1.0, CR: float = 1.0,
       **kwargs: Any) -> Algorithm:
    """pymoo's own DE (``pymoo.algorithms.soo.nonconvex.de.DE``), unmodified: its
    variants ``DE/{rand,best,target-to-best}/{1,2}/{bin,exp}``, its polynomial mutation and
    its bounds repair. Defaults: the paper's setting 45 where pymoo has the parameter
    (best/1, F = 1.0, CR = 1)."""
    from pymoo.algorithms.soo.nonconvex.de import DE

    return DE(pop_size=pop_size, variant=variant, F=F, CR=CR, **kwargs)


@_problem(ONE_NUMBER)
def pso(pop_size: int = 500, w: float = 0.6, c1: float = 2.5, c2: float = 0.5,
        adaptive: bool = False, **kwargs: Any) -> Algorithm:
    """pymoo's own PSO, unmodified. Defaults: the paper's setting 16 (ω = 0.6, c1 = 2.5,
    c2 = 0.5) with fixed coefficients (``adaptive=False``; pymoo's default adapts them)."""
    from pymoo.algorithms.soo.nonconvex.pso import PSO

    return PSO(pop_size=pop_size, w=w, c1=c1, c2=c2, adaptive=adaptive, **kwargs)


@_problem(ONE_NUMBER)
def cmaes(pop_size: int = 500, sigma: float = 0.1, restarts: int = 10, incpopsize: int = 1,
          **kwargs: Any) -> Algorithm:
    """pymoo's CMAES (the ``cma`` package), population ``pop_size``, x normalised to the
    bounds (pymoo's default) with step ``sigma``; it restarts (``restarts``, at the same
    population with ``incpopsize=1``) when cma stops on its own, so that it can spend
    the study's budget."""
    from pymoo.algorithms.soo.nonconvex.cmaes import CMAES

    return CMAES(pop_size=pop_size, sigma=sigma, restarts=restarts, incpopsize=incpopsize,
                 **kwargs)


@_problem(ONE_NUMBER)
def ga(pop_size: int = 500, **kwargs: Any) -> Algorithm:
    """pymoo's own GA, unmodified (SBX crossover, polynomial mutation, tournament and
    survival by fitness: here Rank Partitioning's one-number key)."""
    from pymoo.algorithms.soo.nonconvex.ga import GA

    return GA(pop_size=pop_size, **kwargs)


@_problem({})
def nsga2(pop_size: int = 500, **kwargs: Any) -> Algorithm:
    """pymoo's own NSGA2 with Rank Partitioning as its survival and the tournament on its
    rank, on the five objectives."""
    from pymoo.algorithms.moo.nsga2 import NSGA2

    from pymoo_sgr.operators import RankTournamentSelection
    from pymoo_sgr.survival import RankPartitioning

    return NSGA2(pop_size=pop_size, survival=RankPartitioning(),
                 selection=RankTournamentSelection(), **kwargs)


class SearchAlgorithm(Algorithm):
    """The package's search as a pymoo Algorithm (one "generation").

    It runs search runs (:func:`pymoo_sgr.search.run.run_one`, one after the other, in
    this process) until they have evaluated as many configurations as the run's budget of
    designs times the number of targets (the termination's ``n_max_evals``; one full design
    is one configuration per target), or ``runs`` runs when the termination has no budget
    of evaluations. Each run may do at most the work left of that budget, so the last one
    is cut short where the budget ends (within one of its steps). The result is the best
    of the runs by Rank Partitioning; ``evaluator.n_eval`` counts the configurations in
    designs (rounded up), plus the one evaluation of the result.
    """

    def __init__(self, budget: str = "default", runs: int | None = None,
                 **kwargs: Any) -> None:
        from pymoo_sgr.search.budget import resolve_budget

        super().__init__(**kwargs)
        self.budget = resolve_budget(budget)
        self.runs = runs
        self.search_runs: list[Any] = []

    def _initialize_infill(self) -> Population:
        from pymoo_sgr.search.driver import best_run
        from pymoo_sgr.search.run import run_one

        task = self.problem.task
        limit = getattr(self.termination, "n_max_evals", None)
        limit = None if limit is None or not np.isfinite(limit) else int(limit)
        root = np.random.SeedSequence(int(self.seed if self.seed is not None else 0))
        runs, spent = [], 0
        while (limit is None and len(runs) < (self.runs or self.budget.runs)) or (
                limit is not None and spent < limit * task.n_targets):
            seed = np.random.SeedSequence(root.entropy, spawn_key=(len(runs),))
            # the last run stops where the budget does (its work counts every
            # configuration, so it evaluates at most what is left, give or take a step)
            share = None if limit is None else limit * task.n_targets - spent
            runs.append(run_one(task, len(runs), seed, self.budget, share=share))
            spent += runs[-1].configurations
        self.search_runs = runs
        self.evaluator.n_eval += -(-spent // task.n_targets)
        return Population.new(X=np.asarray(runs[best_run(runs)].x, float)[None])

    def _initialize_advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        self.pop = infills
        self.termination.terminate()

    def _infill(self) -> None:  # pragma: no cover - one generation only
        return None


@_problem({})
def search(pop_size: int = 500, budget: str = "default", runs: int | None = None
           ) -> Algorithm:
    """The package's search (:class:`SearchAlgorithm`); ``pop_size`` is not used (the
    search's budget sets its populations)."""
    return SearchAlgorithm(budget=budget, runs=runs)
