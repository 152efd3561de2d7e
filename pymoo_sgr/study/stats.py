"""Friedman's test and the Bonferroni–Dunn all-pairs procedure (Demšar 2006).

Pure numpy/scipy. Treatments (the study's settings) are the columns of a values matrix,
blocks (the run indices) its rows. Within each block the treatments are ranked 1..k
(ties get the average rank), so the mean ranks run from 1 (best) to k.

Friedman statistic: scipy's ``friedmanchisquare`` (tie-corrected)::

    χ²_F = [12 / (N k (k+1)) · Σ_j S_j² − 3 N (k+1)] / c,   c = 1 − Σ (t³ − t) / (N k (k² − 1))

with S_j the rank sum of treatment j and t the size of each tie group within a block.
scipy needs k >= 3; for k = 2 the same formula reduces to the sign test's
χ²_F = (n₊ − n₋)² / (n₊ + n₋) (n₊, n₋: blocks won by each treatment, ties left out), used
there. When every block is fully tied the statistic is 0 and p = 1 (scipy returns NaN
there: 0/0).

Bonferroni–Dunn over all m = k(k−1)/2 pairs: z = (R_i − R_j) / √(k(k+1)/(6N)),
p = 2·(1 − Φ(|z|)), p_adjusted = min(1, m·p), significant iff p_adjusted < α, which is
the same as |R_i − R_j| > CD with CD = z_{1−α/(2m)}·√(k(k+1)/(6N)).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats as _st

from pymoo_sgr.core.errors import SGRError

__all__ = [
    "FriedmanResult",
    "PairwiseTable",
    "StatsError",
    "bonferroni_dunn",
    "critical_difference",
    "friedman",
    "rank_standard_error",
]


class StatsError(SGRError, ValueError):
    """Bad input to a statistical test (shape, NaN, too few treatments or blocks, α)."""


@dataclass(frozen=True)
class FriedmanResult:
    """Friedman's test over k treatments in N blocks.

    mean_ranks: (k,) average within-block rank of each treatment (1 = best);
    statistic: χ²_F (tie-corrected, as scipy); dof: k − 1; p_value: P(χ²_{k−1} ≥ χ²_F);
    iman_davenport: F_F = (N−1)χ²_F / (N(k−1) − χ²_F) with
    dof (k−1, (k−1)(N−1)) and its p-value ``iman_davenport_p``.
    """

    mean_ranks: NDArray[np.float64]
    statistic: float
    dof: int
    p_value: float
    n_blocks: int
    k: int
    iman_davenport: float
    iman_davenport_dof: tuple[int, int]
    iman_davenport_p: float


def _check_alpha(alpha: float) -> float:
    try:
        a = float(alpha)
    except (TypeError, ValueError):
        raise StatsError(f"alpha must be a number in (0, 1), got {alpha!r}") from None
    if not 0.0 < a < 1.0:
        raise StatsError(f"alpha must be in (0, 1), got {alpha!r}")
    return a


def _check_sizes(k: int, n_blocks: int) -> tuple[int, int]:
    if isinstance(k, bool) or int(k) != k or k < 2:
        raise StatsError(f"k (number of treatments) must be an integer >= 2, got {k!r}")
    if isinstance(n_blocks, bool) or int(n_blocks) != n_blocks or n_blocks < 1:
        raise StatsError(f"n_blocks must be an integer >= 1, got {n_blocks!r}")
    return int(k), int(n_blocks)


def friedman(values: ArrayLike, lower_is_better: bool = True) -> FriedmanResult:
    """Friedman's test of ``values`` (N_blocks, k): rows are blocks, columns treatments.

    Needs k >= 2 treatments and N >= 2 blocks, all values finite. ``lower_is_better``:
    rank 1 goes to the smallest value of a block (else to the largest); the statistic does
    not depend on the direction, the mean ranks do.
    """
    v = np.asarray(values, dtype=float)
    if v.ndim != 2:
        raise StatsError(f"values must be a 2-D (N_blocks, k) array, got shape {v.shape}")
    n, k = v.shape
    if k < 2:
        raise StatsError(f"values: Friedman's test needs >= 2 treatments (columns), got {k}")
    if n < 2:
        raise StatsError(f"values: Friedman's test needs >= 2 blocks (rows), got {n}")
    if not np.all(np.isfinite(v)):
        raise StatsError("values: every entry must be finite (found NaN or inf)")
    mean_ranks = _st.rankdata(v if lower_is_better else -v, method="average", axis=1).mean(0)
    if np.all(v == v[:, :1]):  # every block fully tied: no evidence of any difference
        chi2 = 0.0
    elif k == 2:  # scipy refuses k = 2; its formula is then the sign test's
        wins = np.count_nonzero(v[:, 0] < v[:, 1]), np.count_nonzero(v[:, 1] < v[:, 0])
        chi2 = (wins[0] - wins[1]) ** 2 / (wins[0] + wins[1])
    else:
        chi2 = float(_st.friedmanchisquare(*v.T).statistic)
    dof = k - 1
    p = float(_st.chi2.sf(chi2, dof))
    dof2 = (k - 1) * (n - 1)
    denom = n * (k - 1) - chi2
    if denom <= 1e-12 * n * k:
        ff, pf = math.inf, 0.0
    else:
        ff = (n - 1) * chi2 / denom
        pf = float(_st.f.sf(ff, dof, dof2))
    return FriedmanResult(
        mean_ranks=mean_ranks, statistic=float(chi2), dof=dof, p_value=p, n_blocks=n, k=k,
        iman_davenport=float(ff), iman_davenport_dof=(dof, dof2), iman_davenport_p=pf,
    )


def rank_standard_error(k: int, n_blocks: int) -> float:
    """√(k(k+1)/(6N)): the standard error of a difference of two mean ranks."""
    k, n = _check_sizes(k, n_blocks)
    return math.sqrt(k * (k + 1) / (6.0 * n))


def critical_difference(
    k: int, n_blocks: int, alpha: float = 0.05, n_comparisons: int | None = None
) -> float:
    """The Bonferroni–Dunn critical difference of mean ranks: z_{1−α/(2m)}·√(k(k+1)/(6N)).

    m = ``n_comparisons``, default k(k−1)/2 (all pairs, as :func:`bonferroni_dunn`; Demšar's
    comparison with one control uses m = k − 1). Two treatments differ significantly iff
    the difference of their mean ranks exceeds this value.
    """
    k, n = _check_sizes(k, n_blocks)
    a = _check_alpha(alpha)
    m = k * (k - 1) // 2 if n_comparisons is None else n_comparisons
    if isinstance(m, bool) or int(m) != m or m < 1:
        raise StatsError(f"n_comparisons must be an integer >= 1, got {n_comparisons!r}")
    return float(_st.norm.isf(a / (2.0 * int(m)))) * rank_standard_error(k, n)


@dataclass(frozen=True)
class PairwiseTable:
    """Bonferroni–Dunn comparisons of all pairs i < j (0-based treatment indices).

    Arrays of length m = k(k−1)/2: i, j, mean_rank_i, mean_rank_j, z, p (two-sided,
    unadjusted), p_adjusted = min(1, m·p), significant (p_adjusted < alpha).
    """

    i: NDArray[np.intp]
    j: NDArray[np.intp]
    mean_rank_i: NDArray[np.float64]
    mean_rank_j: NDArray[np.float64]
    z: NDArray[np.float64]
    p: NDArray[np.float64]
    p_adjusted: NDArray[np.float64]
    significant: NDArray[np.bool_]
    alpha: float
    n_comparisons: int
    standard_error: float
    critical_difference: float

    def __len__(self) -> int:
        return int(self.i.size)

    def rows(self) -> Iterator[dict[str, object]]:
        """One dict per pair (i, j, mean ranks, z, p, p_adjusted, significant "Y"/"N")."""
        for n in range(len(self)):
            yield {
                "i": int(self.i[n]), "j": int(self.j[n]),
                "mean_rank_i": float(self.mean_rank_i[n]),
                "mean_rank_j": float(self.mean_rank_j[n]),
                "z": float(self.z[n]), "p": float(self.p[n]),
                "p_adjusted": float(self.p_adjusted[n]),
                "significant": "Y" if self.significant[n] else "N",
            }


def bonferroni_dunn(
    mean_ranks: ArrayLike | Sequence[float], n_blocks: int, alpha: float = 0.05
) -> PairwiseTable:
    """All-pairs Bonferroni–Dunn test of Friedman mean ranks (k >= 2) over ``n_blocks``."""
    r = np.asarray(mean_ranks, dtype=float)
    if r.ndim != 1:
        raise StatsError(f"mean_ranks must be 1-D (k,), got shape {r.shape}")
    if not np.all(np.isfinite(r)):
        raise StatsError("mean_ranks: every entry must be finite")
    k, n = _check_sizes(r.size, n_blocks)
    a = _check_alpha(alpha)
    se = rank_standard_error(k, n)
    m = k * (k - 1) // 2
    i, j = np.triu_indices(k, 1)
    z = (r[i] - r[j]) / se
    p = 2.0 * _st.norm.sf(np.abs(z))  # = 2(1 − Φ(|z|)), accurate in the far tail
    p_adj = np.minimum(1.0, p * m)
    return PairwiseTable(
        i=i.astype(np.intp), j=j.astype(np.intp), mean_rank_i=r[i], mean_rank_j=r[j], z=z,
        p=p, p_adjusted=p_adj, significant=p_adj < a, alpha=a, n_comparisons=m,
        standard_error=se, critical_difference=critical_difference(k, n, a, m),
    )
