"""One registration per objective: its name, unit, label, display decimals, default
Rank Partitioning bin and, for an objective beyond the paper's five, the batched function
that computes its column of F.

The paper's five (IK, LtS, UND, LoS, LEN) are the kernel's own: their values come out of
the one evaluation kernel, in that fixed column order. An *extra* objective is one more
column after LEN that ``SGRProblem(task, objectives=(name, ...))`` computes, after the
kernel, for the whole population at once from :class:`ObjectiveInputs`. TRAVEL (the
visiting plan's total retract + grow length, cm) is the package's own extra objective and
the model for a plugin's::

    from pymoo_sgr.model.objective_registry import Objective, register_objective

    register_objective(Objective(
        name="BENDS", unit="deg", decimals=1,
        compute=lambda inputs: abs(inputs.joint_angles).sum(axis=(1, 2, 3)),
        help="the sum of |joint angles| over every configuration"))

Every place that lists objectives (Rank Partitioning's names and bins, the verbose
table, the log, the design file, the summary line, the convergence plot, the CLI's
``--objective`` choices) reads :data:`OBJECTIVE_REGISTRY`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core.errors import SGRError
from ..core.registry import Registry, RegistryError
from .objectives import OBJECTIVES, TRAVEL
from .phenotype import as_built
from .plan import plan_totals

__all__ = ["KERNEL_OBJECTIVES", "OBJECTIVE_REGISTRY", "RESERVED_NAMES", "TRAVEL_OBJECTIVE",
           "Objective", "ObjectiveInputs", "compute_extras",
           "default_order", "extra_objective_names", "objective", "register_objective",
           "resolve_extra_objectives", "wanting"]


@dataclass(frozen=True)
class ObjectiveInputs:
    """What an extra objective's ``compute`` gets: a population after the kernel.

    x: (N, n_var) the decision vectors; psi: (N, 2|t|+1, n) the same genes as the paper's
    ψ (deg and cm); evaluation: the kernel's :class:`~pymoo_sgr.model.evaluate.Evaluation`
    (F (N, 5), G, penalty, the phenotype ε, n̄, θε, l_n̄, reached ...); problem: the
    SGRProblem (its ``task``, ``options``, ...).
    """

    x: NDArray[np.float64]
    psi: NDArray[np.float64]
    evaluation: Any
    problem: Any = field(repr=False)

    @cached_property
    def built(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(joint angles (N, |t|, n, 2) deg, everted lengths (N, |t|, n) cm) of every
        configuration as built (the phenotype: re-aimed at ε, cut at n̄), computed once."""
        ev = self.evaluation
        return as_built(self.psi, ev.eps, ev.theta_eps, ev.nbar, ev.l_cut)

    @property
    def joint_angles(self) -> NDArray[np.float64]:
        """(N, |t|, n, 2) deg: θx, θy of every joint of every configuration as built."""
        return self.built[0]

    @property
    def everted_lengths(self) -> NDArray[np.float64]:
        """(N, |t|, n) cm: how much of each link each configuration everts (0 beyond n̄)."""
        return self.built[1]

    def __len__(self) -> int:
        return int(self.x.shape[0])


@dataclass(frozen=True)
class Objective:
    """One objective, declared once.

    name: its name (F's column, the log's and the design file's key; case-insensitive
    when looked up). unit: "cm", "%", "deg" or "" (a count). label: the axis label of
    plots (default "NAME (unit)"). decimals: digits after the point in the summary line
    (``Design.objectives_text``); table_decimals: in the verbose table (default
    ``decimals``). integer: whole numbers (shown and logged as integers). bin: the default
    Rank Partitioning bin width (None: ranked by the exact value). compute: for an extra
    objective, ``compute(inputs: ObjectiveInputs) -> (N,) numbers`` (lower is better);
    None for the kernel's five. help: one sentence for ``--help`` and the docs.
    """

    name: str
    unit: str = ""
    label: str = ""
    decimals: int = 2
    table_decimals: int | None = None
    integer: bool = False
    bin: float | None = None
    compute: Callable[[ObjectiveInputs], ArrayLike] | None = field(default=None,
                                                                   compare=False)
    help: str = ""

    @property
    def kernel(self) -> bool:
        """One of the paper's five, computed by the evaluation kernel."""
        return self.name in OBJECTIVES

    @property
    def axis_label(self) -> str:
        return self.label or (f"{self.name} ({self.unit})" if self.unit else self.name)

    def text(self, value: float) -> str:
        """``"LEN 196.16 cm"``: the value as the summary line shows it."""
        return f"{self.name} {value:.{self.decimals}f}" + (f" {self.unit}" if self.unit else "")

    def column(self) -> tuple[int, str]:
        """(width, format) of its column in the verbose table."""
        if self.integer:
            return 5, "{:d}"
        d = self.decimals if self.table_decimals is None else self.table_decimals
        return max(9, d + 6, len(self.name) + 2), f"{{:.{d}f}}"


#: Names an objective may not take: the other columns of the run log (``log_fields``).
RESERVED_NAMES = ("n_gen", "n_eval", "penalty", "feasible", "first_partition_size", "p_mut",
                  "penalty_multiplier")


def _check(o: Any) -> None:
    """A malformed registration is an error where it is made."""
    if not isinstance(o, Objective):
        raise RegistryError(f"objective {getattr(o, 'name', o)!r}: register an Objective "
                            f"(pymoo_sgr.model.objective_registry.Objective), got "
                            f"{type(o).__name__}")
    if not o.name.isidentifier():
        raise RegistryError(f"objective {o.name!r}: a name is letters, digits and '_' "
                            "(it becomes a column of the log and a key of design.json)")
    if o.name.lower() in RESERVED_NAMES:
        raise RegistryError(f"objective {o.name!r}: the run log has a column of that name; "
                            "choose another")
    if o.name not in OBJECTIVES and not callable(o.compute):
        raise RegistryError(f"objective {o.name!r}: compute must be a function of the "
                            f"population (ObjectiveInputs -> (N,) numbers), got "
                            f"{type(o.compute).__name__}")
    for what, v in (("decimals", o.decimals), ("table_decimals", o.table_decimals)):
        if v is not None and (isinstance(v, bool) or not isinstance(v, int)
                              or not 0 <= v <= 12):
            raise RegistryError(f"objective {o.name!r}: {what} must be an integer 0..12, "
                                f"got {v!r}")
    if o.bin is not None and (isinstance(o.bin, bool) or not isinstance(o.bin, int | float)
                              or not (math.isfinite(o.bin) and o.bin > 0)):
        raise RegistryError(f"objective {o.name!r}: bin must be a positive number or None, "
                            f"got {o.bin!r}")
    for what, v in (("unit", o.unit), ("label", o.label), ("help", o.help)):
        if not isinstance(v, str):
            raise RegistryError(f"objective {o.name!r}: {what} must be a string, got {v!r}")


#: Every objective SGRProblem can have: the paper's five (the kernel's, in F's column
#: order), then TRAVEL, then the plugins' (PYMOO_SGR_PLUGINS, entry points).
OBJECTIVE_REGISTRY: Registry[Objective] = Registry("objective", check=_check)


def register_objective(o: Objective) -> Objective:
    """Register an extra objective (a plugin calls this on import); a taken name, a
    missing name or compute, or a bad field is a RegistryError."""
    return OBJECTIVE_REGISTRY.register(o)


def _travel(inputs: ObjectiveInputs) -> NDArray[np.float64]:
    return plan_totals(*inputs.built)


#: The paper's five, the kernel's own, in F's column order (registered first).
KERNEL_OBJECTIVES: tuple[Objective, ...] = (
    Objective("IK", "cm", decimals=3, table_decimals=4, bin=0.5,
              help="the mean distance of the node nearest each target's approach "
                   "segment to that segment"),
    Objective("LtS", label="LtS (links to segment)", integer=True, decimals=0,
              help="links before the node nearest each segment, summed over the targets"),
    Objective("UND", "%", integer=True, decimals=0,
              help="how much the robot undulates, a rounded percentage"),
    Objective("LoS", label="LoS (links on segment)", integer=True, decimals=0,
              help="links from that node to the tip, summed over the targets"),
    Objective("LEN", "cm", bin=5.0,
              help="the everted length of the longest configuration"),
)
#: The package's own extra objective: the model of a plugin's.
TRAVEL_OBJECTIVE = Objective(
    TRAVEL, "cm", compute=_travel,
    help="the visiting plan's total retract + grow length")
for _o in (*KERNEL_OBJECTIVES, TRAVEL_OBJECTIVE):
    OBJECTIVE_REGISTRY.register(_o)
OBJECTIVE_REGISTRY.seal()


def default_order() -> tuple[str, ...]:
    """Every registered objective: the five, TRAVEL, the plugins' (reads the registry,
    so the plugins are imported): the column order of a problem that has them all."""
    return OBJECTIVE_REGISTRY.names()


def objective(name: str) -> Objective:
    """The registration of ``name`` (case-insensitive); RegistryError if unknown."""
    return OBJECTIVE_REGISTRY[name]


def extra_objective_names() -> tuple[str, ...]:
    """The objectives a problem may add after LEN: TRAVEL, then the plugins'."""
    return tuple(n for n in OBJECTIVE_REGISTRY.names() if n not in OBJECTIVES)


def wanting(name: str) -> str:
    """How to ask SGRProblem for the extra objective ``name``."""
    if name == TRAVEL:
        return "SGRProblem(task, travel=True)"
    return f"SGRProblem(task, objectives=({name!r},))"


def resolve_extra_objectives(objectives: Any, travel: bool = False) -> tuple[str, ...]:
    """The extra objectives asked for, validated, in their registered spelling: TRAVEL
    first when ``travel``, then ``objectives`` in order. One SGRError naming the option
    and the problem (a string instead of a list, an unknown name, one of the five, a name
    twice)."""
    if isinstance(objectives, str) or not isinstance(objectives, Sequence):
        raise SGRError(f"objectives: expected a list of objective names (e.g. "
                       f"['{TRAVEL}']), got {objectives!r}")
    asked = [TRAVEL] if travel else []
    for k, name in enumerate(objectives):
        if not isinstance(name, str):
            raise SGRError(f"objectives[{k}]: expected an objective name, got {name!r}")
        o = OBJECTIVE_REGISTRY.get(name)
        extras = ", ".join(extra_objective_names())
        if o is None:
            raise SGRError(f"objectives[{k}]: unknown objective {name!r}; the extra "
                           f"objectives registered: {extras} (a plugin's objective is "
                           f"registered when its module is named in PYMOO_SGR_PLUGINS)")
        if o.kernel:
            raise SGRError(f"objectives[{k}]: {o.name} is one of the paper's five, always "
                           f"the first columns; the extra objectives: {extras}")
        if o.name in asked:
            raise SGRError(f"objectives[{k}]: {o.name} is asked for twice"
                           + (" (travel=True adds it already)" if travel and o.name == TRAVEL
                              else ""))
        asked.append(o.name)
    return tuple(asked)


def compute_extras(names: Sequence[str], inputs: ObjectiveInputs) -> list[NDArray[np.float64]]:
    """The columns (N,) of the extra objectives ``names`` for ``inputs``, in order; an
    objective whose function fails or returns no (N,) numbers is an SGRError naming it."""
    n = len(inputs)
    out = []
    for name in names:
        o = OBJECTIVE_REGISTRY[name]
        try:
            col = np.asarray(o.compute(inputs), dtype=float)  # type: ignore[misc]
        except SGRError:
            raise
        except Exception as exc:  # noqa: BLE001 - a plugin's function
            raise SGRError(f"objective {name}: its compute function failed: "
                           f"{type(exc).__name__}: {exc}") from exc
        if col.shape != (n,):
            raise SGRError(f"objective {name}: compute must return one number per design, "
                           f"shape ({n},), got shape {col.shape}")
        out.append(col)
    return out
