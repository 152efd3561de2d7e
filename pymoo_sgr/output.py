"""Verbose output (``verbose=True``) for SGR runs: the best design's objectives."""

from __future__ import annotations

from typing import Any

from pymoo.util.display.column import Column
from pymoo.util.display.output import Output

from pymoo_sgr.objectives import COUNT_OBJECTIVES, OBJECTIVES
from pymoo_sgr.survival.rank_partitioning import current_best


def _column(name: str) -> tuple[str, int, str]:
    """(name, width, format) of an objective's column: counts as integers, IK to 0.1 µm,
    lengths to 0.01 cm."""
    if name in COUNT_OBJECTIVES:
        return name, 5, "{:d}"
    return (name, 10, "{:.4f}") if name == "IK" else (name, 9, "{:.2f}")


#: The objectives' columns, in SGRProblem's order.
_OBJ_COLUMNS = tuple(_column(name) for name in OBJECTIVES)


class SGROutput(Output):
    """Columns n_gen, n_eval, IK, LtS, UND, LoS, LEN, feasible of the current best design.

    The best design is the algorithm's optimum when it is a single individual (as in
    :class:`pymoo_sgr.GA`), else the best of the population by the algorithm's ranking
    (:func:`~pymoo_sgr.survival.rank_partitioning.current_best`). IK is the raw
    objective (no penalty); ``feasible`` is CV <= 0.
    """

    def __init__(self) -> None:
        super().__init__()
        self.obj = [Column(name, width=w) for name, w, _ in _OBJ_COLUMNS]
        self.feasible = Column("feasible", width=8)
        self.columns += [*self.obj, self.feasible]

    def update(self, algorithm: Any) -> None:
        super().update(algorithm)
        best = current_best(algorithm)
        F = best.F
        for col, (_, _, fmt), v in zip(self.obj, _OBJ_COLUMNS, F, strict=False):
            col.set(fmt.format(int(round(v)) if fmt == "{:d}" else float(v)))
        self.feasible.set("yes" if best.feas else "no")
