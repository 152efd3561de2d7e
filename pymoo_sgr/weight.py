"""Does a built design hold its own weight? Bending moments, wrinkling, pressure needed.

:func:`statics` reads a :class:`~pymoo_sgr.design.Design` (its nodes as built, material
lost in bends included, and its everted material lengths) and the task's ``body_mass``
(g per cm), ``tip_mass`` (g), ``body_radius`` (cm) and ``pressure`` (kPa), and returns
per configuration the bending moment at every node (:mod:`pymoo_sgr.model.bending` has the
model), the wrinkling moment, the worst ratio, whether it holds and the pressure it
needs. The evaluation kernel computes the same worst ratio as the constraint g10.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .model.bending import node_moments, pressure_needed, wrinkling_moment
from .model.constraints import G_WRINKLING

if TYPE_CHECKING:
    from .design import Design
    from .task.model import Task


def has_statics(task: Task) -> bool:
    """True when the task says anything about the robot's weight or pressure (a
    ``pressure``, a ``body_mass`` or a ``tip_mass``): the outputs then show the statics."""
    return task.checks_wrinkling or bool(task.body_mass) or bool(task.tip_mass)


@dataclass(frozen=True, eq=False)
class Statics:
    """The statics of a design (see :func:`statics`). Nodes and targets are 1-based in the
    texts, 0-based in the arrays.

    Attributes:
        moment: (|t|, n) N·m, the bending moment M_k about node k = 1..n of each
            configuration from the weight of everything beyond it (0 after n̄).
        limit: π p r³ / 2 (N·m), the wrinkling moment; None without a pressure.
        ratio: (|t|,) the worst node's moment over ``limit``; None without a pressure.
        holds: (|t|,) ratio ≤ 1 (the configuration holds its weight); None without one.
        pressure_needed: (|t|,) kPa, 2·max_k M_k / (π r³): the least pressure at which the
            configuration holds (inf with a body radius of 0 and a moment).
        worst_node: (|t|,) 1-based node with the largest moment of each configuration.
        pressure, body_mass, tip_mass, body_radius: the task's (kPa, g/cm, g, cm).
    """

    moment: np.ndarray
    limit: float | None
    ratio: np.ndarray | None
    holds: np.ndarray | None
    pressure_needed: np.ndarray
    worst_node: np.ndarray
    pressure: float | None
    body_mass: float
    tip_mass: float
    body_radius: float

    @property
    def node_ratio(self) -> np.ndarray | None:
        """(|t|, n) each node's moment over the wrinkling moment; None without a pressure."""
        return None if self.limit is None else self.moment / self.limit

    @property
    def holds_all(self) -> bool | None:
        """Every configuration holds its weight (None without a pressure)."""
        return None if self.holds is None else bool(np.all(self.holds))

    @property
    def worst_target(self) -> int:
        """0-based target whose configuration bends most (ratio, or moment)."""
        return int(np.argmax(self.moment.max(axis=1)))

    @property
    def max_pressure_needed(self) -> float:
        """kPa: the pressure every configuration holds at."""
        return float(np.max(self.pressure_needed))

    def text(self) -> str:
        """One line for a summary, e.g. ``holds its weight at 10 kPa: worst node 3 of
        target 2 at 86 % of the wrinkling moment; needs ≥ 8.6 kPa``."""
        i = self.worst_target
        k = int(self.worst_node[i])
        need = (f"needs ≥ {self.max_pressure_needed:.3g} kPa" if self.body_radius
                else "give body_radius for the pressure it needs")
        if self.limit is None:
            return (f"largest bending moment {self.moment[i].max():.3g} N·m (node {k} of "
                    f"target {i + 1}); {need}")
        state = (f"holds its weight at {self.pressure:g} kPa" if self.holds_all
                 else f"WRINKLES at {self.pressure:g} kPa")
        assert self.ratio is not None
        return (f"{state}: worst node {k} of target {i + 1} at "
                f"{100 * self.ratio[i]:.0f} % of the wrinkling moment; {need}")

    def to_dict(self) -> dict[str, Any]:
        """The design file's ``statics`` entry (units in the keys; 1-based nodes)."""
        return {
            "pressure_kpa": self.pressure, "body_mass_g_per_cm": self.body_mass,
            "tip_mass_g": self.tip_mass, "body_radius_cm": self.body_radius,
            "wrinkling_moment_nm": self.limit, "holds": self.holds_all,
            "configurations": [
                {"target": i + 1, "moment_nm": self.moment[i],
                 "worst_node": int(self.worst_node[i]),
                 "ratio": None if self.ratio is None else float(self.ratio[i]),
                 "holds": None if self.holds is None else bool(self.holds[i]),
                 "pressure_needed_kpa": float(self.pressure_needed[i])}
                for i in range(self.moment.shape[0])],
        }


def statics(design: Design) -> Statics:
    """Whether the design holds its own weight, per configuration (see :class:`Statics`).

    The moments use the nodes as built (with material lost in bends when the task's
    ``body_radius`` > 0) and the everted material lengths; the masses and the pressure are
    the task's (``body_mass``, ``tip_mass`` both 0 give zero moments). Only the static
    load: no deflection before wrinkling, no support from obstacles or the floor.
    """
    task = design.task
    nodes = np.stack([c.nodes for c in design.configurations])
    everted = np.stack([c.everted_lengths for c in design.configurations])
    moment = node_moments(nodes, everted, task.body_mass, task.tip_mass)
    worst = moment.max(axis=1)
    need = np.asarray(pressure_needed(worst, task.body_radius), dtype=float)
    limit = ratio = holds = None
    if task.checks_wrinkling:
        limit = wrinkling_moment(task.pressure, task.body_radius)  # type: ignore[arg-type]
        ratio = worst / limit
        # the design's own g10 decides (the kernel's sums, in its order)
        holds = np.array([c.constraints[G_WRINKLING] <= 0.0 for c in design.configurations])
    return Statics(moment=moment, limit=limit, ratio=ratio, holds=holds,
                   pressure_needed=need, worst_node=np.argmax(moment, axis=1) + 1,
                   pressure=task.pressure, body_mass=task.body_mass,
                   tip_mass=task.tip_mass, body_radius=task.body_radius)
