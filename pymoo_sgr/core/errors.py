"""Exceptions raised by pymoo_sgr."""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["SGRError", "TaskError"]


class SGRError(Exception):
    """Base class of every exception the package raises on purpose."""


class TaskError(SGRError, ValueError):
    """An invalid task (or task file): every problem found, one per line.

    Attributes:
        problems: the individual problems, each ``"<field path>: <what is wrong>"``,
            e.g. ``"targets[1].position: expected 3 finite numbers, got [1, nan, 2]"``.
        source: the file (or other origin) the task came from, if any.
    """

    def __init__(self, problems: str | Iterable[str], source: str | None = None) -> None:
        self.problems: list[str] = [problems] if isinstance(problems, str) else list(problems)
        self.source = source
        where = f"invalid task file {source!r}" if source else "invalid task"
        n = len(self.problems)
        head = f"{where} ({n} problem{'s' if n != 1 else ''}):"
        super().__init__("\n  ".join([head, *self.problems]))

    def __reduce__(self):  # keep problems/source when pickled (e.g. by Dask workers)
        return (type(self), (self.problems, self.source))
