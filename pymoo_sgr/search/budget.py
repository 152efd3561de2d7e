"""How much work the search does: a fixed budget, never "as much as fits in T seconds"
(the result must not depend on timing)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from pymoo_sgr.errors import SGRError
from pymoo_sgr.validation import Problems, show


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
        """Every field checked, each bounded by the package's limits (``limits.py``: the
        same ceilings as a study's runs, a GA's population and generations), so that a
        slip such as ``runs=10**8`` is one error, not a search that never ends."""
        p = Problems(lambda probs: SearchError(probs[0]), first=True)
        s = self.samples
        if not isinstance(s, SamplerBudget):
            p.add("budget.samples", f"expected a SamplerBudget, got {show(s)}")
        else:
            for name, cap in (("per_dim", "samples"), ("cap", "samples"), ("span", "links")):
                p.integer(f"budget.samples.{name}", getattr(s, name), 1, cap)
        pm = p.number("budget.prob_mut", self.prob_mut, what="a probability in [0, 1]")
        if pm is not None and not 0.0 <= pm <= 1.0:
            p.add("budget.prob_mut", f"expected a probability in [0, 1], got {show(pm)}")
        for name, least, cap in (("runs", 1, "runs"), ("pop_size", 1, "pop_size"),
                                 ("n_gen", 1, "n_gen"), ("refine_gen", 0, "n_gen"),
                                 ("refine_patience", 1, "n_gen"),
                                 ("per_target", 1, "pop_size"),
                                 ("length_moves", 0, "pop_size")):
            p.integer(f"budget.{name}", getattr(self, name), least, cap)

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
