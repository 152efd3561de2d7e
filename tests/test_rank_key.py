"""Rank Partitioning as one number: SGRProblem(task, rank_key=True) and RankKey, and
pymoo's own single-objective algorithms on it."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pymoo.algorithms.soo.nonconvex.cmaes import CMAES
from pymoo.algorithms.soo.nonconvex.de import DE
from pymoo.algorithms.soo.nonconvex.ga import GA
from pymoo.algorithms.soo.nonconvex.pso import PSO
from pymoo.optimize import minimize

from pymoo_sgr import SGRProblem
from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.survival.rank_partitioning import (
    OBJECTIVES_KEY,
    PENALTY_KEY,
    RankKey,
    RankPartitioningError,
    rank_partitioning,
    ranking_spec,
)
from pymoo_sgr.task import paper_task


def sort_keys(F, pen):
    return ranking_spec(n_obj=5).keys(F, pen)


def assert_in_order(F, pen, key):
    """key never orders two designs against Rank Partitioning, and it separates every two
    designs that differ on one of the five sort keys (b1, LtS, UND, LoS, b5)."""
    order = rank_partitioning(F, pen)
    k = key[order]
    assert np.all(np.diff(k) >= 0), "a pair out of order"
    K = sort_keys(F, pen)[order, :5]
    differ = np.any(K[1:] != K[:-1], axis=1)
    assert np.all(np.diff(k)[differ] > 0)


@pytest.mark.parametrize("task_id", [1, 2, 3])
def test_600_random_designs_sort_as_rank_partitioning(task_id):
    problem = SGRProblem(paper_task(task_id), rank_key=True)
    assert problem.n_obj == 1
    rng = np.random.default_rng(task_id)
    X = problem.xl + rng.random((600, problem.n_var)) * (problem.xu - problem.xl)
    out = problem.evaluate(X, return_values_of=["F", OBJECTIVES_KEY, PENALTY_KEY, "G"],
                           return_as_dictionary=True)
    F5, pen = out[OBJECTIVES_KEY], out[PENALTY_KEY]
    plain = SGRProblem(paper_task(task_id)).evaluate(X, return_values_of=["F", "G"],
                                                     return_as_dictionary=True)
    np.testing.assert_array_equal(F5, plain["F"])  # the five objectives, unchanged
    np.testing.assert_array_equal(out["G"], plain["G"])  # constraints as without the key
    assert out["F"].shape == (600, 1)
    assert_in_order(F5, pen, out["F"][:, 0])
    # sorting by the key gives Rank Partitioning's order up to ties of the key, and the key
    # ties only designs whose tie-break (f1') differs by less than the float's resolution
    key = out["F"][:, 0]
    order = rank_partitioning(F5, pen)
    np.testing.assert_array_equal(np.sort(key), key[order])
    tied = np.flatnonzero(np.diff(key[order]) == 0)
    f1p = (F5[:, 0] + pen)[order]
    assert np.all(np.abs(f1p[tied + 1] - f1p[tied]) <= 2 * np.spacing(key[order][tied]))


def test_hand_worked_keys():
    key = RankKey(n_targets=2, n_links=3, max_length=10.0)  # LtS, LoS 0..6; k5 0..6
    assert key.radices == (7, 101, 7, 7)
    M = 7 * 101 * 7 * 7
    F = np.array([[0.0, 1, 50, 2, 12.0],      # on the IK bin's edge: t = 2/10
                  [0.2, 1, 50, 2, 12.0],      # f1' tie-break: t = 0.5 + 0.2
                  [0.7, 0, 0, 0, 0.0]])       # k1 = 1
    k = key(F, [0.0, 0.0, 0.0])
    low = ((1 * 101 + 50) * 7 + 2) * 7 + 2
    np.testing.assert_allclose(k, [low + 0.2, low + 0.7, M + 0.5 + 0.2], rtol=0, atol=1e-9)


def test_tie_breaks_resolved_and_never_reversed():
    key = RankKey.of_task(paper_task(3))
    base = [0.0, 10, 20, 30, 100.0]
    F = np.array([base, [*base[:4], 100.000002], [1e-7, *base[1:]], [2e-7, *base[1:]]])
    k = key(F, np.zeros(4))
    assert k[0] < k[1] < k[2] < k[3]  # f5 on the edge (1e-6 cm), then f1' (1e-7 cm)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(
    st.one_of(st.just(0.0), st.floats(0, 3)), st.integers(0, 16), st.integers(0, 100),
    st.integers(0, 16), st.floats(0, 80), st.sampled_from([0.0, 0.0, 100.0, 250.5, 1e10])),
    min_size=2, max_size=40))
def test_any_designs_never_out_of_order(rows):
    """Hypothesis: the key agrees with Rank Partitioning on arbitrary objective values,
    penalties included (f1' up to 1e10 cm: beyond the exact range, still never reversed)."""
    key = RankKey(n_targets=2, n_links=8, max_length=10.0)
    A = np.array(rows, dtype=float)
    F, pen = A[:, :5], A[:, 5]
    k = key(F, pen)
    order = rank_partitioning(F, pen)
    assert np.all(np.diff(k[order]) >= 0)
    K = sort_keys(F, pen)[order, :5]
    exact = (F[:, 0] + pen)[order] < key.exact_below
    differ = np.any(K[1:] != K[:-1], axis=1) & exact[1:] & exact[:-1]
    assert np.all(np.diff(k[order])[differ] > 0)


def test_exact_range_and_nan():
    key = RankKey.of_task(paper_task(3))
    assert key.exact_below > 3e6  # far above the penalties of random designs (< 1e5)
    k = key(np.array([[np.nan, 0, 0, 0, 0], [1e9, 0, 0, 0, 0], [1e9 + 1, 0, 0, 0, 0]]),
            np.zeros(3))
    assert np.isinf(k[0]) and k[1] < k[2] < k[0]


def test_out_of_range_value_is_an_error():
    key = RankKey(n_targets=1, n_links=2, max_length=10.0)
    with pytest.raises(RankPartitioningError, match="LtS.*outside the integers 0..2"):
        key(np.array([[0.0, 3, 0, 0, 0]]), np.zeros(1))
    with pytest.raises(RankPartitioningError, match=r"shape \(N, 5\)"):
        key(np.zeros((2, 4)))


def test_decode_and_five_objectives_stay():
    problem = SGRProblem(paper_task(1), rank_key=True)
    plain = SGRProblem(paper_task(1))
    x = (problem.xl + problem.xu) / 2
    assert problem.decode(x).objectives == plain.decode(x).objectives


def test_constraints_false_hides_g_from_pymoo_only():
    problem = SGRProblem(paper_task(1), rank_key=True, constraints=False)
    assert problem.n_ieq_constr == 0
    x = ((problem.xl + problem.xu) / 2)[None]
    G = problem.evaluate(x, return_values_of=["sgr_G"])
    np.testing.assert_array_equal(G, SGRProblem(paper_task(1)).evaluate(
        x, return_values_of=["G"]))


def test_options_checked():
    with pytest.raises(SGRError, match="^any_typo: not an option of SGRProblem"):
        SGRProblem(paper_task(1), any_typo=1)
    with pytest.raises(SGRError, match="rank_key"):
        SGRProblem(paper_task(1), rank_key="yes")
    with pytest.raises(SGRError, match="rank_key: .*travel"):
        SGRProblem(paper_task(1), rank_key=True, travel=True)
    SGRProblem(paper_task(1), strict=True)  # pymoo's own keywords pass


@pytest.mark.parametrize("algorithm", [
    DE(pop_size=12, variant="DE/rand/1/bin", F=0.5, CR=1.0),
    PSO(pop_size=12, w=0.6, c1=2.5, c2=0.5, adaptive=False),
    CMAES(popsize=12),
    GA(pop_size=12),
], ids=["DE", "PSO", "CMAES", "GA"])
@pytest.mark.parametrize("constraints", [True, False])
def test_pymoo_own_single_objective_algorithms_run(algorithm, constraints):
    problem = SGRProblem(paper_task(1), rank_key=True, constraints=constraints)
    res = minimize(problem, algorithm, ("n_evals", 60), seed=3)
    assert res.algorithm.evaluator.n_eval >= 12  # (cma may stop itself earlier)
    F5 = res.pop.get(OBJECTIVES_KEY)
    assert F5.shape == (len(res.pop), 5) and np.isfinite(F5).all()
    if not constraints:  # pymoo's optimum is then the key's best: Rank Partitioning's
        pop = res.pop
        best = rank_partitioning(F5, pop.get(PENALTY_KEY))[0]
        assert float(res.F[0]) <= float(pop[best].F[0])


def test_the_packages_own_ga_ranks_a_rank_key_problem_by_its_five_objectives():
    """pymoo_sgr's GA ranks by the stored five objectives: the same run either way."""
    from pymoo_sgr import GA

    a = minimize(SGRProblem(paper_task(1)), GA(pop_size=10), ("n_gen", 3), seed=5)
    b = minimize(SGRProblem(paper_task(1), rank_key=True), GA(pop_size=10), ("n_gen", 3),
                 seed=5)
    np.testing.assert_array_equal(a.X, b.X)
    np.testing.assert_array_equal(a.F, b.opt.get(OBJECTIVES_KEY)[0])
