"""The original implementation's own study runs, shipped with the package.

The authors' study of December 2024 (their MATLAB code) stored the best design of 1 400
runs per paper task at N = 500, G = 350 with the static penalty (R = 100) and Rank
Partitioning (0.5 / 5.0). ``reference/original_runs.csv`` keeps, per run, the five
objectives as the original computed them (IK before the penalty), the static penalty, the
algorithm label and the run's wall time on the authors' computers (built by
``tests/tools/build_original_runs.py``).
"""

from __future__ import annotations

import csv
import functools
import io
from importlib import resources
from typing import Any

from pymoo_sgr.study.data import OBJECTIVE_COLUMNS, StudyAnalysisError
from pymoo_sgr.task.paper import PAPER_TASK_IDS

__all__ = ["LABEL_NOTE", "ORIGINAL_N_GEN", "ORIGINAL_POP_SIZE", "original_runs"]

#: Population size and generations of the original's stored runs.
ORIGINAL_POP_SIZE = 500
ORIGINAL_N_GEN = 350
#: What the stored runs' algorithm labels are worth.
LABEL_NOTE = ("The original's stored runs carry no algorithm name: GA is certain (it was "
              "the only elitist algorithm); PSO, DE and BBBC were inferred from the stored "
              "parameter indices and may be mislabelled.")
_FILE = "original_runs.csv"


@functools.cache
def _table() -> tuple[dict[str, Any], ...]:
    text = resources.files(__package__).joinpath("reference", _FILE).read_text(
        encoding="utf-8")
    rows = []
    for r in csv.DictReader(io.StringIO(text)):
        row: dict[str, Any] = {"task": int(r["task"]), "index": int(r["index"]),
                               "algorithm": r["algorithm"]}
        for c in (*OBJECTIVE_COLUMNS, "penalty", "runtime_s"):
            row[c] = float(r[c])
        row["feasible"] = row["penalty"] == 0.0
        rows.append(row)
    return tuple(rows)


def original_runs(task: int) -> list[dict[str, Any]]:
    """The original's stored runs of paper task ``task`` (1, 2 or 3), in stored order.

    One dict per run: task, index (0-based position in the original's file), algorithm
    (GA, PSO, DE or BBBC — see :data:`LABEL_NOTE`), IK (cm, before the penalty), LtS,
    UND (%), LoS, LEN (cm), penalty (R·Σ terms, 0 = feasible), feasible, runtime_s.
    """
    if isinstance(task, bool) or task not in PAPER_TASK_IDS:
        raise StudyAnalysisError(f"task: the original's stored runs exist for the paper "
                                 f"tasks {list(PAPER_TASK_IDS)}, got {task!r}")
    return [dict(r) for r in _table() if r["task"] == task]
