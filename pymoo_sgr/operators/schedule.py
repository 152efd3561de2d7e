"""Generation-dependent parameter schedules (the paper's dynamic mutation probability)."""

from __future__ import annotations

import math
from typing import Any

from pymoo.core.termination import Termination
from pymoo.termination.max_eval import MaximumFunctionCallTermination
from pymoo.termination.max_gen import MaximumGenerationTermination

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.validation import Problems


class OperatorSettingsError(SGRError, ValueError):
    """Bad operator or schedule argument, or a schedule that cannot know the run length."""


def operator_checks() -> Problems:
    """The operators' option checks: the first problem raises an OperatorSettingsError
    naming the option (a bool or a string is not a number: ``float(True)`` is 1.0)."""
    return Problems(lambda probs: OperatorSettingsError(probs[0]), first=True)


def max_generations(algorithm: Any) -> int | None:
    """The run length in generations implied by ``algorithm.termination`` (None if unknown).

    Looks through the termination (and nested collections / default terminations) for
    a maximum number of generations or evaluations; evaluations are converted with the
    algorithm's ``pop_size`` and ``n_offsprings``. The smallest bound wins.
    """
    found: list[float] = []
    seen: set[int] = set()

    def walk(t: Any) -> None:
        if id(t) in seen:
            return
        seen.add(id(t))
        if isinstance(t, MaximumGenerationTermination) and t.n_max_gen is not None:
            found.append(float(t.n_max_gen))
        elif isinstance(t, MaximumFunctionCallTermination) and t.n_max_evals is not None:
            pop_size = getattr(algorithm, "pop_size", None)
            n_off = getattr(algorithm, "n_offsprings", None) or pop_size
            if pop_size and math.isfinite(t.n_max_evals):
                found.append(1 + math.ceil(max(0.0, t.n_max_evals - pop_size) / n_off))
        if isinstance(t, Termination):
            for v in vars(t).values():
                for u in v if isinstance(v, list | tuple) else (v,):
                    if isinstance(u, Termination):
                        walk(u)

    walk(getattr(algorithm, "termination", None))
    finite = [f for f in found if math.isfinite(f)]
    return int(min(finite)) if finite else None


class LinearDecay:
    """A value that falls linearly from ``start`` to ``stop`` over the offspring generations.

    The paper's dynamic mutation probability: 1.0 for the first offspring
    generation, then lower by (start − stop)/G each generation, never below ``stop``,
    where G is the number of offspring generations (pymoo's ``n_max_gen − 1``: pymoo's
    generation 1 is the initial population). With G generations the last one gets
    start − (G − 1)/G·(start − stop), as in the original. The run length comes from
    ``n_max_gen`` if given, else from the algorithm's termination.
    """

    def __init__(self, start: float = 1.0, stop: float = 0.0, n_max_gen: int | None = None):
        for name, v in (("start", start), ("stop", stop)):
            if not (0.0 <= v <= 1.0):
                raise OperatorSettingsError(f"{name} must be in [0, 1], got {v}")
        if n_max_gen is not None and (int(n_max_gen) != n_max_gen or n_max_gen < 1):
            raise OperatorSettingsError(f"n_max_gen must be a positive integer, got {n_max_gen}")
        self.start, self.stop, self.n_max_gen = float(start), float(stop), n_max_gen

    def __call__(self, algorithm: Any) -> float:
        """The value for the offspring generation ``algorithm`` is about to create."""
        if algorithm is None:
            raise OperatorSettingsError("a schedule needs the algorithm (pass algorithm=...)")
        n_max = self.n_max_gen if self.n_max_gen is not None else max_generations(algorithm)
        if n_max is None:
            raise OperatorSettingsError(
                "cannot tell the run length: terminate on ('n_gen', G) or ('n_eval', E), "
                "or give the schedule n_max_gen"
            )
        n_off = max(1, n_max - 1)  # offspring generations
        k = max(0, (algorithm.n_gen or 2) - 2)  # 0 for the first offspring generation
        lo, hi = min(self.start, self.stop), max(self.start, self.stop)
        v = self.start - (self.start - self.stop) * k / n_off
        return float(min(hi, max(lo, v)))

    def __repr__(self) -> str:
        return f"LinearDecay(start={self.start}, stop={self.stop}, n_max_gen={self.n_max_gen})"
