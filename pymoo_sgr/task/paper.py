"""The three tasks of the paper (arXiv 2501.00368), shipped as package data.

The files ``data/paper_task_{1,2,3}.yaml`` hold exactly the geometry of the authors'
implementation, including each target's ``segment_end``, bit-exact.
"""

from __future__ import annotations

import functools
import os
import re
from importlib import resources
from pathlib import Path

from ..core.errors import TaskError
from .io import load_task, loads_task
from .model import Task
from .schema import validate_task

__all__ = ["PAPER_TASK_IDS", "is_paper_spec", "paper_task", "paper_task_id", "paper_tasks",
           "resolve_task"]

#: The paper's task numbers.
PAPER_TASK_IDS: tuple[int, ...] = (1, 2, 3)
#: How a paper task is named: "paper:K" (spaces allowed around the colon) or
#: "paper-task-K", any case; ``paper_task`` also takes the bare number.
_PAPER_NAME = r"(?:paper\s*:\s*|paper-task-)"
_PAPER_PREFIX = re.compile(r"^\s*" + _PAPER_NAME, re.IGNORECASE)
_PAPER_KEY = re.compile(r"^\s*" + _PAPER_NAME + r"?(\d+)\s*$", re.IGNORECASE)


def is_paper_spec(spec: object) -> bool:
    """Does ``spec`` name a paper task ("paper:K" or "paper-task-K", K not checked)?"""
    return isinstance(spec, str) and _PAPER_PREFIX.match(spec) is not None


def paper_task_id(k: int | str) -> int:
    """The number of paper task ``k`` (1, 2, 3, "1", "paper:1", "paper-task-1"); a
    TaskError naming what is accepted otherwise."""
    m = _PAPER_KEY.match(k) if isinstance(k, str) else None
    num = int(m.group(1)) if m else k
    if isinstance(num, bool) or num not in PAPER_TASK_IDS:
        raise TaskError([f"paper task: expected one of {list(PAPER_TASK_IDS)} "
                         f"(or 'paper:1'..'paper:3'), got {k!r}"])
    return int(num)


@functools.cache
def _load(k: int) -> Task:
    name = f"paper_task_{k}.yaml"
    text = resources.files(__package__).joinpath("data", name).read_text(encoding="utf-8")
    return loads_task(text, "yaml", source=f"pymoo_sgr/task/data/{name}")


def paper_task(k: int | str) -> Task:
    """Task ``k`` of the paper (1, 2 or 3); also accepts "1", "paper:1", "paper-task-1".

    Task 1: two targets on pillars, three more pillars. Task 2: four targets on a desk,
    four pillars. Task 3: eight targets on eight pillars behind a wall of eight pillars.
    """
    return _load(paper_task_id(k))


def paper_tasks() -> tuple[Task, ...]:
    """All the paper's tasks, in order."""
    return tuple(paper_task(k) for k in PAPER_TASK_IDS)


def resolve_task(spec: str | os.PathLike[str] | Task) -> Task:
    """A task from a spec: a :class:`Task` (validated), "paper:K", or a task file path."""
    if isinstance(spec, Task):
        return validate_task(spec)
    if is_paper_spec(spec):
        return paper_task(spec)
    if isinstance(spec, (str, os.PathLike)):
        if not Path(spec).exists():
            raise TaskError([f"no such task file (task specs are 'paper:1'..'paper:3' or a "
                             f".yaml/.json path): {os.fspath(spec)!r}"], source=os.fspath(spec))
        return load_task(spec)
    raise TaskError([f"task: expected a Task, 'paper:K' or a file path, got {spec!r}"])
