"""How robust can any design of a task be? A floor under the collision probability.

A target that sits a gap h above the top of an obstacle (over its footprint) is reached
by the robot's tip, and a built robot's tip is never exactly where it was designed: if
it ends h lower, the last link touches the obstacle's top. Part of that error does not
depend on the design at all. The first joint that steers (joint 2 when the first joint
is the fixed mount at the home base, else joint 1) carries everything after it, and its
pivot is fixed by the task: the home base, or the end of link 1, which the fixed mount
points straight along the base's axis. An angle error δ about an axis a at that pivot
moves the tip by δ·a × r (r: pivot to target), up or down by δ·a·w with w = r × ẑ — the
horizontal lever arm turned by 90°. The tolerance analysis' errors act on the joint's
two angles (θx, then θy in the frame θx leaves): about a1 = R·x̂ and a2 = R·Rx(θx)·ŷ,
R the frame before the joint. So, to first order, the tip's vertical error from that
joint alone has the standard deviation

    σ_θ · sqrt((a1·w)² + (a2·w)²)

(σ_θ in radians), and the cut of link 1 adds σ_L times link 1's vertical share. A design
chooses only θx of that joint (within its bounds) and, when link 1 is not vertical,
link 1's length: the smallest of this over those choices, σ_min, is a floor for every
design. Every other error (the other joints, the other links' cuts) is independent of
these and adds to the tip's vertical spread, and for a zero-mean normal error a larger
spread only makes a drop of h more likely. Hence, for every design that reaches the
target, to first order in the errors

    P(the tip drops by h or more) ≥ Φ(−h / σ_min),

which is a collision as long as the dropped tip is still over the obstacle's top. The
same angle errors move the tip sideways too, by amounts of the same order, which this
argument cannot bound for every design; so a target counts only when the ``room`` from
it to the footprint's edge is at least :data:`ROOM_SIGMAS` times σ_min (a tip that drops
by h then leaves the footprint only with a sideways error of over 4 σ_min as well; on
the designs the search finds the sideways spread is smaller than the vertical one). The
configurations' angle errors are drawn independently, so the counted targets together
leave at most about Π (1 − p_t) for P(no collision) (the shared cuts correlate them a
little); any one of them alone at most 1 − p_t.

On paper Task 3 (eight targets 5 cm above pillar tops, 11.5 cm from their edges, 175 cm
in x from the first steered joint) the four inner targets count (the outer four have
too little room for the argument): each of the two at y = ±69 cm alone leaves at most
0.976, the four about 0.93 — no design reaches 0.99 at σ_L 0.5 cm, σ_θ 1°. On Task 1
(two targets 148 cm away, 12.5 cm of room) the two leave about 0.990: only a design
whose every other error is next to nothing could reach it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .model.kinematics import rotation_xy
from .task.model import Task

#: A target counts only when its room to the footprint's edge is at least this many of
#: its floor's σ (see the module docstring).
ROOM_SIGMAS = 4.0


@dataclass(frozen=True)
class TargetFloor:
    """The floor of one target (0-based ``target``), sitting ``gap`` cm above (or below)
    ``obstacle`` (0-based), ``room`` cm inside its footprint's edge: ``sigma`` (cm) the
    least vertical spread of its tip any design has, ``p_collision`` = Φ(−gap/sigma)."""

    target: int
    obstacle: int
    gap: float
    room: float
    lever: float
    sigma: float
    p_collision: float


@dataclass(frozen=True)
class CollisionFloor:
    """The floors of a task's targets (those that count) for errors σ_L (cm),
    σ_θ (deg): ``p_one`` = min over them of 1 − p_t, the most any design can reach on
    that target alone; ``p_all`` = Π (1 − p_t), about the most on all of them."""

    targets: tuple[TargetFloor, ...]
    sigma_length: float
    sigma_angle: float

    @property
    def p_one(self) -> float:
        return min((1.0 - t.p_collision for t in self.targets), default=1.0)

    @property
    def p_all(self) -> float:
        return float(np.prod([1.0 - t.p_collision for t in self.targets]))

    def as_dict(self) -> dict:
        """The floor as plain numbers (for design.json): p_one, p_all and per target
        (1-based) its obstacle (0-based), gap, room, lever, sigma (cm), p_collision."""
        return {"p_one": self.p_one, "p_all": self.p_all,
                "targets": [{"target": t.target + 1, "obstacle": t.obstacle,
                             "gap": float(t.gap), "room": float(t.room),
                             "lever": float(t.lever), "sigma": float(t.sigma),
                             "p_collision": float(t.p_collision)} for t in self.targets]}


def _frame(task: Task) -> tuple[np.ndarray, np.ndarray, float]:
    """(R, pivot at link 1 = 0, link 1's vertical share): the frame before the first
    steered joint, and where it sits (the home base; with a fixed mount, plus link 1
    along R's axis, so pivot = home + L1 · R[:, 2])."""
    R = rotation_xy(*task.home_base.orientation)
    if task.first_joint_fixed:
        R = R @ rotation_xy(*task.first_joint_angle)
        return R, np.asarray(task.home_base.position, dtype=float), float(R[2, 2])
    return R, np.asarray(task.home_base.position, dtype=float), 0.0


def _levers(task: Task, position: np.ndarray, theta_x: np.ndarray,
            link1: float) -> np.ndarray:
    """sqrt((a1·w)² + (a2·w)²) (cm) for each θx (deg) of ``theta_x``: the lever of the
    first steered joint's angle errors on the tip's height (see the module docstring)."""
    R, home, _ = _frame(task)
    pivot = home + (link1 * R[:, 2] if task.first_joint_fixed else 0.0)
    r = np.asarray(position, dtype=float) - pivot
    w = np.array([r[1], -r[0], 0.0])  # r × ẑ
    th = np.radians(np.asarray(theta_x, dtype=float))
    a2w = np.cos(th) * (R[:, 1] @ w) + np.sin(th) * (R[:, 2] @ w)  # a2 = R·Rx(θx)·ŷ
    return np.hypot(R[:, 0] @ w, a2w)


def _least_theta(task: Task, position: np.ndarray, link1: float) -> np.ndarray:
    """The θx values (deg) among which the lever is least: the bounds, and where
    a2·w = B cos θ + C sin θ is 0 inside them (the lever's only θ-dependent term)."""
    R, home, _ = _frame(task)
    pivot = home + (link1 * R[:, 2] if task.first_joint_fixed else 0.0)
    r = np.asarray(position, dtype=float) - pivot
    w = np.array([r[1], -r[0], 0.0])
    lo, hi = task.angle_bounds_x
    zero = math.degrees(math.atan2(-(R[:, 1] @ w), R[:, 2] @ w))  # B cos θ + C sin θ = 0
    roots = [zero + 180.0 * k for k in range(-3, 4)]
    return np.array([lo, hi, *(z for z in roots if lo <= z <= hi)])


def pivot_spread(task: Task, position: np.ndarray, theta_x: float, link1: float,
                 sigma_length: float, sigma_angle: float) -> tuple[float, float]:
    """(vertical spread in cm, the lever in cm) of a tip at ``position`` from the first
    steered joint's errors (at θx = ``theta_x`` deg) and, with a fixed mount, link 1's
    cut (``link1`` cm long), to first order (see the module docstring)."""
    lever = float(_levers(task, position, np.array([theta_x]), link1)[0])
    return math.hypot(math.radians(sigma_angle) * lever,
                      sigma_length * _frame(task)[2]), lever


def collision_floor(task: Task, sigma_length: float, sigma_angle: float) -> CollisionFloor:
    """The floor of every target that sits over an obstacle's top (or under its bottom),
    with room to its footprint's edge, beyond link 1's reach (see the module docstring)."""
    lmin, lmax = task.length_bounds
    home = np.asarray(task.home_base.position, dtype=float)
    R, _, share = _frame(task)
    # link 1's length moves the pivot along R's axis: it matters unless that is vertical
    # (then the least over 141 lengths: not exact, but the lever changes slowly with it)
    vertical = abs(abs(R[2, 2]) - 1.0) < 1e-12 or not task.first_joint_fixed
    link1 = np.array([lmin]) if vertical else np.linspace(lmin, lmax, 141)
    out = []
    for i, tg in enumerate(task.targets):
        p = np.asarray(tg.position, dtype=float)
        if np.linalg.norm(p - home) <= lmax:
            continue  # link 1 alone may reach it: no steered joint before the tip
        for k, o in enumerate(task.obstacles):
            room = o.radius - math.hypot(p[0] - o.x, p[1] - o.y)
            top, bottom = o.z_range
            gap = max(top - p[2], p[2] - bottom) - task.collision_margin
            if room <= 0.0 or gap <= 0.0 or top <= p[2] <= bottom:
                continue
            lever = min(float(_levers(task, p, _least_theta(task, p, ln), ln).min())
                        for ln in link1)
            sigma = math.hypot(math.radians(sigma_angle) * lever, sigma_length * share)
            if sigma == 0.0 or room < ROOM_SIGMAS * sigma:
                break  # no spread, or too little room for the argument (see above)
            pc = 0.5 * math.erfc(gap / sigma / math.sqrt(2.0))
            out.append(TargetFloor(i, k, gap, room, lever, sigma, pc))
            break
    return CollisionFloor(tuple(out), sigma_length, sigma_angle)


def ceiling_text(ceiling: dict, p: float) -> str | None:
    """What :meth:`CollisionFloor.as_dict` (``ceiling``) says about reaching P ≥ ``p``
    with any design, in a clause (None when there is no target over an obstacle)."""
    targets = ceiling.get("targets") or []
    if not targets:
        return None
    worst = max(targets, key=lambda t: t["p_collision"])
    where = (f"target {worst['target']} sits {worst['gap']:g} cm above obstacles"
             f"[{worst['obstacle']}], and the first steered joint's errors alone (a lever "
             f"of at least {worst['lever']:.0f} cm) drop its tip onto it in at least "
             f"{100 * worst['p_collision']:.2f} % of the builds")
    n = len(targets)
    if ceiling["p_one"] < p:
        return (f"no design can reach {p:g}: {where}; the {n} target{'s' if n > 1 else ''}"
                f" above obstacles leave at most about {ceiling['p_all']:.3f}")
    if ceiling["p_all"] < p:
        return (f"hardly any design can reach {p:g}: the {n} targets above obstacles leave "
                f"at most about {ceiling['p_all']:.4f} ({where})")
    return (f"any design at most about {ceiling['p_all']:.4f}: the {n} target"
            f"{'s' if n > 1 else ''} above obstacles ({where})")
