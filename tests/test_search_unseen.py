"""The search on tasks it was not built on: the fallback GA (the paper's GA, setting 4,
with the search's seed) when the first runs' design is infeasible or off a segment, and
a work cap counted in evaluations (a share of one paper GA run), never in seconds."""

from __future__ import annotations

import numpy as np
import pytest
from pymoo.optimize import minimize

from pymoo_sgr import OBJECTIVES, SGRProblem, rank_partitioning_better
from pymoo_sgr.algorithms import known_settings
from pymoo_sgr.search import SamplerBudget, SearchBudget, design_robot
from pymoo_sgr.search.budget import GA_OVERHEAD, GA_RUN_DESIGNS, ga_run_work
from pymoo_sgr.search.fallback import needs_fallback
from pymoo_sgr.task.random import random_task


def _small(**kwargs) -> SearchBudget:
    return SearchBudget(**{"runs": 3, "pop_size": 4, "n_gen": 2, "samples": SamplerBudget(
        per_dim=16, cap=64, span=2), "refine_gen": 2, "refine_patience": 2, "per_target": 8,
        "length_moves": 4, "fallback_pop": 20, "fallback_gen": 4, **kwargs})


#: A generated task whose small search leaves a design that is infeasible and off its
#: segments (its second target is out of reach of a collision-free robot of 6 links)
TASK = random_task(2000, targets=(1, 2), links=(4, 6))


def test_fallback_is_the_paper_ga_run_with_the_same_seed_and_never_loses_to_it():
    res = design_robot(TASK, seed=3, workers=1, budget=_small())
    fb = res.provenance["fallback"]
    assert fb["needed"] and fb["ran"] and fb["setting_id"] == 4 and fb["seed"] == 3
    problem = SGRProblem(TASK)
    ga = minimize(problem, known_settings()[4].build(pop_size=20), ("n_gen", 4), seed=3)
    ga_design = problem.decode(ga.X)
    assert [fb["objectives"][k] for k in OBJECTIVES] == [ga_design.objectives[k]
                                                         for k in OBJECTIVES]
    assert fb["designs_evaluated"] == 20 * 4
    d = res.design
    F, G = ([x.objectives[k] for k in OBJECTIVES] for x in (d, ga_design))
    assert not rank_partitioning_better(G, F, ga_design.penalty, d.penalty)
    if fb["chosen"]:
        assert np.array_equal(d.x, ga_design.x) and res.log[-1]["stage"] == "fallback"
    # off: the need is recorded, nothing runs, the best run's design is the result
    off = design_robot(TASK, seed=3, workers=1, budget=_small(fallback_gen=0))
    assert off.provenance["fallback"] == {"needed": True, "ran": False}
    assert np.array_equal(off.design.x, off.runs[off.provenance["best_run"] - 1].x)


def test_needs_fallback_by_hand():
    F = np.array([0.0, 6.0, 25.0, 2.0, 196.0])
    assert not needs_fallback(F, 0.0, True)
    assert needs_fallback(F, 0.0, False) and needs_fallback(F, 0.5, True)
    assert needs_fallback(np.array([0.2, 6.0, 25.0, 2.0, 196.0]), 0.0, True)


def test_run_shares_by_hand():
    b = SearchBudget(runs=6, work=2.6)
    unit = GA_RUN_DESIGNS * (2 + GA_OVERHEAD)
    assert ga_run_work(2) == unit
    assert b.run_shares(2, fallback=False) == (int(2.6 / 6 * unit), int(2.6 / 6 * unit))
    # with the GA: the four later runs share 2.6 − 1 − 2 · 2.6 / 6 GA runs
    first, later = b.run_shares(2, fallback=True)
    assert first == int(2.6 / 6 * unit)
    assert later == int((2.6 - 1.0 - 2 * 2.6 / 6) / 4 * unit)
    assert SearchBudget(work=0.0).run_shares(2, fallback=True) == (None, None)
    # never less than a twentieth of a GA run each
    assert SearchBudget(work=1.0).run_shares(2, True)[1] == int(0.05 * unit)
    assert b.sample_cap(None, 2) is None
    assert b.sample_cap(10**7, 2) == 10**7 // (4 * 24 * 2)
    assert b.sample_cap(10, 2) == SamplerBudget().per_dim


@pytest.mark.parametrize("work", [1e-4])
def test_a_small_work_cap_stops_the_runs_early_and_deterministically(work):
    budget = _small(n_gen=12, refine_gen=12, refine_patience=12, work=work, fallback_gen=0)
    task = random_task(5, targets=2, links=6)
    a = design_robot(task, seed=1, workers=1, budget=budget)
    b = design_robot(task, seed=1, workers=1, budget=budget)
    assert np.array_equal(a.design.x, b.design.x)
    share = budget.run_shares(task.n_targets, False)[0]
    for run in a.runs:
        lengths = [r for r in run.log if r["stage"] == "lengths"]
        assert len(lengths) < 12  # stopped by the cap, not by its generations
        assert run.configurations + 0.5 * run.landings >= 0.75 * share
    uncapped = design_robot(task, seed=1, workers=1, budget=_small(
        n_gen=12, refine_gen=12, refine_patience=12, work=0.0, fallback_gen=0))
    assert all(len([r for r in run.log if r["stage"] == "lengths"]) == 12
               for run in uncapped.runs)
