"""What ``pymoo-sgr optimize`` shows while it runs, all through pymoo's own display: its
progress bar (alive_progress) on a terminal, otherwise the verbose table's row every so
many generations, or that table every generation on request."""

from __future__ import annotations

import sys
from typing import Any, TextIO

from pymoo.util.display.display import Display
from pymoo.util.display.progress import ProgressBar

#: ``--display`` choices; ``auto``: ``progress`` on a terminal, else ``lines``.
DISPLAYS = ("auto", "progress", "lines", "table", "none")
#: ``lines`` prints about this many rows over a run (and always the last generation).
LINES_PER_RUN = 10


class EveryKDisplay(Display):
    """pymoo's verbose Display (the algorithm's Output: header once, one row per call),
    printing only generation 1, every ``every``-th generation and the last one."""

    def __init__(self, output: Any, every: int) -> None:
        super().__init__(output, verbose=True)
        self.every = max(1, int(every))

    def update(self, algorithm: Any, **kwargs: Any) -> None:
        g = algorithm.n_gen
        if g == 1 or g % self.every == 0 or algorithm.termination.has_terminated():
            super().update(algorithm, **kwargs)


class BarDisplay(Display):
    """pymoo's Display with pymoo's progress bar (what ``progress=True`` gives), started at
    the first generation and drawn on ``stream`` (alive_progress would otherwise draw on
    the stdout it found when it was imported)."""

    def __init__(self, output: Any, stream: TextIO) -> None:
        super().__init__(output)
        self.progress = ProgressBar(start=False, file=stream)

    def update(self, algorithm: Any, **kwargs: Any) -> None:
        self.progress.start()
        super().update(algorithm, **kwargs)


def minimize_options(display: str, algorithm: Any, n_gen: int,
                     stream: TextIO | None = None) -> dict[str, Any]:
    """Keywords for :func:`pymoo.optimize.minimize` that show the run as ``display`` says
    (``auto`` looks at whether ``stream``, default stdout, is a terminal)."""
    if display == "auto":
        stream = sys.stdout if stream is None else stream
        display = "progress" if stream.isatty() else "lines"
    if display == "progress":
        return {"display": BarDisplay(algorithm.output, sys.stdout if stream is None
                                      else stream)}
    if display == "table":
        return {"verbose": True}
    if display == "lines":
        return {"display": EveryKDisplay(algorithm.output, -(-n_gen // LINES_PER_RUN))}
    return {}
