"""Rank Partitioning: the pure ranking function and the pairwise comparison.

The objective matrix ``F`` is in :class:`~pymoo_sgr.problem.SGRProblem`'s column order
``[IK, LtS, UND, LoS, LEN]``, with the problem's extra objectives (``TRAVEL``, a plugin's)
as more columns after LEN. The default priority is every column of F in that order (the
paper's five; the extra ones after LEN). Objectives are named as registered
(:mod:`pymoo_sgr.model.objective_registry`); without the problem's names at hand, the
columns after LEN are taken in the registry's order (TRAVEL first). A penalty, when given,
is added to the IK column (f1' = f1 + pen). Each objective in the priority order becomes one
sort key; a binned objective's key is ``f - mod(f, size)`` (bins anchored at 0, exactly as
the original). Rows equal on every key are then ordered by the exact values of the binned
objectives (priority order; by default ``(f1', f5)``), and finally by their position
(stable). Because the bins are anchored at 0, the order of two rows never depends on the
other rows, so one comparison serves sorting, tournaments, personal/global bests and
best-so-far.

Non-finite values: NaN is ranked like +inf (after every finite value).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.model.objective_registry import (
    KERNEL_OBJECTIVES,
    OBJECTIVE_REGISTRY,
    default_order,
    wanting,
)
from pymoo_sgr.model.objectives import OBJECTIVES

#: The paper's priority order (most important first): SGRProblem's column order. For an F
#: with more columns (e.g. TRAVEL) the default priority goes on through them in order.
DEFAULT_PRIORITY: tuple[str, ...] = OBJECTIVES
#: The paper's bin sizes (IK in cm, LEN in cm; their registrations' ``bin``); objectives
#: not listed are not binned (TRAVEL neither: ranked after LEN, its exact value decides
#: among designs that share every bin of the paper's five). An extra objective registered
#: with a ``bin`` is binned by it when the problem's names are known (a Ranking).
DEFAULT_BINS: Mapping[str, float] = {o.name: o.bin for o in KERNEL_OBJECTIVES
                                     if o.bin is not None}
Names = tuple[str, ...] | None

Priority = Sequence[str | int] | None
Bins = Mapping[str | int, float | None] | None


class RankPartitioningError(SGRError, ValueError):
    """Bad Rank Partitioning settings (unknown objective, non-positive bin, bad shape)."""


_KERNEL = {n.lower(): i for i, n in enumerate(OBJECTIVES)}


def _order(names: Names) -> tuple[str, ...]:
    """The column of every registered objective: the problem's ``names`` first, then the
    registered ones it has not (columns it lacks); without names, the registry's order."""
    if names is None:
        return default_order()
    return (*names, *(n for n in OBJECTIVE_REGISTRY.names() if n not in names))


def _unknown(name: object, names: Names) -> RankPartitioningError:
    return RankPartitioningError(f"unknown objective {name!r}; use one of "
                                 f"{', '.join(_order(names))}")


def _column(name: str | int, names: Names = None) -> int:
    """F's column of an objective named (case-insensitive) or given by its column."""
    if isinstance(name, bool):
        raise _unknown(name, names)
    if isinstance(name, int | np.integer):
        if name < 0:
            raise RankPartitioningError(f"objective column must be >= 0, got {name}")
        return int(name)
    if isinstance(name, str):
        if name.lower() in _KERNEL:  # the paper's five: always the first columns
            return _KERNEL[name.lower()]
        lower = {n.lower(): i for i, n in enumerate(_order(names))}
        if name.lower() in lower:
            return lower[name.lower()]
    raise _unknown(name, names)


def objective_name(column: int, names: Names = None) -> str:
    """The name of F's column ``column`` (IK .. LEN, then the problem's ``names`` after
    LEN, or the registry's order), else "column k"."""
    if column < len(OBJECTIVES):
        return OBJECTIVES[column]
    order = _order(names)
    return order[column] if column < len(order) else f"column {column}"


def missing_hint(missing: list[str]) -> str:
    """How to ask for the extra objectives among ``missing`` (F's columns it lacks)."""
    extra = [n for n in missing if n in OBJECTIVE_REGISTRY and n not in OBJECTIVES]
    return "".join(f"; {n} is an objective only of {wanting(n)}" for n in extra)


@dataclass(frozen=True)
class RankingSpec:
    """Validated Rank Partitioning settings.

    columns: objective columns of F in priority order; sizes: bin size per entry of
    ``columns`` (None = not binned).
    """

    columns: tuple[int, ...]
    sizes: tuple[float | None, ...]
    #: The problem's objective names the columns were resolved with (None: the default).
    names: Names = None

    @property
    def n_min_obj(self) -> int:
        """Smallest number of F columns these settings can rank."""
        return max(self.columns) + 1

    def keys(
        self,
        F: ArrayLike,
        penalty: ArrayLike | None = None,
        cv: ArrayLike | None = None,
    ) -> NDArray[np.float64]:
        """Sort keys, shape (N, k): most significant first (CV first when given)."""
        F = np.asarray(F, dtype=float)
        if F.ndim == 1:
            F = F[None, :]
        if F.ndim != 2 or F.shape[1] < self.n_min_obj:
            width = F.shape[1] if F.ndim == 2 else 0
            missing = [objective_name(c, self.names) for c in self.columns if c >= width]
            hint = (f": {', '.join(missing)} missing" if missing else "") + missing_hint(
                missing)
            raise RankPartitioningError(
                f"F must have shape (N, >= {self.n_min_obj}) for priority columns "
                f"{self.columns}, got {F.shape}{hint}"
            )
        n = F.shape[0]
        f1 = F[:, 0]
        if penalty is not None:
            pen = np.broadcast_to(np.asarray(penalty, dtype=float).reshape(-1), (n,))
            f1 = f1 + pen
        cols = [f1 if c == 0 else F[:, c] for c in self.columns]
        keys: list[NDArray[np.float64]] = []
        if cv is not None:
            keys.append(np.broadcast_to(np.asarray(cv, dtype=float).reshape(-1), (n,)))
        for v, size in zip(cols, self.sizes, strict=True):
            keys.append(v if size is None else _bin(v, size))
        keys.extend(v for v, size in zip(cols, self.sizes, strict=True) if size is not None)
        K = np.column_stack(keys) if keys else np.empty((n, 0))
        return np.where(np.isnan(K), np.inf, K)


def _bin(v: NDArray[np.float64], size: float) -> NDArray[np.float64]:
    # f - mod(f, size) as the original (exact for finite f); non-finite values keep their value
    with np.errstate(invalid="ignore"):
        b = v - np.mod(v, size)
    return np.where(np.isfinite(v), b, v)


@lru_cache(maxsize=64)
def _spec_cached(priority: tuple | None, bins: tuple, n_obj: int | None,
                 names: Names) -> RankingSpec:
    if priority is None:  # the default: every column in order, at least the paper's five
        priority = tuple(range(max(len(DEFAULT_PRIORITY), n_obj or 0)))
    if len(priority) == 0:
        raise RankPartitioningError("priority must name at least one objective")
    columns = tuple(_column(p, names) for p in priority)
    if len(set(columns)) != len(columns):
        raise RankPartitioningError(f"priority lists an objective twice: {priority}")
    size_by_col: dict[int, float | None] = {_column(k): v for k, v in DEFAULT_BINS.items()}
    for c, name in enumerate(names or (), start=0):  # extra objectives' registered bins
        o = OBJECTIVE_REGISTRY.get(name) if c >= len(OBJECTIVES) else None
        if o is not None and o.bin is not None:
            size_by_col[c] = float(o.bin)
    for k, v in bins:
        c = _column(k, names)
        if v is not None:
            try:
                v = float(v)
            except (TypeError, ValueError):
                raise RankPartitioningError(f"bin size for {k!r} must be a number") from None
            if not (np.isfinite(v) and v > 0):
                raise RankPartitioningError(
                    f"bin size for {k!r} must be positive and finite, got {v}"
                )
        size_by_col[c] = v
    return RankingSpec(columns, tuple(size_by_col.get(c) for c in columns), names)


def ranking_spec(priority: Priority = None, bins: Bins = None,
                 n_obj: int | None = None, names: Names = None) -> RankingSpec:
    """Validate and freeze Rank Partitioning settings.

    Args:
        priority: objectives (registered names: IK, LtS, UND, LoS, LEN, TRAVEL, a
            plugin's; case-insensitive; or F columns), most important first. Objectives
            left out are not used for ranking. Default: every
            column of an F with ``n_obj`` columns in column order, at least the paper's
            five (:data:`DEFAULT_PRIORITY`; ``n_obj=None``: just those) — so TRAVEL,
            when the problem has it, comes after LEN.
        bins: bin size per objective, merged over :data:`DEFAULT_BINS`; ``None`` as a
            value switches binning off for that objective.
        n_obj: how many columns F has (only the default priority depends on it).
        names: F's objective names in column order (``problem.objective_names``); names
            after LEN are resolved by them (default: the registry's order), and an extra
            objective's registered bin applies only when they are given.
    """
    if isinstance(priority, str):
        raise RankPartitioningError("priority must be a sequence of objectives, not a string")
    if n_obj is not None and (isinstance(n_obj, bool) or not isinstance(n_obj, int | np.integer)
                              or n_obj < 0):
        raise RankPartitioningError(f"n_obj must be an integer >= 0, got {n_obj!r}")
    pr = None if priority is None else tuple(priority)
    if bins is not None and not isinstance(bins, Mapping):
        raise RankPartitioningError("bins must be a mapping objective -> size (or None)")
    bn = tuple(sorted((bins or {}).items(), key=lambda kv: str(kv[0])))
    if names is not None:
        names = tuple(names)
    try:
        return _spec_cached(pr, bn, None if n_obj is None else int(n_obj), names)
    except TypeError:  # unhashable entries
        raise RankPartitioningError(f"invalid priority {priority!r} or bins {bins!r}") from None


def _width(F: np.ndarray) -> int:
    """The number of objective columns of F (N, k) or (k,)."""
    return int(F.shape[-1]) if F.ndim else 0


def rank_partitioning(
    F: ArrayLike,
    penalty: ArrayLike | None = None,
    priority: Priority = None,
    bins: Bins = None,
    *,
    cv: ArrayLike | None = None,
) -> NDArray[np.intp]:
    """Row indices of ``F`` best-first under Rank Partitioning (like ``np.argsort``).

    F: (N, n_obj) objectives in SGRProblem's order; penalty: (N,) or scalar added to IK;
    cv: optional (N,) constraint violation used as the most significant key (pymoo's
    feasibility-first order; Rank Partitioning then orders rows with equal CV).
    The paper's 1-based rank of row ``order[k]`` is ``k + 1``.
    """
    F = np.asarray(F, dtype=float)
    K = ranking_spec(priority, bins, _width(F)).keys(F, penalty, cv)
    if K.shape[0] == 0:
        return np.empty(0, dtype=np.intp)
    return np.lexsort(K.T[::-1])


def rank_partitioning_better(
    Fa: ArrayLike,
    Fb: ArrayLike,
    penalty_a: ArrayLike | None = None,
    penalty_b: ArrayLike | None = None,
    priority: Priority = None,
    bins: Bins = None,
    *,
    cv_a: ArrayLike | None = None,
    cv_b: ArrayLike | None = None,
) -> NDArray[np.bool_] | bool:
    """Is a strictly better than b under Rank Partitioning? Row-wise for 2-D inputs.

    Fa, Fb: (n_obj,) or (N, n_obj). Rows equal on every key are not better (keep the
    incumbent ``b``), which matches the stable sort when ``b`` comes first. Returns a bool
    for 1-D inputs, else an (N,) bool array.
    """
    if (cv_a is None) != (cv_b is None):
        raise RankPartitioningError("give both cv_a and cv_b, or neither")
    Fa, Fb = np.asarray(Fa, dtype=float), np.asarray(Fb, dtype=float)
    spec = ranking_spec(priority, bins, max(_width(Fa), _width(Fb)))
    scalar = np.ndim(Fa) == 1 and np.ndim(Fb) == 1
    out = rows_better(spec.keys(Fa, penalty_a, cv_a), spec.keys(Fb, penalty_b, cv_b))
    return bool(out[0]) if scalar else out


def rows_better(Ka: NDArray[np.float64], Kb: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Row-wise lexicographic "strictly less" of two key matrices (broadcast); equal rows
    are not better."""
    Ka, Kb = np.broadcast_arrays(Ka, Kb)
    diff = Ka != Kb
    first = np.argmax(diff, axis=1)
    rows = np.arange(Ka.shape[0])
    return diff[rows, first] & (Ka[rows, first] < Kb[rows, first])


def partition_size(K: NDArray[np.float64], j: int) -> int:
    """How many rows of the key matrix K equal its best row on the first ``j`` keys."""
    if K.shape[0] == 0:
        return 0
    best = np.lexsort(K.T[::-1])[0]
    return int(np.count_nonzero(np.all(K[:, :j] == K[best, :j], axis=1)))


def first_partition_size(
    F: ArrayLike,
    penalty: ArrayLike | None = None,
    priority: Priority = None,
    bins: Bins = None,
    *,
    cv: ArrayLike | None = None,
) -> int:
    """Number of rows sharing the best row's first key (the first IK partition by default;
    with ``cv`` given, its CV too)."""
    F = np.asarray(F, dtype=float)
    K = ranking_spec(priority, bins, _width(F)).keys(F, penalty, cv)
    return partition_size(K, 2 if cv is not None else 1)
