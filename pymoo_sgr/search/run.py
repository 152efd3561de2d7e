"""One run of the search: the link-length search, then the refinement of its best design.

:func:`run_one` is what a worker process executes; everything it returns is plain data,
and it depends only on the task, the budget and its seed (never on timing or on the
process it runs in).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pymoo.core.callback import Callback
from pymoo.core.termination import Termination
from pymoo.optimize import minimize

from pymoo_sgr.algorithms import GA
from pymoo_sgr.model.objectives import OBJECTIVES
from pymoo_sgr.problem import SGRProblem
from pymoo_sgr.search.budget import SearchBudget
from pymoo_sgr.search.lengths import DESIGN_KEY, LinkLengthProblem
from pymoo_sgr.search.refine import TargetwiseRefinement
from pymoo_sgr.search.sampler import ReachSampler
from pymoo_sgr.search.targets import TargetSplit
from pymoo_sgr.survival.rank_partitioning import PENALTY_KEY, Ranking
from pymoo_sgr.task import Task

#: The stages of a run, in order (the log's ``stage`` column).
STAGES = ("lengths", "refine")

#: report(run index, stage, step within the run, its best F (5,), its penalty)
Report = Callable[[int, str, int, np.ndarray, float], None]


def child_seed(seed: np.random.SeedSequence, j: int) -> np.random.SeedSequence:
    """The j-th child of ``seed``, without changing ``seed`` (SeedSequence.spawn counts)."""
    return np.random.SeedSequence(seed.entropy, spawn_key=(*seed.spawn_key, j))


def pymoo_seed(seed: np.random.SeedSequence) -> int:
    """An integer seed for :func:`pymoo.optimize.minimize`, drawn from ``seed``."""
    return int(seed.generate_state(1, dtype=np.uint32)[0])


@dataclass
class RunResult:
    """What one run found: its best design ``x`` with F (5,) and penalty, the design
    after the link-length search (``lengths_F``), the per-step log rows, the number of
    refinement generations that improved it, and the configurations it evaluated."""

    index: int
    x: np.ndarray
    F: np.ndarray
    penalty: float
    lengths_F: np.ndarray
    lengths_penalty: float
    log: list[dict[str, Any]] = field(default_factory=list)
    improvements: int = 0
    configurations: int = 0
    landings: int = 0


class WorkLimit(Termination):
    """Stop after ``n_max_gen`` generations, or once ``count()`` (the run's work in
    evaluations, :attr:`ReachSampler.work`) reaches ``cap`` (None: no cap): a budget in
    evaluations, never in time."""

    def __init__(self, n_max_gen: int, count: Callable[[], float], cap: int | None) -> None:
        super().__init__()
        self.n_max_gen, self.count, self.cap = n_max_gen, count, cap

    def _update(self, algorithm: Any) -> float:
        done = algorithm.n_gen / self.n_max_gen
        if self.cap is not None:
            done = max(done, self.count() / self.cap)
        return min(done, 1.0)


class RunLog(Callback):
    """The best design of a run after each generation of one of its stages."""

    def __init__(self, index: int, stage: str, offset: int, rows: list[dict[str, Any]],
                 count: Callable[[], int], report: Report | None) -> None:
        super().__init__()
        self.index, self.stage, self.offset = index, stage, offset
        self.rows, self.count, self.report = rows, count, report

    def notify(self, algorithm: Any) -> None:
        if self.stage == "refine" and algorithm.n_gen == 1:
            return  # the refinement's start is the length search's end
        best = algorithm.opt[0]
        F = np.asarray(best.F, float)
        pen = float(best.get(PENALTY_KEY))
        step = self.offset + int(algorithm.n_gen) - (1 if self.stage == "refine" else 0)
        self.rows.append({"step": step, "stage": self.stage, "configurations": self.count(),
                          **dict(zip(OBJECTIVES, F.tolist(), strict=True)), "penalty": pen,
                          "feasible": bool(best.feas)})
        if self.report is not None:
            self.report(self.index, self.stage, step, F, pen)


def run_one(task: Task, index: int, seed: np.random.SeedSequence, budget: SearchBudget,
            report: Report | None = None, share: int | None = None) -> RunResult:
    """Run ``index`` of a search on ``task`` with its own ``seed`` (see the module
    docstring), doing at most ``share`` work (evaluations of one configuration,
    :attr:`ReachSampler.work`; None: no cap)."""
    problem = SGRProblem(task)
    split = TargetSplit(problem)
    ranking = Ranking()
    sampler = ReachSampler(split, child_seed(seed, 0), budget.samples,
                           max_samples=budget.sample_cap(share, task.n_targets))
    rows: list[dict[str, Any]] = []

    def count() -> int:
        return sampler.configurations

    def work() -> float:
        return sampler.work

    outer = GA(pop_size=budget.pop_size, prob_mut=budget.prob_mut, ranking=ranking)
    lengths_cap = None if share is None else share * 3 // 4
    res = minimize(LinkLengthProblem(sampler), outer, WorkLimit(budget.n_gen, work,
                                                                lengths_cap),
                   seed=pymoo_seed(child_seed(seed, 1)),
                   callback=RunLog(index, "lengths", 0, rows, count, report))
    best = res.opt[0]
    x = np.asarray(best.get(DESIGN_KEY), float)
    lengths_F, lengths_pen = np.asarray(best.F, float), float(best.get(PENALTY_KEY))
    F, pen, improvements = lengths_F, lengths_pen, 0
    if budget.refine_gen > 0:
        refine = TargetwiseRefinement(x, sampler, per_target=budget.per_target,
                                      length_moves=budget.length_moves,
                                      patience=budget.refine_patience)
        log = RunLog(index, "refine", budget.n_gen, rows, count, report)
        res = minimize(problem, refine, WorkLimit(budget.refine_gen + 1, work, share),
                       seed=pymoo_seed(child_seed(seed, 2)), callback=log)
        best = res.opt[0]
        x, F, pen = np.asarray(best.X, float), np.asarray(best.F, float), \
            float(best.get(PENALTY_KEY))
        improvements = res.algorithm.improvements
    return RunResult(index=index, x=x, F=F, penalty=pen, lengths_F=lengths_F,
                     lengths_penalty=lengths_pen, log=rows, improvements=improvements,
                     configurations=count(), landings=sampler.landings)
