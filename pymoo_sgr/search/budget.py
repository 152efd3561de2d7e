"""How much work the search does: a fixed budget, never "as much as fits in T seconds"
(the result must not depend on timing)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.validation import Problems, show


class SearchError(SGRError, ValueError):
    """A bad argument of the search (budget, seed, workers, progress)."""


#: Designs one paper GA run evaluates (N = G = 500: 500 + 499 × 500).
GA_RUN_DESIGNS = 500 + 499 * 500
#: The time of one paper GA run on a task of |t| targets, in the search's own work
#: (evaluations of one configuration, a landing counted as half of one) is about
#: GA_RUN_DESIGNS × (|t| + GA_OVERHEAD): pymoo's GA spends most of its time on the
#: population (selection, crossover, survival), whatever the number of targets
#: (measured on the paper's tasks and generated ones with 1-8 targets: 1.05-1.7 times
#: this; the least is used, so the cap errs on the side of less work).
GA_OVERHEAD = 15
#: The search's first runs, after which it decides whether the fallback GA runs.
FIRST_RUNS = 2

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
    work: a cap on the whole search's work, in paper GA runs (:func:`ga_run_work`;
        the fallback GA counts as one): each run gets a share of it, stops its length
        search at 3/4 of its share and its refinement at its share, and draws at most
        :meth:`sample_cap` samples per node. Counted in evaluations, never in seconds,
        so the design depends on the seed only. 0: no cap.
    fallback_pop, fallback_gen: when the best design of the first :data:`FIRST_RUNS`
        runs is infeasible or leaves a target off its segment (IK > 0), one run of the
        paper's GA (study setting 4: α = 0.5, dynamic mutation) on the whole problem with
        this population and these generations and the search's own seed, and the other
        runs share what is left of ``work``; the better of the best run's design and the
        GA's by Rank Partitioning is the result. fallback_gen = 0: never.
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
    work: float = 2.6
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

    def run_shares(self, n_targets: int, fallback: bool) -> tuple[int | None, int | None]:
        """The work (evaluations of one configuration) a run may do: (one of the first
        :data:`FIRST_RUNS` runs, one of the others), the others' when the fallback GA
        runs (``fallback``) or not; (None, None): no cap. Without the fallback every run
        has an equal share of :attr:`work`; with it the GA takes one paper GA run of
        it and the later runs share the rest (at least a twentieth of a GA run each)."""
        if self.work == 0.0:
            return None, None
        unit = ga_run_work(n_targets)
        first = self.work / self.runs
        later = first
        n_later = self.runs - min(FIRST_RUNS, self.runs)
        if fallback and n_later:
            later = max(self.work - 1.0 - first * (self.runs - n_later), 0.05 * n_later
                        ) / n_later
        return int(first * unit), int(later * unit)

    def sample_cap(self, share: int | None, n_targets: int) -> int | None:
        """At most this many samples per node in the inner solve of a run with ``share``
        (None: no cap beyond ``samples.cap``): the length search's first generation,
        trying two nodes per target, does at most about half its run's share."""
        if share is None:
            return None
        return max(self.samples.per_dim, share // (4 * self.pop_size * n_targets))

    def to_dict(self) -> dict[str, Any]:
        """The budget as plain data (for provenance records)."""
        return asdict(self)


def ga_run_work(n_targets: int) -> int:
    """One paper GA run's time in the search's work (see :data:`GA_OVERHEAD`)."""
    return GA_RUN_DESIGNS * (int(n_targets) + GA_OVERHEAD)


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
