"""Running the search's runs on worker processes, and collecting them in a fixed order.

Each run gets its own seed and budget up front, so the collected results — and the best
of them, chosen in run order — are the same with one worker or many. Workers are new
processes started with "spawn" (numba's threading layer is not fork-safe); each one
reports its progress through a queue, which only feeds the display.
"""

from __future__ import annotations

import multiprocessing
import queue as queue_module
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any

import numpy as np

from pymoo_sgr.search.budget import SearchBudget
from pymoo_sgr.search.run import RunResult, run_one
from pymoo_sgr.task import Task

#: on_report(run index, stage, step, F (5,), penalty), called in the calling process
OnReport = Callable[[int, str, int, np.ndarray, float], None]

_QUEUE: Any = None


def _init_worker(q: Any) -> None:
    global _QUEUE
    _QUEUE = q


def _report_to_queue(index: int, stage: str, step: int, F: np.ndarray, pen: float) -> None:
    _QUEUE.put((index, stage, step, np.asarray(F, float), float(pen)))


def _run_in_worker(task: Task, index: int, seed: np.random.SeedSequence,
                   budget: SearchBudget, share: int | None) -> RunResult:
    return run_one(task, index, seed, budget, _report_to_queue if _QUEUE is not None
                   else None, share)


def run_all(task: Task, seeds: dict[int, np.random.SeedSequence], budget: SearchBudget,
            workers: int, on_report: OnReport | None = None, share: int | None = None
            ) -> list[RunResult]:
    """Run the runs ``seeds`` (run index: its seed), each with at most ``share`` work, on
    ``workers`` processes (1: here, one after the other); the results in run order."""
    order = sorted(seeds)
    workers = min(workers, len(order))
    if workers <= 1:
        return [run_one(task, i, seeds[i], budget, on_report, share) for i in order]
    ctx = multiprocessing.get_context("spawn")
    q = ctx.Queue()
    results: dict[int, RunResult] = {}
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init_worker,
                             initargs=(q,)) as pool:
        pending: dict[Future, int] = {
            pool.submit(_run_in_worker, task, i, seeds[i], budget, share): i for i in order}
        try:
            while pending:
                done, _ = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
                _drain(q, on_report)
                for fut in done:
                    results[pending.pop(fut)] = fut.result()
            _drain(q, on_report)
        except BaseException:
            for fut in pending:
                fut.cancel()
            raise
    return [results[i] for i in order]


def _drain(q: Any, on_report: OnReport | None) -> None:
    while True:
        try:
            msg = q.get_nowait()
        except queue_module.Empty:
            return
        if on_report is not None:
            on_report(*msg)
