"""The cheapest order to visit every node once, from home: the solver of the visiting plan.

Nodes are the targets; ``cost[i, j]`` is the cost of the move i → j, ``start[j]`` of the
first move from home, ``finish[i]`` of what follows the last (0 for an open path). Three
solvers, as numba kernels:

* Held–Karp's dynamic programme over subsets (exact; 2^|t|·|t| states);
* the closed form when every pair of configurations shares the same length (see
  :func:`pymoo_sgr.model.plan.plan_visits`): the targets' own order with the longest last;
* a heuristic: nearest neighbour from home, then 2-opt and Or-opt moves until none
  improves; also run from the targets' own order, and the better of the two is kept, so
  it is never worse than that order.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..core.errors import SGRError

#: Largest number of targets for which the plan is exact (Held–Karp: 2^|t|·|t| states).
EXACT_MAX_TARGETS = 12
#: Largest number of targets ``shortest_visit(method="exact")`` accepts (memory).
_EXACT_HARD_LIMIT = 16
#: The plan's ``method``: exact dynamic programming; the closed form that holds when every
#: pair of configurations shares the same length (then only the last target matters);
#: or the local-search heuristic.
METHOD_EXACT = "held-karp"
METHOD_CLOSED = "closed-form"
METHOD_HEURISTIC = "nearest-neighbour+2-opt+or-opt"
#: Relative improvement a local-search move must make (guards against rounding loops).
_IMPROVE = 1e-12


class PlanError(SGRError, ValueError):
    """A bad argument to the visiting plan."""


@njit(cache=True)
def _path_cost(C, start, finish, order):
    """start[o_1] + Σ C[o_k, o_k+1] + finish[o_last], summed in visiting order."""
    total = start[order[0]]
    for p in range(order.shape[0] - 1):
        total += C[order[p], order[p + 1]]
    return total + finish[order[order.shape[0] - 1]]


@njit(cache=True)
def _held_karp(C, start, finish, dp, parent, order):
    """The cheapest order (into ``order``) by dynamic programming over subsets; returns its
    cost. dp, parent: (2^|t|, |t|) scratch. Ties go to the first order found."""
    T = C.shape[0]
    full = (1 << T) - 1
    for mask in range(full + 1):
        for j in range(T):
            dp[mask, j] = np.inf
            parent[mask, j] = -1
    for j in range(T):
        dp[1 << j, j] = start[j]
    for mask in range(1, full + 1):
        for j in range(T):
            if (mask >> j) & 1 == 0 or dp[mask, j] == np.inf:
                continue
            v = dp[mask, j]
            for k in range(T):
                if (mask >> k) & 1:
                    continue
                w = v + C[j, k]
                nm = mask | (1 << k)
                if w < dp[nm, k]:
                    dp[nm, k] = w
                    parent[nm, k] = j
    best = np.inf
    last = 0
    for j in range(T):
        w = dp[full, j] + finish[j]
        if w < best:
            best = w
            last = j
    mask = full
    j = last
    for p in range(T - 1, -1, -1):
        order[p] = j
        pj = parent[mask, j]
        mask ^= 1 << j
        j = pj
    return best


@njit(cache=True)
def _edge(C, start, finish, a, b):
    """Cost of the move a → b; a = −1 is home, b = −1 the end of the plan."""
    if a < 0:
        return start[b]
    if b < 0:
        return finish[a]
    return C[a, b]


@njit(cache=True)
def _two_opt(C, start, finish, order):
    """One improving 2-opt move (reverse a stretch of the order); True if one was made.
    Works for asymmetric costs: the reversed stretch is costed in its new direction."""
    T = order.shape[0]
    for i in range(T - 1):
        prev = order[i - 1] if i > 0 else -1
        fwd = 0.0
        rev = 0.0
        for k in range(i + 1, T):
            fwd += C[order[k - 1], order[k]]
            rev += C[order[k], order[k - 1]]
            nxt = order[k + 1] if k + 1 < T else -1
            old = _edge(C, start, finish, prev, order[i]) + fwd + _edge(
                C, start, finish, order[k], nxt)
            new = _edge(C, start, finish, prev, order[k]) + rev + _edge(
                C, start, finish, order[i], nxt)
            if new < old - _IMPROVE * max(1.0, abs(old)):
                a, b = i, k
                while a < b:
                    order[a], order[b] = order[b], order[a]
                    a += 1
                    b -= 1
                return True
    return False


@njit(cache=True)
def _or_opt(C, start, finish, order, trial):
    """One improving Or-opt move (move a run of 1–3 targets elsewhere, either way round);
    True if one was made. ``trial``: (|t|,) scratch."""
    T = order.shape[0]
    cost = _path_cost(C, start, finish, order)
    for run in range(1, 4):
        for i in range(T - run + 1):
            for p in range(T - run + 1):  # insert before the p-th remaining target
                if p == i:
                    continue
                for flip in range(2):
                    q = 0
                    for r in range(T - run + 1):
                        if r == p:
                            for m in range(run):
                                trial[q] = order[i + (run - 1 - m if flip else m)]
                                q += 1
                        if r < T - run:
                            trial[q] = order[r if r < i else r + run]
                            q += 1
                    c = _path_cost(C, start, finish, trial)
                    if c < cost - _IMPROVE * max(1.0, abs(cost)):
                        order[:] = trial
                        return True
    return False


@njit(cache=True)
def _local_search(C, start, finish, order, trial):
    while _two_opt(C, start, finish, order) or _or_opt(C, start, finish, order, trial):
        pass
    return _path_cost(C, start, finish, order)


@njit(cache=True)
def _heuristic(C, start, finish, order):
    """Nearest neighbour from home, improved by 2-opt and Or-opt; the same search from the
    targets' own order; the better of the two into ``order``. Returns its cost."""
    T = C.shape[0]
    trial = np.empty(T, dtype=np.int64)
    used = np.zeros(T, dtype=np.bool_)
    nn = np.empty(T, dtype=np.int64)
    last = -1
    for p in range(T):
        best = np.inf
        pick = -1
        for j in range(T):
            if not used[j]:
                w = _edge(C, start, finish, last, j)
                if w < best or pick < 0:
                    best = w
                    pick = j
        nn[p] = pick
        used[pick] = True
        last = pick
    c_nn = _local_search(C, start, finish, nn, trial)
    for p in range(T):
        order[p] = p
    c_id = _local_search(C, start, finish, order, trial)
    if c_nn <= c_id:
        order[:] = nn
        return c_nn
    return c_id


@njit(cache=True)
def _solve(C, start, finish, uniform, exact, dp, parent, order):
    """The order into ``order``; returns its cost. ``uniform``: every pair shares the same
    length s0, so C[i, j] = T_i + T_j − 2·s0 and start = T: every order costs
    2·ΣT − 2·(|t|−1)·s0 − T_last (+ T_last when finish = T), so the targets' own order
    with the longest configuration moved last is optimal — no search needed."""
    T = C.shape[0]
    if uniform:
        last = 0
        for j in range(T):
            if start[j] > start[last]:
                last = j
        q = 0
        for j in range(T):
            if j != last:
                order[q] = j
                q += 1
        order[T - 1] = last
    elif exact:
        _held_karp(C, start, finish, dp, parent, order)
    else:
        _heuristic(C, start, finish, order)
    return _path_cost(C, start, finish, order)


@njit(cache=True)
def _solve_batch(C, start, finish, uniform, exact, totals):
    """The plan's total for every individual of a batch ((N, |t|, |t|) costs)."""
    N, T = C.shape[0], C.shape[1]
    size = 1 << T if exact else 1
    dp = np.empty((size, T))
    parent = np.empty((size, T), dtype=np.int64)
    order = np.empty(T, dtype=np.int64)
    for i in range(N):
        totals[i] = _solve(C[i], start[i], finish[i], uniform[i], exact, dp, parent, order)


def _exact(n_targets: int, method: str) -> bool:
    """True for the exact solver; checks ``method``."""
    if method not in ("auto", "exact", "heuristic"):
        raise PlanError(f"method: expected 'auto', 'exact' or 'heuristic', got {method!r}")
    if method == "exact" and n_targets > _EXACT_HARD_LIMIT:
        raise PlanError(f"method: 'exact' handles up to {_EXACT_HARD_LIMIT} targets "
                        f"(memory 2^|t|·|t|), got {n_targets}")
    return method == "exact" or (method == "auto" and n_targets <= EXACT_MAX_TARGETS)


def shortest_visit(cost: np.ndarray, start: np.ndarray, finish: np.ndarray,
                   method: str = "auto", uniform: bool = False
                   ) -> tuple[np.ndarray, float, str]:
    """The cheapest order to visit every node once: (order, total, method used).

    cost: (|t|, |t|) move costs; start: (|t|,) cost of the first move from home to each
    node; finish: (|t|,) cost after the last (0 for an open path). ``method``: "exact"
    (Held–Karp, up to 16 nodes), "heuristic", or "auto" (exact up to
    :data:`EXACT_MAX_TARGETS`). The total is the order's cost summed in visiting order.
    ``uniform``: the costs come from configurations that all share the same length, which
    makes the answer known in closed form (:data:`METHOD_CLOSED`, whatever ``method``).
    """
    C = np.ascontiguousarray(cost, dtype=float)
    start = np.ascontiguousarray(start, dtype=float)
    finish = np.ascontiguousarray(finish, dtype=float)
    T = start.shape[0] if start.ndim == 1 else -1
    if T < 1 or C.shape != (T, T) or finish.shape != (T,):
        raise PlanError(f"cost, start, finish: expected shapes (T, T), (T,), (T,) with "
                        f"T >= 1, got {C.shape}, {start.shape}, {finish.shape}")
    if not (np.isfinite(C).all() and np.isfinite(start).all() and np.isfinite(finish).all()):
        raise PlanError("cost, start, finish: contain a non-finite number")
    exact = _exact(T, method)
    size = 1 << T if exact and not uniform else 1
    order = np.empty(T, dtype=np.int64)
    total = _solve(C, start, finish, bool(uniform), exact, np.empty((size, T)),
                   np.empty((size, T), dtype=np.int64), order)
    used = METHOD_CLOSED if uniform else METHOD_EXACT if exact else METHOD_HEURISTIC
    return order, float(total), used


def order_totals(cost: np.ndarray, start: np.ndarray, finish: np.ndarray,
                 uniform: np.ndarray, method: str = "auto") -> np.ndarray:
    """The cheapest order's cost for each of N instances: (N,). cost (N, |t|, |t|), start
    and finish (N, |t|), uniform (N,) as for :func:`shortest_visit`."""
    cost = np.ascontiguousarray(cost, dtype=float)
    totals = np.empty(cost.shape[0])
    _solve_batch(cost, np.ascontiguousarray(start, dtype=float),
                 np.ascontiguousarray(finish, dtype=float),
                 np.ascontiguousarray(uniform, dtype=np.bool_), _exact(cost.shape[1], method),
                 totals)
    return totals

