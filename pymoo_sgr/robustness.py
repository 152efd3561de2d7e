"""Tolerance of a built design: how far it misses when it is cut and steered imprecisely.

Manufacturing and actuation are not exact. :func:`tolerance` draws ``samples`` robots,
each built from the design with random errors, and measures every configuration of
each again:

* **link material**: every link's length L_m + N(0, σ_L), one draw per link and sample,
  shared by all configurations (the robot is cut once). Lengths below 0 count as 0
  (as 1e-9 cm, so that the link's direction stays defined).
* **everted lengths**: the robot does not re-plan. A link the configuration everts fully
  is fully everted at its perturbed length; the partially everted last link n̄ keeps its
  everted length l_n̄ — the eversion is controlled, not the cut — unless the perturbed link
  is shorter, when it is everted to its end; folded links stay folded.
* **joint angles**: every as-built joint angle + N(0, σ_θ), per configuration, joint and
  axis (the actuators err each time). A fixed first joint is the rigid mount at the home
  base, which does not steer and is left as built.

The nodes follow by forward kinematics. Per sample and target: the IK, the distance of
node ε (the design's ε: the robot does not re-plan) to the target's orientation segment,
rounded as the design's own evaluation rounds it (its ``round_decimals``), and whether
the configuration collides — a link touching an obstacle or a node outside the z-limits
(g7), or a steering stub touching one (g8), checked exactly as the evaluation checks
them. With σ_L = σ_θ = 0 every sample is the design itself: its own IK values and
collisions. When the task gives a ``pressure``, each sample's configuration is also
checked for its weight (:mod:`pymoo_sgr.model.bending`: its worst bending moment over the
wrinkling moment, from the perturbed nodes and everted lengths): ``Tolerance.ratio`` and
the share of built robots that hold, :attr:`Tolerance.p_holds`.

Random numbers: the seed's ``numpy.random.SeedSequence`` spawns two streams, each read
by ``numpy.random.default_rng``: the first draws the length errors (samples × n), the
second the angle errors (samples × |t| × n × 2), as standard normals scaled by σ. So the
same seed gives the same samples, and a longer run starts with the samples of a shorter.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from .core.errors import SGRError
from .core.memory import check_memory
from .core.validation import Problems, escape, is_real, show
from .design import Design
from .model.bending import max_moment
from .model.constraints import G_COLLISIONS, G_STEERING, N_G, _steer_hits, config_constraints
from .model.geometry import segment_hits_cylinder
from .model.kinematics import forward_kinematics, sincos_deg_array
from .model.material_loss import effective_lengths_row
from .model.phenotype import segment_distances
from .problem import SGRProblem
from .task.model import Fabrication

#: The defaults of :func:`tolerance` (cm, degrees), shared with the command line.
DEFAULT_SAMPLES = 10_000
DEFAULT_SIGMA_LENGTH = Fabrication.sigma_length
DEFAULT_SIGMA_ANGLE = Fabrication.sigma_angle
DEFAULT_TAU = 0.5
DEFAULT_SEED = 0
#: cm: a link cut shorter than this (an error of its whole length or more) is this long, so
#: that its direction stays defined.
_SHORTEST = 1e-9
#: Samples per block of angle errors (bounds the memory; results do not depend on it).
_BLOCK = 4096


class ToleranceError(SGRError, ValueError):
    """A bad argument to the tolerance analysis."""


@dataclass(frozen=True, eq=False)
class Tolerance:
    """The result of :func:`tolerance` (cm, degrees).

    Attributes:
        ik: (samples, |t|) IK of every sample and target (cm).
        collides: (samples, |t|) whether that sample's configuration collides (g7 or g8).
        nominal_ik: (|t|,) the design's own IK per target (cm).
        samples, sigma_length, sigma_angle, tau, seed: the analysis' settings
            (``tau`` is the default of :meth:`p_within`).
        task_name: the design's task.
        ratio: (samples, |t|) the worst bending moment of that sample's configuration over
            the wrinkling moment (> 1: it wrinkles under its weight), when the task gives
            a pressure; None otherwise.
        pressure: the task's pressure (kPa), or None.
        cause: (samples, |t|) integers, what each colliding configuration hits first (in
            the order of the checks): obstacle k (0-based, a link touches it: 0..|o|−1),
            |o| a node above the upper z-limit, |o| + 1 one below the lower (the floor
            side), |o| + 2 + k a steering stub touching obstacle k; −1 where the
            configuration does not collide (None when not recorded).
    """

    ik: np.ndarray
    collides: np.ndarray
    nominal_ik: np.ndarray
    samples: int
    sigma_length: float
    sigma_angle: float
    tau: float
    seed: int
    task_name: str = "task"
    ratio: np.ndarray | None = None
    pressure: float | None = None
    cause: np.ndarray | None = None

    @property
    def collision_free(self) -> np.ndarray:
        """(samples,) True where no configuration of the sample collides."""
        return ~self.collides.any(axis=1)

    @property
    def p_collision_free(self) -> float:
        """The share of samples in which no configuration collides."""
        return float(np.mean(self.collision_free))

    @property
    def holds(self) -> np.ndarray | None:
        """(samples,) True where every configuration of the sample holds its weight (None
        without a pressure)."""
        return None if self.ratio is None else np.all(self.ratio <= 1.0, axis=1)

    @property
    def p_holds(self) -> float | None:
        """The share of built robots (samples) in which every configuration holds its
        weight without wrinkling; None when the task gives no pressure."""
        holds = self.holds
        return None if holds is None else float(np.mean(holds))

    def p_within(self, tau: float | None = None) -> float:
        """The share of samples in which every target's IK is at most ``tau`` cm
        (default: the analysis' ``tau``)."""
        tau = self.tau if tau is None else _non_negative(tau, "tau")
        return float(np.mean(np.all(self.ik <= tau, axis=1)))

    def quantile(self, q: float) -> np.ndarray:
        """(|t|,) the q-quantile (0 ≤ q ≤ 1) of each target's IK (cm)."""
        q = _non_negative(q, "q")
        if q > 1:
            raise ToleranceError(f"q: expected a quantile in [0, 1], got {q!r}")
        return np.quantile(self.ik, q, axis=0)

    def summary(self) -> str:
        """A table per target (IK as designed, median and 95th percentile over the
        samples) and the probabilities."""
        med, p95 = self.quantile(0.5), self.quantile(0.95)
        hit = self.collides.mean(axis=0)
        lines = [
            f"Tolerance of the {escape(self.task_name)} design: {self.samples} samples, link "
            f"lengths ± {self.sigma_length:g} cm, joint angles ± {self.sigma_angle:g} deg "
            f"(1 σ), seed {self.seed}",
            "  target   IK designed   IK median   IK 95 %   collides",
        ]
        for i in range(self.ik.shape[1]):
            lines.append(f"  {i + 1:>6}   {self.nominal_ik[i]:8.3f} cm {med[i]:8.3f} cm "
                         f"{p95[i]:7.3f} cm   {100 * hit[i]:6.2f} %")
        both = float(np.mean(np.all(self.ik <= self.tau, axis=1) & self.collision_free))
        lines += [f"  P(every target within {self.tau:g} cm) = {self.p_within():.4f}",
                  f"  P(no collision)                = {self.p_collision_free:.4f}",
                  f"  P(both)                        = {both:.4f}"]
        if self.p_holds is not None:
            lines.append(f"  P(holds its weight at {self.pressure:g} kPa) = {self.p_holds:.4f}")
        return "\n".join(lines)

    __str__ = summary


def _checks() -> Problems:
    return Problems(lambda probs: ToleranceError(probs[0]), first=True)


def _non_negative(v: Any, name: str, magnitude: str | None = None) -> float:
    """A finite number >= 0 (within the package's limit ``magnitude``, "length": cm or
    "angle": degrees, when given), or one ToleranceError naming ``name``."""
    p = _checks()
    if not is_real(v):
        p.add(name, f"expected a number, got {type(v).__name__} {show(v)}")
    got = p.number(name, v, what="a finite number >= 0", magnitude=magnitude)
    if got is not None and got < 0:
        p.add(name, f"expected a finite number >= 0, got {show(v)}")
    return got  # type: ignore[return-value]


def _integer(v: Any, name: str, minimum: int, maximum: str | None = None) -> int:
    return _checks().integer(name, v, minimum, maximum)  # type: ignore[return-value]


#: Codes of :attr:`Tolerance.cause` beyond the obstacle numbers 0..|o|−1 (a link touches
#: that obstacle): a node above the upper z-limit / below the lower (the floor), and a
#: steering stub touching obstacle k is |o| + 2 + k; −1 where the sample does not collide.
CAUSE_NONE = -1
#: the kernel's ratio argument when no wrinkling check is made (never written)
_NO_RATIO = np.empty((1, 1))


@njit(cache=True, nogil=True)
def _collision_cause(Q, W, ph, t, cyls, zlim, lmin, full_sweep, step, cand):
    """What a colliding configuration hits first in the order of the checks (the g7
    walk over links 1..n̄, then the g8 steering stubs): see :data:`CAUSE_NONE`."""
    n_o = cyls.shape[0]
    nbar = int(ph[4])
    for k in range(nbar):
        for o in range(n_o):
            if segment_hits_cylinder(Q[k, 0], Q[k, 1], Q[k, 2], Q[k + 1, 0], Q[k + 1, 1],
                                     Q[k + 1, 2], cyls, o):
                return o
        if Q[k, 2] < zlim[0]:
            return n_o
        if Q[k, 2] > zlim[1]:
            return n_o + 1
    ie = int(ph[0]) - 1
    for j in range(1, ie + 1):
        if j < ie:
            d1x, d1y, d1z = Q[j + 1, 0] - Q[j, 0], Q[j + 1, 1] - Q[j, 1], Q[j + 1, 2] - Q[j, 2]
            sweep = True
        else:
            d1x, d1y, d1z = t[0] - Q[j, 0], t[1] - Q[j, 1], t[2] - Q[j, 2]
            sweep = full_sweep
        for o in range(n_o):
            if _steer_hits(Q, j, d1x, d1y, d1z, sweep, lmin, step, cyls[o:o + 1], cand):
                return n_o + 2 + o
    return CAUSE_NONE


@njit(cache=True, nogil=True)
def _sample_kernel(A, E, full, L, dL, dA, first, eps, nbar, scene, ik, hit, cause, ratio):
    """Samples first..first+len(dA)−1: ik, hit, cause and ratio (samples, |t|) for the
    perturbed robots (ratio: the worst bending moment over the wrinkling moment, written
    only when the scene has a wrinkling check).

    A (|t|, n, 2), E (|t|, n): the design as built (material); full (|t|, n): link fully
    everted; L (n,) material lengths; dL (samples, n) and dA (block, |t|, n, 2) the
    errors; scene: the task and the design's evaluation options (``evaluate.Scene``) —
    with its body radius > 0, each perturbed link reaches its effective length; cause
    (samples, |t|) int: what a colliding configuration hits (:func:`_collision_cause`).
    """
    T, n = A.shape[0], A.shape[1]
    # the scene's fields as locals, once (as in evaluate._evaluate_range: an array read
    # from the bundle inside the loops costs numba reference-count updates each time)
    targets, ends, cyls = scene.targets, scene.ends, scene.cyls
    home_position, home_rotation = scene.home_position, scene.home_rotation
    bounds, zlim, lmin = scene.bounds, scene.zlim, scene.lmin
    round_scale, full_sweep, sweep_step = scene.round_scale, scene.full_sweep, scene.sweep_step
    radius = scene.body_radius
    wrinkling, body_mass, tip_mass = scene.wrinkling_moment, scene.body_mass, scene.tip_mass
    ang = np.empty((2 * T, n))
    S = np.empty((2 * T, n))
    C = np.empty((2 * T, n))
    Lp = np.empty(n)
    Ek = np.empty(n)
    W = np.empty(n)
    P = np.empty((n + 1, 3))
    R = np.empty((n + 1, 3, 3))
    D = np.empty(n + 1)
    t = np.empty(3)
    b = np.empty(3)
    ph = np.empty(8)
    g = np.empty(N_G)
    cand = np.empty(max(cyls.shape[0], 1), dtype=np.int64)
    for r in range(dA.shape[0]):
        s = first + r
        for m in range(n):
            Lp[m] = max(L[m] + dL[s, m], _SHORTEST)
        for k in range(T):
            for m in range(n):
                ang[2 * k, m] = A[k, m, 0] + dA[r, k, m, 0]
                ang[2 * k + 1, m] = A[k, m, 1] + dA[r, k, m, 1]
        sincos_deg_array(ang, S, C)
        for k in range(T):
            for c in range(3):
                t[c] = targets[k, c]
                b[c] = ends[k, c]
            for m in range(n):
                if full[k, m]:
                    Ek[m] = Lp[m]
                elif E[k, m] > 0.0:
                    Ek[m] = min(E[k, m], Lp[m])
                else:
                    Ek[m] = 0.0
            if radius > 0.0:  # what the everted material reaches, bent as built
                effective_lengths_row(S, C, 2 * k, 2 * k + 1, Ek, radius, W)
            else:
                for m in range(n):
                    W[m] = Ek[m]
            forward_kinematics(S, C, 2 * k, 2 * k + 1, W, home_position, home_rotation, P, R)
            segment_distances(P, t, b, round_scale, D)
            e = eps[k]
            ik[s, k] = D[e - 1]
            # the constraint kernel's phenotype row: ε, IK, θε, n̄, l_n̄, shortfall, reached
            ph[0] = e
            ph[1] = D[e - 1]
            ph[2] = ang[2 * k, min(e, n) - 1]
            ph[3] = ang[2 * k + 1, min(e, n) - 1]
            ph[4] = nbar[k]
            ph[5] = Ek[nbar[k] - 1]
            ph[6] = 0.0
            ph[7] = 1.0
            config_constraints(P, P, W, ph, t, b, cyls, bounds, lmin, zlim, full_sweep,
                               sweep_step, cand, g)
            hit[s, k] = g[G_COLLISIONS] > 0.0 or g[G_STEERING] > 0.0
            cause[s, k] = CAUSE_NONE if not hit[s, k] else _collision_cause(
                P, W, ph, t, cyls, zlim, lmin, full_sweep, sweep_step, cand)
            if wrinkling > 0.0:  # the perturbed robot's weight on its perturbed nodes
                ratio[s, k] = max_moment(P, Ek, nbar[k], Ek[nbar[k] - 1], body_mass,
                                         tip_mass) / wrinkling


@dataclass(frozen=True, eq=False)
class BuiltDesign:
    """A design as the sample kernel reads it: as-built angles A (|t|, n, 2) and everted
    lengths E (|t|, n), ``full`` (links fully everted), material lengths L (n,), ε and n̄
    per target, and the scene of the design's own evaluation options (with the task's
    collision margin). :meth:`run` measures perturbed copies of it."""

    A: np.ndarray
    E: np.ndarray
    full: np.ndarray
    L: np.ndarray
    eps: np.ndarray
    nbar: np.ndarray
    scene: Any
    first_joint_fixed: bool

    @classmethod
    def of(cls, design: Design) -> BuiltDesign:
        configs = design.configurations
        A = np.ascontiguousarray(np.stack([c.joint_angles for c in configs]), dtype=float)
        E = np.ascontiguousarray(np.stack([c.everted_lengths for c in configs]), dtype=float)
        L = np.ascontiguousarray(design.link_lengths, dtype=float)
        return cls(A=A, E=E, full=E >= L, L=L,
                   eps=np.array([c.eps for c in configs], dtype=np.int64),
                   nbar=np.array([c.n_bar for c in configs], dtype=np.int64),
                   scene=SGRProblem(design.task, **design.problem).scene,
                   first_joint_fixed=design.task.first_joint_fixed)

    def allocate(self, samples: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Empty (ik, hit, cause) arrays for ``samples`` copies."""
        T = self.A.shape[0]
        return (np.empty((samples, T)), np.empty((samples, T), dtype=np.bool_),
                np.empty((samples, T), dtype=np.int64))

    def run(self, dL: np.ndarray, dA: np.ndarray, first: int, ik: np.ndarray,
            hit: np.ndarray, cause: np.ndarray, ratio: np.ndarray | None = None) -> None:
        """Copies first..first+len(dA)−1 with length errors dL[first + r] (cm) and angle
        errors dA[r] (|t|, n, 2) (deg) into ik, hit and cause (see :class:`Tolerance`),
        and into ratio (samples, |t|) when given and the task gives a pressure.
        A fixed first joint is the mount at the home base: its errors are set to 0."""
        if self.first_joint_fixed:
            dA[:, :, 0, :] = 0.0  # the mount at the home base does not steer
        _sample_kernel(self.A, self.E, self.full, self.L, dL, dA, first, self.eps,
                       self.nbar, self.scene, ik, hit, cause,
                       _NO_RATIO if ratio is None else ratio)


def tolerance(design: Design, samples: int = DEFAULT_SAMPLES,
              sigma_length: float = DEFAULT_SIGMA_LENGTH,
              sigma_angle: float = DEFAULT_SIGMA_ANGLE, tau: float = DEFAULT_TAU,
              seed: int = DEFAULT_SEED) -> Tolerance:
    """How the design fares when built with random errors (see the module docstring).

    Args:
        design: the design (e.g. ``SGRProblem.decode(x)`` or ``load_design(path)``).
        samples: robots to draw (>= 1).
        sigma_length: standard deviation of each link's material length (cm, >= 0).
        sigma_angle: standard deviation of each joint angle, per axis (degrees, >= 0).
        tau: the IK (cm) a target must be within for :meth:`Tolerance.p_within`.
        seed: an integer >= 0, the entropy of the ``numpy.random.SeedSequence`` whose two
            children draw the length and the angle errors (see the module docstring).

    Returns:
        A :class:`Tolerance` with the IK and collisions of every sample.
    """
    if not isinstance(design, Design):
        raise ToleranceError(f"design: expected a pymoo_sgr Design, got "
                             f"{type(design).__name__}")
    samples = _integer(samples, "samples", 1, "samples")
    sigma_length = _non_negative(sigma_length, "sigma_length", "length")
    sigma_angle = _non_negative(sigma_angle, "sigma_angle", "angle")
    tau = _non_negative(tau, "tau")
    seed = _integer(seed, "seed", 0)
    T, n = design.task.n_targets, design.task.n_links
    check_memory(f"samples: {samples} robots", 2 * samples * (8 * n + 9 * T)
                 + min(samples, _BLOCK) * T * n * 2 * 8 * 2, ToleranceError)
    built = BuiltDesign.of(design)
    rng_length, rng_angle = (np.random.default_rng(s)
                             for s in np.random.SeedSequence(seed).spawn(2))
    dL = sigma_length * rng_length.standard_normal((samples, n))
    ik, hit, cause = built.allocate(samples)
    ratio = np.empty((samples, T)) if design.task.checks_wrinkling else None
    for first in range(0, samples, _BLOCK):
        size = min(_BLOCK, samples - first)
        dA = sigma_angle * rng_angle.standard_normal((size, T, n, 2))
        built.run(dL, dA, first, ik, hit, cause, ratio)
    configs = design.configurations
    task = design.task
    return Tolerance(ik=ik, collides=hit, nominal_ik=np.array([c.ik for c in configs]),
                     samples=samples, sigma_length=sigma_length, sigma_angle=sigma_angle,
                     tau=tau, seed=seed, task_name=task.name, cause=cause,
                     ratio=ratio, pressure=task.pressure)


#: The cutting tolerances (σ_L, cm) :func:`cutting_tolerance` chooses from, finest first.
CUT_SIGMAS = (0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0)
#: The share of builds that must keep every target within τ for a cutting tolerance.
CUT_CONFIDENCE = 0.95
#: Samples per candidate σ_L (the same seed for each: common random numbers).
CUT_SAMPLES = 400


def cutting_tolerance(design: Design, tau: float = DEFAULT_TAU,
                      confidence: float = CUT_CONFIDENCE, samples: int = CUT_SAMPLES,
                      seed: int = DEFAULT_SEED) -> float | None:
    """The coarsest cutting tolerance of :data:`CUT_SIGMAS` (σ_L, cm; joint angles exact)
    with which at least ``confidence`` of ``samples`` builds keep every target within
    ``tau`` cm (:meth:`Tolerance.p_within`); None when even the finest does not (a design
    whose own IK exceeds ``tau`` has none). Cheap: a few thousand perturbed robots."""
    p = _checks()
    got = p.number("confidence", confidence, what="a share in (0, 1]")
    if got is None or not 0 < got <= 1:
        p.add("confidence", f"expected a share in (0, 1], got {show(confidence)}")
    if np.any(np.array([c.ik for c in design.configurations]) > tau):
        return None
    best = None
    for sigma in CUT_SIGMAS:
        result = tolerance(design, samples=samples, sigma_length=sigma, sigma_angle=0.0,
                           tau=tau, seed=seed)
        if result.p_within() < confidence:
            break
        best = sigma
    return best
