"""The paper's GA on pymoo's GA class: operators, survival, best-so-far, logging (SPEC §10)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from pymoo.algorithms.soo.nonconvex.ga import GA as PymooGA
from pymoo.core.callback import Callback
from pymoo.core.population import Population
from pymoo.core.problem import Problem
from pymoo.core.survival import Survival
from pymoo.optimize import minimize

from conftest import all_outputs
from pymoo_sgr.algorithms import GA
from pymoo_sgr.callbacks import FIELDS, ConvergenceCallback
from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.operators import (
    BLXAlphaCrossover,
    LinearDecay,
    OperatorSettingsError,
    RandomResetMutation,
    RankTournamentSelection,
    compare_by_rank,
    max_generations,
)
from pymoo_sgr.output import SGROutput
from pymoo_sgr.survival import RankPartitioning, rank_partitioning


class ToyProblem(Problem):
    """A cheap stand-in with SGRProblem's shape: 5 objectives, constraints, sgr_penalty."""

    def __init__(self, n_var: int = 12, R: float = 100.0) -> None:
        xl = np.full(n_var, -45.0)
        xu = np.full(n_var, 45.0)
        xl[-3:], xu[-3:] = 25.0, 70.0  # a few "link lengths" with other bounds
        super().__init__(n_var=n_var, n_obj=5, n_ieq_constr=2, xl=xl, xu=xu)
        self.R = R

    def _evaluate(self, x, out, *args, **kwargs):
        ik = np.sqrt(np.sum((x[:, :-3] - 10.0) ** 2, axis=1)) / 10
        lts = np.sum(np.abs(x[:, :-3]) > 30, axis=1)
        und = np.round(100 * np.mean(np.diff(np.sign(x[:, :-3]), axis=1) != 0, axis=1))
        los = np.sum(x[:, -3:] > 60, axis=1)
        length = np.sum(x[:, -3:], axis=1)
        out["F"] = np.column_stack([ik, lts, und, los, length])
        G = np.column_stack([x[:, 0] - 35.0, 100.0 - length])
        out["G"] = G
        out["sgr_penalty"] = self.R * np.sum(np.ceil(np.maximum(G, 0.0)), axis=1)


def paper_ga_operators(alpha=0.5, prob_mut="dynamic") -> dict:
    return dict(
        selection=RankTournamentSelection(),
        crossover=BLXAlphaCrossover(alpha=alpha),
        mutation=RandomResetMutation(prob=prob_mut),
        survival=RankPartitioning(),
        eliminate_duplicates=False,
    )


class Recorder(Callback):
    """Keeps every evaluated individual and each generation's population."""

    def __init__(self) -> None:
        super().__init__()
        self.evaluated: list = []
        self.pops: list = []

    def notify(self, algorithm):
        self.evaluated.extend(algorithm.off if algorithm.off is not None else algorithm.pop)
        self.pops.append(algorithm.pop.get("X").copy())


# ------------------------------------------------------------------ BLX-α
def blx_children(alpha, X, seed=0, problem=None):
    problem = problem or ToyProblem(n_var=X.shape[-1])
    return BLXAlphaCrossover(alpha=alpha)._do(problem, X, random_state=np.random.default_rng(seed))


def test_blx_children_lie_in_the_blend_interval_and_bounds():
    problem = ToyProblem()
    rng = np.random.default_rng(1)
    X = rng.uniform(problem.xl, problem.xu, (2, 200, problem.n_var))
    for alpha in (0.0, 0.381, 0.5):
        Y = blx_children(alpha, X, problem=problem)
        assert Y.shape == (2, 200, problem.n_var)
        lo, hi = X.min(axis=0), X.max(axis=0)
        d = hi - lo
        assert np.all(Y >= np.maximum(lo - alpha * d, problem.xl) - 1e-12)
        assert np.all(Y <= np.minimum(hi + alpha * d, problem.xu) + 1e-12)
        assert not np.allclose(Y[0], Y[1])  # two independent children


def test_blx_gamma_follows_the_formula():
    # parents 0 and 1 in a wide box: child = γ exactly, γ ~ U(-α, 1+α)
    X = np.zeros((2, 20000, 1))
    X[1] = 1.0
    problem = Problem(n_var=1, n_obj=1, xl=-10.0, xu=10.0)
    Y = blx_children(0.5, X, seed=3, problem=problem)
    assert Y.min() >= -0.5 and Y.max() <= 1.5
    assert Y.min() < -0.45 and Y.max() > 1.45
    assert abs(Y.mean() - 0.5) < 0.02
    u = np.random.default_rng(3).random((2, 20000, 1))
    np.testing.assert_allclose(Y, 2.0 * u - 0.5)  # every draw from the given random_state


def test_blx_clips_to_bounds_and_validates():
    problem = Problem(n_var=2, n_obj=1, xl=0.0, xu=1.0)
    X = np.array([[[0.0, 0.9]], [[0.1, 1.0]]])
    Y = blx_children(0.5, np.repeat(X, 500, axis=1), problem=problem)
    assert Y.min() == 0.0 and Y.max() == 1.0
    with pytest.raises(OperatorSettingsError):
        BLXAlphaCrossover(alpha=-0.1)
    with pytest.raises(OperatorSettingsError):
        BLXAlphaCrossover(prob=1.5)
    assert issubclass(OperatorSettingsError, ValueError) and issubclass(OperatorSettingsError,
                                                                          SGRError)


# ------------------------------------------------------------------ random mutation
def mutate(mutation, problem, X, seed=0, **kw):
    pop = Population.new("X", X.copy())
    return mutation.do(problem, pop, random_state=np.random.default_rng(seed), **kw).get("X")


def test_random_mutation_replaces_whole_individuals():
    problem = ToyProblem()
    X = np.tile((problem.xl + problem.xu) / 2, (4000, 1))
    Y = mutate(RandomResetMutation(prob=0.4), problem, X)
    changed = np.any(Y != X, axis=1)
    assert np.all(np.all(Y != X, axis=1) == changed)  # all genes or none
    assert abs(changed.mean() - 0.4) < 0.03
    assert np.all((Y >= problem.xl) & (Y <= problem.xu))
    assert np.all(mutate(RandomResetMutation(prob=1.0), problem, X) != X)
    np.testing.assert_array_equal(mutate(RandomResetMutation(prob=0.0), problem, X), X)
    # uniform over the box
    Z = mutate(RandomResetMutation(prob=1.0), problem, X)
    np.testing.assert_allclose(Z.mean(axis=0), (problem.xl + problem.xu) / 2, atol=1.5)


@pytest.mark.parametrize("prob", [-0.1, 1.1, "sometimes"])
def test_random_mutation_validates(prob):
    with pytest.raises(OperatorSettingsError):
        RandomResetMutation(prob=prob)


@pytest.mark.parametrize(("build", "message"), [
    (lambda: RandomResetMutation(prob=True), "prob: expected a finite number"),
    (lambda: RandomResetMutation(prob=None), "prob: expected a finite number"),
    (lambda: BLXAlphaCrossover(alpha=True), "alpha: expected a finite number"),
    (lambda: BLXAlphaCrossover(alpha="0.5"), "alpha: expected a finite number"),
    (lambda: BLXAlphaCrossover(prob=False), "prob: expected a finite number"),
    (lambda: RankTournamentSelection(pressure=True), "pressure: expected an integer >= 1"),
    (lambda: RankTournamentSelection(pressure=2.5), "pressure: expected an integer >= 1"),
])
def test_operator_options_are_not_coerced(build, message):
    """float(True) is 1.0 and int(True) is 1: a bool or a string is one error naming the
    option, not a probability, a blend factor or a tournament size."""
    with pytest.raises(OperatorSettingsError, match=f"^{message}"):
        build()


def test_dynamic_schedule_runs_from_one_down():
    problem = ToyProblem()
    cb = ConvergenceCallback()
    minimize(problem, GA(pop_size=20), ("n_gen", 11), seed=0, callback=cb)
    p = np.array(cb.data["p_mut"])
    assert np.isnan(p[0])  # generation 1 is the initial population: no mutation
    np.testing.assert_allclose(p[1:], 1.0 - np.arange(10) / 10)  # 1.0, 0.9, ..., 0.1


def test_schedule_reads_the_run_length_from_the_termination():
    algo = GA(pop_size=10)
    algo.setup(ToyProblem(), termination=("n_eval", 210))
    assert max_generations(algo) == 21
    algo.n_gen = 21
    assert LinearDecay()(algo) == pytest.approx(1 - 19 / 20)
    assert LinearDecay(n_max_gen=3)(algo) == 0.0  # never below stop
    algo = GA(pop_size=10)
    algo.setup(ToyProblem(), termination=("time", 10.0))
    with pytest.raises(OperatorSettingsError, match="run length"):
        LinearDecay()(algo)
    with pytest.raises(OperatorSettingsError):
        LinearDecay(start=2.0)


# ------------------------------------------------------------------ tournament
def test_binary_tournament_picks_the_better_rank():
    pop = Population.new("X", np.zeros((6, 1)))
    pop.set("rank", np.array([5, 0, 3, 1, 4, 2]))
    P = np.array([[0, 1], [2, 3], [4, 5], [3, 2], [0, 0]])
    assert compare_by_rank(pop, P).ravel().tolist() == [1, 3, 5, 3, 0]
    S = RankTournamentSelection().do(None, pop, 300, 2, to_pop=False,
                                     random_state=np.random.default_rng(0))
    assert S.shape == (300, 2)
    ranks = pop.get("rank")[S.ravel()]
    assert ranks.mean() < 2.0  # binary tournament on 0..5 gives E[min] = 55/36 ≈ 1.53


def test_tournament_ranks_an_unranked_population():
    problem = ToyProblem()
    pop = Population.new("X", np.random.default_rng(0).uniform(problem.xl, problem.xu, (8, 12)))
    from pymoo.core.evaluator import Evaluator

    Evaluator().eval(problem, pop)
    order = rank_partitioning(pop.get("F"), pop.get("sgr_penalty"))
    P = np.column_stack([order[:4], order[4:]])
    assert compare_by_rank(pop, P).ravel().tolist() == order[:4].tolist()


# ------------------------------------------------------------------ the GA
def test_seed_reproduces_a_run_bit_for_bit():
    problem = ToyProblem()
    a = minimize(problem, GA(pop_size=30), ("n_gen", 15), seed=7)
    b = minimize(problem, GA(pop_size=30), ("n_gen", 15), seed=7)
    c = minimize(problem, GA(pop_size=30), ("n_gen", 15), seed=8)
    np.testing.assert_array_equal(a.pop.get("X"), b.pop.get("X"))
    np.testing.assert_array_equal(a.X, b.X)
    assert not np.array_equal(a.pop.get("X"), c.pop.get("X"))


def test_pymoo_ga_with_the_paper_operators_gives_the_same_run():
    problem = ToyProblem()
    ra, rb = Recorder(), Recorder()
    ours = minimize(problem, GA(pop_size=30, alpha=0.419, prob_mut=0.4), ("n_gen", 12),
                    seed=3, callback=ra)
    theirs = minimize(problem, PymooGA(pop_size=30, **paper_ga_operators(0.419, 0.4)),
                      ("n_gen", 12), seed=3, callback=rb)
    assert len(ra.pops) == len(rb.pops) == 12
    for xa, xb in zip(ra.pops, rb.pops, strict=True):
        np.testing.assert_array_equal(xa, xb)
    np.testing.assert_array_equal(ours.pop.get("F"), theirs.pop.get("F"))
    # the same best individual, but pymoo's GA reports a non-dominated set as res.opt
    np.testing.assert_array_equal(ours.X, theirs.pop[0].X)


def test_optimum_is_the_single_rank_partitioning_best():
    problem = ToyProblem()
    rec = Recorder()
    res = minimize(problem, GA(pop_size=40, prob_mut=0.2), ("n_gen", 20), seed=1, callback=rec)
    assert len(res.opt) == 1
    assert res.X.shape == (problem.n_var,) and res.F.shape == (5,)
    assert res.G.shape == (2,) and res.CV.shape == (1,)
    everything = Population.create(*rec.evaluated)
    best = everything[rank_partitioning(everything.get("F"), everything.get("sgr_penalty"))[0]]
    np.testing.assert_array_equal(res.F, best.F)
    np.testing.assert_array_equal(res.X, res.opt[0].X)


class OffspringOnly(Survival):
    """A non-elitist (μ, λ) survival: the offspring replace the population."""

    def __init__(self) -> None:
        super().__init__(filter_infeasible=False)

    def _do(self, problem, pop, *args, n_survive=None, algorithm=None, **kwargs):
        return pop[len(pop) - n_survive:] if algorithm.off is not None else pop[:n_survive]


def test_best_so_far_is_kept_with_a_non_elitist_survival():
    problem = ToyProblem()

    class Check(Recorder):
        lost = 0

        def notify(self, algorithm):
            super().notify(algorithm)
            seen = Population.create(*self.evaluated)
            best = seen[rank_partitioning(seen.get("F"), seen.get("sgr_penalty"))[0]]
            np.testing.assert_array_equal(algorithm.opt[0].F, best.F)  # best so far
            pop = algorithm.pop
            pop_best = pop[rank_partitioning(pop.get("F"), pop.get("sgr_penalty"))[0]]
            self.lost += not np.array_equal(pop_best.F, best.F)

    rec = Check()
    res = minimize(problem, GA(pop_size=30, survival=OffspringOnly(), prob_mut=1.0),
                   ("n_gen", 25), seed=2, callback=rec)
    assert rec.lost > 5  # the population often lost the best; the optimum kept it
    seen = Population.create(*rec.evaluated)
    best = seen[rank_partitioning(seen.get("F"), seen.get("sgr_penalty"))[0]]
    np.testing.assert_array_equal(res.F, best.F)  # the best of everything ever evaluated


@pytest.mark.parametrize("mode", ["static", "adaptive", "feasibility"])
def test_penalty_modes_run(mode):
    problem = ToyProblem()
    cb = ConvergenceCallback()
    res = minimize(problem, GA(pop_size=30, survival=RankPartitioning(penalty=mode)),
                   ("n_gen", 15), seed=4, callback=cb)
    assert res.X is not None and res.CV[0] == 0.0
    mult = cb.data["penalty_multiplier"]
    if mode == "adaptive":  # the window of 10 bests fills (gens 2-11), then all feasible
        assert mult[:11] == [50.0] * 11
        np.testing.assert_allclose(mult[11:], 50.0 / 1.75 ** np.arange(1, 5))
    else:
        assert set(mult) == {1.0}


def test_duplicate_elimination_is_off_by_default_and_available():
    assert type(GA().eliminate_duplicates).__name__ == "NoDuplicateElimination"
    problem = ToyProblem()
    res = minimize(problem, GA(pop_size=30, prob_mut=0.0, eliminate_duplicates=True),
                   ("n_gen", 10), seed=0)
    X = res.pop.get("X")
    assert len(np.unique(X, axis=0)) == len(X)


# ------------------------------------------------------------------ logging and display
@pytest.mark.parametrize("suffix", [".csv", ".jsonl"])
def test_callback_records_and_streams(tmp_path, suffix):
    problem = ToyProblem()
    path = tmp_path / f"log{suffix}"
    cb = ConvergenceCallback(path)
    res = minimize(problem, GA(pop_size=20), ("n_gen", 8), seed=5, callback=cb)
    data = cb.arrays()
    assert set(data) == set(FIELDS)
    assert data["n_gen"].tolist() == list(range(1, 9))
    assert data["n_eval"].tolist() == [20 * k for k in range(1, 9)]
    np.testing.assert_array_equal(data["IK"][-1], res.F[0])
    assert data["LEN"][-1] == res.F[4] and data["feasible"][-1] == (res.CV[0] <= 0)
    assert np.all(data["first_partition_size"] >= 1) and np.all(data["first_partition_size"] <= 20)
    lines = path.read_text().splitlines()
    if suffix == ".csv":
        assert lines[0].split(",") == list(FIELDS) and len(lines) == 9
        assert lines[-1].split(",")[0] == "8"
    else:
        rows = [json.loads(line) for line in lines]
        assert len(rows) == 8 and rows[0]["p_mut"] is None and rows[1]["p_mut"] == 1.0
        assert rows[-1]["IK"] == res.F[0]
    # the best-so-far never gets worse under Rank Partitioning
    F = np.column_stack([data[k] for k in ("IK", "LtS", "UND", "LoS", "LEN")])
    assert rank_partitioning(F[::-1], data["penalty"][::-1])[0] == 0


def test_callback_validates():
    with pytest.raises(SGRError):
        ConvergenceCallback("log.txt", fmt="xml")


def test_verbose_output_columns(capsys):
    minimize(ToyProblem(), GA(pop_size=10), ("n_gen", 3), seed=0, verbose=True)
    out = capsys.readouterr().out.splitlines()
    header = [c.strip() for c in out[1].split("|")]
    assert header == ["n_gen", "n_eval", "IK", "LtS", "UND", "LoS", "LEN", "feasible"]
    last = [c.strip() for c in out[-1].split("|")]
    assert last[0] == "3" and last[1] == "30" and last[-1] in ("yes", "no")
    assert isinstance(GA().output, SGROutput)


def test_verbose_output_shows_a_nan_count_instead_of_failing():
    # a third-party problem may hand back NaN for a count objective (LtS, UND, LoS)
    res = minimize(ToyProblem(), GA(pop_size=10), ("n_gen", 2), seed=0)
    algorithm = res.algorithm
    algorithm.opt[0].F[1] = np.nan
    out = SGROutput()
    out.initialize(algorithm)
    out.update(algorithm)
    assert [c.value for c in out.obj][1] == "nan"


# ------------------------------------------------------------------ the real problem
def sgr_problem(k: int):
    from pymoo_sgr.problem import SGRProblem
    from pymoo_sgr.task import paper_task

    return SGRProblem(paper_task(k))


def test_headline_usage_on_task1():
    problem = sgr_problem(1)
    res = minimize(problem, GA(survival=RankPartitioning()), ("n_gen", 20), seed=1)
    assert res.X.shape == (problem.n_var,) and res.F.shape == (5,)
    assert res.opt[0].get("sgr_penalty") == all_outputs(problem, res.X[None])[
        "sgr_penalty"][0]


def test_task1_quality_small_budget():
    """N = 100, G = 100: a feasible design with IK < 0.5 cm for at least 9 of 10 seeds."""
    problem = sgr_problem(1)
    good = 0
    for seed in range(10):
        res = minimize(problem, GA(pop_size=100), ("n_gen", 100), seed=seed)
        good += bool(res.CV[0] <= 0 and res.F[0] < 0.5)
    assert good >= 9
