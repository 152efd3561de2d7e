"""Progress of a running search, for people: the share of the work done and the best
design so far. Nothing here changes what the search does."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TextIO

import numpy as np
from pymoo.util.display.progress import ProgressBar

from pymoo_sgr.model.objectives import OBJECTIVES
from pymoo_sgr.survival.rank_partitioning import Ranking, scored


@dataclass(frozen=True)
class SearchProgress:
    """A snapshot: ``done`` of ``total`` steps (over all runs), the runs finished, the
    best design reported so far (F (5,) and penalty; None before the first report) and
    the seconds elapsed."""

    done: int
    total: int
    runs_done: int
    runs: int
    best_F: np.ndarray | None
    best_penalty: float | None
    elapsed: float

    @property
    def fraction(self) -> float:
        return self.done / self.total if self.total else 1.0


class ProgressTracker:
    """Collects the runs' reports and passes a :class:`SearchProgress` to ``callback``."""

    def __init__(self, runs: int, steps_per_run: int,
                 callback: Callable[[SearchProgress], Any]) -> None:
        self.runs, self.steps = runs, steps_per_run
        self.callback = callback
        self._step = [0] * runs
        self._finished: set[int] = set()
        self._best: tuple[np.ndarray, float] | None = None
        self._ranking = Ranking()
        self._t0 = time.perf_counter()
        self._shown: tuple | None = None

    def report(self, index: int, stage: str, step: int, F: np.ndarray, pen: float) -> None:
        self._step[index] = max(self._step[index], step)
        if self._best is None or self._better(F, pen, *self._best):
            self._best = (np.asarray(F, float), float(pen))
        self._emit()

    def finished(self, index: int) -> None:
        """Run ``index`` is done (it may have stopped before its last step)."""
        self._finished.add(index)
        self._step[index] = self.steps
        self._emit()

    def _better(self, F: np.ndarray, pen: float, F0: np.ndarray, pen0: float) -> bool:
        return bool(self._ranking.better(None, scored(F, pen), scored(F0, pen0))[0])

    def _emit(self) -> None:
        best = self._best
        state = (sum(self._step), len(self._finished),
                 None if best is None else (tuple(best[0]), best[1]))
        if state == self._shown:
            return
        self._shown = state
        self.callback(SearchProgress(
            done=sum(self._step), total=self.runs * self.steps, runs_done=len(self._finished),
            runs=self.runs, best_F=None if best is None else best[0],
            best_penalty=None if best is None else best[1],
            elapsed=time.perf_counter() - self._t0))


class ProgressPrinter:
    """Progress on ``stream`` (stderr): share done, runs finished, the best design so far
    (IK, LtS, UND, LoS, LEN; feasible or not) and the time elapsed.

    ``bar``: True draws pymoo's progress bar (alive_progress, as ``minimize(...,
    progress=True)`` does) with the rest as its text; False prints a line every tenth of
    the work (for logs and CI); None (default) the bar on a terminal, else the lines.
    """

    def __init__(self, stream: TextIO | None = None, bar: bool | None = None) -> None:
        self.stream = stream or sys.stderr
        self.bar = bar
        self._bar: ProgressBar | None = None
        self._last_tenth = -1
        self._closed = False

    def __call__(self, p: SearchProgress) -> None:
        bar = self.bar
        if bar is None:
            bar = bool(getattr(self.stream, "isatty", lambda: False)())
        text = f"runs {p.runs_done}/{p.runs}{_best_text(p)}"
        final = p.done >= p.total and p.runs_done >= p.runs  # the last snapshot
        if self._closed:
            return
        if bar:
            if self._bar is None:
                self._bar = ProgressBar(title="search", file=self.stream)
            self._bar.obj.text = text
            self._bar.set(p.fraction)
            if final:
                self._bar.close()
                self._closed = True
            return
        tenth = int(p.fraction * 10)
        if tenth == self._last_tenth and not final:
            return
        self._closed = final
        self._last_tenth = tenth
        print(f"search: {100 * p.fraction:3.0f} %  {text}  {p.elapsed:.0f} s",
              file=self.stream, flush=True)


def _best_text(p: SearchProgress) -> str:
    """"  best IK / LtS / UND / LoS / LEN feasible" of a snapshot ("" before the first)."""
    if p.best_F is None:
        return ""
    best = "  best " + " / ".join(
        f"{v:.3f}" if k == "IK" else f"{v:.2f}" if k == "LEN" else f"{v:.0f}"
        for k, v in zip(OBJECTIVES, p.best_F, strict=True))
    return best + (" feasible" if (p.best_penalty or 0.0) <= 0.0 else " infeasible")
