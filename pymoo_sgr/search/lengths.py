"""The link-length search's problem: link lengths in, the best design found for them out.

:class:`LinkLengthProblem` is a pymoo Problem over the n link lengths alone. Evaluating a
length vector runs the inner solve (:class:`~pymoo_sgr.search.sampler.ReachSampler`):
each target gets its best configuration for those lengths, and the assembled design's
objectives, constraints and static penalty become the length vector's. Any pymoo_sgr
algorithm then searches the lengths under Rank Partitioning, as it would the whole
genotype; the assembled design travels with each individual as ``sgr_x``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.core.problem import Problem

from pymoo_sgr.model.objectives import OBJECTIVES
from pymoo_sgr.search.sampler import ReachSampler
from pymoo_sgr.survival.rank_partitioning import PENALTY_KEY

#: Key of the assembled design (the full problem's x) on each individual.
DESIGN_KEY = "sgr_x"


class LinkLengthProblem(Problem):
    """The design problem seen through its link lengths (see the module docstring).

    x = (l_1..l_n) in cm within the task's length bounds; F, G and ``sgr_penalty`` are
    those of the assembled design, ``sgr_x`` the design itself (the full problem's x).
    """

    def __init__(self, sampler: ReachSampler, **kwargs: Any) -> None:
        self.sampler = sampler
        full = sampler.split.problem
        lo, hi = full.task.length_bounds
        super().__init__(n_var=full.n_links, n_obj=len(OBJECTIVES),
                         n_ieq_constr=full.n_ieq_constr, xl=lo, xu=hi, vtype=float,
                         **kwargs)

    @property
    def full(self) -> Any:
        """The SGRProblem of the whole task."""
        return self.sampler.split.problem

    def _evaluate(self, x: np.ndarray, out: dict, *args: Any, **kwargs: Any) -> None:
        designs = np.stack([self.sampler.solve(row) for row in np.atleast_2d(x)])
        ev = self.full.evaluation(designs)
        self.sampler.configurations += designs.shape[0] * self.full.n_targets
        out["F"], out["G"], out[PENALTY_KEY] = ev.F, ev.G, ev.penalty
        out[DESIGN_KEY] = designs
