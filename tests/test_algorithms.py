"""PSO, DE, BBBC under Rank Partitioning and the paper's 58 settings (SPEC §10)."""

from __future__ import annotations

import numpy as np
import pytest
from pymoo.core.callback import Callback
from pymoo.core.population import Population
from pymoo.optimize import minimize

from pymoo_sgr import SGRProblem, paper_task
from pymoo_sgr.algorithms import BBBC, DE, DE_VARIANTS, PSO, de_mutant, paper_settings
from pymoo_sgr.algorithms.bbbc import rescaled_noise
from pymoo_sgr.algorithms.de import distinct_partners
from pymoo_sgr.survival import (
    RankPartitioning,
    rank_partitioning,
    rank_partitioning_better,
    static_penalty,
)

SETTINGS = paper_settings()


@pytest.fixture(scope="module")
def task2():
    return SGRProblem(paper_task(2))


def run(problem, algorithm, n_gen=5, seed=3, callback=None):
    kwargs = {} if callback is None else {"callback": callback}
    return minimize(problem, algorithm, ("n_gen", n_gen), seed=seed, **kwargs)


def better(problem, a, b) -> bool:
    pa, pb = (static_penalty(problem, Population.create(i))[0] for i in (a, b))
    return bool(rank_partitioning_better(a.F, b.F, pa, pb))


class BestTracker(Callback):
    """Stores each generation's optimum and (PSO) personal bests."""

    def __init__(self) -> None:
        super().__init__()
        self.opt: list = []
        self.pbest: list = []

    def notify(self, algorithm):
        self.opt.append(algorithm.opt[0])
        if isinstance(algorithm, PSO):  # pymoo's PSO state: pop = the personal bests
            self.pbest.append(list(algorithm.pop))


# ------------------------------------------------------------------ settings
def test_paper_settings_order_and_names():
    assert [s.id for s in SETTINGS] == list(range(1, 59))
    algs = [s.algorithm for s in SETTINGS]
    assert algs == ["GA"] * 12 + ["PSO"] * 27 + ["DE"] * 18 + ["BBBC"]
    assert SETTINGS[0].name == "GA α=0.500 pm=0.2"
    assert SETTINGS[7].name == "GA α=0.419 pm=dynamic"
    assert SETTINGS[12].params == {"w": 0.6, "c1": 0.5, "c2": 0.5}
    assert SETTINGS[13].params == {"w": 0.6, "c1": 0.5, "c2": 2.5}
    assert SETTINGS[38].params == {"w": 1.0, "c1": 5.0, "c2": 5.0}
    assert SETTINGS[39].name == "DE rand/1 F=0.50"
    assert SETTINGS[56].params == {"variant": "current-to-rand/1", "F": 1.0}
    assert len({s.name for s in SETTINGS}) == 58
    a, b = SETTINGS[20].build(), SETTINGS[20].build(pop_size=50)
    assert a is not b and a.pop_size == 500 and b.pop_size == 50
    assert not SETTINGS[20].build().elitist and SETTINGS[40].build().CR == 1.0


@pytest.mark.parametrize("setting", SETTINGS, ids=[s.name for s in SETTINGS])
def test_every_setting_runs_and_reproduces(task2, setting):
    res = run(task2, setting.build(pop_size=50))
    assert res.X.shape == (task2.n_var,) and res.F.shape == (5,)
    assert np.all(res.X >= task2.xl) and np.all(res.X <= task2.xu)
    again = run(task2, setting.build(pop_size=50))
    np.testing.assert_array_equal(res.X, again.X)
    np.testing.assert_array_equal(res.F, again.F)


@pytest.mark.parametrize("cls", [PSO, DE, BBBC])
def test_seed_changes_the_run(task2, cls):
    a = run(task2, cls(pop_size=20), n_gen=3, seed=1)
    b = run(task2, cls(pop_size=20), n_gen=3, seed=2)
    assert not np.array_equal(a.X, b.X)


# ------------------------------------------------------------------ best-so-far
@pytest.mark.parametrize(
    "algorithm",
    [PSO(pop_size=30), PSO(pop_size=30, elitist=True), DE(pop_size=30, variant="best/2"),
     DE(pop_size=30, elitist=True), BBBC(pop_size=30), BBBC(pop_size=30, centre="mass")],
    ids=["pso", "pso-elitist", "de", "de-elitist", "bbbc", "bbbc-mass"],
)
def test_best_so_far_never_gets_worse(task2, algorithm):
    cb = BestTracker()
    res = run(task2, algorithm, n_gen=8, callback=cb)
    for prev, cur in zip(cb.opt, cb.opt[1:], strict=False):
        assert not better(task2, prev, cur)
    np.testing.assert_array_equal(res.X, cb.opt[-1].X)


def test_pso_personal_bests_never_get_worse(task2):
    cb = BestTracker()
    run(task2, PSO(pop_size=30, w=0.6, c1=2.5, c2=2.5), n_gen=8, callback=cb)
    assert len(cb.pbest) == 8
    changed = 0
    for prev, cur in zip(cb.pbest, cb.pbest[1:], strict=False):
        for a, b in zip(prev, cur, strict=True):
            assert not better(task2, a, b)
            changed += a is not b
    assert changed > 0


def test_pso_velocity_update_and_clipping(task2):
    algo = PSO(pop_size=10, w=0.5, c1=1.0, c2=2.0)
    algo.setup(task2, seed=7)
    algo.next()  # initial swarm, v0 = 0
    np.testing.assert_array_equal(algo.particles.get("V"), 0.0)
    X, P, G = algo.particles.get("X"), algo.pop.get("X"), algo.opt[0].X
    state = algo.random_state.bit_generator.state
    off = algo._infill()
    rng = np.random.default_rng()
    rng.bit_generator.state = state
    r1, r2 = rng.random(X.shape), rng.random(X.shape)
    V = r1 * 1.0 * (P - X) + r2 * 2.0 * (G - X)
    np.testing.assert_allclose(off.get("V"), V)
    np.testing.assert_allclose(off.get("X"), np.clip(X + V, task2.xl, task2.xu))


# ------------------------------------------------------------------ DE
def test_de_variant_formulas_on_a_hand_case():
    X = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 2.0], [3.0, 3.0], [4.0, 1.0], [2.0, 5.0]])
    # row i's partners r1..r5
    R = np.array([[1, 2, 3, 4, 5], [0, 2, 3, 4, 5], [0, 1, 3, 4, 5],
                  [0, 1, 2, 4, 5], [0, 1, 2, 3, 5], [0, 1, 2, 3, 4]])
    F, b, i = 0.5, 3, 0
    x, r1, r2, r3, r4, r5, xb = X[0], X[1], X[2], X[3], X[4], X[5], X[b]
    expected = {
        "rand/1": r1 + F * (r2 - r3),
        "best/1": xb + F * (r1 - r2),
        "rand/2": r1 + F * (r2 - r3) + F * (r4 - r5),
        "best/2": xb + F * (r1 - r2) + F * (r3 - r4),
        "current-to-best/1": x + F * (xb - x) + F * (r1 - r2),
        "current-to-rand/1": x + 0.25 * (r1 - x) + F * (r2 - r3),
    }
    for v, want in expected.items():
        got = de_mutant(X, b, R, v, F, K=np.full(6, 0.25))
        np.testing.assert_allclose(got[i], want, err_msg=v)
    assert np.allclose(de_mutant(X, b, R, "DE/current-to-rand/1/bin", F)[0],
                       x + F * (r1 - x) + F * (r2 - r3))  # K = F when not given
    with pytest.raises(ValueError):
        de_mutant(X, b, R, "target-to-best/1", F)


def test_de_partners_are_distinct_and_not_the_target():
    R = distinct_partners(7, 5, np.random.default_rng(0))
    assert R.shape == (7, 5)
    for i, row in enumerate(R):
        assert len(set(row)) == 5 and i not in row
    with pytest.raises(ValueError):
        distinct_partners(5, 5, np.random.default_rng(0))
    assert DE_VARIANTS["rand/2"] == 5
    with pytest.raises(ValueError):
        DE(pop_size=5, variant="rand/2")


def test_de_trial_is_clipped_donor_with_cr_one(task2):
    """best/1, F = 1, CR = 1: each trial is clip(x_best + x_r1 − x_r2) for two distinct
    partners r1, r2 other than the target — found here by trying every pair."""
    algo = DE(pop_size=12, variant="best/1", F=1.0)
    algo.setup(task2, seed=5)
    algo.next()
    pop = algo.pop
    X = pop.get("X")
    best = X[rank_partitioning(pop.get("F"), pop.get("sgr_penalty"))[0]]
    trials = algo._infill().get("X")
    used = set()
    for i, trial in enumerate(trials):
        pairs = [(a, b) for a in range(12) for b in range(12) if len({a, b, i}) == 3
                 and np.array_equal(trial, np.clip(best + (X[a] - X[b]), task2.xl, task2.xu))]
        assert len(pairs) == 1, i
        used.add(pairs[0])
    assert len(used) > 6  # partners drawn afresh per target


def test_de_binomial_crossover_mixes(task2):
    algo = DE(pop_size=12, CR=0.3)
    algo.setup(task2, seed=5)
    algo.next()
    X, T = algo.pop.get("X"), algo._infill().get("X")
    from_target = np.mean(T == X)
    assert 0.5 < from_target < 0.9 and np.all(np.any(T != X, axis=1))


# ------------------------------------------------------------------ BBBC
def test_rescaled_noise_range():
    rng = np.random.default_rng(0)
    for mode, axis in (("all", None), ("variable", 0), ("individual", 1)):
        r = rescaled_noise((30, 8), rng, mode)
        np.testing.assert_allclose(r.min(axis=axis), -1.0)
        np.testing.assert_allclose(r.max(axis=axis), 1.0)
    with pytest.raises(ValueError):
        BBBC(rescale="nope")


def test_bbbc_spread_shrinks_around_the_centre(task2):
    algo = BBBC(pop_size=40)
    algo.setup(task2, seed=2)
    algo.next()
    span = task2.xu - task2.xl
    spreads = []
    for k in range(1, 6):
        c = algo.big_crunch(algo.pop)
        np.testing.assert_array_equal(c, algo.pop[0].X)  # rank 1 (pop is best-first)
        off = algo._infill()
        D = np.abs(off.get("X") - c)
        assert np.all(D <= span / k + 1e-9)
        spreads.append(D.max(axis=0).mean())
        algo.evaluator.eval(task2, off)
        algo.advance(infills=off)
    assert all(a > b for a, b in zip(spreads, spreads[1:], strict=False))


def test_bbbc_mass_centre_weights_by_inverse_f1(task2):
    algo = BBBC(pop_size=20, centre="mass")
    algo.setup(task2, seed=4)
    algo.next()
    pop = algo.pop
    w = 1.0 / (pop.get("F")[:, 0] + pop.get("sgr_penalty"))  # 1 / f1', f1' = IK + penalty
    np.testing.assert_allclose(algo.big_crunch(pop), w @ pop.get("X") / w.sum())


@pytest.mark.parametrize("cls", [PSO, DE, BBBC])
@pytest.mark.parametrize("mode", ["adaptive", "feasibility"])
def test_penalty_modes_with_every_algorithm(cls, mode):
    """The ranking's penalty mode reaches the comparisons of PSO, DE and BBBC too."""
    from pymoo_sgr import ConvergenceCallback, Ranking

    problem = SGRProblem(paper_task(1))
    cb = ConvergenceCallback()
    algo = cls(pop_size=20, ranking=Ranking(penalty=mode))
    res = run(problem, algo, n_gen=14, seed=2, callback=cb)
    assert res.X is not None and res.F.shape == (5,)
    mult = cb.data["penalty_multiplier"]
    if mode == "adaptive":  # λ0 = 50 until the window of 10 bests is full (SPEC §8)
        assert mult[:10] == [50.0] * 10
        for prev, cur in zip(mult, mult[1:], strict=False):  # only the rule's three moves
            assert cur in (prev, pytest.approx(max(1.0, prev / 1.75)),
                           pytest.approx(1.05 * prev)), (prev, cur)
        alg = res.algorithm  # the logged factor is the one the ranking ranks with
        assert alg.ranking.multiplier == pytest.approx(mult[-1])
    else:
        assert set(mult) == {1.0}
        # feasibility first: once a feasible design is the optimum it stays feasible
        feas = cb.data["feasible"]
        first = feas.index(True) if True in feas else len(feas)
        assert all(feas[first:])


@pytest.mark.parametrize("kw", [{"w": -0.1}, {"c1": float("nan")}, {"c2": float("inf")},
                                {"w": "0.5"}, {"max_velocity_rate": 0.0}])
def test_pso_rejects_bad_coefficients(kw):
    with pytest.raises(ValueError, match=next(iter(kw))):
        PSO(pop_size=10, **kw)


@pytest.mark.parametrize("make, name", [
    (lambda: DE(variant="current-to-rand/1", K=float("nan")), "K"),
    (lambda: DE(variant="current-to-rand/1", K=1e308), "K"),
    (lambda: DE(variant="current-to-rand/1", K=True), "K"),
    (lambda: DE(K="1"), "K"),
    (lambda: DE(variant="foo"), "variant"),
    (lambda: DE(pop_size=2, variant="rand/2"), "pop_size"),
    (lambda: BBBC(centre="x"), "centre"),
    (lambda: BBBC(noise=None), "noise"),
    (lambda: PSO(initial_velocity="fast"), "initial_velocity"),
    (lambda: PSO(survival=RankPartitioning()), "survival"),
])
def test_bad_algorithm_options_are_one_error_naming_the_option(make, name):
    """A package error (SGRError and ValueError) whose message starts with the option."""
    from pymoo_sgr.core.errors import SGRError

    with pytest.raises(SGRError) as info:
        make()
    assert isinstance(info.value, ValueError) and str(info.value).startswith(f"{name}: ")


@pytest.mark.parametrize("n_offsprings", [0, -3, 2.5, "10"])
def test_ga_refuses_a_bad_number_of_offspring(n_offsprings):
    from pymoo_sgr import GA
    from pymoo_sgr.core.errors import SGRError

    with pytest.raises(SGRError, match="n_offsprings"):
        GA(pop_size=10, n_offsprings=n_offsprings)


def test_an_elitist_pso_chooses_its_swarm_with_the_given_survival(task2):
    """The (μ+λ) survival of an elitist PSO is the one it is given (not a copy of it)."""
    calls = []

    class Counting(RankPartitioning):
        def _do(self, problem, pop, *args, **kwargs):
            calls.append(len(pop))
            return super()._do(problem, pop, *args, **kwargs)

    run(task2, PSO(pop_size=12, elitist=True, survival=Counting()), n_gen=4)
    assert calls == [24, 24, 24]  # generations 2..4: old and moved particles together
