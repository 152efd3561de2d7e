"""Verbose output (``verbose=True``) for SGR runs: the best design's objectives."""

from __future__ import annotations

import math
from typing import Any

from pymoo.util.display.column import Column
from pymoo.util.display.output import Output

from pymoo_sgr.model.objective_registry import OBJECTIVE_REGISTRY
from pymoo_sgr.model.objectives import OBJECTIVES, objective_names
from pymoo_sgr.survival.rank_partitioning import current_best


def _column(name: str) -> tuple[str, int, str]:
    """(name, width, format) of an objective's column, as its registration says: counts
    as integers, IK to 1 µm (4 decimals of a cm), lengths (LEN, TRAVEL) to 0.01 cm."""
    o = OBJECTIVE_REGISTRY.get(name)
    if o is None:  # a problem's own objective that is not registered
        return name, max(9, len(name) + 2), "{:g}"
    return (name, *o.column())


class SGROutput(Output):
    """Columns n_gen, n_eval, IK, LtS, UND, LoS, LEN, feasible of the current best design
    (with the problem's extra objectives, TRAVEL or a plugin's, after LEN: the problem's
    objectives in order, formatted as registered).

    The best design is the algorithm's optimum when it is a single individual (as in
    :class:`pymoo_sgr.GA`), else the best of the population by the algorithm's ranking
    (:func:`~pymoo_sgr.survival.rank_partitioning.current_best`). IK is the raw
    objective (no penalty); ``feasible`` is CV <= 0.
    """

    def __init__(self) -> None:
        super().__init__()
        self.feasible = Column("feasible", width=8)
        self._set_objectives(OBJECTIVES)

    def _set_objectives(self, names: tuple[str, ...]) -> None:
        self._formats = tuple(_column(name) for name in names)
        self.obj = [Column(name, width=w) for name, w, _ in self._formats]
        self.columns = [self.n_gen, self.n_eval, *self.obj, self.feasible]

    def initialize(self, algorithm: Any) -> None:
        super().initialize(algorithm)
        self._set_objectives(objective_names(algorithm.problem))

    def update(self, algorithm: Any) -> None:
        super().update(algorithm)
        best = current_best(algorithm)
        F = best.F
        for col, (_, _, fmt), v in zip(self.obj, self._formats, F, strict=False):
            count = fmt == "{:d}" and math.isfinite(v)  # a NaN count shows as nan
            col.set(fmt.format(int(round(v))) if count else f"{float(v):g}" if fmt == "{:d}"
                    else fmt.format(float(v)))
        self.feasible.set("yes" if best.feas else "no")
