"""``design_robot``: the search from a task to a finished Design, with its provenance."""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from pymoo_sgr.core.validation import limit, limit_hint
from pymoo_sgr.design import Design
from pymoo_sgr.model.objectives import COUNT_OBJECTIVES, OBJECTIVES
from pymoo_sgr.problem import SGRProblem
from pymoo_sgr.search.budget import (
    FALLBACK_SETTING,
    FIRST_RUNS,
    SearchBudget,
    SearchError,
    resolve_budget,
)
from pymoo_sgr.search.fallback import needs_fallback, run_fallback
from pymoo_sgr.search.log import search_log
from pymoo_sgr.search.parallel import run_all
from pymoo_sgr.search.progress import ProgressPrinter, ProgressTracker, SearchProgress
from pymoo_sgr.search.run import RunResult
from pymoo_sgr.survival.rank_partitioning import Ranking, scored
from pymoo_sgr.task import Task, resolve_task

#: The name of the search in provenance records and default folder names.
SEARCH_NAME = "search"
#: The log's ``stage`` of the fallback GA's design, when it is the result.
FALLBACK_STAGE = "fallback"


@dataclass(frozen=True)
class SearchResult:
    """The outcome of :func:`design_robot`.

    design: the best design (its ``meta`` holds the provenance too); provenance: what
    the search did (budget, seed, each run's seed, result and work, the winning run,
    workers and wall time); log: the search's log rows (see
    :mod:`pymoo_sgr.search.log`); runs: every run's result, in run order.
    """

    design: Design
    provenance: dict[str, Any]
    log: list[dict[str, Any]]
    runs: tuple[RunResult, ...]


def available_cores() -> int:
    """Cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _workers(workers: int | str, runs: int) -> int:
    if workers == "auto":
        return min(available_cores(), runs)
    if isinstance(workers, bool) or not isinstance(workers, int | np.integer) or workers < 1:
        raise SearchError(f"workers: expected an integer >= 1 or 'auto', got {workers!r}")
    if workers > limit("workers"):
        raise SearchError(f"workers: expected at most {limit('workers')}, got {workers!r} "
                          f"({limit_hint('workers')})")
    return min(int(workers), runs)


def _progress(progress: bool | Callable[[SearchProgress], Any] | None
              ) -> Callable[[SearchProgress], Any] | None:
    if progress is None or progress is False:
        return None
    if progress is True:
        return ProgressPrinter()
    if callable(progress):
        return progress
    raise SearchError(f"progress: expected None, True/False or a callable, got {progress!r}")


def best_run(runs: list[RunResult] | tuple[RunResult, ...], ranking: Ranking | None = None
             ) -> int:
    """Index of the best run by Rank Partitioning (the first of equals)."""
    return (ranking or Ranking()).best(None, scored([r.F for r in runs],
                                                    [r.penalty for r in runs]))


def design_robot(task: Task | str, seed: int = 1, workers: int | str = "auto",
                 budget: str | SearchBudget = "default",
                 progress: bool | Callable[[SearchProgress], Any] | None = None,
                 robust: Any = None) -> SearchResult:
    """Design a robot for ``task`` with the package's strongest search.

    The search runs ``budget.runs`` independent runs and returns the best design by Rank
    Partitioning. Each run searches the link lengths with the paper's GA, where every
    length vector is scored by the best design found for it — each target gets the
    configuration that reaches its orientation segment with the fewest links (joint
    angles sampled toward the joint bounds, the last joint turned so that the node lands
    exactly on the segment) — and then refines its best design target by target and in
    its lengths (see docs/search.md).

    Args:
        task: a Task, a task file or ``"paper:1|2|3"``.
        seed: an integer >= 0. Each run's seed derives from it (numpy's SeedSequence), so
            the design depends on the seed and the budget only — not on ``workers`` or
            on timing.
        workers: processes to run on: an integer or ``"auto"`` (one per core, at most one
            per run).
        budget: ``"default"``, ``"tiny"`` (a quick trial) or a :class:`SearchBudget`.
        progress: None/False (quiet), True (pymoo's progress bar on stderr; a line every
            tenth of the work when stderr is not a terminal) or a callable
            receiving :class:`SearchProgress` snapshots.
        robust: None/False (the plain search), True or a mapping (sigma_length cm,
            sigma_angle deg, p_no_collision, samples) for a design that keeps clear of
            the obstacles when built with those errors (:mod:`pymoo_sgr.search.robust`).

    Returns:
        :class:`SearchResult`: ``.design`` (a :class:`~pymoo_sgr.Design`, provenance in
        its ``meta``), ``.provenance``, ``.log``, ``.runs``.
    """
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise SearchError(f"seed: expected an integer >= 0, got {seed!r}")
    budget = resolve_budget(budget)
    n_workers = _workers(workers, budget.runs)
    show = _progress(progress)
    task = resolve_task(task)
    problem = SGRProblem(task)  # validates the task before any work
    if robust is not None and robust is not False:
        from pymoo_sgr.search.robust import resolve_robust, robust_search

        return robust_search(task, resolve_robust(robust, task), seed, design_robot,
                             workers=workers, budget=budget, progress=progress)
    root = np.random.SeedSequence(int(seed))
    seeds = [np.random.SeedSequence(root.entropy, spawn_key=(i,)) for i in range(budget.runs)]
    tracker = None if show is None else ProgressTracker(budget.runs, budget.steps, show)

    def on_report(index: int, stage: str, step: int, F: np.ndarray, pen: float) -> None:
        if tracker is not None:
            tracker.report(index, stage, step, F, pen)
            if step >= budget.steps:
                tracker.finished(index)

    t0 = time.perf_counter()
    first = dict(enumerate(seeds[:FIRST_RUNS]))
    later = {i: s for i, s in enumerate(seeds) if i >= FIRST_RUNS}
    share, _ = budget.run_shares(task.n_targets, fallback=False)
    runs = run_all(task, first, budget, n_workers, on_report, share)
    lead = runs[best_run(runs)]
    needed = needs_fallback(lead.F, lead.penalty, bool(problem.decode(lead.x).feasible))
    fallback: dict[str, Any] = {"needed": needed, "ran": needed and budget.fallback_gen > 0}
    _, share = budget.run_shares(task.n_targets, fallback=fallback["ran"])
    if later:
        runs += run_all(task, later, budget, n_workers, on_report, share)
    win = best_run(runs)
    log = search_log(runs, task.n_targets)
    x = runs[win].x
    if fallback["ran"]:
        best = runs[win]
        fb = run_fallback(problem, int(seed), budget)
        chosen = bool(Ranking().better(None, scored(fb.F, fb.penalty),
                                       scored(best.F, best.penalty))[0])
        fallback.update({"setting_id": FALLBACK_SETTING, "pop_size": budget.fallback_pop,
                         "n_gen": budget.fallback_gen, "seed": int(seed),
                         "designs_evaluated": fb.designs,
                         "objectives": _objectives(fb.F, fb.penalty), "chosen": chosen})
        if chosen:
            x = fb.x
            last = log[-1] if log else {"n_gen": 0, "n_eval": 0}
            log.append({"n_gen": last["n_gen"] + 1, "n_eval": last["n_eval"] + fb.designs,
                        **{k: (int(round(v)) if k in COUNT_OBJECTIVES else float(v))
                           for k, v in zip(OBJECTIVES, fb.F, strict=True)},
                        "penalty": fb.penalty, "feasible": fb.penalty <= 0.0,
                        "stage": FALLBACK_STAGE, "run": 0})
    wall = time.perf_counter() - t0
    provenance = {
        "algorithm": SEARCH_NAME, "seed": int(seed), "budget": budget.to_dict(),
        "runs": [{"run": r.index + 1, "seed_spawn_key": [int(seed), r.index],
                  "after_lengths": _objectives(r.lengths_F, r.lengths_penalty),
                  "after_refine": _objectives(r.F, r.penalty),
                  "refine_improvements": r.improvements,
                  "configurations_evaluated": r.configurations,
                  "landings_attempted": r.landings} for r in runs],
        "best_run": win + 1, "fallback": fallback, "workers": n_workers,
        "wall_time_s": round(wall, 3),
    }
    design = problem.decode(x)
    design = replace(design, meta={**design.meta, **provenance})
    return SearchResult(design=design, provenance=provenance, log=log, runs=tuple(runs))


def _objectives(F: np.ndarray, penalty: float) -> dict[str, float]:
    return {**{k: float(v) for k, v in zip(OBJECTIVES, F, strict=True)},
            "penalty": float(penalty)}
