"""Local refinement of one design, aimed at the discrete objectives.

:class:`TargetwiseRefinement` is a pymoo Algorithm that improves a single incumbent.
Each generation it proposes, for every target, a batch of new configurations with the
link lengths held fixed — small turns of the joints before the landed one, fresh
bound-seeking samples, and attempts to land one node earlier — each re-landed on the
segment (:mod:`~pymoo_sgr.search.landing`) and ranked on that target's own problem
(fewer links before ε, fewer sign changes, fewer links on the segment, shorter). The best
of each target that beats the incumbent's configuration there goes into a candidate
design; so does their combination. A joint step moves the link lengths and re-lands
every configuration at its ε. The candidates are evaluated on the whole problem and the
best replaces the incumbent only if Rank Partitioning ranks it strictly higher, so the
refinement never makes a design worse.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.core.algorithm import Algorithm
from pymoo.core.population import Population

from pymoo_sgr.algorithms._base import RankedMixin
from pymoo_sgr.core.validation import Problems
from pymoo_sgr.output import SGROutput
from pymoo_sgr.search.budget import SearchError
from pymoo_sgr.search.landing import LANDED
from pymoo_sgr.search.sampler import ReachSampler, corner_biased
from pymoo_sgr.survival.rank_partitioning import Ranking

#: Standard deviations (deg) of the joint turns and (cm) of the length steps.
ANGLE_STEPS = (0.3, 1.0, 3.0, 10.0)
LENGTH_STEPS = (0.1, 0.5, 2.0, 5.0)


class TargetwiseRefinement(RankedMixin, Algorithm):
    """Improve the design ``x0`` (see the module docstring) on ``sampler.split.problem``.

    Args:
        x0: the design to start from (the full problem's x).
        sampler: the link-length search's sampler (its target split, joint bounds and
            first-node rule; its sample sets are not reused).
        per_target: configurations proposed per target and generation (an integer >= 1).
        length_moves: length vectors proposed per generation (an integer >= 0).
        patience: stop after this many generations without improvement (an integer
            >= 1; None: never).

    Run it with :func:`pymoo.optimize.minimize` on ``sampler.split.problem`` and a
    termination such as ``("n_gen", 40)``; ``res.X`` is the refined design.
    """

    def __init__(self, x0: np.ndarray, sampler: ReachSampler, per_target: int = 128,
                 length_moves: int = 64, patience: int | None = None,
                 output: Any = None, **kwargs: Any) -> None:
        p = Problems(lambda probs: SearchError(probs[0]), first=True)
        per_target = p.integer("per_target", per_target, 1, "pop_size")
        length_moves = p.integer("length_moves", length_moves, 0, "pop_size")
        if patience is not None:
            patience = p.integer("patience", patience, 1, "n_gen")
        kwargs.setdefault("return_least_infeasible", True)
        super().__init__(output=SGROutput() if output is None else output, **kwargs)
        self.x0 = np.asarray(x0, float)
        self.sampler = sampler
        self.split = sampler.split
        #: the paper's ranking, which every comparison of the refinement asks
        self.ranking = Ranking()
        self.per_target, self.length_moves = per_target, length_moves
        self.patience = patience
        self.improvements = 0
        self._stale = 0

    # ------------------------------------------------------------------ pymoo's loop
    def _initialize_infill(self) -> Population:
        return Population.new(X=self.x0[None])

    def _initialize_advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        self.pop = infills

    def _infill(self) -> Population:
        x = self.pop[0].X
        ev = self.problem.evaluation(x)
        eps = ev.eps[0]
        rows, lengths = self.split.rows(x), self.split.lengths(x)
        better = {}
        for t in range(self.split.n_targets):
            new = self._improve_target(t, rows[t], lengths, int(eps[t]))
            if new is not None:
                better[t] = new
        cands = []
        for t, r in better.items():
            rr = rows.copy()
            rr[t] = r
            cands.append(self.split.assemble(rr, lengths))
        if len(better) > 1:
            rr = rows.copy()
            for t, r in better.items():
                rr[t] = r
            cands.append(self.split.assemble(rr, lengths))
        cands.extend(self._length_moves(rows, lengths, eps))
        if not cands:  # nothing to propose: the incumbent again (no improvement)
            cands.append(x)
        return Population.new(X=np.asarray(cands))

    def _advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        self.sampler.configurations += len(infills) * self.split.n_targets
        best = infills[[self.ranking.best(self.problem, infills)]]
        if self.ranking.better(self.problem, best, self.pop)[0]:
            self.pop = best
            self.improvements += 1
            self._stale = 0
        else:
            self._stale += 1
            if self.patience is not None and self._stale >= self.patience:
                self.termination.terminate()

    # ------------------------------------------------------------------ moves
    def _improve_target(self, t: int, rows: np.ndarray, lengths: np.ndarray,
                        eps: int) -> np.ndarray | None:
        """Angle rows of target t that its own problem ranks above ``rows``, or None."""
        rng = self.random_state
        sub = self.split.subs[t]
        M = self.per_target
        k_min = self.sampler.first_node(t, lengths)
        kind = rng.choice(3, size=M, p=(0.5, 0.25, 0.25))  # turn, earlier node, fresh
        nodes = np.where((kind == 1) & (eps - 1 >= k_min), eps - 1, eps)
        R = np.repeat(rows[None], M, axis=0)
        lo, hi, first = self.sampler.lo, self.sampler.hi, self.sampler.first_free
        for c in range(M):
            k = int(nodes[c])
            free = slice(first, k - 2)
            if kind[c] == 0 or (kind[c] == 1 and rng.random() < 0.5):
                step = rng.choice(ANGLE_STEPS)
                R[c, :, free] += rng.normal(0.0, step, R[c, :, free].shape)
            else:
                R[c, :, free] = corner_biased(rng, lo[:, free], hi[:, free],
                                              R[c, :, free].shape)
            if kind[c] != 0:
                R[c, :, k - 1:] = self.sampler.rest[:, k - 1:]
        R = np.clip(R, lo, hi)
        tau = np.where(rng.random(M) < 0.5, -1.0, rng.random(M))
        X, status = self.sampler.land(sub, self.split.sub_x(t, R, lengths), nodes[:, None],
                                      tau=tau[:, None])
        X = X[status[:, 0] == LANDED]
        if len(X) == 0:
            return None
        X = np.concatenate([self.split.sub_x(t, rows[None], lengths), X])
        b, _, _ = self.sampler.best_of(t, X)  # 0, the incumbent's, unless one ranks higher
        return None if b == 0 else self.split.sub_rows(t, X[b])[0]

    def _length_moves(self, rows: np.ndarray, lengths: np.ndarray,
                      eps: np.ndarray) -> list[np.ndarray]:
        """Designs with moved link lengths, every configuration re-landed at its ε."""
        rng = self.random_state
        M = self.length_moves
        if M == 0:
            return []
        n = self.split.n_links
        share = rng.choice((0.1, 0.3, 1.0), size=(M, 1))
        step = rng.choice(LENGTH_STEPS, size=(M, 1))
        L = lengths[None] + rng.normal(0.0, 1.0, (M, n)) * step * (rng.random((M, n)) < share)
        lo, hi = self.split.problem.task.length_bounds
        L = np.clip(L, lo, hi)
        X = self.split.assemble(np.repeat(rows[None], M, axis=0), L)
        X, _ = self.sampler.land(self.split.problem, X, eps[None, :])
        return list(X)
