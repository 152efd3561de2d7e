"""The search's log: the best design the search holds after each of its steps.

A run's steps are the generations of its link-length search, then those of its
refinement. Step s of the search is step s of every run (the runs go side by side); its
row is the best, by Rank Partitioning, of the runs' best designs after s steps (a run
that stopped early keeps its last design). ``n_gen`` is the step, ``n_eval`` the designs
evaluated by then over all runs (configurations evaluated / targets), ``run`` the run that
holds the best. The columns are those of a paper run's log, so ``pymoo-sgr plot --log``
draws either.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

from pymoo_sgr.core.output_text import csv_cell
from pymoo_sgr.model.objectives import COUNT_OBJECTIVES, OBJECTIVES
from pymoo_sgr.search.run import RunResult
from pymoo_sgr.survival.rank_partitioning import Ranking, scored

#: The columns of log.csv, in order.
LOG_FIELDS = ("n_gen", "n_eval", *OBJECTIVES, "penalty", "feasible", "stage", "run")


def search_log(runs: list[RunResult], n_targets: int, problem: Any = None,
               ranking: Ranking | None = None) -> list[dict[str, Any]]:
    """The rows of the search's log (see the module docstring) from its runs."""
    ranking = ranking or Ranking()
    steps = max((r["step"] for run in runs for r in run.log), default=0)
    out = []
    for s in range(1, steps + 1):
        latest = []
        for run in runs:
            rows = [r for r in run.log if r["step"] <= s]
            if rows:
                latest.append((run.index, rows[-1]))
        if not latest:
            continue
        i = ranking.best(problem, scored([[r[k] for k in OBJECTIVES] for _, r in latest],
                                         [r["penalty"] for _, r in latest]))
        index, row = latest[i]
        out.append({
            "n_gen": s, "n_eval": int(sum(r["configurations"] for _, r in latest)
                                     // max(n_targets, 1)),
            **{k: (int(round(row[k])) if k in COUNT_OBJECTIVES else row[k]) for k in OBJECTIVES},
            "penalty": row["penalty"], "feasible": row["feasible"], "stage": row["stage"],
            "run": index + 1,
        })
    return out


def write_log(rows: list[dict[str, Any]], path: str | Path) -> Path:
    """Write the log rows as CSV (:data:`LOG_FIELDS`); returns the path."""
    path = Path(path)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(LOG_FIELDS)
        for r in rows:
            w.writerow([csv_cell(r[k]) for k in LOG_FIELDS])
    return path
