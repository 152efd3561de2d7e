"""Per-generation log of an SGR run (a pymoo Callback), for convergence plots."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from pymoo.core.callback import Callback
from pymoo.core.population import Population
from pymoo.core.variable import get

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.output_text import csv_cell
from pymoo_sgr.model.objective_registry import OBJECTIVE_REGISTRY
from pymoo_sgr.model.objectives import OBJECTIVES, objective_names
from pymoo_sgr.survival.rank_partitioning import (
    current_best,
    objective_matrix,
    ranking_of,
    static_penalty,
)


def log_fields(objectives: tuple[str, ...] = OBJECTIVES) -> tuple[str, ...]:
    """The recorded fields, in column order, of a problem with these objectives."""
    return ("n_gen", "n_eval", *objectives, "penalty", "feasible",
            "first_partition_size", "p_mut", "penalty_multiplier")


#: The recorded fields of a run on the paper's five objectives (with extra objectives,
#: TRAVEL or a plugin's: they follow LEN, see :func:`log_fields`).
FIELDS = log_fields()


class CallbackSettingsError(SGRError, ValueError):
    """Bad ConvergenceCallback argument."""


def _integer(name: str) -> bool:
    """The objective holds whole numbers (its registration says so)."""
    o = OBJECTIVE_REGISTRY.get(name)
    return o is not None and o.integer


def _mutation_prob(algorithm: Any) -> float:
    mutation = getattr(getattr(algorithm, "mating", None), "mutation", None)
    if mutation is None:
        return math.nan
    if hasattr(mutation, "last_prob"):
        return math.nan if mutation.last_prob is None else float(mutation.last_prob)
    try:
        return float(get(mutation.prob))
    except (AttributeError, TypeError, ValueError):
        return math.nan


class ConvergenceCallback(Callback):
    """Record the best design of every generation; optionally stream it to a file.

    Per generation: n_gen, n_eval, the best individual's IK, LtS, UND, LoS, LEN (raw; and the
    problem's extra objectives: TRAVEL, cm, a plugin's), its static penalty and feasibility,
    the size of the first IK partition of the population (by the algorithm's ranking: for
    PSO the personal bests), the mutation probability used for that generation's offspring
    (NaN when no mutation ran yet) and the adaptive-penalty factor (1 unless adaptive).

    Args:
        path: file to write while running (overwritten at the first generation); None
            keeps the data in memory only (``self.data``: field -> list).
        fmt: ``"csv"`` or ``"jsonl"`` (JSON lines); default from the suffix of ``path``
            (``.csv`` -> csv, else jsonl).

    Pass it to :func:`pymoo.optimize.minimize` (``callback=...``): minimize deep-copies
    the algorithm, so a callback given to the algorithm's constructor is copied too
    (find it in ``res.algorithm.callback``).
    """

    def __init__(self, path: str | Path | None = None, fmt: str | None = None) -> None:
        super().__init__()
        if fmt is None:
            fmt = "csv" if path is not None and str(path).lower().endswith(".csv") else "jsonl"
        if fmt not in ("csv", "jsonl"):
            raise CallbackSettingsError(f"fmt must be 'csv' or 'jsonl', got {fmt!r}")
        self.path = None if path is None else Path(path)
        self.fmt = fmt
        #: The fields recorded (:data:`FIELDS`; with the problem's extra objectives after
        #: LEN), set when the run starts.
        self.fields: tuple[str, ...] = FIELDS
        self.data = {k: [] for k in self.fields}

    def initialize(self, algorithm: Any) -> None:
        self.fields = log_fields(objective_names(algorithm.problem))
        self.data = {k: [] for k in self.fields}
        if self.path is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with self.path.open("w", newline="") as fh:
                if self.fmt == "csv":
                    csv.writer(fh).writerow(self.fields)

    def record(self, algorithm: Any) -> dict[str, Any]:
        """The row for the current generation (without storing it)."""
        problem, pop = algorithm.problem, algorithm.pop
        ranking = ranking_of(algorithm)
        best = current_best(algorithm)
        one = Population.create(best)
        F = np.asarray(objective_matrix(problem, one)[0], dtype=float)
        pen = float(static_penalty(problem, one)[0])
        first = ranking.first_partition_size(problem, pop)
        mult = ranking.multiplier
        names = objective_names(problem)
        values = [float(v) for v in F[:len(names)]]
        values += [math.nan] * (len(names) - len(values))  # a problem with fewer
        obj = [int(round(v)) if _integer(name) and math.isfinite(v) else v
               for name, v in zip(names, values, strict=True)]
        row = dict(zip(log_fields(names), [
            int(algorithm.n_gen), int(algorithm.evaluator.n_eval), *obj, pen,
            bool(best.feas) and pen <= 0.0, int(first), _mutation_prob(algorithm), float(mult),
        ], strict=True))
        return row

    def notify(self, algorithm: Any) -> None:
        row = self.record(algorithm)
        for k, v in row.items():
            self.data[k].append(v)
        if self.path is not None:
            with self.path.open("a", newline="") as fh:
                if self.fmt == "csv":
                    csv.writer(fh).writerow([csv_cell(row[k]) for k in self.fields])
                else:
                    clean = {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                             for k, v in row.items()}
                    fh.write(json.dumps(clean) + "\n")

    def arrays(self) -> dict[str, np.ndarray]:
        """The recorded data as numpy arrays (field -> array over generations)."""
        return {k: np.asarray(v) for k, v in self.data.items()}
