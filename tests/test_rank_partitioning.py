"""Rank Partitioning: pure function, pairwise comparison and the pymoo Survival (SPEC §8–9)."""

from __future__ import annotations

import functools
import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from pymoo.core.population import Population

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.survival import (
    RankPartitioning,
    RankPartitioningError,
    first_partition_size,
    rank_partitioning,
    rank_partitioning_better,
)

DATA = Path(__file__).parent / "data" / "rank_partitioning.json"
CASES = json.loads(DATA.read_text())["cases"]


def case_arrays(case: dict) -> tuple[np.ndarray, np.ndarray]:
    rows = case["input_rows"]
    ids = np.array([r["id"] for r in rows])
    F = np.array([[r["ik"], r["lts"], r["und"], r["los"], r["length"]] for r in rows], float)
    return ids, F


def population(F, penalty=None, G=None) -> Population:
    pop = Population.new("F", np.asarray(F, dtype=float))
    if penalty is not None:
        pop.set("sgr_penalty", np.asarray(penalty, dtype=float))
    if G is not None:
        G = np.asarray(G, dtype=float)
        pop.set("G", G, "CV", np.maximum(G, 0).sum(axis=1, keepdims=True))
    return pop


def sort_by_comparison(F, **kw) -> list[int]:
    def cmp(i: int, j: int) -> int:
        if rank_partitioning_better(F[i], F[j], **kw):
            return -1
        if rank_partitioning_better(F[j], F[i], **kw):
            return 1
        return 0

    return sorted(range(len(F)), key=functools.cmp_to_key(cmp))


def fake_algorithm(n_gen: int = 1):
    return SimpleNamespace(data={}, n_gen=n_gen, problem=None)


# ------------------------------------------------------------------ reference oracle
@pytest.mark.parametrize("case", CASES, ids=[f"case{c['case']}" for c in CASES])
def test_function_matches_reference(case):
    ids, F = case_arrays(case)
    assert ids[rank_partitioning(F)].tolist() == case["expected_order_ids"]


@pytest.mark.parametrize("case", CASES, ids=[f"case{c['case']}" for c in CASES])
def test_survival_and_comparison_give_the_reference_order(case):
    ids, F = case_arrays(case)
    pop = population(F, penalty=np.zeros(len(F)))
    out = RankPartitioning().do(None, pop)
    index = {id(ind): k for k, ind in enumerate(pop)}
    got = ids[[index[id(ind)] for ind in out]].tolist()
    assert got == case["expected_order_ids"]
    assert ids[sort_by_comparison(F)].tolist() == case["expected_order_ids"]
    # rank is the 0-based position in that order
    assert out.get("rank").tolist() == list(range(len(F)))
    # the reported first partition is the rows sharing the best row's IK bin
    assert first_partition_size(F) == case["firstPartitionSize"]


def test_penalty_is_added_to_ik():
    _, F = case_arrays(CASES[0])
    pen = np.where(F[:, 0] > 100, 100.0, 0.0)
    raw = F.copy()
    raw[:, 0] -= pen
    np.testing.assert_array_equal(rank_partitioning(raw, pen), rank_partitioning(F))
    pop = population(raw, penalty=pen)
    out = RankPartitioning().do(None, pop)
    index = {id(ind): k for k, ind in enumerate(pop)}
    assert [index[id(ind)] for ind in out] == rank_partitioning(F).tolist()


# ------------------------------------------------------------------ semantics
def test_bins_lexicographic_and_tiebreak():
    F = np.array(
        [
            [0.49, 5, 0, 1, 200.0],  # IK bin 0, LtS 5
            [0.20, 6, 0, 1, 200.0],  # IK bin 0, LtS 6 -> after row 0 despite lower IK
            [0.50, 0, 0, 0, 100.0],  # IK bin 0.5 -> after every bin-0 row
            [0.30, 5, 0, 1, 204.9],  # same keys as row 0 (LEN bin 200): IK tiebreak -> first
            [0.30, 5, 0, 1, 201.0],  # same keys, same IK, lower LEN -> before row 3
            [0.30, 5, 0, 1, 201.0],  # exact duplicate of row 4 -> stays after it (stable)
        ]
    )
    assert rank_partitioning(F).tolist() == [4, 5, 3, 0, 1, 2]


def test_bins_are_configurable_and_can_be_switched_off():
    F = np.array([[0.49, 5, 0, 1, 200.0], [0.20, 6, 0, 1, 200.0]])
    assert rank_partitioning(F).tolist() == [0, 1]
    assert rank_partitioning(F, bins={"IK": None}).tolist() == [1, 0]
    assert rank_partitioning(F, bins={"ik": 0.1}).tolist() == [1, 0]
    G = np.array([[0.1, 1, 0, 0, 203.0], [0.1, 1, 0, 0, 196.0]])
    assert rank_partitioning(G).tolist() == [1, 0]  # LEN bins 200 vs 195
    assert rank_partitioning(G, bins={"LEN": 10.0}).tolist() == [1, 0]  # 200 vs 190
    assert rank_partitioning(G, bins={"LEN": 20.0}).tolist() == [1, 0]  # same bin: LEN tiebreak
    assert rank_partitioning(G[::-1], bins={"LEN": 20.0}).tolist() == [0, 1]


def test_priority_order_is_configurable():
    F = np.array([[0.1, 9, 0, 0, 250.0], [3.0, 1, 0, 0, 150.0]])
    assert rank_partitioning(F).tolist() == [0, 1]
    assert rank_partitioning(F, priority=["LEN", "IK", "LtS", "UND", "LoS"]).tolist() == [1, 0]
    assert rank_partitioning(F, priority=["LtS"]).tolist() == [1, 0]
    assert rank_partitioning(F, priority=[4, 0]).tolist() == [1, 0]


@pytest.mark.parametrize(
    "kwargs",
    [
        {"priority": ["IK", "SPEED"]},
        {"priority": ["IK", "IK"]},
        {"priority": []},
        {"priority": "IK"},
        {"bins": {"IK": 0.0}},
        {"bins": {"LEN": -5.0}},
        {"bins": {"IK": float("nan")}},
        {"bins": {"IK": "wide"}},
        {"bins": {"WIDTH": 1.0}},
        {"bins": [0.5, 5.0]},
    ],
)
def test_bad_settings_raise_clear_errors(kwargs):
    F = np.zeros((3, 5))
    with pytest.raises(RankPartitioningError) as info:
        rank_partitioning(F, **kwargs)
    assert isinstance(info.value, ValueError) and isinstance(info.value, SGRError)
    with pytest.raises(RankPartitioningError):
        RankPartitioning(**kwargs)


def test_bad_survival_arguments_and_shapes():
    with pytest.raises(RankPartitioningError, match="penalty mode"):
        RankPartitioning(penalty="death")
    with pytest.raises(RankPartitioningError, match="R must"):
        RankPartitioning(R=-1)
    with pytest.raises(RankPartitioningError, match="shape"):
        rank_partitioning(np.zeros((4, 3)))  # LEN (column 4) missing
    with pytest.raises(RankPartitioningError, match="both"):
        rank_partitioning_better(np.zeros(5), np.zeros(5), cv_a=0.0)


def test_nan_ranks_last():
    F = np.array([[np.nan, 0, 0, 0, 100.0], [100.0, 9, 100, 9, 900.0]])
    assert rank_partitioning(F).tolist() == [1, 0]
    assert rank_partitioning_better(F[1], F[0]) and not rank_partitioning_better(F[0], F[1])


def _objective_rows(n: int):
    ik = st.sampled_from([0.0, 0.2, 0.49, 0.5, 0.51, 1.7, 101.3, 250.0])
    ints = st.integers(0, 4)
    length = st.sampled_from([195.0, 197.4, 199.99, 200.0, 204.9])
    row = st.tuples(ik, ints, st.sampled_from([0, 25, 50]), ints, length)
    return st.lists(row, min_size=1, max_size=n).map(lambda r: np.array(r, dtype=float))


@settings(max_examples=150, deadline=None)
@given(_objective_rows(40))
def test_function_and_comparison_agree(F):
    order = rank_partitioning(F)
    assert sorted(order.tolist()) == list(range(len(F)))
    assert order.tolist() == sort_by_comparison(F)
    # vectorised comparison, consecutive pairs of the order: never "later beats earlier"
    a, b = F[order[1:]], F[order[:-1]]
    assert not np.any(rank_partitioning_better(a, b))


@settings(max_examples=100, deadline=None)
@given(_objective_rows(30), _objective_rows(30))
def test_order_of_two_rows_does_not_depend_on_the_rest(F, others):
    """Bins are anchored at 0: ranking a row pair alone or inside any population agrees."""
    if len(F) < 2:
        return
    a, b = F[0], F[1]
    both = np.vstack([a, b])
    alone = rank_partitioning(both).tolist()
    mixed = np.vstack([a, others, b])
    order = rank_partitioning(mixed).tolist()
    inside = [0, 1] if order.index(0) < order.index(len(mixed) - 1) else [1, 0]
    assert alone == inside


@settings(max_examples=50, deadline=None)
@given(arrays(float, (25, 5), elements=st.floats(0, 300, allow_nan=False)))
def test_random_floats_sorted_and_stable(F):
    order = rank_partitioning(F)
    assert order.tolist() == sort_by_comparison(F)


# ------------------------------------------------------------------ the Survival
def test_survival_truncates_best_first_and_sets_rank():
    rng = np.random.default_rng(3)
    F = np.column_stack(
        [rng.random(50) * 3, rng.integers(0, 5, 50), rng.integers(0, 3, 50) * 25,
         rng.integers(0, 5, 50), 180 + rng.random(50) * 40]
    )
    pen = np.where(rng.random(50) < 0.3, 100.0, 0.0)
    pop = population(F, penalty=pen)
    surv = RankPartitioning()
    assert surv.filter_infeasible is False
    out = surv.do(None, pop, n_survive=20)
    order = rank_partitioning(F, pen)
    index = {id(ind): k for k, ind in enumerate(pop)}
    assert [index[id(ind)] for ind in out] == order[:20].tolist()
    ranks = pop.get("rank")
    assert ranks[order].tolist() == list(range(50))  # every individual ranked, 0 = best


def test_static_penalty_falls_back_to_R_times_cv():
    F = np.array([[0.1, 0, 0, 0, 100.0], [0.2, 0, 0, 0, 100.0], [0.3, 0, 0, 0, 100.0]])
    G = np.array([[0.004], [0.0], [0.0]])  # row 0 violates by 0.004: R·CV = 0.4 -> IK' 0.5
    pop = population(F, G=G)
    out = RankPartitioning().do(None, pop)
    assert [ind.F[0] for ind in out] == [0.2, 0.3, 0.1]
    out = RankPartitioning(R=10).do(None, population(F, G=G))  # 0.04 -> still bin 0
    assert [ind.F[0] for ind in out] == [0.1, 0.2, 0.3]


def test_R_rescales_the_problems_penalty():
    F = np.array([[0.1, 0, 0, 0, 100.0], [0.2, 0, 0, 0, 100.0]])
    problem = SimpleNamespace(R=100.0)
    pen = np.array([0.45, 0.0])  # 100 · 0.0045
    out = RankPartitioning().do(problem, population(F, penalty=pen))
    assert [ind.F[0] for ind in out] == [0.2, 0.1]  # 0.55 vs 0.2
    out = RankPartitioning(R=10.0).do(problem, population(F, penalty=pen))
    assert [ind.F[0] for ind in out] == [0.1, 0.2]  # 0.145 vs 0.2
    with pytest.raises(RankPartitioningError, match="R"):
        RankPartitioning(R=10.0).do(SimpleNamespace(), population(F, penalty=pen))


def test_feasibility_mode_orders_by_cv_first():
    F = np.array([[0.1, 0, 0, 0, 100.0], [5.0, 3, 0, 0, 100.0], [0.2, 0, 0, 0, 100.0],
                  [0.0, 0, 0, 0, 100.0]])
    G = np.array([[2.0], [0.0], [1.0], [1.0]])
    pen = np.zeros(4)  # ignored in this mode
    out = RankPartitioning(penalty="feasibility").do(None, population(F, pen, G))
    assert [ind.F[0] for ind in out] == [5.0, 0.0, 0.2, 0.1]
    assert rank_partitioning(F, cv=G[:, 0]).tolist() == [1, 3, 2, 0]
    assert rank_partitioning_better(F[1], F[3], cv_a=0.0, cv_b=1.0)
    assert not rank_partitioning_better(F[3], F[1], cv_a=1.0, cv_b=0.0)


def _adaptive_step(surv, algo, feasible_best: bool):
    F = np.array([[0.1, 0, 0, 0, 100.0], [0.2, 0, 0, 0, 100.0]])
    pen = np.array([0.0 if feasible_best else 1.0, 2.0])
    surv.do(None, population(F, pen), algorithm=algo)
    algo.n_gen += 1


def test_adaptive_penalty_schedule():
    surv = RankPartitioning(penalty="adaptive")
    ranking = surv.ranking
    algo = fake_algorithm()
    assert ranking.multiplier == 50.0
    for _ in range(10):  # the window fills first: no change
        _adaptive_step(surv, algo, feasible_best=False)
    assert ranking.multiplier == 50.0
    _adaptive_step(surv, algo, feasible_best=False)  # 10 infeasible bests
    assert ranking.multiplier == pytest.approx(50.0 * 1.05)
    _adaptive_step(surv, algo, feasible_best=True)  # mixed window: unchanged
    assert ranking.multiplier == pytest.approx(50.0 * 1.05)
    for _ in range(8):
        _adaptive_step(surv, algo, feasible_best=True)
    assert ranking.multiplier == pytest.approx(50.0 * 1.05)  # 9 feasible + 1 not
    _adaptive_step(surv, algo, feasible_best=True)  # 10 feasible bests
    assert ranking.multiplier == pytest.approx(50.0 * 1.05 / 1.75)
    for _ in range(30):
        _adaptive_step(surv, algo, feasible_best=True)
    assert ranking.multiplier == 1.0  # never below 1
    # λ rises again after 10 infeasible bests; a second call in one generation is no update
    for _ in range(10):
        _adaptive_step(surv, algo, feasible_best=False)
    assert ranking.multiplier == pytest.approx(1.05)
    F = np.zeros((2, 5))
    surv.do(None, population(F, [1.0, 1.0]), algorithm=algo)
    surv.do(None, population(F, [1.0, 1.0]), algorithm=algo)
    assert ranking.adaptive.value == pytest.approx(1.05 ** 2)  # one update, not two
    ranking.reset()
    assert ranking.multiplier == 50.0 and ranking.adaptive.history == []
    assert RankPartitioning(penalty="adaptive").ranking.multiplier == 50.0


def test_ranking_is_shared_by_survival_and_algorithm():
    from pymoo_sgr import BBBC, DE, GA, PSO, Ranking
    from pymoo_sgr.survival.rank_partitioning import PAPER_RANKING, ranking_of

    r = Ranking(penalty="adaptive")
    for cls in (GA, DE, BBBC):
        alg = cls(pop_size=10, ranking=r)
        assert alg.ranking is r and alg.survival.ranking is r and ranking_of(alg) is r
        alg = cls(pop_size=10, survival=RankPartitioning(r))
        assert alg.ranking is r
        with pytest.raises(ValueError, match="ranking"):
            cls(pop_size=10, survival=RankPartitioning(), ranking=r)
    assert PSO(pop_size=10, ranking=r).ranking is r
    # a third-party algorithm: the survival's ranking, else the paper's
    assert ranking_of(SimpleNamespace(survival=RankPartitioning(r))) is r
    assert ranking_of(SimpleNamespace()) is PAPER_RANKING
    with pytest.raises(RankPartitioningError, match="not both"):
        RankPartitioning(r, penalty="static")


def test_adaptive_multiplier_changes_the_order():
    # row 0: IK 0.1 + static 0.02 (infeasible); row 1: feasible, IK 0.6
    F = np.array([[0.1, 0, 0, 0, 100.0], [0.6, 0, 0, 0, 100.0]])
    pen = [0.02, 0.0]
    static = RankPartitioning().do(None, population(F, pen))
    assert static[0].F[0] == 0.1  # 0.12 < 0.6
    adaptive = RankPartitioning(penalty="adaptive").do(None, population(F, pen),
                                                       algorithm=fake_algorithm())
    assert adaptive[0].F[0] == 0.6  # 0.1 + 50 · 0.02 = 1.1 > 0.6

