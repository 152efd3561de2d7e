"""Particle swarm optimisation with Rank Partitioning personal / global bests (SPEC §10)."""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.algorithms.soo.nonconvex.pso import PSO as PymooPSO
from pymoo.algorithms.soo.nonconvex.pso import pso_equation
from pymoo.core.population import Population
from pymoo.operators.sampling.rnd import FloatRandomSampling

from pymoo_sgr.algorithms._rp import RPMixin, rp_better
from pymoo_sgr.options import check_options
from pymoo_sgr.survival.rank_partitioning import RankPartitioning


class PSO(RPMixin, PymooPSO):
    """pymoo's PSO with fixed ω, c1, c2 and Rank Partitioning comparisons.

    v ← ω·v + r1·c1·(pbest − x) + r2·c2·(gbest − x) (pymoo's ``pso_equation``, r1, r2 ~
    U(0, 1) per gene from ``random_state``), x ← clip(x + v) to the bounds (v is kept).
    A personal best is replaced only by a strictly Rank-Partitioning-better position; the
    global best is the best personal best (= the best so far, also ``res.X``/``res.F``).

    Differences from pymoo's PSO: ``adaptive=False`` by default (pymoo's adaptation
    computes all pairwise swarm distances every generation, ~2.4 s at N = 500 here, and
    is not the paper's); no velocity clamp unless ``max_velocity_rate`` is given
    (``None`` = unbounded); v₀ = 0 by default (``initial_velocity="random"``: pymoo's
    U(0, V_max), V_max = 0.2·(xu − xl) when unclamped); out-of-bounds positions are
    clipped instead of redrawn/reinitialised; no perturbation of the best; comparisons by
    Rank Partitioning instead of ``FitnessSurvival``/``ImprovementReplacement``; uniform
    random sampling.

    ``self.pop`` (and ``res.pop``) is the current swarm, ``self.pbest`` the personal
    bests (row i belongs to particle i). ``elitist=False`` (the paper's): the moved swarm
    replaces the old. ``elitist=True``: (μ+λ) Rank Partitioning survival of old and moved
    particles; each survivor keeps its velocity and its particle's personal best.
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
        **kwargs: Any,
    ) -> None:
        from pymoo_sgr.output import SGROutput

        check_options(pop_size=pop_size, w=w, c1=c1, c2=c2, adaptive=adaptive,
                      max_velocity_rate=max_velocity_rate, elitist=elitist)
        if initial_velocity not in ("zero", "random"):
            raise ValueError(
                f"initial_velocity must be 'zero' or 'random', got {initial_velocity!r}"
            )
        kwargs.setdefault("return_least_infeasible", True)
        super().__init__(
            pop_size=pop_size,
            sampling=FloatRandomSampling() if sampling is None else sampling,
            w=w, c1=c1, c2=c2, adaptive=adaptive, initial_velocity=initial_velocity,
            max_velocity_rate=max_velocity_rate, pertube_best=False,
            output=SGROutput() if output is None else output, **kwargs,
        )
        self.survival = RankPartitioning() if survival is None else survival
        self.elitist = bool(elitist)
        self.pbest: Population | None = None

    def _setup(self, problem: Any, **kwargs: Any) -> None:
        span = problem.xu - problem.xl
        rate = self.max_velocity_rate
        self.V_max = np.full(problem.n_var, np.inf) if rate is None else rate * span
        self._V0_max = 0.2 * span if rate is None else self.V_max
        self.f, self.strategy = None, None

    def _initialize_advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        n, n_var = len(infills), self.problem.n_var
        if self.initial_velocity == "random":
            V = self.random_state.random((n, n_var)) * self._V0_max[None, :]
        else:
            V = np.zeros((n, n_var))
        infills.set("V", V)
        self._survive(infills, return_indices=True)  # sets rank, keeps particle order
        self.particles = self.pop = infills
        self.pbest = Population.create(*infills)

    def _optimum_candidates(self) -> Population:
        return self.pbest

    def _social_best(self) -> Population:
        return Population([self.opt[0]] * len(self.pop))

    def _infill(self) -> Population:
        problem = self.problem
        X, V = self.particles.get("X", "V")
        sbest = self._social_best()
        Xp, Vp = pso_equation(
            X, self.pbest.get("X"), sbest.get("X"), V, self.V_max, self.w, self.c1, self.c2,
            random_state=self.random_state,
        )
        self.sbest = sbest
        return Population.new(X=np.clip(Xp, problem.xl, problem.xu), V=Vp)

    def _advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        assert infills is not None, "ask-and-tell: infills must be provided"
        n = len(self.particles)
        if self.elitist:
            merged = Population.merge(self.particles, infills)
            idx = self._survive(merged, n, return_indices=True)
            swarm, origin = merged[idx], np.asarray(idx) % n
        else:
            self._survive(infills, return_indices=True)
            swarm, origin = infills, np.arange(n)
        pbest = self.pbest[origin]
        improved = rp_better(self, swarm, pbest)
        pbest[improved] = swarm[improved]
        self.pbest = pbest
        self.particles = self.pop = swarm
        if self.adaptive:
            self._adapt()
