"""How much work the search does: a fixed budget, never "as much as fits in T seconds"
(the result must not depend on timing)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields
from typing import Any

from pymoo_sgr.errors import SGRError


class SearchError(SGRError, ValueError):
    """A bad argument of the search (budget, seed, workers, progress)."""


@dataclass(frozen=True)
class SamplerBudget:
    """The inner solve's samples: per node ``per_dim`` × the number of free joint angles
    (at least ``per_dim``), at most ``cap``; at most ``span`` nodes tried per target."""

    per_dim: int = 400
    cap: int = 4000
    span: int = 4


@dataclass(frozen=True)
class SearchBudget:
    """The work of one search.

    runs: independent runs (each: a link-length search, then a refinement of its best
        design); the result is the best of them. Fixed, whatever the number of workers.
    pop_size, n_gen, prob_mut: the link-length search's GA (population of length
        vectors, generations, probability that an offspring is replaced by a random one).
    samples: the inner solve's samples per node (see :class:`SamplerBudget`).
    refine_gen: at most this many refinement generations; refine_patience: stop after
        this many without improvement. per_target, length_moves: proposals per
        refinement generation (per target; length vectors).
    """

    runs: int = 6
    pop_size: int = 24
    n_gen: int = 20
    prob_mut: float = 0.1
    samples: SamplerBudget = field(default_factory=SamplerBudget)
    refine_gen: int = 60
    refine_patience: int = 15
    per_target: int = 128
    length_moves: int = 64

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "samples":
                if not isinstance(v, SamplerBudget):
                    raise SearchError(f"budget.samples: expected a SamplerBudget, got {v!r}")
                for g in fields(v):
                    w = getattr(v, g.name)
                    if isinstance(w, bool) or not isinstance(w, int) or w < 1:
                        raise SearchError(f"budget.samples.{g.name}: expected an integer "
                                          f">= 1, got {w!r}")
            elif f.name == "prob_mut":
                if isinstance(v, bool) or not isinstance(v, int | float) or not 0 <= v <= 1:
                    raise SearchError(f"budget.prob_mut: expected a probability in [0, 1], "
                                      f"got {v!r}")
            else:
                least = 0 if f.name in ("refine_gen", "length_moves") else 1
                if isinstance(v, bool) or not isinstance(v, int) or v < least:
                    raise SearchError(f"budget.{f.name}: expected an integer >= {least}, "
                                      f"got {v!r}")

    @property
    def steps(self) -> int:
        """Steps of one run: the length search's generations, then the refinement's."""
        return self.n_gen + self.refine_gen

    def to_dict(self) -> dict[str, Any]:
        """The budget as plain data (for provenance records)."""
        return asdict(self)


#: Named budgets: the default search, and a tiny one for tests and trials.
BUDGETS: dict[str, SearchBudget] = {
    "default": SearchBudget(),
    "tiny": SearchBudget(runs=2, pop_size=4, n_gen=2, samples=SamplerBudget(
        per_dim=16, cap=64, span=2), refine_gen=2, refine_patience=2, per_target=8,
        length_moves=4),
}


def resolve_budget(budget: str | SearchBudget) -> SearchBudget:
    """A :class:`SearchBudget` from itself or from a name in :data:`BUDGETS`."""
    if isinstance(budget, SearchBudget):
        return budget
    if isinstance(budget, str) and budget in BUDGETS:
        return BUDGETS[budget]
    raise SearchError(f"budget: expected one of {', '.join(BUDGETS)} or a SearchBudget, "
                      f"got {budget!r}")
