"""The inner solve of the link-length search: for given link lengths, a configuration
for every target that reaches its segment with as few links as possible.

For target t and node k, joint angles of the joints before joint k−1 come from a fixed
set of samples; joint k−1 is then turned so that node k lands on the segment
(:mod:`~pymoo_sgr.search.landing`); every landed sample is evaluated on the target's own
problem and ranked there. Node k = 3, 4, … is tried in turn (from the first node the
lengths can carry that far) until a feasible landing is found. The samples favour the
joint bounds (a quarter of each angle's draws sit on a bound): the configurations that
slip past an obstacle with the fewest links bend as far as the joints allow.

The sample set of each node is drawn once per sampler from its seed, so the result is
a deterministic function of the lengths (common random numbers for the outer search).

With material lost in bends (the task's ``body_radius`` r > 0) a link reaches its
effective length, which depends on its joint's bend; the first node is then found with
the longest each link can reach with its joint anywhere within the bounds (the fixed
first joint at its angle): an upper bound on how far node k can get, so no node that
could land is skipped.
"""

from __future__ import annotations

import numpy as np

from pymoo_sgr.model.material_loss import effective_lengths
from pymoo_sgr.search.budget import SamplerBudget, SearchError
from pymoo_sgr.search.landing import LANDED, land
from pymoo_sgr.search.targets import TargetSplit
from pymoo_sgr.survival.rank_partitioning import rank_partitioning

#: A landing attempt's work in evaluations of one configuration (measured: a landing
#: costs 0.4-0.6 of an evaluation), for the work cap (:attr:`ReachSampler.work`).
LANDING_COST = 0.5

#: Angle draws are c + h·u with u uniform on ±BOUND_BIAS, clipped to ±1 (c, h: the
#: centre and half-width of the joint's bounds): (BOUND_BIAS − 1) / BOUND_BIAS of them
#: sit on a bound.
BOUND_BIAS = 4.0 / 3.0


def corner_biased(rng: np.random.Generator, lo: np.ndarray, hi: np.ndarray,
                  shape: tuple[int, ...]) -> np.ndarray:
    """Angles within [lo, hi] (broadcast over ``shape``), a quarter of them on a bound."""
    u = np.clip(rng.uniform(-BOUND_BIAS, BOUND_BIAS, shape), -1.0, 1.0)
    return 0.5 * (lo + hi) + 0.5 * (hi - lo) * u


class ReachSampler:
    """Per-target configurations for given link lengths (see the module docstring).

    Args:
        split: the task split into its targets.
        seed: an integer >= 0 or a numpy SeedSequence; the sample sets derive from it.
        budget: sample counts (default :class:`SamplerBudget`'s).
        max_samples: at most this many samples per node whatever ``budget`` says (an
            integer >= 1; None: no more than ``budget.cap``). A node tried after the
            first one without a feasible landing is skipped once the target's
            configurations evaluated for these lengths reach twice this many.
    """

    def __init__(self, split: TargetSplit, seed: int | np.random.SeedSequence,
                 budget: SamplerBudget | None = None, max_samples: int | None = None
                 ) -> None:
        if not isinstance(seed, np.random.SeedSequence) and (
                isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0):
            # SeedSequence(None) would draw fresh entropy: a different sampler every time
            raise SearchError(f"seed: expected an integer >= 0 or a SeedSequence, "
                              f"got {seed!r}")
        if budget is not None and not isinstance(budget, SamplerBudget):
            raise SearchError(f"budget: expected a SamplerBudget, got "
                              f"{type(budget).__name__}")
        if max_samples is not None and (isinstance(max_samples, bool) or not isinstance(
                max_samples, int | np.integer) or max_samples < 1):
            raise SearchError(f"max_samples: expected an integer >= 1 or None, got "
                              f"{max_samples!r}")
        self.split = split
        self.budget = SamplerBudget() if budget is None else budget
        self.max_samples = None if max_samples is None else int(max_samples)
        self.seed = seed if isinstance(seed, np.random.SeedSequence) else \
            np.random.SeedSequence(int(seed))
        task = split.problem.task
        n = task.n_links
        lo = np.array([task.angle_bounds_x[0], task.angle_bounds_y[0]])[:, None]
        hi = np.array([task.angle_bounds_x[1], task.angle_bounds_y[1]])[:, None]
        #: (2, n) the joint bounds (θx row, θy row), deg
        self.lo, self.hi = np.broadcast_to(lo, (2, n)), np.broadcast_to(hi, (2, n))
        #: (2, n) the angles given to the joints after the landed one (0 within bounds)
        self.rest = np.clip(0.0, self.lo, self.hi)
        #: 0-based column of the first joint that steers (1 when the first is fixed)
        self.first_free = 1 if task.first_joint_fixed else 0
        self._first = np.array(task.first_joint_angle, float)
        self._sets: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._templates: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._length_cols = split.subs[0].psi_columns[-1]
        home = np.asarray(task.home_base.position, float)
        targets = np.array([t.position for t in task.targets], float).reshape(-1, 3)
        self._reach_needed = np.array([
            _point_segment_distance(home, a, b) for a, b in zip(
                targets, split.problem.segment_ends, strict=True)])
        self._radius = float(split.problem.scene.body_radius)
        #: (4, n, 2) bends (deg) among which each link's longest reach lies (r > 0)
        self._reach_bends = _reach_bends(self.lo, self.hi, self._first if self.first_free
                                         else None)
        #: configurations evaluated so far (one target each), by everything using it
        self.configurations = 0
        #: landings attempted so far (one configuration each), by everything using it
        self.landings = 0

    @property
    def work(self) -> float:
        """The work done so far, in evaluations of one configuration: those evaluated,
        and each landing attempted at :data:`LANDING_COST`."""
        return self.configurations + LANDING_COST * self.landings

    def land(self, problem, X: np.ndarray, nodes, **kwargs) -> tuple[np.ndarray, np.ndarray]:
        """:func:`~pymoo_sgr.search.landing.land`, counted in :attr:`landings`."""
        self.landings += len(X) * problem.n_targets
        return land(problem, X, nodes, **kwargs)

    def samples(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """(angle rows (S, 2, n), crossing choices (S,)) for landing node k."""
        if k not in self._sets:
            free = 2 * (k - 2 - self.first_free)
            S = int(min(self.budget.cap, self.budget.per_dim * max(1, free),
                        self.max_samples or self.budget.cap))
            child = np.random.SeedSequence(self.seed.entropy,
                                           spawn_key=(*self.seed.spawn_key, k))
            rng = np.random.default_rng(child)
            n = self.split.n_links
            rows = np.broadcast_to(self.rest, (S, 2, n)).copy()
            rows[:, :, :k - 2] = corner_biased(rng, self.lo[:, :k - 2], self.hi[:, :k - 2],
                                               (S, 2, k - 2))
            if self.first_free:
                rows[:, :, 0] = self._first[None, :]
            self._sets[k] = (rows, rng.random(S))
        return self._sets[k]

    def _template(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """(the samples for node k as x of a target's problem, lengths to be filled in;
        crossing choices). Every target's problem has the same layout of x."""
        if k not in self._templates:
            rows, pick = self.samples(k)
            self._templates[k] = (self.split.sub_x(0, rows, self.rest[0] * 0.0), pick)
        X, pick = self._templates[k]
        return X.copy(), pick

    def longest_reach(self, lengths: np.ndarray) -> np.ndarray:
        """(n,) cm: the farthest each link can reach with its joint anywhere within the
        bounds: its material length, or with material lost in bends (r > 0) the largest
        effective length over those bends (see :func:`_reach_bends`)."""
        lengths = np.asarray(lengths, float)
        if self._radius == 0.0:
            return lengths
        return effective_lengths(self._reach_bends, lengths, self._radius).max(axis=0)

    def first_node(self, t: int, lengths: np.ndarray) -> int:
        """The first node k that the links before it can carry as far as target t's
        segment (its distance from the home base), each link at its
        :meth:`longest_reach`."""
        reach = np.concatenate([[0.0], np.cumsum(self.longest_reach(lengths))])
        ok = np.flatnonzero(reach >= self._reach_needed[t] - 1e-9) + 1
        k = int(ok[0]) if len(ok) else self.split.n_links + 1
        return max(k, 2 + self.first_free)

    def best_of(self, t: int, X: np.ndarray) -> tuple[int, np.ndarray, float]:
        """The best of configurations X (rows: x of target t's problem) by Rank
        Partitioning (the first of equals), counted in :attr:`configurations`: (its row,
        its F (5,), its penalty)."""
        ev = self.split.subs[t].evaluation(X)
        self.configurations += len(X)
        i = best_row(ev.F, ev.penalty)
        return i, ev.F[i], float(ev.penalty[i])

    def best_config(self, t: int, lengths: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """The best configuration of target t found for ``lengths``: (x of target t's
        problem, its F (5,), its penalty)."""
        sub = self.split.subs[t]
        n = self.split.n_links
        best: tuple[np.ndarray, np.ndarray, float] | None = None
        k0 = self.first_node(t, lengths)
        start, enough = self.work, None if self.max_samples is None else 2 * self.max_samples
        for k in range(k0, min(k0 + self.budget.span, n + 2)):
            if enough is not None and self.work - start >= enough:
                break
            X, pick = self._template(k)
            X[:, self._length_cols] = lengths
            X, status = self.land(sub, X, k, tau=pick[:, None])
            X = X[status[:, 0] == LANDED]
            if len(X) == 0:
                continue
            i, F, pen = self.best_of(t, X)
            cand = (X[i], F, pen)
            if best is None or best_row(np.stack([best[1], cand[1]]),
                                        np.array([best[2], cand[2]])) == 1:
                best = cand
            if best[2] <= 0.0:
                break
        if best is None:  # nothing lands: the first samples as they are
            rows, _ = self.samples(k0)
            X = self.split.sub_x(t, rows[:64], lengths)
            i, F, pen = self.best_of(t, X)
            best = (X[i], F, pen)
        return best

    def solve(self, lengths: np.ndarray) -> np.ndarray:
        """x of the whole task: each target's best configuration with these lengths."""
        lengths = np.asarray(lengths, float)
        rows = np.stack([self.split.sub_rows(t, self.best_config(t, lengths)[0])[0]
                         for t in range(self.split.n_targets)])
        return self.split.assemble(rows, lengths)


def best_row(F: np.ndarray, penalty: np.ndarray) -> int:
    """Index of the best row of F (N, 5) with its penalties (N,) by Rank Partitioning
    (the paper's ranking); the first of equals."""
    return int(rank_partitioning(F, penalty)[0])


def _reach_bends(lo: np.ndarray, hi: np.ndarray, first: np.ndarray | None) -> np.ndarray:
    """(4, n, 2) bends (θx, θy) deg: per joint, the four pairs of the least and the
    largest |θx| and |θy| within its bounds lo, hi (2, n); the fixed first joint's angle
    ``first`` (2,) in all four, if given.

    A bend of |θ| first shortens a link, then (past atan(w/r), near 90°) lengthens it
    again, so over an interval of |θ| the effective length is largest at one of its
    ends; and the second bend's result grows with what the first left. The longest
    reach over the bounds is therefore the longest of these four.
    """
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    least = np.where((lo <= 0.0) & (hi >= 0.0), 0.0, np.minimum(abs(lo), abs(hi)))
    most = np.maximum(abs(lo), abs(hi))
    ends = np.stack([least, most])  # (2: least, most; 2: θx, θy; n)
    bends = np.stack([np.stack([ends[a, 0], ends[b, 1]], axis=-1)
                      for a in (0, 1) for b in (0, 1)])  # (4, n, 2)
    if first is not None:
        bends[:, 0] = first
    return bends


def _point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    d = b - a
    dd = float(d @ d)
    s = 0.0 if dd == 0.0 else min(max(float((p - a) @ d) / dd, 0.0), 1.0)
    return float(np.linalg.norm(p - (a + s * d)))
