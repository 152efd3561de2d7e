"""Friedman and Bonferroni–Dunn (pymoo_sgr.study.stats): hand-worked numbers and scipy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import friedmanchisquare, norm

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.study.stats import (
    StatsError,
    bonferroni_dunn,
    critical_difference,
    friedman,
    rank_standard_error,
)


def phi(x: float) -> float:
    """Standard normal CDF from math.erf (independent of scipy)."""
    return 0.5 * (1.0 + math.erf(x / math.sqrt(2.0)))


# 4 blocks x 3 treatments; the last block has a tie between treatments 2 and 3.
TIED = np.array([[1, 2, 3], [2, 1, 3], [1, 3, 2], [1, 2, 2]], dtype=float)


def test_friedman_hand_worked_with_tie():
    # ranks: [1,2,3], [2,1,3], [1,3,2], [1,2.5,2.5] -> sums 5, 8.5, 10.5
    r = friedman(TIED)
    np.testing.assert_allclose(r.mean_ranks, [5 / 4, 8.5 / 4, 10.5 / 4])
    raw = 12 / (4 * 3 * 4) * (5**2 + 8.5**2 + 10.5**2) - 3 * 4 * 4  # = 3.875
    c = 1 - (2**3 - 2) / (4 * 3 * (3**2 - 1))  # one tie of size 2 -> 0.9375
    assert raw == pytest.approx(3.875) and c == pytest.approx(0.9375)
    assert r.statistic == pytest.approx(3.875 / 0.9375)  # 4.1333...
    assert r.dof == 2 and r.n_blocks == 4 and r.k == 3
    assert r.p_value == pytest.approx(math.exp(-r.statistic / 2))  # chi2 sf for dof 2
    # Iman–Davenport
    ff = 3 * r.statistic / (4 * 2 - r.statistic)
    assert r.iman_davenport == pytest.approx(ff) and r.iman_davenport_dof == (2, 6)


def test_friedman_matches_scipy_with_and_without_ties():
    rng = np.random.default_rng(3)
    for n, k, levels in ((5, 3, 3), (12, 6, 4), (50, 58, 1000), (30, 58, 6), (8, 4, None)):
        v = rng.normal(size=(n, k)) if levels is None else rng.integers(0, levels, (n, k))
        ours = friedman(v)
        ref = friedmanchisquare(*np.asarray(v, dtype=float).T)
        assert ours.statistic == pytest.approx(float(ref.statistic), rel=1e-12)
        assert ours.p_value == pytest.approx(float(ref.pvalue), rel=1e-9, abs=1e-300)


def test_friedman_two_treatments_is_the_tie_corrected_formula():
    """k = 2 (scipy refuses it): the sign-test form equals the general tie-corrected
    formula, ties included."""
    rng = np.random.default_rng(5)
    for _ in range(20):
        v = rng.integers(0, 3, (int(rng.integers(2, 15)), 2)).astype(float)
        if np.all(v[:, 0] == v[:, 1]):
            continue
        ranks = np.where(v[:, :1] < v[:, 1:], [1.0, 2.0], np.where(v[:, :1] > v[:, 1:],
                                                                    [2.0, 1.0], 1.5))
        n = len(v)
        raw = 12 / (n * 2 * 3) * float(np.sum(ranks.sum(0) ** 2)) - 3 * n * 3
        c = 1 - 6 * np.count_nonzero(v[:, 0] == v[:, 1]) / (n * 2 * 3)
        assert friedman(v).statistic == pytest.approx(raw / c, rel=1e-12, abs=1e-12)


def test_friedman_higher_is_better_mirrors_ranks():
    rng = np.random.default_rng(0)
    v = rng.integers(0, 5, (10, 4))
    lo, hi = friedman(v), friedman(v, lower_is_better=False)
    np.testing.assert_allclose(hi.mean_ranks, 4 + 1 - lo.mean_ranks)
    assert hi.statistic == pytest.approx(lo.statistic)
    np.testing.assert_allclose(friedman(-v, lower_is_better=False).mean_ranks, lo.mean_ranks)


def test_friedman_two_treatments_and_all_tied():
    # k = 2 (scipy refuses it): A better in 3 of 4 blocks -> mean ranks 1.25, 1.75
    r = friedman([[1, 2], [1, 2], [1, 2], [2, 1]])
    np.testing.assert_allclose(r.mean_ranks, [1.25, 1.75])
    assert r.statistic == pytest.approx(12 / (4 * 2 * 3) * (5**2 + 7**2) - 3 * 4 * 3)  # = 1
    all_tied = friedman(np.ones((5, 3)))
    assert all_tied.statistic == 0.0 and all_tied.p_value == 1.0
    np.testing.assert_allclose(all_tied.mean_ranks, 2.0)


def test_friedman_perfect_agreement_gives_infinite_iman_davenport():
    r = friedman(np.tile([1.0, 2.0, 3.0], (10, 1)))
    assert r.statistic == pytest.approx(20.0)  # 12*10/12*14 - 120
    assert r.p_value == pytest.approx(math.exp(-10.0))
    assert math.isinf(r.iman_davenport) and r.iman_davenport_p == 0.0


@pytest.mark.parametrize(
    "values, match",
    [([1, 2, 3], "2-D"), (np.ones((3, 1)), "treatments"), (np.ones((1, 3)), "blocks"),
     ([[1, np.nan], [1, 2]], "finite")],
)
def test_friedman_bad_input(values, match):
    with pytest.raises(StatsError, match=match) as info:
        friedman(values)
    assert isinstance(info.value, SGRError)


def test_bonferroni_dunn_hand_worked_small():
    # the tied example: R = 1.25, 2.125, 2.625, N = 4, k = 3 -> se = sqrt(12/24), m = 3
    t = bonferroni_dunn([1.25, 2.125, 2.625], 4)
    se = math.sqrt(3 * 4 / (6 * 4))
    assert t.standard_error == pytest.approx(se) and t.n_comparisons == 3
    assert list(zip(t.i.tolist(), t.j.tolist(), strict=True)) == [(0, 1), (0, 2), (1, 2)]
    z01 = (1.25 - 2.125) / se  # -1.23744
    assert t.z[0] == pytest.approx(z01) and t.z[0] == pytest.approx(-1.237437, abs=1e-6)
    p01 = 2 * (1 - phi(abs(z01)))
    assert t.p[0] == pytest.approx(p01) and t.p[0] == pytest.approx(0.215925, abs=1e-6)
    assert t.p_adjusted[0] == pytest.approx(3 * p01)
    assert t.p[1] == pytest.approx(0.051830, abs=1e-6)  # z = -1.944544
    assert t.p_adjusted[2] == 1.0  # 3 * 0.4795 clipped to 1
    assert not t.significant.any()


def test_bonferroni_dunn_hand_worked_significant():
    # 10 blocks, A always best, C always worst: R = 1, 2, 3, se = sqrt(12/60)
    t = bonferroni_dunn([1.0, 2.0, 3.0], 10)
    se = math.sqrt(0.2)
    rows = list(t.rows())
    assert rows[1]["z"] == pytest.approx(-2 / se)  # A vs C: -4.4721
    p_ac = 2 * (1 - phi(2 / se))
    assert rows[1]["p"] == pytest.approx(p_ac, rel=1e-6)
    assert rows[1]["p"] == pytest.approx(7.744e-6, rel=1e-3)
    assert rows[1]["p_adjusted"] == pytest.approx(3 * p_ac, rel=1e-6)
    assert rows[1]["significant"] == "Y"
    assert rows[0]["p"] == pytest.approx(2 * (1 - phi(1 / se)))  # A vs B: 0.02535
    assert rows[0]["p_adjusted"] == pytest.approx(0.076, abs=5e-4) and rows[0]["significant"] == "N"
    assert rows[2]["significant"] == "N"
    cd = critical_difference(3, 10, 0.05)
    assert cd == pytest.approx(2.39398 * se, rel=1e-5)  # z_{1 - 0.05/6} = 2.39398
    assert t.critical_difference == pytest.approx(cd)
    assert 1.0 < cd < 2.0  # matches: |1 - 3| > CD is significant, |1 - 2| is not


def test_bonferroni_dunn_58_settings_all_pairs_and_cd_consistency():
    rng = np.random.default_rng(11)
    k, n = 58, 50
    r = friedman(rng.integers(0, 2900, (n, k)) + np.arange(k) * 40.0)
    t = bonferroni_dunn(r.mean_ranks, n, alpha=0.05)
    assert len(t) == 1653 == k * (k - 1) // 2 == t.n_comparisons
    assert np.all(t.i < t.j)
    assert len(set(zip(t.i.tolist(), t.j.tolist(), strict=True))) == 1653
    assert np.allclose(t.p, 2 * norm.sf(np.abs(t.z)))
    assert np.allclose(t.p_adjusted, np.minimum(1, t.p * 1653))
    cd = critical_difference(k, n, 0.05)
    diff = np.abs(t.mean_rank_i - t.mean_rank_j)
    np.testing.assert_array_equal(t.significant, diff > cd)
    assert 0 < t.significant.sum() < 1653  # the data was built to have both kinds
    assert cd == pytest.approx(norm.ppf(1 - 0.05 / (2 * 1653)) * rank_standard_error(k, n))


def test_critical_difference_control_comparisons_and_errors():
    # Demšar's Table 5 (Bonferroni–Dunn vs a control): k = 5 -> q_0.05 = 2.498
    se = rank_standard_error(5, 30)
    assert critical_difference(5, 30, 0.05, n_comparisons=4) == pytest.approx(2.498 * se,
                                                                             rel=1e-3)
    with pytest.raises(StatsError, match="alpha"):
        critical_difference(5, 30, 1.5)
    with pytest.raises(StatsError, match="n_comparisons"):
        critical_difference(5, 30, 0.05, n_comparisons=0)
    with pytest.raises(StatsError, match="k"):
        rank_standard_error(1, 30)
    with pytest.raises(StatsError, match="mean_ranks"):
        bonferroni_dunn([[1, 2]], 4)
    with pytest.raises(StatsError, match="n_blocks"):
        bonferroni_dunn([1, 2], 0)
