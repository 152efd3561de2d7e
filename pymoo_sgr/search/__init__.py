"""The package's own search, beside the paper's algorithms: a design at or above the
paper's best from one call (:func:`design_robot`, and ``pymoo-sgr optimize TASK``).

Layout: ``landing`` (put a node on its segment in closed form), ``targets`` (the task
split target by target), ``sampler`` (the best configurations for given link lengths),
``lengths`` (the link lengths as a pymoo Problem), ``refine`` (a local refinement as a
pymoo Algorithm), ``run`` (one run), ``parallel`` (runs on worker processes), ``log``,
``progress``, ``budget`` and ``driver`` (:func:`design_robot`).
"""

from pymoo_sgr.search.budget import (
    BUDGETS,
    SamplerBudget,
    SearchBudget,
    SearchError,
    resolve_budget,
)
from pymoo_sgr.search.driver import SEARCH_NAME, SearchResult, design_robot
from pymoo_sgr.search.lengths import LinkLengthProblem
from pymoo_sgr.search.log import LOG_FIELDS, search_log, write_log
from pymoo_sgr.search.progress import ProgressPrinter, SearchProgress
from pymoo_sgr.search.refine import TargetwiseRefinement
from pymoo_sgr.search.sampler import ReachSampler
from pymoo_sgr.search.targets import TargetSplit

__all__ = [
    "BUDGETS",
    "LOG_FIELDS",
    "SEARCH_NAME",
    "LinkLengthProblem",
    "ProgressPrinter",
    "ReachSampler",
    "SamplerBudget",
    "SearchBudget",
    "SearchError",
    "SearchProgress",
    "SearchResult",
    "TargetSplit",
    "TargetwiseRefinement",
    "design_robot",
    "resolve_budget",
    "search_log",
    "write_log",
]
