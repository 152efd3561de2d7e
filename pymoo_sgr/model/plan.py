"""The visiting plan: in which order to reach the targets, and how to move between them.

A design's configurations share their link lengths but not their joint angles. To go
from configuration i to configuration j the robot retracts to the first joint where the
two differ, re-steers, and grows again. Walk the joints m = 1, 2, …: stop at the first m
where the as-built angles differ (either axis, by more than ``angle_tol`` degrees);
otherwise the two share min(E_i[m], E_j[m]) of link m, and the walk stops after it when
the everted lengths E_i[m] and E_j[m] differ. With s(i, j) the shared length and T_i the
everted length of configuration i:

    retract(i → j) = T_i − s(i, j),   grow(i → j) = T_j − s(i, j),   from home: grow T_i

The plan starts fully retracted at home and visits every target once, with the least
total retract + grow length (an open path; with ``return_home`` it ends retracted at
home, + T_last). Up to :data:`EXACT_MAX_TARGETS` targets it is exact (Held–Karp dynamic
programming); beyond, a heuristic (nearest neighbour, then 2-opt and Or-opt moves, and
never worse than visiting the targets in their own order), and the plan says which.
When every pair of configurations shares the same length (the usual case for continuous
angles: only the fixed first joint is common), every order costs the same but for the
last target, and the plan is exact in closed form for any number of targets. The
solvers live in :mod:`pymoo_sgr.model.ordering`.

Everything here works on arrays — as-built joint angles A (..., |t|, n, 2) in degrees and
everted lengths E (..., |t|, n) in cm — so that :func:`plan_totals` can score a whole
population at once; :func:`as_built <pymoo_sgr.model.phenotype.as_built>` makes A and E from an
evaluation, and :meth:`pymoo_sgr.Design.visiting_plan` from a design.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from .ordering import (
    EXACT_MAX_TARGETS,
    METHOD_CLOSED,
    METHOD_EXACT,
    METHOD_HEURISTIC,
    PlanError,
    order_totals,
    shortest_visit,
)

__all__ = ["ANGLE_TOL", "EXACT_MAX_TARGETS", "METHOD_CLOSED", "METHOD_EXACT",
           "METHOD_HEURISTIC", "PlanError", "PlanStep", "Steer", "VisitingPlan",
           "plan_totals", "plan_visits", "shared_lengths", "shortest_visit",
           "transition_lengths"]

_METHOD_TEXT = {METHOD_EXACT: "exact, Held-Karp",
                METHOD_CLOSED: "exact: all targets share one trunk",
                METHOD_HEURISTIC: "heuristic: nearest neighbour + 2-opt + Or-opt"}
#: Default tolerance (degrees) below which two joint angles count as equal.
ANGLE_TOL = 1e-9


class Steer(NamedTuple):
    """A joint re-steered on the way to a target: 1-based joint, new (θx, θy) in degrees."""

    joint: int
    theta_x: float
    theta_y: float


@dataclass(frozen=True)
class PlanStep:
    """One move of the plan: retract ``retract`` cm, re-steer ``joints``, grow ``grow`` cm,
    and the robot reaches ``target`` (0-based)."""

    target: int
    retract: float
    grow: float
    joints: tuple[Steer, ...]


@dataclass(frozen=True)
class VisitingPlan:
    """The order in which to reach the targets, and the moves between them (cm, degrees).

    Attributes:
        order: 0-based target indices in visiting order.
        steps: one per target, in order (the first one grows from home).
        total: the total retract + grow length (cm), ``retract_home`` included.
        method: :data:`METHOD_EXACT`, :data:`METHOD_CLOSED` or :data:`METHOD_HEURISTIC`.
        exact: whether ``total`` is the least possible.
        return_home: whether the plan ends retracted at home.
        retract_home: the final retraction to home (cm); 0 for an open plan.
        angle_tol: degrees below which two joint angles counted as equal.
    """

    order: tuple[int, ...]
    steps: tuple[PlanStep, ...]
    total: float
    method: str
    exact: bool
    return_home: bool = False
    retract_home: float = 0.0
    angle_tol: float = ANGLE_TOL

    def summary(self) -> str:
        """The plan in words, one line per step (targets numbered from 1)."""
        end = "ending at home" if self.return_home else "open path from home"
        lines = [f"Visiting plan ({_METHOD_TEXT[self.method]}; {end}): "
                 f"total {self.total:.2f} cm of retract + grow"]
        for k, s in enumerate(self.steps, start=1):
            move = (f"grow {s.grow:.2f} cm" if k == 1 and s.retract == 0.0
                    else f"retract {s.retract:.2f} cm, grow {s.grow:.2f} cm")
            steer = "; ".join(f"joint {j.joint} to ({j.theta_x:.2f}, {j.theta_y:.2f}) deg"
                              for j in s.joints) or "no joint re-steered"
            lines.append(f"  {k}. target {s.target + 1}: {move}; {steer}")
        if self.return_home:
            lines.append(f"  then retract {self.retract_home:.2f} cm to home")
        return "\n".join(lines)

    __str__ = summary

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able form (targets numbered from 1, as in the design file)."""
        return {
            "method": self.method, "exact": self.exact, "return_home": self.return_home,
            "angle_tol": self.angle_tol, "total": self.total,
            "order": [i + 1 for i in self.order],
            "steps": [{"target": s.target + 1, "retract": s.retract, "grow": s.grow,
                       "joints": [{"joint": j.joint, "angles": [j.theta_x, j.theta_y]}
                                  for j in s.joints]} for s in self.steps],
            "retract_home": self.retract_home,
        }


# --- the pairwise lengths (numpy, batched) -------------------------------------------------
def _check_arrays(A: Any, E: Any, batched: bool) -> tuple[np.ndarray, np.ndarray]:
    lead = 2 if batched else 1
    try:
        A = np.asarray(A, dtype=float)
        E = np.asarray(E, dtype=float)
    except (TypeError, ValueError) as exc:
        raise PlanError(f"joint angles / everted lengths: expected numbers ({exc})") from None
    want = "(N, |t|, n)" if batched else "(|t|, n)"
    if E.ndim != lead + 1 or E.shape[-2] < 1 or E.shape[-1] < 1:
        raise PlanError(f"everted lengths: expected shape {want} with at least one target "
                        f"and one link, got {E.shape}")
    if A.shape != (*E.shape, 2):
        raise PlanError(f"joint angles: expected shape {(*E.shape, 2)} (θx, θy per "
                        f"configuration and joint), got {A.shape}")
    if not (np.isfinite(A).all() and np.isfinite(E).all()):
        raise PlanError("joint angles / everted lengths: contain a non-finite number")
    if (E < 0).any():
        raise PlanError("everted lengths: contain a negative length")
    return A, E


def _check_options(return_home: Any, angle_tol: Any) -> float:
    if not isinstance(return_home, bool | np.bool_):
        raise PlanError(f"return_home: expected True or False, got {return_home!r}")
    if (isinstance(angle_tol, bool) or not isinstance(angle_tol, int | float | np.number)
            or not math.isfinite(angle_tol) or angle_tol < 0):
        raise PlanError(f"angle_tol: expected a finite number of degrees >= 0, "
                        f"got {angle_tol!r}")
    return float(angle_tol)


def shared_lengths(A: np.ndarray, E: np.ndarray, angle_tol: float = ANGLE_TOL) -> np.ndarray:
    """s(i, j) (cm), the body length configurations i and j have in common.

    A: (..., |t|, n, 2) as-built joint angles (degrees); E: (..., |t|, n) everted lengths
    (cm); any leading axes are a batch (e.g. a population). Returns (..., |t|, |t|),
    symmetric. Link m counts (with min(E_i[m], E_j[m])) if the angles of joints 1..m agree
    within ``angle_tol`` and the everted lengths of links 1..m−1 are equal.

    Vectorised over the batch and every pair of configurations, one link at a time: the
    walk usually ends at joint 2 (the first that steers), so the loop stops early. The
    diagonal s(i, i) is T_i.
    """
    A = np.asarray(A, dtype=float)
    E = np.asarray(E, dtype=float)
    T = E.shape[-2]
    s = np.zeros(E.shape[:-1] + (T,))
    walking = np.broadcast_to(~np.eye(T, dtype=bool), s.shape).copy()
    for m in range(E.shape[-1]):
        a = A[..., m, :]
        d = np.abs(a[..., :, None, :] - a[..., None, :, :])
        e = E[..., m]
        ei, ej = e[..., :, None], e[..., None, :]
        walking &= (d[..., 0] <= angle_tol) & (d[..., 1] <= angle_tol)
        s += np.where(walking, np.minimum(ei, ej), 0.0)
        walking &= ei == ej
        if not walking.any():
            break
    diag = np.arange(T)
    s[..., diag, diag] = _everted_totals(E)
    return s


def transition_lengths(A: np.ndarray, E: np.ndarray, angle_tol: float = ANGLE_TOL
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(retract, grow, T): retract[..., i, j] and grow[..., i, j] of the move from
    configuration i to j (cm, (..., |t|, |t|)), and T[..., i] = Σ_m E_i[m], the length
    grown from home to configuration i (summed link by link, as LEN is)."""
    retract, grow, total, _ = _transitions(A, E, angle_tol)
    return retract, grow, total


def _transitions(A: np.ndarray, E: np.ndarray, angle_tol: float) -> tuple[np.ndarray, ...]:
    """(retract, grow, T, shared): a move from i to j retracts what i grew beyond the
    trunk it shares with j and grows what j needs beyond it."""
    total = _everted_totals(E)
    s = shared_lengths(A, E, angle_tol)
    return total[..., :, None] - s, total[..., None, :] - s, total, s


def _everted_totals(E: np.ndarray) -> np.ndarray:
    """T (..., |t|): Σ_m E[..., m], link by link in order."""
    E = np.asarray(E, dtype=float)
    total = np.zeros(E.shape[:-1])
    for m in range(E.shape[-1]):
        total += E[..., m]
    return total


def _uniform(s: np.ndarray) -> np.ndarray:
    """(...,) True where every pair of configurations shares the same length: then any
    order ending at the longest configuration is optimal (see ``_solve``)."""
    T = s.shape[-1]
    off = s[..., ~np.eye(T, dtype=bool)].reshape(*s.shape[:-2], -1)
    return np.all(off == off[..., :1], axis=-1) if T > 1 else np.ones(s.shape[:-2], bool)


def _costs(A: np.ndarray, E: np.ndarray, return_home: bool, angle_tol: float
           ) -> tuple[np.ndarray, ...]:
    """Move costs, start and finish costs, retract, grow, and the uniform flags."""
    retract, grow, total, s = _transitions(A, E, angle_tol)
    finish = total if return_home else np.zeros_like(total)
    return retract + grow, total, finish, retract, grow, _uniform(s)


def plan_totals(A: np.ndarray, E: np.ndarray, return_home: bool = False,
                angle_tol: float = ANGLE_TOL, method: str = "auto") -> np.ndarray:
    """The plan's total (cm) for each of N designs at once: (N,).

    A: (N, |t|, n, 2) as-built joint angles (degrees), E: (N, |t|, n) everted lengths (cm),
    e.g. from :func:`pymoo_sgr.model.phenotype.as_built` on a population's evaluation. Equal to
    ``VisitingPlan.total`` of each design.
    """
    A, E = _check_arrays(A, E, batched=True)
    angle_tol = _check_options(return_home, angle_tol)
    if not len(E):  # no design, no total (an empty population evaluates to nothing)
        T = E.shape[1]
        return order_totals(np.zeros((0, T, T)), np.zeros((0, T)), np.zeros((0, T)),
                            np.zeros(0, dtype=bool), method)  # still checks ``method``
    C, start, finish, _, _, uniform = _costs(A, E, bool(return_home), angle_tol)
    return order_totals(C, start, finish, uniform, method)


def plan_visits(A: np.ndarray, E: np.ndarray, return_home: bool = False,
                angle_tol: float = ANGLE_TOL, method: str = "auto") -> VisitingPlan:
    """The visiting plan of one design from its as-built joint angles A (|t|, n, 2)
    (degrees) and everted lengths E (|t|, n) (cm); see the module docstring."""
    A, E = _check_arrays(A, E, batched=False)
    angle_tol = _check_options(return_home, angle_tol)
    C, start, finish, retract, grow, uniform = _costs(A, E, bool(return_home), angle_tol)
    order, total, used = shortest_visit(C, start, finish, method, uniform=bool(uniform))
    steps = []
    prev_angles = np.zeros_like(A[0])  # the robot starts retracted and straight
    prev = -1
    for j in map(int, order):
        moved = (E[j] > 0) & np.any(np.abs(A[j] - prev_angles) > angle_tol, axis=-1)
        steps.append(PlanStep(
            target=j, retract=0.0 if prev < 0 else float(retract[prev, j]),
            grow=float(start[j] if prev < 0 else grow[prev, j]),
            joints=tuple(Steer(int(m) + 1, float(A[j, m, 0]) + 0.0, float(A[j, m, 1]) + 0.0)
                         for m in np.flatnonzero(moved))))
        prev, prev_angles = j, A[j]
    return VisitingPlan(
        order=tuple(int(i) for i in order), steps=tuple(steps), total=total,
        method=used, exact=used != METHOD_HEURISTIC,
        return_home=bool(return_home), retract_home=float(finish[prev]),
        angle_tol=angle_tol)
