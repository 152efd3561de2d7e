"""The batched evaluation kernel: a whole population × every target in one numba loop.

Input is the decision matrix itself and a map from the genotype ψ to its columns;
output is every per-configuration quantity the constraints and the Design need, and the
objectives, constraints and static penalty per individual, so that an optimisation step
does no numpy work besides validating x. Nothing here knows pymoo.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from ._numba_cache import ensure_consistent_cache

ensure_consistent_cache()

from .constraints import N_G, config_constraints, penalty_terms  # noqa: E402
from .kinematics import forward_kinematics, sincos_deg_array  # noqa: E402
from .objectives import objective_row, undulation  # noqa: E402
from .phenotype import phenotype, round_scale  # noqa: E402


@dataclass
class Evaluation:
    """Results for N individuals and |t| targets (1-based node and link numbers).

    F (N, 5): IK, LtS, UND, LoS, LEN; G (N, 9·|t|): g1..g9 of each target in turn;
    penalty (N,): the static penalty R·Σ terms; per configuration (N, |t|): ik (cm), eps,
    nbar, l_cut (cm), reached, und in [0, 1], theta_eps (N, |t|, 2) deg, g (N, |t|, 9);
    nodes (N, |t|, n+1, 3) (or None) the phenotype's nodes q_1..q_{n+1} (cm), folded
    links collapsed onto the tip. ``phenotype`` (N, |t|, 8) holds the kernel's rows (ε,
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
        return self.g.reshape(self.g.shape[0], -1)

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


@njit(cache=True)
def _evaluate_range(lo, hi, x, src, fixed, targets, ends, cyls, p0, R0, bounds, lmin, zlim,
                    round_scale, full_sweep, step, R_pen, F, pen, ph_out, und_out, g_out,
                    q_out, store_nodes):
    """Individuals lo..hi−1 × every target, with scratch arrays of its own."""
    T = targets.shape[0]
    n = src.shape[1]
    P = np.empty((n + 1, 3))
    R = np.empty((n + 1, 3, 3))
    D = np.empty(n + 1)
    A = np.empty((2 * T, n))
    S = np.empty((2 * T, n))
    C = np.empty((2 * T, n))
    L = np.empty(n)
    Q = np.empty((n + 1, 3))
    t = np.empty(3)
    b = np.empty(3)
    ph = np.empty(8)
    g = np.empty(N_G)
    cand = np.empty(max(cyls.shape[0], 1), dtype=np.int64)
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
            forward_kinematics(S, C, 2 * k, 2 * k + 1, L, p0, R0, P, R)
            phenotype(P, R, L, t, b, round_scale, Q, D, ph)
            und_out[i, k] = undulation(Q, int(ph[0]))
            config_constraints(P, Q, L, ph, t, b, cyls, bounds, lmin, zlim, full_sweep,
                               step, cand, g)
            for m in range(8):
                ph_out[i, k, m] = ph[m]
            for m in range(N_G):
                g_out[i, k, m] = g[m]
            if store_nodes:
                for j in range(n + 1):
                    for c in range(3):
                        q_out[i, k, j, c] = Q[j, c]
        objective_row(ph_out[i], und_out[i], L, F[i])
        pen[i] = R_pen * penalty_terms(g_out[i])


@njit(cache=True)
def _evaluate_kernel(x, src, fixed, targets, ends, cyls, p0, R0, bounds, lmin, zlim,
                     round_scale, full_sweep, step, R_pen, F, pen, ph_out, und_out, g_out,
                     q_out, store_nodes):
    """The whole population on the calling thread."""
    _evaluate_range(0, x.shape[0], x, src, fixed, targets, ends, cyls, p0, R0, bounds, lmin,
                    zlim, round_scale, full_sweep, step, R_pen, F, pen, ph_out, und_out,
                    g_out, q_out, store_nodes)


@njit(cache=True, parallel=True)
def _evaluate_kernel_parallel(x, src, fixed, targets, ends, cyls, p0, R0, bounds, lmin, zlim,
                              round_scale, full_sweep, step, R_pen, F, pen, ph_out, und_out,
                              g_out, q_out, store_nodes, n_chunks):
    """The population in n_chunks contiguous chunks on numba's threads. Each individual is
    computed by the same serial code, so results do not depend on the thread count."""
    N = x.shape[0]
    for c in prange(n_chunks):
        _evaluate_range(c * N // n_chunks, (c + 1) * N // n_chunks, x, src, fixed, targets,
                        ends, cyls, p0, R0, bounds, lmin, zlim, round_scale, full_sweep,
                        step, R_pen, F, pen, ph_out, und_out, g_out, q_out, store_nodes)


def evaluate_population(
    x: np.ndarray,
    src: np.ndarray,
    fixed: np.ndarray,
    targets: np.ndarray,
    ends: np.ndarray,
    cyls: np.ndarray,
    home_position: np.ndarray,
    home_rotation: np.ndarray,
    bounds: np.ndarray,
    lmin: float,
    zlim: np.ndarray,
    R: float = 100.0,
    round_decimals: int | None = 3,
    full_sweep: bool = False,
    sweep_step: float = 3.0,
    store_nodes: bool = True,
    threads: int = 1,
) -> Evaluation:
    """Evaluate N genotypes on |t| targets.

    x: (N, m) decision vectors; src: (2|t|+1, n) integer map of the genotype ψ (rows θx,
    θy of each target in turn, then the link lengths; degrees and cm) to columns of x,
    −1 where the entry is the constant ``fixed[r, j]`` instead; targets, ends: (|t|, 3)
    targets and orientation segment ends; cyls: (|o|, 5) from ``geometry.cylinder_array``;
    bounds: (θx_min, θx_max, θy_min, θy_max); zlim: (zmin, zmax); R: the static penalty's
    weight; round_decimals: round node–segment distances as the original does (None:
    exact); store_nodes: False leaves ``nodes`` None (an optimisation does not need
    them); threads: > 1 splits the population over numba's threads (same results;
    numba's threading layer then starts, and GNU OpenMP's is not fork-safe — fork child
    processes before, or use spawn).
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    src = np.ascontiguousarray(src, dtype=np.int64)
    N = x.shape[0]
    T, n = len(targets), src.shape[1]
    F = np.empty((N, 5))
    pen = np.empty(N)
    ph = np.empty((N, T, 8))
    und = np.empty((N, T))
    g = np.empty((N, T, N_G))
    q = np.empty((N, T, n + 1, 3) if store_nodes else (1, 1, n + 1, 3))
    scale = round_scale(round_decimals)
    args = (
        x, src, np.ascontiguousarray(fixed, dtype=np.float64),
        np.ascontiguousarray(targets, dtype=np.float64),
        np.ascontiguousarray(ends, dtype=np.float64),
        np.ascontiguousarray(cyls, dtype=np.float64).reshape(-1, 5),
        np.asarray(home_position, dtype=np.float64), np.asarray(home_rotation, np.float64),
        np.asarray(bounds, dtype=np.float64), float(lmin), np.asarray(zlim, np.float64),
        scale, bool(full_sweep), float(sweep_step), float(R), F, pen, ph, und, g, q,
        bool(store_nodes),
    )
    chunks = min(int(threads), N)
    if chunks > 1:
        _evaluate_kernel_parallel(*args, chunks)
    else:
        _evaluate_kernel(*args)
    return Evaluation(F=F, penalty=pen, g=g, und=und, phenotype=ph,
                      nodes=q if store_nodes else None)
