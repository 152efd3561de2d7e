"""The examples run (with tiny budgets), so the README and docs cannot rot."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_quickstart_prints_a_design():
    run = subprocess.run(
        [sys.executable, str(EXAMPLES / "quickstart.py"), "--pop", "20", "--gen", "5",
         "--quiet", "--task", "2"],
        capture_output=True, text=True, timeout=300, check=True)
    assert "Design for paper-task-2" in run.stdout
    assert run.stdout.count("target ") == 4
    assert "links to manufacture" in run.stdout


def test_headline_snippet():
    from pymoo.optimize import minimize

    from pymoo_sgr import GA, RankPartitioning, SGRProblem, paper_task

    res = minimize(SGRProblem(paper_task(1)), GA(pop_size=20, survival=RankPartitioning()),
                   ("n_gen", 5), seed=1)
    assert res.X.shape == (96,) and res.F.shape == (5,)
