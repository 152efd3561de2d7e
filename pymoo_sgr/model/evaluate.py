"""The batched evaluation kernel: a whole population × every target in one numba loop.

Input is the decision matrix itself and a map from the genotype ψ to its columns;
output is every per-configuration quantity the constraints and the Design need, and the
objectives, constraints and static penalty per individual, so that an optimisation step
does no numpy work besides validating x. Nothing here knows pymoo.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from ..core._numba_cache import ensure_consistent_cache, kernels_cached

ensure_consistent_cache()

from .bending import max_moment, newton_metres, wrinkling_moment  # noqa: E402
from .constraints import (  # noqa: E402
    G_WRINKLING,
    N_G,
    config_constraints,
    n_constraints,
    penalty_terms,
)
from .kinematics import forward_kinematics, sincos_deg_array  # noqa: E402
from .material_loss import effective_lengths_row  # noqa: E402
from .objectives import objective_row, undulation  # noqa: E402
from .phenotype import phenotype, round_scale  # noqa: E402


@dataclass
class Evaluation:
    """Results for N individuals and |t| targets (1-based node and link numbers).

    F (N, 5): IK, LtS, UND, LoS, LEN; G (N, 9·|t|): g1..g9 of each target in turn (with
    the wrinkling check (N, 10·|t|): g1..g10);
    penalty (N,): the static penalty R·Σ terms; per configuration (N, |t|): ik (cm), eps,
    nbar, l_cut (cm of material), reached, und in [0, 1], theta_eps (N, |t|, 2) deg, g
    (N, |t|, 9 or 10); nodes (N, |t|, n+1, 3) (or None) the phenotype's nodes q_1..q_{n+1} (cm),
    folded links collapsed onto the tip (with material lost in bends consecutive nodes are
    the links' effective lengths apart). ``phenotype`` (N, |t|, 8) holds the kernel's rows (ε,
    IK_i, θx_ε, θy_ε, n̄, l_n̄, shortfall, reached) that the properties read.
    """

    F: np.ndarray
    penalty: np.ndarray
    g: np.ndarray
    und: np.ndarray
    phenotype: np.ndarray
    nodes: np.ndarray | None

    @property
    def G(self) -> np.ndarray:
        return self.g.reshape(self.g.shape[0], int(np.prod(self.g.shape[1:])))  # N = 0 too

    @property
    def ik(self) -> np.ndarray:
        return self.phenotype[..., 1]

    @property
    def eps(self) -> np.ndarray:
        return self.phenotype[..., 0].astype(np.int64)

    @property
    def nbar(self) -> np.ndarray:
        return self.phenotype[..., 4].astype(np.int64)

    @property
    def theta_eps(self) -> np.ndarray:
        return self.phenotype[..., 2:4]

    @property
    def l_cut(self) -> np.ndarray:
        return self.phenotype[..., 5]

    @property
    def reached(self) -> np.ndarray:
        return self.phenotype[..., 7] > 0.5


class Scene(NamedTuple):
    """What the kernel needs to know of a task and the problem's options, as arrays.

    targets, ends: (|t|, 3) targets and the far ends of their orientation segments (cm);
    cyls: (|o|, 5) obstacles as the collision checks see them (``geometry.
    collision_cylinders``: grown by the task's body radius + clearance); home_position
    (3,), home_rotation (3, 3): the home base; bounds: (θx_min, θx_max, θy_min, θy_max)
    deg; lmin: the shortest link (cm); zlim: (zmin, zmax) the z-range the nodes must keep
    (``geometry.collision_z_limits``: narrowed by the same margin); round_scale: 10**k to round
    node–segment distances to k decimals as the original does (0: exact); full_sweep:
    check the whole steering sweep at joint ε; sweep_step: its step (deg);
    penalty_weight: R of the static penalty R·Σ terms; body_radius: r (cm) of the
    material lost in bends (``material_loss``), 0 for none (the paper's model);
    wrinkling_moment: the wrinkling moment π p r³ / 2 as a weight's moment (g·cm, see
    ``bending``), 0 for no wrinkling check (no g10); body_mass (g per cm), tip_mass (g).
    """

    targets: np.ndarray
    ends: np.ndarray
    cyls: np.ndarray
    home_position: np.ndarray
    home_rotation: np.ndarray
    bounds: np.ndarray
    lmin: float
    zlim: np.ndarray
    round_scale: float
    full_sweep: bool
    sweep_step: float
    penalty_weight: float
    body_radius: float
    wrinkling_moment: float = 0.0
    body_mass: float = 0.0
    tip_mass: float = 0.0


def make_scene(targets: np.ndarray, ends: np.ndarray, cyls: np.ndarray,
               home_position: np.ndarray, home_rotation: np.ndarray, bounds: np.ndarray,
               lmin: float, zlim: np.ndarray, penalty_weight: float = 100.0,
               round_decimals: int | None = 3, full_sweep: bool = False,
               sweep_step: float = 3.0, body_radius: float = 0.0,
               pressure: float | None = None, body_mass: float = 0.0,
               tip_mass: float = 0.0) -> Scene:
    """A :class:`Scene` with every array contiguous float64 (see its fields); a
    ``pressure`` (kPa) turns on the wrinkling check g10 for a body of radius
    ``body_radius`` (cm)."""
    def arr(a: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(a, dtype=np.float64)

    return Scene(arr(targets).reshape(-1, 3), arr(ends).reshape(-1, 3),
                 arr(cyls).reshape(-1, 5), arr(home_position), arr(home_rotation),
                 arr(bounds), float(lmin), arr(zlim),
                 round_scale(round_decimals),
                 bool(full_sweep), float(sweep_step), float(penalty_weight),
                 float(body_radius),
                 0.0 if pressure is None else
                 float(wrinkling_moment(pressure, body_radius) / newton_metres(1.0)),
                 float(body_mass), float(tip_mass))


class Outputs(NamedTuple):
    """The arrays the kernel writes (see :class:`Evaluation`); ``nodes`` is written only
    when ``store_nodes``."""

    F: np.ndarray
    penalty: np.ndarray
    phenotype: np.ndarray
    und: np.ndarray
    g: np.ndarray
    nodes: np.ndarray
    store_nodes: bool


@njit(cache=True, nogil=True)
def _evaluate_range(lo, hi, x, src, fixed, scene, out):
    """Individuals lo..hi−1 × every target, with scratch arrays of its own.

    x (N, m): decision vectors; src (2|t|+1, n): column of x of each ψ entry (rows θx, θy
    of each target in turn, then the link lengths), −1 where it is ``fixed[r, j]``.
    """
    # the scene's fields as locals, once: read from the bundle inside the loops, each
    # array would cost numba reference-count updates per configuration
    targets, ends, cyls = scene.targets, scene.ends, scene.cyls
    home_position, home_rotation = scene.home_position, scene.home_rotation
    bounds, zlim, lmin = scene.bounds, scene.zlim, scene.lmin
    round_scale, full_sweep, sweep_step = scene.round_scale, scene.full_sweep, scene.sweep_step
    penalty_weight = scene.penalty_weight
    radius = scene.body_radius
    wrinkling, body_mass, tip_mass = scene.wrinkling_moment, scene.body_mass, scene.tip_mass
    T = targets.shape[0]
    n = src.shape[1]
    P = np.empty((n + 1, 3))
    frames = np.empty((n + 1, 3, 3))
    D = np.empty(n + 1)
    A = np.empty((2 * T, n))
    S = np.empty((2 * T, n))
    C = np.empty((2 * T, n))
    L = np.empty(n)
    E = np.empty(n)
    W = np.empty(n)
    Q = np.empty((n + 1, 3))
    t = np.empty(3)
    b = np.empty(3)
    ph = np.empty(8)
    g = np.empty(N_G + 1)
    cand = np.empty(max(cyls.shape[0], 1), dtype=np.int64)
    F, pen, ph_out, und_out, g_out, q_out = (out.F, out.penalty, out.phenotype, out.und,
                                             out.g, out.nodes)
    store_nodes = out.store_nodes
    n_g = g_out.shape[2]
    # the lengths forward kinematics builds with: E, refilled per configuration, with
    # material lost in bends, else the material lengths L themselves (bound once: an
    # array rebound inside the loops costs reference-count updates)
    fk_lens = E if radius > 0.0 else L
    # Per configuration the kernels work on these scratch arrays and the results are
    # copied out element by element: a row view (q_out[i, k], ...) in this loop would
    # cost numba two atomic reference-count updates each, a quarter of the run time.
    for i in range(lo, hi):
        # ψ of individual i: its angle rows θx, θy per target, then the link lengths
        for r in range(2 * T + 1):
            for j in range(n):
                v = x[i, src[r, j]] if src[r, j] >= 0 else fixed[r, j]
                if r < 2 * T:
                    A[r, j] = v
                else:
                    L[j] = v
        sincos_deg_array(A, S, C)
        for k in range(T):
            for c in range(3):
                t[c] = targets[k, c]
                b[c] = ends[k, c]
            # the links' lengths as the genotype bends them (material lost in bends)
            if radius > 0.0:
                effective_lengths_row(S, C, 2 * k, 2 * k + 1, L, radius, E)
            forward_kinematics(S, C, 2 * k, 2 * k + 1, fk_lens, home_position,
                               home_rotation, P, frames)
            phenotype(P, frames, L, fk_lens, radius, t, b, round_scale, Q, D, W, ph)
            und_out[i, k] = undulation(Q, int(ph[0]))
            config_constraints(P, Q, W, ph, t, b, cyls, bounds, lmin, zlim, full_sweep,
                               sweep_step, cand, g)
            if wrinkling > 0.0:  # g10: the worst bending moment over the wrinkling one
                g[G_WRINKLING] = max(0.0, max_moment(Q, L, int(ph[4]), ph[5], body_mass,
                                                     tip_mass) / wrinkling - 1.0)
            for m in range(8):
                ph_out[i, k, m] = ph[m]
            for m in range(n_g):
                g_out[i, k, m] = g[m]
            if store_nodes:
                for j in range(n + 1):
                    for c in range(3):
                        q_out[i, k, j, c] = Q[j, c]
        objective_row(ph_out[i], und_out[i], L, F[i])
        pen[i] = penalty_weight * penalty_terms(g_out[i])


@njit(cache=True, nogil=True)
def _evaluate_kernel(x, src, fixed, scene, out):
    """The whole population on the calling thread (without the GIL, so several Python
    threads can evaluate at once)."""
    _evaluate_range(0, x.shape[0], x, src, fixed, scene, out)


@njit(cache=True, parallel=True, nogil=True)
def _evaluate_kernel_parallel(x, src, fixed, scene, out, n_chunks):
    """The population in n_chunks contiguous chunks on numba's threads. Each individual is
    computed by the same serial code, so results do not depend on the thread count."""
    N = x.shape[0]
    for c in prange(n_chunks):
        _evaluate_range(c * N // n_chunks, (c + 1) * N // n_chunks, x, src, fixed, scene, out)


def evaluate_population(x: np.ndarray, src: np.ndarray, fixed: np.ndarray, scene: Scene,
                        store_nodes: bool = True, threads: int = 1) -> Evaluation:
    """Evaluate N genotypes on the scene's |t| targets.

    x: (N, m) decision vectors; src: (2|t|+1, n) integer map of the genotype ψ (rows θx,
    θy of each target in turn, then the link lengths; degrees and cm) to columns of x,
    −1 where the entry is the constant ``fixed[r, j]`` instead; scene: the task and
    options (:func:`make_scene`); store_nodes: False leaves ``nodes`` None (an
    optimisation does not need them); threads: > 1 splits the population over numba's
    threads (same results; numba's threading layer then starts, and GNU OpenMP's is not
    fork-safe — fork child processes before, or use spawn).
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    src = np.ascontiguousarray(src, dtype=np.int64)
    N = x.shape[0]
    T, n = len(scene.targets), src.shape[1]
    out = Outputs(F=np.empty((N, 5)), penalty=np.empty(N), phenotype=np.empty((N, T, 8)),
                  und=np.empty((N, T)),
                  g=np.empty((N, T, n_constraints(scene.wrinkling_moment > 0.0))),
                  nodes=np.empty((N, T, n + 1, 3) if store_nodes else (1, 1, n + 1, 3)),
                  store_nodes=bool(store_nodes))
    fixed = np.ascontiguousarray(fixed, dtype=np.float64)
    chunks = min(int(threads), N)
    if chunks > 1:
        _evaluate_kernel_parallel(x, src, fixed, scene, out, chunks)
    else:
        _evaluate_kernel(x, src, fixed, scene, out)
    return Evaluation(F=out.F, penalty=out.penalty, g=out.g, und=out.und,
                      phenotype=out.phenotype, nodes=out.nodes if store_nodes else None)


def kernels_ready(threads: int = 1) -> bool:
    """False when the first evaluation with ``threads`` will compile the kernels (nothing
    in numba's cache yet: the first run after installing, about 10–30 s); True otherwise."""
    used = (_evaluate_kernel, _evaluate_kernel_parallel) if threads > 1 else (_evaluate_kernel,)
    return kernels_cached(*used)
