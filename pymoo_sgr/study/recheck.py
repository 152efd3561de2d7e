"""The analysis trusts no stored number: each run record's x is evaluated again.

A record's F, G, penalty and feasibility are what the kernel gave for its x. A record
whose numbers x does not give (edited, forged, or made by an incompatible version) would
otherwise rank where its numbers say: :func:`recheck_records` evaluates the x of every
record of the study in batches (one :class:`~pymoo_sgr.problem.SGRProblem` per task, as
the runs used) and names the first record whose stored numbers differ (the record's own
checks, :class:`~pymoo_sgr.study.checks.RecordCheck`, have made sure its x is within the
task's bounds). ``study analyze`` and ``study compare`` run it before any work.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from typing import Any

import numpy as np

from pymoo_sgr.core.validation import show
from pymoo_sgr.model.objectives import OBJECTIVES
from pymoo_sgr.problem import SGRProblem
from pymoo_sgr.survival.rank_partitioning.penalty import PENALTY_KEY
from pymoo_sgr.task import task_from_dict

__all__ = ["recheck_records"]

#: Designs evaluated at once (bounds the work arrays: a few MB).
_BATCH = 4096
#: How close a stored number must be to the fresh one.
_RTOL = _ATOL = 1e-9


def _differs(stored: Any, fresh: float) -> bool:
    if stored is None:  # NaN is stored as null
        return not math.isnan(fresh)
    return not abs(float(stored) - fresh) <= _ATOL + _RTOL * abs(fresh)


def _where(rec: Mapping[str, Any]) -> str:
    return f"record {rec['task_slug']}/s{rec['setting_id']:03d}/r{rec['run']:03d}"


def recheck_records(manifest: Mapping[str, Any], records: Iterable[Mapping[str, Any]],
                    error: Callable[[str], Exception]) -> None:
    """Raise ``error(message)`` for the first ok record (of a task of the manifest) whose x
    does not give its stored F, G and penalty (feasibility is the penalty's being 0, a
    rule of the record's checks); the message names the record, the field and both
    values."""
    tasks = {t["slug"]: t for t in manifest["tasks"]}
    groups: dict[str, list[Mapping[str, Any]]] = {}
    for rec in records:
        if rec.get("status") == "ok" and rec.get("task_slug") in tasks:
            groups.setdefault(rec["task_slug"], []).append(rec)
    for slug, recs in groups.items():
        problem = SGRProblem(task_from_dict(tasks[slug]["task"]))
        for first in range(0, len(recs), _BATCH):
            _check_batch(problem, recs[first:first + _BATCH], error)


def _check_batch(problem: SGRProblem, recs: list[Mapping[str, Any]],
                 error: Callable[[str], Exception]) -> None:
    X = np.array([r["x"] for r in recs], dtype=float)  # in bounds: checked with the record
    F, G, pen = problem.evaluate(X, return_values_of=["F", "G", PENALTY_KEY])
    for i, rec in enumerate(recs):
        fresh = [*((f"F[{name}]", rec["F"][j], F[i, j]) for j, name in enumerate(OBJECTIVES)),
                 *((f"G[{j}]", g, G[i, j]) for j, g in enumerate(rec["G"])),
                 ("penalty", rec["penalty"], pen[i])]
        for name, stored, value in fresh:
            if _differs(stored, float(value)):
                raise error(f"{_where(rec)}: {name}: stored {show(stored)}, but evaluating its "
                            f"x gives {float(value):.6g}: its numbers are not its design's "
                            f"({_advice()})")


def _advice() -> str:
    return ("edited by hand or made by an incompatible version? delete the file and a "
            "resumed `pymoo-sgr study run` runs it again")
