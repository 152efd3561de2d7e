"""The robust search's last step: turn a design's joints toward fewer collisions.

When no margin task gave a design with P(no collision) ≥ p, the most robust one found
is refined target by target. A configuration's collisions depend on its own joint
angles and on the shared link lengths only, and its angle errors are drawn apart from
the other configurations', so with the lengths held fixed each target is a problem of
its own (:class:`~pymoo_sgr.search.targets.TargetSplit`): a (1+λ) evolution strategy
per target proposes ``per_target`` configurations a generation — the joints before the
landed one turned by a normal step (σ of :data:`STEPS`, deg), then node ε landed back
on the orientation segment (:func:`~pymoo_sgr.search.landing.land`) — and keeps the
best by the share of ``samples`` built copies of that configuration that do not
collide, estimated with common random numbers (the same copies for every proposal, so
that two proposals are compared on the same errors). A proposal counts only if its
configuration stays feasible and keeps its IK; among equal shares the one that its own
problem ranks higher (Rank Partitioning on the target's objectives) wins, and it stops
after ``patience`` generations without a better one or ``generations`` in all.

The copies' errors come from their own seed (drawn from the robust search's seed), so
the final estimate of the refined design — 10 000 copies with the robust search's
estimate seed — is independent of the draws the refinement was chosen on. All draws
are seeded: the same seed gives the same refined design.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pymoo_sgr.model.phenotype import as_built
from pymoo_sgr.problem import SGRProblem
from pymoo_sgr.robustness import BuiltDesign
from pymoo_sgr.search.landing import LANDED, land
from pymoo_sgr.search.targets import TargetSplit
from pymoo_sgr.survival.rank_partitioning import Ranking, scored

#: Standard deviations (deg) of the joint turns, one drawn per proposal.
STEPS = (0.5, 2.0, 6.0, 15.0)


@dataclass(frozen=True)
class RefineBudget:
    """The refinement's work: proposals per target and generation, generations at
    most, generations without improvement before it stops, copies per estimate."""

    per_target: int = 24
    generations: int = 40
    patience: int = 12
    samples: int = 600


def _shares(split: TargetSplit, t: int, X: np.ndarray, dL: np.ndarray,
            dA: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(share of copies without a collision, feasible, IK, objectives) of target t's
    configurations X (S, n_var_t) on the fixed copies dL (samples, n), dA (samples, 1,
    n, 2)."""
    sub = split.subs[t]
    ev = sub.evaluation(X)
    psi = sub.psi_from_x(X)
    A, E = as_built(psi, ev.eps, ev.theta_eps, ev.nbar, ev.l_cut)
    L = np.ascontiguousarray(psi[:, -1], dtype=float)
    share = np.zeros(len(X))
    feasible = ev.penalty <= 0.0
    for c in np.flatnonzero(feasible):
        built = BuiltDesign(A=np.ascontiguousarray(A[c]), E=np.ascontiguousarray(E[c]),
                            full=E[c] >= L[c], L=L[c],
                            eps=ev.eps[c].astype(np.int64), nbar=ev.nbar[c].astype(np.int64),
                            scene=sub.scene, first_joint_fixed=sub.task.first_joint_fixed)
        ik, hit, cause = built.allocate(len(dA))
        built.run(dL, dA.copy(), 0, ik, hit, cause)
        share[c] = 1.0 - hit.mean()
    return share, feasible, ev.ik[:, 0], ev.F


def refine_robust(problem: SGRProblem, x: np.ndarray, sigma_length: float,
                  sigma_angle: float, seed: int,
                  budget: RefineBudget = RefineBudget()) -> tuple[np.ndarray, list[float]]:
    """The design x with each target's configuration turned toward fewer collisions
    (see the module docstring); (x', per-target share of copies without a collision,
    as estimated on the refinement's own copies)."""
    split = TargetSplit(problem)
    task = problem.task
    n, T = task.n_links, task.n_targets
    streams = np.random.SeedSequence(int(seed)).spawn(T + 1)
    dL = sigma_length * np.random.default_rng(streams[0]).standard_normal((budget.samples, n))
    rows, lengths = split.rows(x), split.lengths(x)
    eps = problem.evaluation(x).eps[0]
    lo = np.array([task.angle_bounds_x[0], task.angle_bounds_y[0]])[:, None]
    hi = np.array([task.angle_bounds_x[1], task.angle_bounds_y[1]])[:, None]
    first = 1 if task.first_joint_fixed else 0
    ranking = Ranking()
    shares = []
    for t in range(T):
        rng = np.random.default_rng(streams[t + 1])
        dA = sigma_angle * rng.standard_normal((budget.samples, 1, n, 2))
        x_t = split.sub_x(t, rows[t][None], lengths)
        share, feasible, ik0, F = _shares(split, t, x_t, dL, dA)
        best, best_share, best_F = x_t[0], share[0], F[0]
        k = int(eps[t])
        stale = 0
        for _ in range(budget.generations):
            if best_share >= 1.0 or k - 2 <= first:
                break  # nothing to gain, or no free joint before the landed one
            M = budget.per_target
            R = np.repeat(split.sub_rows(t, best[None]), M, axis=0)
            step = rng.choice(STEPS, size=(M, 1, 1))
            R[:, :, first:k - 2] += step * rng.standard_normal((M, 2, k - 2 - first))
            R = np.clip(R, lo, hi)
            tau = np.where(rng.random(M) < 0.5, -1.0, rng.random(M))
            X, status = land(split.subs[t], split.sub_x(t, R, lengths), np.full((M, 1), k),
                             tau=tau[:, None])
            X = X[status[:, 0] == LANDED]
            if len(X) == 0:
                stale += 1
                continue
            share, feasible, ik, F = _shares(split, t, X, dL, dA)
            ok = np.flatnonzero(feasible & (ik <= ik0[0]) & (share >= best_share))
            improved = False
            if len(ok):
                top = ok[share[ok] == share[ok].max()]
                c = top[ranking.best(None, scored(F[top], 0.0))]
                if share[c] > best_share or ranking.better(
                        None, scored(F[c], 0.0), scored(best_F, 0.0))[0]:
                    improved = share[c] > best_share
                    best, best_share, best_F = X[c], share[c], F[c]
            stale = 0 if improved else stale + 1
            if stale >= budget.patience:
                break
        rows[t] = split.sub_rows(t, best[None])[0]
        shares.append(float(best_share))
    return split.assemble(rows, lengths), shares
