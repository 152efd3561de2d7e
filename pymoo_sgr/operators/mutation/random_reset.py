"""Whole-individual random mutation (the paper's "random" mutation)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray
from pymoo.core.mutation import Mutation
from pymoo.core.variable import get

from pymoo_sgr.operators.schedule import LinearDecay, OperatorSettingsError, operator_checks

ProbSchedule = Callable[[Any], float]


class RandomResetMutation(Mutation):
    """Replace a mutated individual by a new uniformly random one within the bounds.

    Args:
        prob: per-individual mutation probability: a number in [0, 1], ``"dynamic"``
            (the paper's schedule: :class:`~pymoo_sgr.operators.schedule.LinearDecay`
            from 1.0 to 0 over the run), or any callable ``algorithm -> probability``
            evaluated once per generation.

    The probability used last is kept in ``last_prob`` (None before the first call).
    """

    def __init__(self, prob: float | str | ProbSchedule = 0.2, **kwargs: Any) -> None:
        schedule: ProbSchedule | None = None
        if isinstance(prob, str):
            if prob != "dynamic":
                raise OperatorSettingsError(
                    f"prob must be a number, 'dynamic' or a callable, got {prob!r}"
                )
            schedule, p0 = LinearDecay(1.0, 0.0), 1.0
        elif callable(prob):
            schedule, p0 = prob, 1.0
        else:
            p0 = operator_checks().number("prob", prob, minimum=0.0, maximum=1.0)
        super().__init__(prob=p0, **kwargs)
        self.schedule = schedule
        self.last_prob: float | None = None

    def do(
        self,
        problem: Any,
        pop: Any,
        inplace: bool = True,
        *args: Any,
        random_state: Any = None,
        algorithm: Any = None,
        **kwargs: Any,
    ) -> Any:
        if self.schedule is not None:
            p = float(self.schedule(algorithm))
            if not (0.0 <= p <= 1.0):
                raise OperatorSettingsError(f"schedule returned a probability {p} not in [0, 1]")
            self.prob.set(p)
        self.last_prob = float(get(self.prob))
        return super().do(
            problem, pop, inplace, *args, random_state=random_state, algorithm=algorithm, **kwargs
        )

    def _do(
        self, problem: Any, X: NDArray, *args: Any, random_state: Any = None, **kwargs: Any
    ) -> NDArray:
        if not problem.has_bounds():
            raise OperatorSettingsError("random mutation needs a problem with bounds xl, xu")
        xl, xu = problem.bounds()
        return xl + (xu - xl) * random_state.random(np.shape(X))
