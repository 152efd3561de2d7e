"""A dependency-free generation progress bar that also keeps the convergence log."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any

from pymoo_sgr.callbacks import ConvergenceCallback


class ProgressLog(ConvergenceCallback):
    """ConvergenceCallback (CSV at ``path``) plus a one-line progress bar on stderr:
    generation g/G, best IK (cm), feasibility, elapsed and estimated remaining time."""

    def __init__(self, path: str | Path | None, n_gen: int, width: int = 30) -> None:
        super().__init__(path, fmt="csv")
        self.n_gen, self.width = n_gen, width
        self._t0 = time.perf_counter()

    def initialize(self, algorithm: Any) -> None:
        super().initialize(algorithm)
        self._t0 = time.perf_counter()

    def notify(self, algorithm: Any) -> None:
        super().notify(algorithm)
        g = self.data["n_gen"][-1]
        done = min(g / self.n_gen, 1.0)
        elapsed = time.perf_counter() - self._t0
        eta = elapsed / done * (1 - done) if done > 0 else float("nan")
        bar = "#" * int(round(done * self.width))
        feas = "feasible" if self.data["feasible"][-1] else "infeasible"
        line = (f"\r[{bar:<{self.width}}] gen {g}/{self.n_gen}  IK {self.data['IK'][-1]:.4f} cm"
                f"  {feas}  {elapsed:.0f} s elapsed, ~{eta:.0f} s left ")
        end = "\n" if g >= self.n_gen else ""
        if sys.stderr.isatty() or end or g == 1 or g % max(1, self.n_gen // 10) == 0:
            print(line if sys.stderr.isatty() else line.lstrip("\r"), end=end if
                  sys.stderr.isatty() else "\n", file=sys.stderr, flush=True)
