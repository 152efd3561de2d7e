"""The sixth objective TRAVEL: the problem's column, its ranking at a chosen priority, the
log / output / design file / CLI that follow the problem's objectives, and the
trunk-sharing mutation."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pymoo.core.population import Population
from pymoo.optimize import minimize

from hand_designs import hand_design, hand_task
from pymoo_sgr import (
    BBBC,
    DE,
    GA,
    OBJECTIVES,
    PSO,
    ConvergenceCallback,
    Ranking,
    SGROutput,
    SGRProblem,
    load_design,
    paper_task,
    save_design,
)
from pymoo_sgr.callbacks import FIELDS, log_fields
from pymoo_sgr.cli import main
from pymoo_sgr.model.objectives import ALL_OBJECTIVES, TRAVEL
from pymoo_sgr.operators import OperatorSettingsError, RandomResetMutation, TrunkSharingMutation
from pymoo_sgr.operators.mutation import share_trunks
from pymoo_sgr.survival import RankPartitioningError, rank_partitioning, rank_partitioning_better

SIX = (*OBJECTIVES, TRAVEL)


@pytest.fixture(scope="module")
def task2():
    return SGRProblem(paper_task(2)), SGRProblem(paper_task(2), travel=True)


# --- the objective ------------------------------------------------------------------------
def test_travel_is_the_sixth_column_and_the_five_stay_bit_identical(task2):
    five, six = task2
    assert (five.n_obj, six.n_obj) == (5, 6)
    assert five.objective_names == OBJECTIVES and six.objective_names == SIX == ALL_OBJECTIVES
    X = np.random.default_rng(3).uniform(five.xl, five.xu, (40, five.n_var))
    F5 = five.evaluate(X, return_values_of=["F"])
    F6 = six.evaluate(X, return_values_of=["F"])
    np.testing.assert_array_equal(F6[:, :5], F5)
    assert np.all(F6[:, 5] > 0)
    assert "travel" not in five.options and six.options["travel"] is True


def test_hand_design_travel_is_the_plan_worked_on_paper():
    # hand_designs: B then A, 89.9 + (39.9 + 50) = 179.8 cm
    d = hand_design(travel=True)
    assert list(d.objectives) == list(SIX)
    assert d.objectives[TRAVEL] == pytest.approx(179.8, abs=1e-12)
    assert d.F[5] == d.objectives[TRAVEL] and "TRAVEL 179.80 cm" in d.summary()
    problem = SGRProblem(hand_task(), travel=True)
    F = problem.evaluate(np.atleast_2d(d.x), return_values_of=["F"])
    assert F[0, 5] == pytest.approx(179.8, abs=1e-12)
    assert "TRAVEL" not in hand_design().summary() and len(hand_design().F) == 5


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([1, 2, 3]), st.booleans())
def test_travel_equals_the_decoded_plan(seed, k, trunks):
    problem = SGRProblem(paper_task(k), travel=True)
    rng = np.random.default_rng(seed)
    X = rng.uniform(problem.xl, problem.xu, (6, problem.n_var))
    if trunks:  # shared trunks make the order matter (Held-Karp, not the closed form)
        X = problem.x_from_psi(share_trunks(problem.psi_from_x(X), rng, p_join=0.8))
    F = problem.evaluate(X, return_values_of=["F"])
    for x, f in zip(X, F, strict=True):
        design = problem.decode(x)
        assert f[5] == design.visiting_plan().total == design.objectives[TRAVEL]


def test_travel_option_is_checked():
    with pytest.raises(Exception, match="travel: expected true or false"):
        SGRProblem(paper_task(1), travel="yes")


# --- the ranking ---------------------------------------------------------------------------
# Three designs in one partition of the paper's five (IK bin 0-0.5 cm, same counts,
# LEN bin 200-205 cm) and one in the next IK bin:
#   A: IK 0.1, LEN 201, TRAVEL 500     B: IK 0.4, LEN 203, TRAVEL 450
#   C: IK 0.2, LEN 204, TRAVEL 450     D: IK 0.6, LEN 201, TRAVEL 100
HAND = np.array([
    [0.1, 2, 0, 3, 201.0, 500.0],
    [0.4, 2, 0, 3, 203.0, 450.0],
    [0.2, 2, 0, 3, 204.0, 450.0],
    [0.6, 2, 0, 3, 201.0, 100.0],
])


def test_default_priority_ranks_travel_after_len():
    # five columns: the exact IK decides within the partition: A (0.1), C (0.2), B (0.4)
    assert rank_partitioning(HAND[:, :5]).tolist() == [0, 2, 1, 3]
    # six: TRAVEL decides first (B and C 450 before A 500), then the exact IK (C 0.2 < B
    # 0.4); D stays last, in the next IK bin, for all its short plan
    assert rank_partitioning(HAND).tolist() == [2, 1, 0, 3]
    assert rank_partitioning_better(HAND[1], HAND[0])
    assert not rank_partitioning_better(HAND[1, :5], HAND[0, :5])
    ranking = Ranking()
    pop = Population.new("F", HAND)
    assert ranking.order(None, pop).tolist() == [2, 1, 0, 3]
    assert ranking.order(None, Population.new("F", HAND[:, :5])).tolist() == [0, 2, 1, 3]


def test_a_chosen_priority_and_a_travel_bin():
    F = np.array([[0.1, 2, 10, 3, 201.0, 300.0],   # UND 10 %, short plan
                  [0.1, 2, 0, 3, 201.0, 400.0]])   # UND 0 %, long plan
    assert rank_partitioning(F).tolist() == [1, 0]
    chosen = ("IK", "LtS", "TRAVEL", "UND", "LoS", "LEN")
    assert rank_partitioning(F, priority=chosen).tolist() == [0, 1]
    assert rank_partitioning(F, priority=[n.lower() for n in chosen]).tolist() == [0, 1]
    assert Ranking(priority=chosen).order(None, Population.new("F", F)).tolist() == [0, 1]
    # a 200 cm TRAVEL bin puts A (500) and B, C (450) together (400-600 cm); the exact IK
    # then decides; with 100 cm bins, 500 and 450 fall apart again
    assert rank_partitioning(HAND, bins={"TRAVEL": 200.0}).tolist() == [0, 2, 1, 3]
    assert rank_partitioning(HAND, bins={"TRAVEL": 100.0}).tolist() == [2, 1, 0, 3]


def test_ranking_travel_without_the_objective_is_one_clear_error():
    with pytest.raises(RankPartitioningError, match="TRAVEL missing.*travel=True"):
        rank_partitioning(HAND[:, :5], priority=("IK", "TRAVEL"))
    with pytest.raises(RankPartitioningError, match="unknown objective 'TRAVL'.*TRAVEL"):
        Ranking(priority=("IK", "TRAVL"))
    evaluated = []

    class Counting(SGRProblem):
        def _evaluate(self, x, out, *args, **kwargs):
            evaluated.append(len(x))
            super()._evaluate(x, out, *args, **kwargs)

    algorithm = GA(pop_size=10, ranking=Ranking(priority=("IK", "LtS", "TRAVEL")))
    with pytest.raises(RankPartitioningError, match="ranks TRAVEL, but the problem has 5 "
                                                    "objectives.*travel=True"):
        minimize(Counting(paper_task(1)), algorithm, ("n_gen", 2), seed=1)
    assert evaluated == []  # before any work


@pytest.mark.parametrize("cls", [GA, PSO, DE, BBBC])
def test_every_algorithm_runs_with_travel(cls, tmp_path):
    problem = SGRProblem(paper_task(1), travel=True)
    log = ConvergenceCallback(tmp_path / "log.csv")
    res = minimize(problem, cls(pop_size=16), ("n_gen", 4), seed=2, callback=log)
    assert res.F.shape == (6,)
    design = problem.decode(res.X)
    assert res.F[5] == design.visiting_plan().total == design.objectives[TRAVEL]
    np.testing.assert_array_equal(design.F, res.F)
    assert log.data[TRAVEL][-1] == res.F[5] and len(log.data[TRAVEL]) == 4
    with (tmp_path / "log.csv").open() as fh:
        header = next(csv.reader(fh))
    assert header == list(log_fields(SIX))
    assert header.index(TRAVEL) == header.index("LEN") + 1


def test_output_and_log_follow_the_problems_objectives(capsys):
    five = SGRProblem(paper_task(1))
    six = SGRProblem(paper_task(1), travel=True)
    for problem, names in ((five, OBJECTIVES), (six, SIX)):
        minimize(problem, GA(pop_size=10), ("n_gen", 2), seed=1, verbose=True)
        header = capsys.readouterr().out.splitlines()[1]
        assert [c.strip() for c in header.split("|")] == ["n_gen", "n_eval", *names,
                                                          "feasible"]
    # the paper's five columns exactly as before TRAVEL existed
    out = SGROutput()
    assert out.header() == ("n_gen  |  n_eval  |     IK     |  LtS  |  UND  |  LoS  |    LEN"
                            "    | feasible")
    assert FIELDS == log_fields(OBJECTIVES) and TRAVEL not in FIELDS


def test_design_file_saves_and_loads_travel(tmp_path):
    problem = SGRProblem(paper_task(2), travel=True)
    res = minimize(problem, GA(pop_size=12), ("n_gen", 2), seed=5)
    design = problem.decode(res.X)
    path = save_design(design, tmp_path / "d.json")
    data = json.loads(path.read_text())
    assert data["problem"]["travel"] is True
    assert list(data["objectives"]) == list(SIX)
    assert data["objectives"][TRAVEL] == data["visiting_plan"]["total"]
    back = load_design(path, verify=True)
    assert back.objectives == design.objectives and back.problem["travel"] is True
    data["objectives"][TRAVEL] += 1.0
    (tmp_path / "edited.json").write_text(json.dumps(data))
    with pytest.raises(Exception, match="objectives.TRAVEL: stored .*, but evaluating x gives"):
        load_design(tmp_path / "edited.json", verify=True)
    del data["objectives"][TRAVEL]
    (tmp_path / "cut.json").write_text(json.dumps(data))
    with pytest.raises(Exception, match="objectives.TRAVEL: missing"):
        load_design(tmp_path / "cut.json")
    plain = SGRProblem(paper_task(2)).decode(res.X)
    assert "travel" not in json.loads(save_design(plain, tmp_path / "p.json").read_text())[
        "problem"]


def test_convergence_plot_draws_travel_when_logged():
    from pymoo_sgr.plot import plot_convergence
    from pymoo_sgr.plot.convergence import read_log

    log = ConvergenceCallback()
    minimize(SGRProblem(paper_task(1), travel=True), GA(pop_size=10), ("n_gen", 3), seed=1,
             callback=log)
    assert list(read_log(log)[TRAVEL]) == log.data[TRAVEL]
    gids = {line.get_gid() for ax in plot_convergence(log).axes for line in ax.lines}
    assert "conv-TRAVEL" in gids
    log5 = ConvergenceCallback()
    minimize(SGRProblem(paper_task(1)), GA(pop_size=10), ("n_gen", 3), seed=1, callback=log5)
    fig = plot_convergence(log5)
    assert TRAVEL not in read_log(log5) and len(fig.axes) == 6


def test_cli_optimize_travel(tmp_path, capsys):
    code = main(["optimize", "paper:1", "-a", "ga",
                 "--travel", "--pop", "16", "--gen", "3", "--seed",
                 "2", "--out", str(tmp_path / "t"), "--display", "none", "--no-plot"])
    out = capsys.readouterr().out
    assert code == 0
    design = load_design(tmp_path / "t" / "design.json", verify=True)
    assert f"TRAVEL {design.objectives[TRAVEL]:.2f} cm" in out
    assert f"total {design.objectives[TRAVEL]:.2f} cm" in out  # the plan printed below
    with (tmp_path / "t" / "log.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert float(rows[-1][TRAVEL]) == design.objectives[TRAVEL]
    problem = SGRProblem(paper_task(1), travel=True)
    res = minimize(problem, GA(pop_size=16), ("n_gen", 3), seed=2)
    np.testing.assert_array_equal(design.x, res.X)


# --- trunk sharing -------------------------------------------------------------------------
@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(2, 5), st.integers(2, 8), st.integers(2, 9))
def test_share_trunks_copies_a_prefix_of_one_configuration(seed, T, n, max_depth):
    rng = np.random.default_rng(seed)
    psi = rng.uniform(-45, 45, (7, 2 * T + 1, n))
    out = share_trunks(psi, np.random.default_rng(seed), max_depth=max_depth)
    assert out.shape == psi.shape and out is not psi
    np.testing.assert_array_equal(out[:, -1], psi[:, -1])  # link lengths untouched
    for p, q in zip(psi, out, strict=True):
        a, b = p[:-1].reshape(T, 2, n), q[:-1].reshape(T, 2, n)
        changed = np.flatnonzero(np.any(a != b, axis=(1, 2)))
        assert changed.size >= 1  # at least one configuration joins
        depth = max(np.flatnonzero(np.any(a[i] != b[i], axis=0)).max() + 1 for i in changed)
        assert 2 <= depth <= min(max_depth, n)
        donors = [d for d in range(T) if d not in changed
                  and all(np.array_equal(b[i, :, :depth], a[d, :, :depth]) for i in changed)]
        assert donors  # every receiver holds one unchanged configuration's first joints
        for i in changed:
            np.testing.assert_array_equal(b[i, :, depth:], a[i, :, depth:])
    np.testing.assert_array_equal(share_trunks(psi, np.random.default_rng(seed), max_depth),
                                  out)  # every draw from the given generator


def test_nearest_pairing_copies_into_the_nearest_configuration():
    # three targets, joints 1-3: target 2's joints 2-3 are 1 degree from target 1's,
    # target 3's 40 degrees: whichever donates, target 1 or 2 takes the trunk (target 3
    # donates to target 2, its nearest)
    row = np.array([[0, 10, 20, 5], [0, -10, 0, 5],     # target 1: θx, θy
                    [0, 11, 21, 9], [0, -9, 1, 9],      # target 2
                    [0, 50, 60, 7], [0, 30, 40, 7],     # target 3
                    [30, 30, 30, 30]], dtype=float)     # link lengths
    psi = np.repeat(row[None], 200, axis=0)
    out = share_trunks(psi, np.random.default_rng(0), max_depth=3, pairing="nearest")
    for q in out:
        t = q[:-1].reshape(3, 2, 4)
        pairs = [(i, j) for i in range(3) for j in range(3)
                 if i != j and np.array_equal(t[i, :, :2], t[j, :, :2])]
        assert pairs and all({i, j} in ({0, 1}, {1, 2}) for i, j in pairs)
        changed = [i for i in range(3) if not np.array_equal(t[i], row[2 * i:2 * i + 2])]
        assert changed in ([0], [1])  # one receiver; target 3 is nobody's nearest
        np.testing.assert_array_equal(t[:, :, 3], row[:-1, 3].reshape(3, 2))  # joint 4 kept
    assert {tuple(q[:-1, 1]) for q in out} >= {(10, -10, 10, -10, 50, 30),
                                                (11, -9, 11, -9, 50, 30)}
    with pytest.raises(OperatorSettingsError, match="pairing"):
        share_trunks(psi, np.random.default_rng(0), pairing="closest")


def test_trunk_sharing_mutation_shares_trunks_in_the_problem_genes():
    problem = SGRProblem(paper_task(3))
    X = np.random.default_rng(0).uniform(problem.xl, problem.xu, (50, problem.n_var))
    pop = Population.new("X", X)
    op = TrunkSharingMutation(prob=1.0, mutation=RandomResetMutation(prob=0.0))
    Y = op.do(problem, pop, random_state=np.random.default_rng(1)).get("X")
    psi = problem.psi_from_x(Y)
    angles = psi[:, :-1].reshape(50, 8, 2, 20)
    joint2 = angles[:, :, :, 1]  # (N, T, 2): joint 2 shared by two configurations at least
    shared = [len({tuple(v) for v in j}) < 8 for j in joint2]
    assert all(shared)
    assert np.all((Y >= problem.xl) & (Y <= problem.xu))
    assert op.last_prob == 0.0  # the inner mutation's, for the log's p_mut
    F = SGRProblem(paper_task(3), travel=True).evaluate(Y, return_values_of=["F"])[:, 5]
    F0 = SGRProblem(paper_task(3), travel=True).evaluate(X, return_values_of=["F"])[:, 5]
    assert np.median(F) < np.median(F0)  # shared trunks shorten the plan


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"max_depth": 1}, "max_depth must be an integer >= 2"),  # was numpy's "low >= high"
    ({"max_depth": 3.0}, "max_depth must be an integer >= 2"),
    ({"p_join": 1.5}, "p_join must be a number in"),  # was a silent "every target joins"
    ({"p_join": True}, "p_join must be a number in"),
])
def test_share_trunks_checks_its_settings(kwargs, message):
    psi = np.zeros((2, 5, 4))
    with pytest.raises(OperatorSettingsError, match=message):
        share_trunks(psi, np.random.default_rng(0), **kwargs)


def test_trunk_sharing_in_the_ga_is_reproducible_and_checks_its_settings():
    problem = SGRProblem(paper_task(1), travel=True)

    def run(seed):
        return minimize(problem, GA(pop_size=12, mutation=TrunkSharingMutation()),
                        ("n_gen", 3), seed=seed).X

    np.testing.assert_array_equal(run(1), run(1))
    assert not np.array_equal(run(1), run(2))
    for kwargs in ({"prob": 1.5}, {"prob": True}, {"max_depth": 1}, {"p_join": -0.1},
                   {"mutation": "random"}, {"pairing": "closest"}):
        with pytest.raises(OperatorSettingsError):
            TrunkSharingMutation(**kwargs)
    from pymoo.core.problem import Problem

    with pytest.raises(OperatorSettingsError, match="SGRProblem"):
        TrunkSharingMutation(mutation=RandomResetMutation(0.2)).do(
            Problem(n_var=2, n_obj=1, xl=0.0, xu=1.0),
                                  Population.new("X", np.zeros((3, 2))),
                                  random_state=np.random.default_rng(0))
