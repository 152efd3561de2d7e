"""The Design: one solution decoded into what a person needs to build and check it.

Printing, plotting and export all read this object (DESIGN.md: one source of truth).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .collision_floor import ceiling_text
from .core.validation import escape
from .model.constraints import CONSTRAINT_NAMES, N_G
from .model.evaluate import Evaluation
from .model.material_loss import effective_lengths
from .model.objective_registry import OBJECTIVE_REGISTRY
from .model.objectives import OBJECTIVES
from .model.phenotype import as_built
from .model.plan import ANGLE_TOL, VisitingPlan, plan_visits
from .task.model import Task, approach_direction
from .weight import Statics, has_statics, statics

#: How far (cm) the tip may end from its target before the target counts as missed (the
#: default of :meth:`Design.missed_targets`, the summaries and ``--reach-tol``).
REACH_TOL_CM = 0.5
#: By how much (degrees) the last link may arrive off the approach asked for before the
#: target counts as missed (the default of ``--approach-tol``).
APPROACH_TOL_DEG = 5.0

#: Names of the per-configuration constraints g1..g9 (see the docs' concepts page); a
#: task with a pressure adds g10_wrinkling (``constraints.CONSTRAINT_NAMES``).
CONSTRAINTS: tuple[str, ...] = CONSTRAINT_NAMES[:N_G]
#: What a violated constraint means, in a few words (summaries, files, warnings).
CONSTRAINT_MEANINGS: dict[str, str] = {
    "g1_theta_x_min": "θx at joint ε below its bound",
    "g2_theta_x_max": "θx at joint ε above its bound",
    "g3_theta_y_min": "θy at joint ε below its bound",
    "g4_theta_y_max": "θy at joint ε above its bound",
    "g5_gripper_room": "a lone last link too short for the gripper",
    "g6_overshoot": "overshoots the target",
    "g7_collisions": "collides",
    "g8_steering": "collides while steering",
    "g9_shortfall": "cannot reach the target",
    "g10_wrinkling": "wrinkles under its own weight",
}


@dataclass(frozen=True)
class Configuration:
    """The robot as it reaches one target (its shape as grown). 1-based indices.

    Attributes:
        target: 0-based index of the target.
        joint_angles: (n, 2) (θx, θy) in degrees as built — the genotype's angles before
            joint ε, θε at ε and 0 after it.
        everted_lengths: (n,) cm of material — links before n̄ fully everted, l_n̄ for link
            n̄, 0 after (folded).
        nodes: (n+1, 3) cm, q_1 = home base ... q_{n+1}; folded links collapse onto the tip.
            With material loss (``task.body_radius`` > 0) consecutive nodes are the
            effective lengths apart (:attr:`Design.effective_lengths`).
        eps: ε, the node closest to the orientation segment.
        n_bar: n̄, the last everted link.
        l_cut: l_n̄ (cm of material), how far link n̄ is everted.
        reached: whether the tip reaches the target.
        ik: distance of node ε to the orientation segment (cm).
        und: the undulation in [0, 1].
        constraints: g1..g9, and g10 when the task gives a pressure (0 = satisfied).
        segment: (2, 3) the orientation segment (target, far end).
        tip_distance: how far (cm) the tip ends from the target (0 when it reaches it).
        approach_error: the angle (degrees) between the last everted link's direction
            and the approach direction the target asks for (0 = along it).
        Both come from :func:`reach_errors`.
    """

    target: int
    joint_angles: np.ndarray
    everted_lengths: np.ndarray
    nodes: np.ndarray
    eps: int
    n_bar: int
    l_cut: float
    reached: bool
    ik: float
    und: float
    constraints: np.ndarray
    segment: np.ndarray
    tip_distance: float
    approach_error: float

    def miss(self, reach_tol: float = REACH_TOL_CM,
             approach_tol: float = APPROACH_TOL_DEG) -> str | None:
        """How this configuration misses its target, in words (``"target 2: the tip ends
        1.20 cm from the target (more than 0.5 cm)"``), or None when the tip is within
        ``reach_tol`` cm of the target and the last link within ``approach_tol`` degrees of
        the approach asked for."""
        why = []
        if self.tip_distance > reach_tol:
            why.append(f"the tip ends {self.tip_distance:.2f} cm from the target (more "
                       f"than {reach_tol:g} cm)")
        if self.approach_error > approach_tol:
            why.append(f"the last link arrives {self.approach_error:.1f}° off the approach "
                       f"asked for (more than {approach_tol:g}°)")
        return f"target {self.target + 1}: " + " and ".join(why) if why else None

    @property
    def feasible(self) -> bool:
        """True if every constraint of this configuration holds."""
        return bool(np.all(self.constraints <= 0))

    @property
    def theta_eps(self) -> tuple[float, float] | None:
        """θε = (θx, θy) in degrees at joint ε, or None when ε is the tip (ε = n + 1:
        there is no joint there to re-aim)."""
        if self.eps > len(self.joint_angles):
            return None
        ax, ay = self.joint_angles[self.eps - 1]
        return (float(ax), float(ay))

    @property
    def violated(self) -> tuple[str, ...]:
        """Names (:data:`CONSTRAINTS`, and g10_wrinkling) of the constraints this
        configuration violates."""
        return tuple(CONSTRAINT_NAMES[k] for k in np.flatnonzero(self.constraints > 0))

    def __repr__(self) -> str:
        state = "feasible" if self.feasible else "violates " + ",".join(
            v.split("_")[0] for v in self.violated)
        return (f"<Configuration target {self.target + 1}: ε={self.eps} n̄={self.n_bar} "
                f"l_n̄={self.l_cut:.2f} cm ik={self.ik:.3f} cm, {state}>")


@dataclass(frozen=True)
class Design:
    """A decoded solution of an SGRProblem.

    Save and load it with :func:`pymoo_sgr.save_design` / :func:`pymoo_sgr.load_design`;
    :func:`pymoo_sgr.write_cutlist` writes the cut list.

    Attributes:
        task: the task it solves.
        x: the decision vector.
        psi: the paper's (2|t|+1) × n matrix ψ.
        link_lengths: (n,) cm, the design lengths l_1..l_n.
        objectives: IK, LtS, UND, LoS, LEN (and the problem's extra objectives: TRAVEL,
            cm, a plugin's), in the problem's column order.
        G: (9·|t|,) the constraints, target-major ((10·|t|,) with the wrinkling check).
        penalty: the static penalty.
        configurations: one per target.
        problem: the SGRProblem options it was evaluated with (R, fixed_in_x, ...).
        meta: provenance (algorithm, settings, seed, versions, ...) when known.
    """

    task: Task
    x: np.ndarray
    psi: np.ndarray
    link_lengths: np.ndarray
    objectives: dict[str, float]
    G: np.ndarray
    penalty: float
    configurations: tuple[Configuration, ...]
    problem: dict[str, Any] = field(default_factory=dict)
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def feasible(self) -> bool:
        """True if every constraint of every configuration holds (G ≤ 0)."""
        return bool(np.all(self.G <= 0))

    @property
    def n_used_links(self) -> int:
        """Links to manufacture: up to the largest n̄ over the configurations."""
        return max(c.n_bar for c in self.configurations)

    @property
    def used_link_lengths(self) -> np.ndarray:
        """Design lengths (cm) of the links that some configuration everts."""
        return self.link_lengths[: self.n_used_links].copy()

    @property
    def effective_lengths(self) -> np.ndarray:
        """(|t|, n) cm: how far each everted link of each configuration reaches as built
        (its joint's bend takes material, see :mod:`pymoo_sgr.model.material_loss`); the
        material ``everted_lengths`` themselves when the task's ``body_radius`` is 0."""
        angles = np.stack([c.joint_angles for c in self.configurations])
        material = np.stack([c.everted_lengths for c in self.configurations])
        return effective_lengths(angles, material, self.task.body_radius)

    @property
    def F(self) -> np.ndarray:
        """The objective vector in SGRProblem's column order."""
        return np.array(list(self.objectives.values()), dtype=float)

    def visiting_plan(self, return_home: bool = False,
                      angle_tol: float = ANGLE_TOL) -> VisitingPlan:
        """In which order to reach the targets and how to move between them (cm, deg).

        The robot starts retracted at home; between two targets it retracts to the first
        joint where the two configurations differ (by more than ``angle_tol`` degrees),
        re-steers and grows again. The plan has the least total retract + grow length,
        ending at the last target or, with ``return_home``, retracted at home. Exact up to
        :data:`pymoo_sgr.model.ordering.EXACT_MAX_TARGETS` targets (and for any number when they
        all share one trunk), a heuristic beyond (``plan.exact`` and ``plan.method`` say
        which); see :mod:`pymoo_sgr.model.plan`.
        """
        return plan_visits(np.stack([c.joint_angles for c in self.configurations]),
                           np.stack([c.everted_lengths for c in self.configurations]),
                           return_home=return_home, angle_tol=angle_tol)

    @property
    def joint_distances(self) -> np.ndarray:
        """(n,) cm: distance along the robot from the home base to joint j (joint 1 at the
        base, joint j at the start of link j: l_1 + … + l_{j−1})."""
        return np.concatenate([[0.0], np.cumsum(self.link_lengths[:-1])])

    def missed_targets(self, reach_tol: float = REACH_TOL_CM,
                       approach_tol: float = APPROACH_TOL_DEG) -> tuple[str, ...]:
        """One line per target the design misses by more than the tolerances (see
        :meth:`Configuration.miss`); empty when every target is met. A feasible design
        can miss a target: the constraints bound where the robot goes, not how far the
        approach is off."""
        return tuple(m for c in self.configurations
                     if (m := c.miss(reach_tol, approach_tol)) is not None)

    @property
    def violations(self) -> tuple[str, ...]:
        """One line per configuration that violates a constraint, e.g. ``"target 2: g7
        collides"``; empty when the design is feasible."""
        return tuple(
            f"target {c.target + 1}: " + ", ".join(
                f"{v.split('_')[0]} {CONSTRAINT_MEANINGS[v]}" for v in c.violated)
            for c in self.configurations if not c.feasible)

    def statics(self) -> Statics:
        """Whether it holds its own weight: bending moments, the wrinkling moment, the
        pressure each configuration needs (:func:`pymoo_sgr.statics`)."""
        return statics(self)

    def objectives_text(self) -> str:
        """The objectives in one line, with units: ``IK 0.000 cm | LtS 6 | UND 25 % | LoS 2 |
        LEN 196.16 cm`` (and ``| TRAVEL … cm``, an extra objective as registered, when
        the design has it)."""
        return " | ".join(_objective_text(k, v) for k, v in self.objectives.items())

    def __repr__(self) -> str:
        state = "feasible" if self.feasible else "INFEASIBLE"
        return (f"<Design for {escape(self.task.name)}: {state}, {self.n_used_links} links "
                f"({self.used_link_lengths.sum():.2f} cm), {self.objectives_text()}>")

    def angle_lines(self, width: int = 88) -> list[str]:
        """The joint angles (θx, θy) in degrees of every configuration, compactly: joints
        1..ε of each target (the joints after ε stay straight), wrapped at ``width``."""
        lines = ["  joint angles (θx, θy) deg, joints 1..ε; straight after ε:"]
        for c in self.configurations:
            head = f"    target {c.target + 1}:"
            line = head
            for j in range(min(c.eps, len(c.joint_angles))):
                ax, ay = c.joint_angles[j]
                item = f" {j + 1}({ax:.1f}, {ay:.1f})"
                if len(line) + len(item) > width and line != head:
                    lines.append(line)
                    line = " " * len(head)
                line += item
            lines.append(line)
        return lines

    def summary(self, reach_tol: float = REACH_TOL_CM,
                approach_tol: float = APPROACH_TOL_DEG) -> str:
        """A short human-readable description (cm, degrees); a target missed by more than
        ``reach_tol`` cm or ``approach_tol`` degrees gets a WARNING line."""
        lines = [
            f"Design for {escape(self.task.name)}: "
            f"{'feasible' if self.feasible else 'INFEASIBLE'}"
            f" (penalty {self.penalty:g})",
            f"  {self.objectives_text()}",
            f"  links to manufacture ({self.n_used_links}): "
            + ", ".join(f"{v:.2f}" for v in self.used_link_lengths) + " cm",
        ]
        robust = self.meta.get("robust") if isinstance(self.meta, dict) else None
        if isinstance(robust, dict) and "p_no_collision" in robust:  # the robust search's
            lines.append(_robust_line(robust))
        if self.task.body_radius:
            lines.append(f"  material lost in bends: on, body radius {self.task.body_radius:g}"
                         " cm (lengths, l_n̄ and LEN are material to cut; the geometry "
                         "uses what the bends leave)")
        if has_statics(self.task):
            lines.append(f"  statics: {self.statics().text()}")
        for c in self.configurations:
            th = c.theta_eps
            angles = "θε=— (ε is the tip)" if th is None else f"θε=({th[0]:.2f}, {th[1]:.2f}) deg"
            lines.append(
                f"  target {c.target + 1}: ε={c.eps} n̄={c.n_bar} l_n̄={c.l_cut:.2f} cm "
                f"{angles} ik={c.ik:.3f} cm tip {c.tip_distance:.2f} cm off, approach "
                f"{c.approach_error:.1f}° off"
                + ("" if c.reached else " UNREACHABLE")
                + ("" if c.feasible else " violates "
                   + ",".join(v.split("_")[0] for v in c.violated))
            )
        lines += [f"  WARNING missed {m}" for m in self.missed_targets(reach_tol, approach_tol)]
        lines += self.angle_lines()
        return "\n".join(lines)


def reach_errors(nodes: np.ndarray, target_position: np.ndarray,
                 orientation: tuple[float, float]) -> tuple[float, float]:
    """(tip distance in cm, approach error in degrees) of a configuration: how far its tip
    (the last node; folded links lie on it) ends from the target, and the angle between
    its last link of non-zero length and the target's approach direction
    (:func:`~pymoo_sgr.task.model.approach_direction`). The one place both are computed."""
    nodes = np.asarray(nodes, dtype=float)
    tip = float(np.linalg.norm(nodes[-1] - np.asarray(target_position, dtype=float)))
    steps = np.diff(nodes, axis=0)
    norms = np.linalg.norm(steps, axis=1)
    live = np.flatnonzero(norms > 1e-9)
    if live.size == 0:
        return tip, 180.0  # no link grown: no direction at all
    d, u = steps[live[-1]], approach_direction(orientation)
    angle = np.arctan2(np.linalg.norm(np.cross(d, u)), d @ u)  # exact near 0 and 180°
    return tip, float(np.degrees(angle))


def _objective_text(name: str, value: float) -> str:
    """One objective as the summary line shows it (its registration's decimals, unit)."""
    o = OBJECTIVE_REGISTRY.get(name)
    return o.text(value) if o is not None else f"{name} {value:g}"


def _robust_line(r: dict[str, Any]) -> str:
    """The summary's line on a robust search's design (its ``meta.robust``)."""
    verdict = "reaches" if r.get("reached") else "is BELOW"
    line = (f"  P(no collision) = {r['p_no_collision']:.4f} when cut to ± "
            f"{r['sigma_length']:g} cm and steered to ± {r['sigma_angle']:g} deg (1 σ; "
            f"{r['samples']} copies, seed {r['seed']}): {verdict} the target "
            f"{r['p_target']:g}")
    ceiling = r.get("ceiling")
    why = None if r.get("reached") or not isinstance(ceiling, dict) else ceiling_text(
        ceiling, r["p_target"])
    return line + ("" if why is None else f"\n    ({why})")


def decode_design(task: Task, x: np.ndarray, psi: np.ndarray, ev: Evaluation,
                  ends: np.ndarray, problem: dict[str, Any] | None = None,
                  objectives: dict[str, float] | None = None) -> Design:
    """Assemble a Design from a one-individual Evaluation (used by SGRProblem.decode);
    ``objectives`` (name -> value, in column order) default to the evaluation's five."""
    T = task.n_targets
    F, G, penalty = ev.F[0], ev.G[0], float(ev.penalty[0])
    lens = psi[-1]
    n_g = G.size // T  # 9, or 10 with the wrinkling check
    A, E = as_built(psi[None], ev.eps, ev.theta_eps, ev.nbar, ev.l_cut)
    configs = []
    for i in range(T):
        eps, nbar = int(ev.eps[0, i]), int(ev.nbar[0, i])
        tip, approach = reach_errors(ev.nodes[0, i], task.targets[i].position,
                                     task.targets[i].orientation)
        configs.append(Configuration(
            target=i, joint_angles=A[0, i].copy(), everted_lengths=E[0, i].copy(),
            nodes=ev.nodes[0, i].copy(), eps=eps, n_bar=nbar, l_cut=float(ev.l_cut[0, i]),
            reached=bool(ev.reached[0, i]), ik=float(ev.ik[0, i]), und=float(ev.und[0, i]),
            constraints=G[n_g * i:n_g * (i + 1)].copy(),
            segment=np.stack([np.asarray(task.targets[i].position, float), ends[i]]),
            tip_distance=tip, approach_error=approach,
        ))
    return Design(
        task=task, x=np.asarray(x, float).copy(), psi=psi.copy(), link_lengths=lens.copy(),
        objectives=(dict(objectives) if objectives is not None else
                    {k: float(v) for k, v in zip(OBJECTIVES, F, strict=True)}),
        G=G.copy(), penalty=penalty, configurations=tuple(configs),
        problem=dict(problem or {}),
    )
