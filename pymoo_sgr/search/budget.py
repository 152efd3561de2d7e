"""How much work the search does: a fixed budget, never "as much as fits in T seconds"
(the result must not depend on timing)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from pymoo_sgr.errors import SGRError
from pymoo_sgr.validation import Problems, show


class SearchError(SGRError, ValueError):
    """A bad argument of the search (budget, seed, workers, progress)."""


#: Designs one paper GA run evaluates (N = G = 500: 500 + 499 × 500): the unit of the
#: search's work cap (:attr:`SearchBudget.work`).
GA_RUN_DESIGNS = 500 + 499 * 500

#: The paper's study setting the fallback GA runs (GA, α = 0.5, dynamic mutation).
FALLBACK_SETTING = 4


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
    work: a cap on the work of the runs together, as a multiple of one paper GA run's
        (:data:`GA_RUN_DESIGNS` designs, i.e. that many configurations per target):
        each run stops its length search at 3/4 of its share of configurations evaluated
        and its refinement at its share, and the inner solve draws at most
        :meth:`sample_cap` samples per node. Counted in evaluations, never in seconds,
        so the design depends on the seed only. 0: no cap.
    fallback_pop, fallback_gen: when the best design of the runs is infeasible or leaves
        a target off its segment (IK > 0), one run of the paper's GA (study setting 4:
        α = 0.5, dynamic mutation) on the whole problem with this population and these
        generations and the search's own seed; the better of the two designs by Rank
        Partitioning is the result. fallback_gen = 0: never.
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
    work: float = 1.6
    fallback_pop: int = 500
    fallback_gen: int = 500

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
        p.number("budget.work", self.work, minimum=0.0, maximum=1000.0)
        for name, least, cap in (("runs", 1, "runs"), ("pop_size", 1, "pop_size"),
                                 ("n_gen", 1, "n_gen"), ("refine_gen", 0, "n_gen"),
                                 ("refine_patience", 1, "n_gen"),
                                 ("per_target", 1, "pop_size"),
                                 ("length_moves", 0, "pop_size"),
                                 ("fallback_pop", 1, "pop_size"),
                                 ("fallback_gen", 0, "n_gen")):
            p.integer(f"budget.{name}", getattr(self, name), least, cap)

    @property
    def steps(self) -> int:
        """Steps of one run: the length search's generations, then the refinement's."""
        return self.n_gen + self.refine_gen

    def run_share(self, n_targets: int) -> int | None:
        """Configurations one run may evaluate (its share of :attr:`work`); None: no cap."""
        if self.work == 0.0:
            return None
        return int(self.work * GA_RUN_DESIGNS * n_targets / self.runs)

    def sample_cap(self) -> int | None:
        """At most this many samples per node in the inner solve (None: no cap beyond
        ``samples.cap``): the length search's first generation alone, trying two nodes
        per target, evaluates at most about its run's share."""
        share = self.run_share(1)
        if share is None:
            return None
        return max(self.samples.per_dim, share // (2 * self.pop_size))

    def to_dict(self) -> dict[str, Any]:
        """The budget as plain data (for provenance records)."""
        return asdict(self)


#: Named budgets: the default search, and a tiny one for tests and trials.
BUDGETS: dict[str, SearchBudget] = {
    "default": SearchBudget(),
    "tiny": SearchBudget(runs=2, pop_size=4, n_gen=2, samples=SamplerBudget(
        per_dim=16, cap=64, span=2), refine_gen=2, refine_patience=2, per_target=8,
        length_moves=4, fallback_gen=0),
}


def resolve_budget(budget: str | SearchBudget) -> SearchBudget:
    """A :class:`SearchBudget` from itself or from a name in :data:`BUDGETS`."""
    if isinstance(budget, SearchBudget):
        return budget
    if isinstance(budget, str) and budget in BUDGETS:
        return BUDGETS[budget]
    raise SearchError(f"budget: expected one of {', '.join(BUDGETS)} or a SearchBudget, "
                      f"got {budget!r}")
