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

from ..errors import TaskError
from .io import load_task, loads_task
from .model import Task
from .schema import validate_task

__all__ = ["PAPER_TASK_IDS", "paper_task", "paper_tasks", "resolve_task"]

#: The paper's task numbers.
PAPER_TASK_IDS: tuple[int, ...] = (1, 2, 3)
_PAPER_KEY = re.compile(r"^\s*(?:paper\s*:\s*|paper-task-)?(\d+)\s*$", re.IGNORECASE)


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
    m = _PAPER_KEY.match(k) if isinstance(k, str) else None
    num = int(m.group(1)) if m else k
    if isinstance(num, bool) or num not in PAPER_TASK_IDS:
        raise TaskError([f"paper task: expected one of {list(PAPER_TASK_IDS)} "
                         f"(or 'paper:1'..'paper:3'), got {k!r}"])
    return _load(int(num))


def paper_tasks() -> tuple[Task, ...]:
    """All the paper's tasks, in order."""
    return tuple(paper_task(k) for k in PAPER_TASK_IDS)


def resolve_task(spec: str | os.PathLike[str] | Task) -> Task:
    """A task from a spec: a :class:`Task` (validated), "paper:K", or a task file path."""
    if isinstance(spec, Task):
        return validate_task(spec)
    if isinstance(spec, str) and re.match(r"^\s*paper(?:\s*:|-task-)", spec, re.IGNORECASE):
        return paper_task(spec)
    if isinstance(spec, (str, os.PathLike)):
        if not Path(spec).exists():
            raise TaskError([f"no such task file (task specs are 'paper:1'..'paper:3' or a "
                             f".yaml/.json path): {os.fspath(spec)!r}"], source=os.fspath(spec))
        return load_task(spec)
    raise TaskError([f"task: expected a Task, 'paper:K' or a file path, got {spec!r}"])
