"""Names the whole package shares, each written once: the algorithms, their order, and the
rule that turns a name into a file or folder name.

This module imports nothing of the package, so that every room can use it (plotting and
the study need the algorithms' names without importing the algorithms).
"""

from __future__ import annotations

import re
from collections.abc import Iterable

__all__ = ["ALGORITHM_NAMES", "SLUG_CHARS", "SLUG_RULE", "algorithm_order", "slug"]

#: The paper's algorithms, in the paper's order: ``pymoo_sgr.algorithms.registry`` registers
#: them under these names first (then plugins' algorithms follow), and reports list them
#: first (:func:`algorithm_order`).
ALGORITHM_NAMES: tuple[str, ...] = ("GA", "PSO", "DE", "BBBC")

#: What :func:`slug` makes: letters, digits, ``.``, ``_`` and ``-``, not starting with
#: one of the last three.
SLUG_RULE = r"^[A-Za-z0-9][A-Za-z0-9._-]*$"
#: The longest slug (a longer name is cut).
SLUG_CHARS = 120


def algorithm_order(names: Iterable[str]) -> list[str]:
    """The distinct names of ``names``: GA, PSO, DE, BBBC first, then the others in order
    of appearance."""
    seen = list(dict.fromkeys(names))
    return [a for a in ALGORITHM_NAMES if a in seen] + [a for a in seen
                                                       if a not in ALGORITHM_NAMES]


def slug(text: str, lower: bool = False) -> str:
    """A file-name-safe version of ``text``: every run of other characters becomes one
    ``-``, leading and trailing ``-._`` go ("paper task 1" → "paper-task-1"); "task" if
    nothing is left; at most :data:`SLUG_CHARS` characters (a file name must fit in 255
    bytes, with room for what the package adds). ``lower=True`` also lower-cases it."""
    s = re.sub(r"[^A-Za-z0-9._-]+", "-", text)[:SLUG_CHARS].strip("-._")
    s = s or "task"
    return s.lower() if lower else s

