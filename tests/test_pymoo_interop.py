"""The package's pieces inside pymoo's own algorithms: GA and NSGA2 with the Rank
Partitioning survival, and picking one design from NSGA2's set."""

from __future__ import annotations

import numpy as np
import pytest
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.algorithms.soo.nonconvex.ga import GA as PymooGA
from pymoo.optimize import minimize

from pymoo_sgr import RankPartitioning, SGRProblem, paper_task, rank_partitioning
from pymoo_sgr.operators import RankTournamentSelection
from pymoo_sgr.survival.rank_partitioning import RankPartitioningError


def test_pymoos_ga_with_the_survival_stops_before_any_evaluation_saying_what_to_pass():
    problem = SGRProblem(paper_task(1))
    algorithm = PymooGA(pop_size=20, survival=RankPartitioning())
    with pytest.raises(RankPartitioningError) as info:
        minimize(problem, algorithm, ("n_gen", 5), seed=1, copy_algorithm=False)
    msg = str(info.value)
    assert "selection=RankTournamentSelection()" in msg and "pymoo_sgr.GA" in msg
    assert "\n" not in msg
    # the error came on entry to the first evaluation: nothing was evaluated
    assert algorithm.evaluator.n_eval == 0 and len(algorithm.pop) == 0


def test_pymoos_ga_with_the_rank_tournament_runs_rank_partitioning_end_to_end():
    problem = SGRProblem(paper_task(1))
    algorithm = PymooGA(pop_size=20, selection=RankTournamentSelection(),
                        survival=RankPartitioning())
    res = minimize(problem, algorithm, ("n_gen", 15), seed=1)
    pop = res.algorithm.pop
    # the survival ordered the population best-first by Rank Partitioning
    np.testing.assert_array_equal(pop.get("rank"), np.arange(len(pop)))
    order = rank_partitioning(pop.get("F"), penalty=pop.get("sgr_penalty"))
    np.testing.assert_array_equal(order, np.arange(len(pop)))


def test_nsga2_with_the_survival_runs_and_one_design_is_picked_from_its_set():
    problem = SGRProblem(paper_task(1))
    res = minimize(problem, NSGA2(pop_size=30, survival=RankPartitioning()), ("n_gen", 40),
                   seed=2)
    assert res.algorithm.evaluator.n_eval == 30 * 40
    pop = res.algorithm.pop
    assert np.all(pop.get("feas")), "the run is long enough that ties of rank matter"
    np.testing.assert_array_equal(pop.get("crowding"), -pop.get("rank").astype(float))
    F = np.atleast_2d(res.F)
    best = F[rank_partitioning(F)[0]]
    design = problem.decode(np.atleast_2d(res.X)[rank_partitioning(F)[0]])
    np.testing.assert_allclose(design.F, best)
    # what docs/pymoo.md says: NSGA2 reports its rank-0 individuals, and with the survival
    # the rank is Rank Partitioning's: one design, the best of the final population
    assert np.shape(res.X) == (1, problem.n_var) and len(res.opt) == 1
    np.testing.assert_array_equal(res.X[0], pop[0].X)
    assert pop.get("rank")[0] == 0 and np.all(pop.get("rank")[1:] > 0)
