"""Tasks: the model (targets, cylinder obstacles, home base, budget), the file schema,
builders for walls / holes / boxes, and the paper's three tasks.

Units: cm and degrees everywhere; z points down (the paper's floor is z = 150).
"""

from ..core.errors import SGRError, TaskError
from .builders import BOX_SIDES, box_around, wall, wall_with_hole
from .io import dumps_task, load_task, loads_task, save_task, task_format
from .model import Cylinder, Fabrication, HomeBase, Target, Task
from .paper import (
    PAPER_TASK_IDS,
    is_paper_spec,
    paper_task,
    paper_task_id,
    paper_tasks,
    resolve_task,
)
from .schema import SCHEMA_VERSION, task_from_dict, task_to_dict, validate_task

__all__ = [
    "BOX_SIDES",
    "PAPER_TASK_IDS",
    "SCHEMA_VERSION",
    "Cylinder",
    "Fabrication",
    "HomeBase",
    "SGRError",
    "Target",
    "Task",
    "TaskError",
    "box_around",
    "dumps_task",
    "load_task",
    "loads_task",
    "is_paper_spec",
    "paper_task",
    "paper_task_id",
    "paper_tasks",
    "resolve_task",
    "save_task",
    "task_format",
    "task_from_dict",
    "task_to_dict",
    "validate_task",
    "wall",
    "wall_with_hole",
]
