"""pymoo_sgr: design soft growing ("vine") robot manipulators with pymoo.

A task (targets with approach directions, cylinder obstacles, a link budget and joint
limits) becomes a 5-objective pymoo Problem ranked lexicographically by Rank
Partitioning (arXiv 2501.00368). Units: cm and degrees; z points down.

The public names below are imported when first used (PEP 562), so that ``import
pymoo_sgr`` — and the ``pymoo-sgr`` command, which starts by importing the package — is
quick, and a Ctrl-C during the start of the command reaches the command's own handler.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from .core._moved import install_moved_modules
from .core._numba_cache import ensure_consistent_cache

install_moved_modules(__name__)  # pymoo_sgr.model.geometry etc. still import (see core/_moved.py)
ensure_consistent_cache()

__version__ = "0.1.0"

from ._notebook import register_notebook_display  # noqa: E402

register_notebook_display()  # a Design shows its picture in Jupyter (registered by name)

#: public name -> the module that defines it
_EXPORTS: dict[str, str] = {
    **dict.fromkeys(("BBBC", "DE", "GA", "PSO", "Setting", "paper_settings"), "algorithms"),
    "ConvergenceCallback": "callbacks",
    **dict.fromkeys(("CONSTRAINTS", "Configuration", "Design"), "design"),
    **dict.fromkeys(("SGRError", "TaskError"), "core.errors"),
    **dict.fromkeys(("load_design", "save_design", "write_build_sheet", "write_cutlist",
                     "write_drawing"), "export"),
    **dict.fromkeys(("approach_direction", "orientation_from_direction"), "model.geometry"),
    "OBJECTIVES": "model.objectives",
    **dict.fromkeys(("Objective", "ObjectiveInputs", "register_objective"),
                    "model.objective_registry"),
    "SGROutput": "output",
    "VisitingPlan": "model.plan",
    "SGRProblem": "problem",
    **dict.fromkeys(("Tolerance", "tolerance"), "robustness"),
    **dict.fromkeys(("Statics", "statics"), "weight"),
    **dict.fromkeys(("SearchBudget", "SearchResult", "design_robot"), "search"),
    **dict.fromkeys(("Ranking", "RankPartitioning", "rank_partitioning",
                     "rank_partitioning_better"), "survival.rank_partitioning"),
    "advise": "advice",
    **dict.fromkeys(("Cylinder", "Fabrication", "HomeBase", "Target", "Task", "box_around",
                     "load_task", "paper_task", "resolve_task", "save_task", "validate_task",
                     "wall",
                     "wall_with_hole"), "task"),
}

__all__ = [
    "CONSTRAINTS",
    "OBJECTIVES",
    "BBBC",
    "DE",
    "GA",
    "PSO",
    "Setting",
    "Configuration",
    "ConvergenceCallback",
    "Cylinder",
    "Design",
    "Fabrication",
    "HomeBase",
    "Objective",
    "ObjectiveInputs",
    "RankPartitioning",
    "Ranking",
    "SGROutput",
    "SGRError",
    "SGRProblem",
    "SearchBudget",
    "SearchResult",
    "Statics",
    "Target",
    "Task",
    "TaskError",
    "Tolerance",
    "VisitingPlan",
    "__version__",
    "advise",
    "approach_direction",
    "box_around",
    "design_robot",
    "load_design",
    "load_task",
    "orientation_from_direction",
    "paper_settings",
    "paper_task",
    "rank_partitioning",
    "rank_partitioning_better",
    "register_objective",
    "resolve_task",
    "save_design",
    "save_task",
    "statics",
    "tolerance",
    "validate_task",
    "wall",
    "wall_with_hole",
    "write_build_sheet",
    "write_cutlist",
    "write_drawing",
]


def __getattr__(name: str) -> Any:
    """Import a public name (or a submodule, e.g. ``pymoo_sgr.problem``) on first use."""
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    if name.startswith("__"):
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    try:
        return importlib.import_module(f".{name}", __name__)
    except ModuleNotFoundError as exc:
        if exc.name != f"{__name__}.{name}":
            raise
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None


def __dir__() -> list[str]:
    return sorted({*globals(), *_EXPORTS})


if TYPE_CHECKING:  # the names as static tools see them
    from .advice import advise
    from .algorithms import BBBC, DE, GA, PSO, Setting, paper_settings
    from .callbacks import ConvergenceCallback
    from .core.errors import SGRError, TaskError
    from .design import CONSTRAINTS, Configuration, Design
    from .export import (
        load_design,
        save_design,
        write_build_sheet,
        write_cutlist,
        write_drawing,
    )
    from .model.geometry import approach_direction, orientation_from_direction
    from .model.objective_registry import Objective, ObjectiveInputs, register_objective
    from .model.objectives import OBJECTIVES
    from .model.plan import VisitingPlan
    from .output import SGROutput
    from .problem import SGRProblem
    from .robustness import Tolerance, tolerance
    from .search import SearchBudget, SearchResult, design_robot
    from .survival.rank_partitioning import (
        Ranking,
        RankPartitioning,
        rank_partitioning,
        rank_partitioning_better,
    )
    from .task import (
        Cylinder,
        Fabrication,
        HomeBase,
        Target,
        Task,
        box_around,
        load_task,
        paper_task,
        resolve_task,
        save_task,
        validate_task,
        wall,
        wall_with_hole,
    )
    from .weight import Statics, statics
