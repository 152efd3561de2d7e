"""Rank Partitioning as one number: a float key that orders designs as the paper's ranking.

Because the bins are anchored at 0, Rank Partitioning is a fixed total order on designs, so
one number can carry it. :func:`rank_key` maps the five objectives (and the static penalty)
to a float64 ``key`` with

* ``key[a] < key[b]`` whenever a comes before b on the five sort keys (b1, LtS, UND, LoS,
  b5) — exactly, while f1' stays below :attr:`RankKey.exact_below` (about 3·10^6 cm on
  the paper's task 3), and
* ``key[a] <= key[b]`` whenever Rank Partitioning puts a before b: never out of order.

How: the five sort keys are integers in known ranges (b1 = 0.5·k1, b5 = 5·k5; LtS and LoS
between 0 and |t|·n; UND between 0 and 100; LEN at most n·lmax), so they form one integer
I in mixed radix, k1 the most significant digit, held exactly by a float64 below 2^52. The
fraction t in [0, 1) breaks ties within those five keys by (f1', f5) as Rank Partitioning
does, as finely as the float allows:

* a design with f1' exactly on its bin's lower edge (f1' = 0.5·k1, e.g. IK = 0 and no
  penalty, the usual case of a good design) gets ``t = (f5 - b5) / 10`` in [0, 0.5): the
  f5 tie-break, resolved to 10 ulp(I) cm (about 1e-6 cm for a feasible design of paper
  task 3);
* any other design gets ``t = 0.5 + (f1' - b1)`` in (0.5, 1): the f1' tie-break, resolved
  to 1 ulp(I) cm (about 1e-7 cm for a feasible design of paper task 3); two such designs
  with f1' equal to that resolution get equal keys (their f5 tie-break is not carried).

Above :attr:`RankKey.exact_below` the key is ``k1 · M`` (M the radix product): it still
never orders two designs against Rank Partitioning, but it ties designs that share the IK
bin. NaN ranks last (+inf), as in Rank Partitioning.

The key is for the paper's ranking (priority IK > LtS > UND > LoS > LEN, bins 0.5 cm and
5 cm): ``SGRProblem(task, rank_key=True)`` gives it to any single-objective optimiser.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pymoo_sgr.survival.rank_partitioning.ranking import (
    DEFAULT_BINS,
    RankPartitioningError,
    ranking_spec,
)

__all__ = ["RankKey"]

_IK_BIN, _LEN_BIN = DEFAULT_BINS["IK"], DEFAULT_BINS["LEN"]
_UND_MAX = 100


@dataclass(frozen=True)
class RankKey:
    """The one-number key of Rank Partitioning for designs of a task with ``n_targets``
    targets, ``n_links`` links and links at most ``max_length`` cm long."""

    n_targets: int
    n_links: int
    max_length: float

    @property
    def radices(self) -> tuple[int, int, int, int]:
        """The number of values of LtS, UND, LoS and k5 = b5 / 5 (the digits below k1)."""
        counts = self.n_targets * self.n_links + 1
        k5 = math.floor(self.n_links * self.max_length / _LEN_BIN) + 1
        return (counts, _UND_MAX + 1, counts, k5)

    @property
    def span(self) -> int:
        """M: how many integers one IK bin spans (the product of :attr:`radices`)."""
        return math.prod(self.radices)

    @property
    def k1_limit(self) -> int:
        """The IK bins ``k1 < k1_limit`` keep every key below 2^52, where the float still
        has room for the tie-break."""
        return 2 ** 52 // self.span

    @property
    def exact_below(self) -> float:
        """f1' (cm) below which the key is exact on all five sort keys."""
        return self.k1_limit * _IK_BIN

    def __call__(self, F: ArrayLike, penalty: ArrayLike | None = None) -> NDArray[np.float64]:
        """The key (N,) of designs with objectives F (N, 5) and static penalties (N,)."""
        F = np.asarray(F, dtype=float)
        if F.ndim != 2 or F.shape[1] != 5:
            raise RankPartitioningError(f"rank key: F must have shape (N, 5) (IK, LtS, UND, "
                                        f"LoS, LEN), got {F.shape}")
        K = ranking_spec(n_obj=5).keys(F, penalty)  # b1, f2, f3, f4, b5, f1', f5
        b1, f2, f3, f4, b5, f1p, f5 = K.T
        finite = np.isfinite(K).all(axis=1)
        k1, k5 = b1 / _IK_BIN, b5 / _LEN_BIN
        digits = (f2, f3, f4, k5)
        with np.errstate(invalid="ignore"):
            for name, d, radix in zip(("LtS", "UND", "LoS", "LEN"), digits, self.radices,
                                      strict=True):
                bad = finite & ((d < 0) | (d >= radix) | (d != np.floor(d)))
                if bad.any():
                    i = int(np.argmax(bad))
                    raise RankPartitioningError(
                        f"rank key: row {i}: {name} gives the sort key {float(d[i])!r}, "
                        f"outside the integers 0..{radix - 1} of a task with "
                        f"{self.n_targets} targets and {self.n_links} links")
            bad = finite & (k1 < 0)
            if bad.any():
                raise RankPartitioningError(f"rank key: row {int(np.argmax(bad))}: IK + "
                                            "penalty is negative")
        out = np.full(len(F), np.inf)
        exact = finite & (k1 < self.k1_limit)
        low = np.zeros(len(F))  # the digits below k1, an exact integer < M
        for d, radix in zip(digits, self.radices, strict=True):
            low = low * radix + np.where(finite, d, 0.0)
        I = k1[exact] * self.span + low[exact]  # exact: < 2^52  # noqa: E741
        r1 = f1p[exact] - b1[exact]
        t = np.where(r1 == 0.0, (f5[exact] - b5[exact]) / (2 * _LEN_BIN), 0.5 + r1 / (2 * _IK_BIN))
        out[exact] = np.minimum(I + t, np.nextafter(I + 1.0, 0.0))
        big = finite & ~exact
        out[big] = k1[big] * float(self.span)
        return out

    @classmethod
    def of_task(cls, task: object) -> RankKey:
        """The key for designs of ``task`` (a :class:`~pymoo_sgr.Task`)."""
        return cls(int(task.n_targets), int(task.n_links),  # type: ignore[attr-defined]
                   float(task.length_bounds[1]))  # type: ignore[attr-defined]
