"""A dependency-free progress line for a study (on stderr).

``study: 123/8700 runs (1.4 %) | failed 0 | elapsed 0:12:03 | ETA 14:02:11``

On a terminal the line is redrawn in place; otherwise (a log file, CI) one line is
printed every 10 % of the study or every 30 s, whichever comes first, and at the end.
The ETA uses the rate of the runs finished in this session only.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress", "format_duration"]


def format_duration(seconds: float) -> str:
    """``H:MM:SS`` (days as ``Dd H:MM:SS``)."""
    s = max(0, int(round(seconds)))
    d, s = divmod(s, 86400)
    h, s = divmod(s, 3600)
    m, s = divmod(s, 60)
    return (f"{d}d " if d else "") + f"{h}:{m:02d}:{s:02d}"


class Progress:
    """Progress of ``total`` runs, ``done`` of them finished before this session.

    Args:
        total: runs in the study. done: runs already finished (not counted in the rate).
        stream: where to write (default ``sys.stderr``). enabled: False hides the progress
            line (messages are still printed).
        interval: seconds between lines when ``stream`` is not a terminal.
    """

    def __init__(self, total: int, done: int = 0, stream: TextIO | None = None,
                 enabled: bool = True, interval: float = 30.0) -> None:
        self.total, self.done0, self.done, self.failed = total, done, done, 0
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled
        self.interval = interval
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.start = time.monotonic()
        self._last_time = self.start
        self._last_decile = self._decile(done)
        self._width = 0
        self._last_counts: tuple[int, int] | None = None

    def _decile(self, done: int) -> int:
        return 10 * done // self.total if self.total else 10

    def line(self) -> str:
        """The current progress line."""
        elapsed = time.monotonic() - self.start
        pct = 100.0 * self.done / self.total if self.total else 100.0
        new = self.done - self.done0
        left = self.total - self.done - self.failed
        eta = format_duration(elapsed / new * left) if new and left > 0 else (
            "-" if left > 0 else "0:00:00")
        return (f"study: {self.done}/{self.total} runs ({pct:.1f} %) | failed {self.failed} | "
                f"elapsed {format_duration(elapsed)} | ETA {eta}")

    def _write(self, end: str = "") -> None:
        text = self.line()
        counts = (self.done, self.failed)
        if not self.tty and counts == self._last_counts:
            return
        self._last_counts = counts
        if self.tty:
            pad = max(0, self._width - len(text))
            self.stream.write("\r" + text + " " * pad + end)
            self._width = len(text)
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def update(self, done: int | None = None, failed: int | None = None) -> None:
        """Set the counts (runs finished, runs failed for good) and redraw if due."""
        if done is not None:
            self.done = done
        if failed is not None:
            self.failed = failed
        if not self.enabled:
            return
        now = time.monotonic()
        decile = self._decile(self.done + self.failed)
        if self.tty or decile > self._last_decile or now - self._last_time >= self.interval:
            self._last_decile, self._last_time = decile, now
            self._write()

    def message(self, text: str) -> None:
        """Print a message line (a note, a warning, a failed run) without garbling the
        progress line. Printed even when the progress line is disabled."""
        if self.tty and self._width:
            self.stream.write("\r" + " " * self._width + "\r")
            self._width = 0
        self.stream.write(text + "\n")
        self.stream.flush()

    def close(self) -> None:
        """Print the final line."""
        if not self.enabled:
            return
        self._write(end="\n" if self.tty else "")
        self._width = 0
