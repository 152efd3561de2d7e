"""All four algorithms on all three paper tasks through minimize, verbose and logged."""

from __future__ import annotations

import pytest
from pymoo.optimize import minimize

from pymoo_sgr import BBBC, DE, GA, PSO, ConvergenceCallback, SGRProblem, paper_task


@pytest.mark.parametrize("k", [1, 2, 3])
@pytest.mark.parametrize("make", [GA, PSO, DE, BBBC], ids=["GA", "PSO", "DE", "BBBC"])
def test_runs_verbose_with_log(make, k, capsys, tmp_path):
    problem = SGRProblem(paper_task(k))
    log = ConvergenceCallback(path=tmp_path / "log.csv")
    res = minimize(problem, make(pop_size=20), ("n_gen", 4), seed=3, verbose=True,
                   callback=log)
    shown = capsys.readouterr().out
    assert "LtS" in shown and "feasible" in shown  # the SGR columns, not pymoo's default
    assert res.X.shape == (problem.n_var,) and res.F.shape == (5,)
    assert len(res.algorithm.callback.data["n_gen"]) == 4
    rows = (tmp_path / "log.csv").read_text().strip().splitlines()
    assert len(rows) == 1 + 4  # header + one row per generation
