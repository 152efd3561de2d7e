"""Particle swarm optimisation with Rank Partitioning personal / global bests."""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.algorithms.soo.nonconvex.pso import PSO as PymooPSO
from pymoo.algorithms.soo.nonconvex.pso import pso_equation
from pymoo.core.population import Population

from pymoo_sgr.algorithms._base import RankedAlgorithm
from pymoo_sgr.core.options import AlgorithmSettingsError, check_choice, check_options
from pymoo_sgr.survival.rank_partitioning import Ranking


class PSO(RankedAlgorithm):
    """Particle swarm optimisation with fixed ω, c1, c2 and Rank Partitioning comparisons.

    v ← ω·v + r1·c1·(pbest − x) + r2·c2·(gbest − x) (pymoo's ``pso_equation``, r1, r2 ~
    U(0, 1) per gene from ``random_state``), x ← clip(x + v) to the bounds (v is kept).
    A personal best is replaced only by a strictly Rank-Partitioning-better position; the
    global best is the best personal best (= the best so far, also ``res.X``/``res.F``).

    State as in pymoo's PSO: ``self.pop`` (and ``res.pop``) holds the personal bests
    (row i belongs to particle i) and ``self.particles`` the swarm, whose individuals
    carry their velocity ``V``.

    Differences from pymoo's PSO: ``adaptive=False`` by default (pymoo's adaptation of
    ω, c1, c2 — its own ``_adapt``, reused as it is with ``adaptive=True`` — computes all
    pairwise distances of the personal bests every generation, ~2.4 s at N = 500 here,
    and is not the paper's); no velocity clamp
    unless ``max_velocity_rate`` is given (``None`` = unbounded); v₀ = 0 by default
    (``initial_velocity="random"``: pymoo's U(0, V_max), V_max = 0.2·(xu − xl) when
    unclamped); out-of-bounds positions are clipped instead of redrawn/reinitialised; no
    perturbation of the best; comparisons by the algorithm's :class:`~pymoo_sgr.Ranking`
    instead of ``FitnessSurvival``/``ImprovementReplacement``; uniform random sampling.

    ``elitist=False`` (the paper's): the moved swarm replaces the old. ``elitist=True``:
    (μ+λ) survival of old and moved particles (``survival``, by default Rank Partitioning
    with the algorithm's ranking); each survivor keeps its velocity and its particle's
    personal best. A survival has no role without ``elitist=True``: giving one is an error.
    """

    def __init__(
        self,
        pop_size: int = 100,
        w: float = 0.8,
        c1: float = 2.5,
        c2: float = 2.5,
        adaptive: bool = False,
        initial_velocity: str = "zero",
        max_velocity_rate: float | None = None,
        sampling: Any = None,
        survival: Any = None,
        elitist: bool = False,
        output: Any = None,
        ranking: Ranking | None = None,
        **kwargs: Any,
    ) -> None:
        check_options(w=w, c1=c1, c2=c2, max_velocity_rate=max_velocity_rate,
                      adaptive=adaptive)
        if survival is not None and elitist is False:
            raise AlgorithmSettingsError("survival: PSO uses a survival only with "
                                         "elitist=True (the swarm then keeps the best of old "
                                         "and moved particles)")
        super().__init__(pop_size, sampling, survival, elitist, output, ranking, **kwargs)
        self.w, self.c1, self.c2 = float(w), float(c1), float(c2)
        check_choice("initial_velocity", initial_velocity, ("zero", "random"))
        self.adaptive = adaptive
        self.initial_velocity = initial_velocity
        self.max_velocity_rate = max_velocity_rate
        self.particles: Population | None = None
        self.sbest: Population | None = None  # the global best the last move used

    def _setup(self, problem: Any, **kwargs: Any) -> None:
        super()._setup(problem, **kwargs)
        span = problem.xu - problem.xl
        rate = self.max_velocity_rate
        self.V_max = np.full(problem.n_var, np.inf) if rate is None else rate * span
        self._V0_max = 0.2 * span if rate is None else self.V_max
        self.f, self.strategy = None, None  # pymoo's adaptation state

    def _observe(self, swarm: Population) -> None:
        """Report the moved swarm's best to the ranking (the adaptive penalty's window)."""
        self.ranking.observe(self.problem, swarm[self.ranking.best(self.problem, swarm)],
                             self.n_gen)

    def _initialize_advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        n, n_var = len(infills), self.problem.n_var
        if self.initial_velocity == "random":
            V = self.random_state.random((n, n_var)) * self._V0_max[None, :]
        else:
            V = np.zeros((n, n_var))
        infills.set("V", V)
        self._observe(infills)
        self.particles = infills
        self.pop = Population.create(*infills)

    def _infill(self) -> Population:
        problem = self.problem
        X, V = self.particles.get("X", "V")
        self.sbest = Population.create(self.opt[0])
        gbest = np.broadcast_to(self.opt[0].X, X.shape)
        Xp, Vp = pso_equation(X, self.pop.get("X"), gbest, V, self.V_max, self.w, self.c1,
                              self.c2, random_state=self.random_state)
        return Population.new(X=np.clip(Xp, problem.xl, problem.xu), V=Vp)

    def _advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        if infills is None:
            raise ValueError("PSO uses ask-and-tell: tell it the evaluated offspring")
        n = len(self.particles)
        if self.elitist:  # the survival chooses the swarm (and reports its best)
            merged = Population.merge(self.particles, infills)
            idx = np.asarray(self._survive(merged, n, return_indices=True))
            swarm, origin = merged[idx], idx % n
        else:
            self._observe(infills)
            swarm, origin = infills, np.arange(n)
        pbest = self.pop[origin]
        improved = self.ranking.better(self.problem, swarm, pbest)
        pbest[improved] = swarm[improved]
        self.pop = pbest
        self.particles = swarm
        if self.adaptive:
            PymooPSO._adapt(self)  # pymoo's rule, on pymoo's state (pop = personal bests)
