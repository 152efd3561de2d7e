"""What to do about a design's tolerance: what its collisions hit, which joint or link its
IK is most sensitive to, and how precisely it must be cut and steered.

:func:`advise` reads a :class:`~pymoo_sgr.robustness.Tolerance` result and its design:

* **collisions**: per target, the share of copies whose configuration hits each obstacle
  (a link touching it, or a steering stub), the upper z-limit or the floor side, from
  :attr:`Tolerance.cause`.
* **sensitivity**: per target, how far the IK moves (mean |ΔIK|, cm) when one joint
  angle is off by 1 degree (either axis, either sign; every other error 0), and when one
  link is cut 1 cm off; the joint and the link that move it most.
* **largest errors**: the largest σ_L and σ_θ (both scaled together from the analysed
  pair, keeping their ratio) at which P(no collision) stays at least ``p`` (0.99), and
  each alone with the other error 0 — found by bisection on the error scale with common
  random numbers (the same standard normals at every scale, drawn from the analysis'
  seed), so the answer is deterministic.
* targets whose designed IK is already above τ.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .design import Design
from .robustness import BuiltDesign, Tolerance, ToleranceError

#: The probability of no collision the advice keeps (the robust search's default too).
DEFAULT_P = 0.99
#: Copies per probability estimate in the bisection (at most the analysis' samples).
ADVICE_SAMPLES = 4000
#: Bisection steps on the error scale (a factor of 2 in 5 steps: about 2 %).
_STEPS = 5
#: Copies per kernel call of the bisection (it stops once too many collide).
_CHUNK = 500
#: The largest error scale tried (× the analysed σ).
_MAX_SCALE = 64.0
#: The largest errors tried: σ_L up to this share of the shortest link, σ_θ up to this
#: many degrees (beyond, the advice says "any error").
LENGTH_CAP = 0.25
ANGLE_CAP = 10.0


@dataclass(frozen=True)
class TargetAdvice:
    """One target: ``hits`` maps what its collisions hit (words) to the share of copies
    (0..1), most frequent first; ``joint`` / ``link`` (1-based) the joint and the link its
    IK is most sensitive to, with the mean |ΔIK| (cm) per degree / per cm; ``ik_designed``
    (cm) and ``above_tau``: the design's own IK is already above τ."""

    target: int
    hits: tuple[tuple[str, float], ...]
    joint: int
    joint_cm_per_deg: float
    link: int
    link_cm_per_cm: float
    ik_designed: float
    above_tau: bool


@dataclass(frozen=True)
class Advice:
    """The result of :func:`advise`: per target (:class:`TargetAdvice`) and the largest
    errors (cm, degrees, 1 σ) at which P(no collision) ≥ ``p``: ``sigma_length`` and
    ``sigma_angle`` together (``scale`` × the analysed ones; None when neither was
    analysed above 0), ``sigma_length_alone`` (exact steering) and ``sigma_angle_alone``
    (exact cutting). A value is ``inf`` when even the largest error tried (σ_L a quarter
    of the shortest link, σ_θ 10 degrees, or 64 × the analysed errors) keeps P ≥ p, 0
    when the design collides as designed. ``samples``: copies per estimate."""

    targets: tuple[TargetAdvice, ...]
    p: float
    sigma_length: float | None
    sigma_angle: float | None
    scale: float | None
    sigma_length_alone: float
    sigma_angle_alone: float
    samples: int
    tau: float
    length_cap: float = float("inf")
    angle_cap: float = ANGLE_CAP

    def summary(self) -> str:
        """The advice in words."""
        lines = ["What the collisions hit, and what the IK is most sensitive to:"]
        for t in self.targets:
            hit = ", ".join(f"{what} {100 * share:.2f} %" for what, share in t.hits[:3])
            lines.append(f"  target {t.target}: " + (f"hits {hit}" if hit else "no collision")
                         + f"; IK most sensitive to joint {t.joint} "
                         f"({t.joint_cm_per_deg:.2f} cm per deg) and link {t.link} "
                         f"({t.link_cm_per_cm:.2f} cm per cm)")
            if t.above_tau:
                lines.append(f"    target {t.target}: IK {t.ik_designed:.3f} cm is already "
                             f"above τ = {self.tau:g} cm as designed: no building precision "
                             "brings it within τ")
        lines.append(f"To keep P(no collision) >= {self.p:g} "
                     f"(estimated from {self.samples} copies):")
        if self.sigma_length_alone == 0.0 and self.sigma_angle_alone == 0.0:
            lines.append("  the design collides as designed: no precision keeps it clear")
            return "\n".join(lines)
        if self.sigma_length is not None and self.sigma_angle is not None:
            if np.isfinite(self.sigma_length) and np.isfinite(self.sigma_angle):
                lines.append(f"  cut to ± {_mm(self.sigma_length)} and steer to "
                             f"± {_deg(self.sigma_angle)} for this design (1 σ; "
                             f"{_times(self.scale)} the errors analysed)")
            else:
                lines.append("  errors of the analysed kind do not matter, up to the "
                             "largest tried")
        cut = (f"cut to ± {_mm(self.sigma_length_alone)}"
               if np.isfinite(self.sigma_length_alone) else
               f"cutting errors up to ± {_mm(self.length_cap)} do not matter")
        steer = (f"steer to ± {_deg(self.sigma_angle_alone)}"
                 if np.isfinite(self.sigma_angle_alone) else
                 f"steering errors up to ± {_deg(self.angle_cap)} do not matter")
        lines.append(f"  with exact steering: {cut}; with exact cutting: {steer}")
        return "\n".join(lines)

    __str__ = summary


def _mm(cm: float) -> str:
    return f"{10 * cm:.2g} mm"


def _deg(deg: float) -> str:
    return f"{deg:.2g} deg"


def _times(scale: float | None) -> str:
    return f"{scale:.2f} ×"


def _hit_names(design: Design) -> list[str]:
    """Words for the cause codes 0..2|o|+1 of :attr:`Tolerance.cause`."""
    obs = [f"obstacles[{k}] at ({o.x:g}, {o.y:g})" for k, o in enumerate(design.task.obstacles)]
    zmin, zmax = design.task.z_limits
    return [*obs, f"the upper z-limit (z = {zmin:g})", f"the floor (z = {zmax:g})",
            *(f"{o} (steering)" for o in obs)]


def _hits(cause: np.ndarray, names: list[str]) -> list[tuple[tuple[str, float], ...]]:
    """Per target: (what, share of copies) pairs, most frequent first."""
    out = []
    for k in range(cause.shape[1]):
        codes, counts = np.unique(cause[:, k][cause[:, k] >= 0], return_counts=True)
        order = np.lexsort((codes, -counts))
        out.append(tuple((names[int(codes[i])], float(counts[i]) / cause.shape[0])
                         for i in order))
    return out


def _sensitivity(built: BuiltDesign) -> tuple[np.ndarray, np.ndarray]:
    """(|t|, n) mean |ΔIK| per degree of each joint and per cm of each link."""
    T, n = built.A.shape[0], built.A.shape[1]
    rows = 4 * n + 2 * n  # joint m: ±1 deg on x, ±1 deg on y; link m: ±1 cm
    dL = np.zeros((rows + 1, n))
    dA = np.zeros((rows + 1, T, n, 2))
    for m in range(n):
        for a in range(2):
            dA[4 * m + 2 * a, :, m, a] = 1.0
            dA[4 * m + 2 * a + 1, :, m, a] = -1.0
        dL[4 * n + 2 * m, m] = 1.0
        dL[4 * n + 2 * m + 1, m] = -1.0
    ik, hit, cause = built.allocate(rows + 1)  # the last row: the design itself
    built.run(dL, dA, 0, ik, hit, cause)
    delta = np.abs(ik[:rows] - ik[rows])
    joints = delta[:4 * n].reshape(n, 4, T).mean(axis=1).T
    links = delta[4 * n:].reshape(n, 2, T).mean(axis=1).T
    if built.first_joint_fixed:
        joints[:, 0] = -1.0  # the mount does not steer: never the advice
    return joints, links


def _largest_scale(f: Callable[[float], float], p: float, top: float = _MAX_SCALE) -> float:
    """The largest s in [0, top] with f(s) >= p (bisection in log s; below 1 down to
    2**-10): 0 if f is below p even there, inf if f(top) >= p."""
    if f(min(1.0, top)) >= p:
        if top <= 1.0:
            return float("inf")
        lo, hi = 1.0, min(2.0, top)
        while f(hi) >= p:
            if hi >= top:
                return float("inf")
            lo, hi = hi, min(2 * hi, top)
    else:
        hi = min(1.0, top)
        lo = hi / 2
        while f(lo) < p:
            lo, hi = lo / 2, lo
            if lo < 2.0 ** -10:
                return 0.0
    for _ in range(_STEPS):
        mid = float(np.sqrt(lo * hi))
        if f(mid) >= p:
            lo = mid
        else:
            hi = mid
    return lo


def advise(design: Design, result: Tolerance, p: float = DEFAULT_P,
           samples: int = ADVICE_SAMPLES) -> Advice:
    """Advice for building ``design`` from its tolerance ``result`` (see the module
    docstring); ``p`` the probability of no collision to keep, ``samples`` the copies per
    estimate of the error search (at most the analysis' own)."""
    if not isinstance(result, Tolerance) or result.cause is None:
        raise ToleranceError("result: expected the Tolerance of pymoo_sgr.tolerance()")
    if not isinstance(design, Design) or design.task.n_targets != result.ik.shape[1]:
        raise ToleranceError("design: expected the Design the tolerance result is of")
    if not (isinstance(p, float | int) and 0.0 < p < 1.0):
        raise ToleranceError(f"p: expected a probability in (0, 1), got {p!r}")
    built = BuiltDesign.of(design)
    T, n = built.A.shape[0], built.A.shape[1]
    S = max(1, min(int(samples), result.samples))
    rng_length, rng_angle = (np.random.default_rng(s)
                             for s in np.random.SeedSequence(result.seed).spawn(2))
    zL = rng_length.standard_normal((S, n))
    zA = rng_angle.standard_normal((S, T, n, 2))
    ik, hit, cause = built.allocate(S)
    allowed = (1.0 - p) * S  # more colliding copies than this: P < p

    def p_clear(sl: float, sa: float) -> float:
        """P(no collision) at these errors; in chunks, stopping (with an estimate below
        p) as soon as too many copies collide."""
        dL = sl * zL
        bad = 0
        for first in range(0, S, _CHUNK):
            last = min(first + _CHUNK, S)
            built.run(dL, sa * zA[first:last], first, ik, hit, cause)
            bad += int(hit[first:last].any(axis=1).sum())
            if bad > allowed:
                return min(p, 1.0 - bad / S) - 1e-12
        return 1.0 - bad / S

    cap_l, cap_a = LENGTH_CAP * design.task.length_bounds[0], ANGLE_CAP
    unit_l = result.sigma_length or 0.5
    unit_a = result.sigma_angle or 1.0
    s_l = _largest_scale(lambda s: p_clear(s * unit_l, 0.0), p, cap_l / unit_l)
    s_a = _largest_scale(lambda s: p_clear(0.0, s * unit_a), p, cap_a / unit_a)
    both = scale = None
    if result.sigma_length > 0 and result.sigma_angle > 0:
        top = min(cap_l / result.sigma_length, cap_a / result.sigma_angle, _MAX_SCALE)
        scale = _largest_scale(lambda s: p_clear(s * result.sigma_length,
                                                 s * result.sigma_angle), p, top)
        both = (scale * result.sigma_length, scale * result.sigma_angle)
    joints, links = _sensitivity(built)
    hits = _hits(result.cause, _hit_names(design))
    targets = tuple(TargetAdvice(
        target=k + 1, hits=hits[k], joint=int(np.argmax(joints[k])) + 1,
        joint_cm_per_deg=float(max(joints[k].max(), 0.0)),
        link=int(np.argmax(links[k])) + 1, link_cm_per_cm=float(links[k].max()),
        ik_designed=float(result.nominal_ik[k]),
        above_tau=bool(result.nominal_ik[k] > result.tau)) for k in range(T))
    return Advice(targets=targets, p=float(p),
                  sigma_length=None if both is None else both[0],
                  sigma_angle=None if both is None else both[1], scale=scale,
                  sigma_length_alone=s_l * unit_l, sigma_angle_alone=s_a * unit_a,
                  samples=S, tau=result.tau, length_cap=cap_l, angle_cap=cap_a)


__all__ = ["ADVICE_SAMPLES", "DEFAULT_P", "Advice", "TargetAdvice", "advise"]
