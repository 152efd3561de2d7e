"""pymoo_sgr: design soft growing ("vine") robot manipulators with pymoo.

A task (targets with approach directions, cylinder obstacles, a link budget and joint
limits) becomes a 5-objective pymoo Problem ranked lexicographically by Rank
Partitioning (arXiv 2501.00368). Units: cm and degrees; z points down.
"""

from ._numba_cache import ensure_consistent_cache

ensure_consistent_cache()

from .algorithms import BBBC, DE, GA, PSO, Setting, paper_settings  # noqa: E402
from .callbacks import ConvergenceCallback  # noqa: E402
from .design import CONSTRAINTS, Configuration, Design  # noqa: E402
from .errors import SGRError, TaskError  # noqa: E402
from .export import load_design, save_design, write_cutlist  # noqa: E402
from .objectives import OBJECTIVES  # noqa: E402
from .output import SGROutput  # noqa: E402
from .problem import SGRProblem  # noqa: E402
from .search import SearchBudget, SearchResult, design_robot  # noqa: E402
from .survival.rank_partitioning import (  # noqa: E402
    Ranking,
    RankPartitioning,
    rank_partitioning,
    rank_partitioning_better,
)
from .task import (  # noqa: E402
    Cylinder,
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

__version__ = "0.1.0"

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
    "HomeBase",
    "RankPartitioning",
    "Ranking",
    "SGROutput",
    "SGRError",
    "SGRProblem",
    "SearchBudget",
    "SearchResult",
    "Target",
    "Task",
    "TaskError",
    "__version__",
    "box_around",
    "design_robot",
    "load_design",
    "load_task",
    "paper_settings",
    "paper_task",
    "rank_partitioning",
    "rank_partitioning_better",
    "resolve_task",
    "save_design",
    "save_task",
    "validate_task",
    "wall",
    "wall_with_hole",
    "write_cutlist",
]
