"""The seed of every run of a study, derived from what the run is — never from scheduling.

``run_seed(root_seed, task, setting_id, run)`` feeds the four integers

    (root_seed, task_hash(task), setting_id, run)

to :class:`numpy.random.SeedSequence` and draws one uint32 from it; that number is the
``seed`` given to :func:`pymoo.optimize.minimize`. ``task_hash`` is the first 4 bytes
(big-endian) of the SHA-256 of the task's canonical JSON (``task_to_dict`` with sorted
keys and no spaces), so a task's seeds depend on its content only: not on its file name,
its path or its position in the study's task list. Any run can therefore be reproduced
alone::

    minimize(SGRProblem(task), setting.build(pop_size=N), ("n_gen", G),
             seed=run_seed(root_seed, task, setting.id, run))
"""

from __future__ import annotations

import hashlib
import json
import numbers
from collections.abc import Mapping
from typing import Any

import numpy as np

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.task import Task, task_to_dict

__all__ = ["canonical_task_json", "run_seed", "seed_from_hash", "task_digest", "task_hash"]


def canonical_task_json(task: Task | Mapping[str, Any]) -> str:
    """The task's canonical JSON text: ``task_to_dict`` form, sorted keys, no spaces.

    ``task`` is a :class:`Task` or its ``task_to_dict`` dict (as stored in a manifest).
    """
    d = task_to_dict(task) if isinstance(task, Task) else dict(task)
    return json.dumps(d, sort_keys=True, separators=(",", ":"), ensure_ascii=False,
                      allow_nan=False)


def task_digest(task: Task | Mapping[str, Any]) -> str:
    """SHA-256 (hex) of the task's canonical JSON."""
    return hashlib.sha256(canonical_task_json(task).encode("utf-8")).hexdigest()


def task_hash(task: Task | Mapping[str, Any]) -> int:
    """A stable 32-bit hash of the task's content: the first 8 hex digits of its digest."""
    return int(task_digest(task)[:8], 16)


def _non_negative_int(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 0:
        raise SGRError(f"{name}: expected an integer >= 0, got {value!r}")
    return int(value)


def run_seed(root_seed: int, task: Task | Mapping[str, Any], setting_id: int, run: int) -> int:
    """The seed (0 ≤ seed < 2³²) of run ``run`` of setting ``setting_id`` on ``task``.

    Args:
        root_seed: the study's root seed (integer ≥ 0).
        task: a :class:`Task` or its ``task_to_dict`` dict.
        setting_id: the setting's id (1..58 for the paper's settings).
        run: the run index (1-based in a study).
    """
    return seed_from_hash(root_seed, task_hash(task), setting_id, run)


def seed_from_hash(root_seed: int, task_hash_: int, setting_id: int, run: int) -> int:
    """:func:`run_seed` with the task given by its :func:`task_hash`."""
    entropy = [
        _non_negative_int("root_seed", root_seed),
        _non_negative_int("task_hash", task_hash_),
        _non_negative_int("setting_id", setting_id),
        _non_negative_int("run", run),
    ]
    state = np.random.SeedSequence(entropy).generate_state(1, dtype=np.uint32)
    return int(state[0])
