"""The objectives' registry: the paper's five and TRAVEL registered once, read by every
place that lists objectives; ``SGRProblem(objectives=...)`` with ``travel=True`` the very
same; bad names and bad registrations one clear error."""

from __future__ import annotations

import numpy as np
import pytest
from pymoo.core.population import Population

from conftest import run_cli
from pymoo_sgr import OBJECTIVES, Objective, Ranking, SGRError, SGRProblem, paper_task
from pymoo_sgr.callbacks import log_fields
from pymoo_sgr.core.registry import RegistryError
from pymoo_sgr.model.objective_registry import (
    KERNEL_OBJECTIVES,
    OBJECTIVE_REGISTRY,
    RESERVED_NAMES,
    extra_objective_names,
    register_objective,
)
from pymoo_sgr.model.objectives import ALL_OBJECTIVES, COUNT_OBJECTIVES, TRAVEL
from pymoo_sgr.output import _column
from pymoo_sgr.plot.convergence import panels
from pymoo_sgr.survival.rank_partitioning import DEFAULT_BINS
from pymoo_sgr.survival.rank_partitioning import ranking as ranking_module
from pymoo_sgr.survival.rank_partitioning.penalty import PENALTY_KEY


@pytest.fixture
def toy():
    """A registered extra objective for one test (x's first gene, binned by 10)."""
    o = register_objective(Objective("FIRSTGENE", "deg", compute=lambda i: i.x[:, 0],
                                     bin=10.0, help="the first gene"))
    yield o
    OBJECTIVE_REGISTRY.unregister("FIRSTGENE")
    ranking_module._spec_cached.cache_clear()


def test_the_package_registers_the_five_then_travel():
    assert OBJECTIVE_REGISTRY.builtin_names() == ALL_OBJECTIVES == (*OBJECTIVES, TRAVEL)
    assert tuple(o.name for o in KERNEL_OBJECTIVES) == OBJECTIVES
    assert all(o.kernel and o.compute is None for o in KERNEL_OBJECTIVES)
    assert tuple(o.name for o in KERNEL_OBJECTIVES if o.integer) == COUNT_OBJECTIVES
    assert DEFAULT_BINS == {"IK": 0.5, "LEN": 5.0}
    assert extra_objective_names()[0] == TRAVEL and not OBJECTIVE_REGISTRY[TRAVEL].kernel
    # the registry's units and decimals are the table's and the summary's of before
    assert [_column(n) for n in ALL_OBJECTIVES] == [
        ("IK", 10, "{:.4f}"), ("LtS", 5, "{:d}"), ("UND", 5, "{:d}"), ("LoS", 5, "{:d}"),
        ("LEN", 9, "{:.2f}"), ("TRAVEL", 9, "{:.2f}")]
    assert [OBJECTIVE_REGISTRY[n].text(v) for n, v in zip(
        ALL_OBJECTIVES, (0.0, 6, 25, 2, 196.164, 179.8), strict=True)] == [
        "IK 0.000 cm", "LtS 6", "UND 25 %", "LoS 2", "LEN 196.16 cm", "TRAVEL 179.80 cm"]
    assert panels()[:5] == (("LtS", "LtS (links to segment)"), ("UND", "UND (%)"),
                            ("LoS", "LoS (links on segment)"), ("LEN", "LEN (cm)"),
                            ("TRAVEL", "TRAVEL (cm)"))
    # an objective cannot take a name of the log's other columns
    assert set(log_fields(())) == set(RESERVED_NAMES)


def test_objectives_travel_is_travel_true_bit_for_bit():
    travel = SGRProblem(paper_task(3), travel=True)
    named = SGRProblem(paper_task(3), objectives=["travel"])
    assert named.objective_names == travel.objective_names == ALL_OBJECTIVES
    assert named.options == travel.options and named.options["travel"] is True
    assert "objectives" not in named.options and named.travel
    X = np.random.default_rng(7).uniform(travel.xl, travel.xu, (30, travel.n_var))
    np.testing.assert_array_equal(named.evaluate(X, return_values_of=["F"]),
                                  travel.evaluate(X, return_values_of=["F"]))
    assert SGRProblem(paper_task(1), **named.options).objective_names == ALL_OBJECTIVES
    assert SGRProblem(paper_task(1)).extra_objectives == ()


@pytest.mark.parametrize("kwargs, message", [
    ({"objectives": "TRAVEL"}, r"objectives: expected a list of objective names"),
    ({"objectives": ("TRAVL",)}, r"objectives\[0\]: unknown objective 'TRAVL'; the extra "
                                 r"objectives registered: TRAVEL"),
    ({"objectives": ("TRAVEL", "len")}, r"objectives\[1\]: LEN is one of the paper's five"),
    ({"objectives": ("TRAVEL", "Travel")}, r"objectives\[1\]: TRAVEL is asked for twice"),
    ({"objectives": ("TRAVEL",), "travel": True}, r"twice \(travel=True adds it already\)"),
    ({"objectives": (3,)}, r"objectives\[0\]: expected an objective name, got 3"),
    ({"objectives": None}, r"objectives: expected a list"),
    ({"objectives": ("TRAVEL",), "rank_key": True}, r"rank_key: .*extra objective \(TRAVEL\)"),
])
def test_bad_extra_objectives_are_one_clear_error(kwargs, message):
    with pytest.raises(SGRError, match=message):
        SGRProblem(paper_task(1), **kwargs)


@pytest.mark.parametrize("entry, message", [
    (Objective("LEN", compute=abs), "objective 'LEN' is registered already"),
    (Objective("travel", compute=abs), "objective 'travel' is registered already"),
    (Objective("", compute=abs), "non-empty string name"),
    (Objective("X2"), "objective 'X2': compute must be a function"),
    (Objective("X2", compute=abs, decimals=-1), "decimals must be an integer 0..12"),
    (Objective("X2", compute=abs, bin=0.0), "bin must be a positive number"),
    (Objective("X2", compute=abs, unit=None), "unit must be a string"),  # type: ignore
    (Objective("n_eval", compute=abs), "the run log has a column of that name"),
])
def test_a_bad_registration_is_refused_where_it_is_made(entry, message):
    with pytest.raises(RegistryError, match=message):
        register_objective(entry)
    assert OBJECTIVE_REGISTRY.names() == ALL_OBJECTIVES


def test_an_extra_objective_runs_through_the_problem_table_log_and_ranking(toy, capsys):
    from pymoo.optimize import minimize

    from pymoo_sgr import GA, ConvergenceCallback

    problem = SGRProblem(paper_task(1), objectives=("FIRSTGENE",))
    X = np.random.default_rng(1).uniform(problem.xl, problem.xu, (8, problem.n_var))
    F = problem.evaluate(X, return_values_of=["F"])
    np.testing.assert_array_equal(F[:, 5], X[:, 0])
    log = ConvergenceCallback()
    res = minimize(problem, GA(pop_size=10), ("n_gen", 2), seed=1,
                   callback=log, verbose=True)
    header = capsys.readouterr().out.splitlines()[1]
    assert [c.strip() for c in header.split("|")][-2:] == ["FIRSTGENE", "feasible"]
    assert log.fields[7] == "FIRSTGENE" and log.data["FIRSTGENE"][-1] == res.F[5]
    # its registered bin (10) applies: 3.0 and 9.0 share a bin, so the exact IK decides
    rows = np.array([[0.2, 2, 0, 3, 201.0, 3.0], [0.1, 2, 0, 3, 201.0, 9.0],
                     [0.1, 2, 0, 3, 201.0, 11.0]])
    pop = Population.new("F", rows, **{PENALTY_KEY: np.zeros(3)})
    assert Ranking().order(problem, pop).tolist() == [1, 0, 2]
    assert Ranking(bins={"FIRSTGENE": None}).order(problem, pop).tolist() == [0, 1, 2]


def test_a_failing_or_misshapen_objective_names_itself(toy):
    problem = SGRProblem(paper_task(1), objectives=("FIRSTGENE",))
    X = np.zeros((3, problem.n_var)) + (problem.xl + problem.xu) / 2
    object.__setattr__(toy, "compute", lambda i: i.x[:2, 0])
    with pytest.raises(SGRError, match=r"objective FIRSTGENE: compute must return one number "
                                       r"per design, shape \(3,\), got shape \(2,\)"):
        problem.evaluate(X, return_values_of=["F"])
    object.__setattr__(toy, "compute", lambda i: 1 / 0)
    with pytest.raises(SGRError, match=r"objective FIRSTGENE: its compute function failed: "
                                       r"ZeroDivisionError"):
        problem.evaluate(X, return_values_of=["F"])


@pytest.mark.parametrize("argv, message", [
    (["--objective", "NOPE"], "argument --objective: 'NOPE' is no registered objective; "
                              "choose from TRAVEL"),
    (["--objective", "LEN"], "'LEN' is one of the paper's five, always there"),
    (["--objective", "TRAVEL", "--travel"], "TRAVEL is asked for twice"),
])
def test_optimize_objective_errors(capsys, tmp_path, argv, message):
    code, _, err = run_cli(capsys, "optimize", "paper:1", "-a", "GA", "--pop", "10", "--gen",
                           "1", "--out", str(tmp_path / "o"), *argv)
    assert code == 2 and message in " ".join(err.split()), err
    assert not (tmp_path / "o").exists()


def test_optimize_objective_is_for_a_paper_algorithm(capsys, tmp_path):
    code, _, err = run_cli(capsys, "optimize", "paper:1", "--objective", "TRAVEL",
                           "--out", str(tmp_path / "o"))
    assert code == 2 and "--objective applies to a paper algorithm" in err
