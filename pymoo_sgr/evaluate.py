"""The batched evaluation kernel: a whole population × every target in one numba loop.

Input is the phenotype-free genotype (angles per configuration and shared link lengths);
output is every per-configuration quantity the objectives, constraints and the Design
need. Nothing here knows pymoo.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from ._numba_cache import ensure_consistent_cache

ensure_consistent_cache()

from .constraints import N_G, config_constraints  # noqa: E402
from .kinematics import forward_kinematics  # noqa: E402
from .objectives import undulation  # noqa: E402
from .phenotype import phenotype  # noqa: E402


@dataclass
class Evaluation:
    """Per-configuration results for N individuals and |t| targets (1-based indices).

    ik (N, t) cm; eps, nbar (N, t) int; theta_eps (N, t, 2) deg; l_cut (N, t) cm;
    reached (N, t) bool; und (N, t) in [0, 1]; g (N, t, 9); nodes (N, t, n+1, 3) (or None) the
    phenotype's nodes q_1..q_{n+1} (cm), folded links collapsed onto the tip.
    """

    ik: np.ndarray
    eps: np.ndarray
    nbar: np.ndarray
    theta_eps: np.ndarray
    l_cut: np.ndarray
    reached: np.ndarray
    und: np.ndarray
    g: np.ndarray
    nodes: np.ndarray | None


@njit(cache=True)
def _evaluate_range(lo, hi, ang, lens, targets, ends, cyls, p0, R0, bounds, lmin, zlim,
                    round_scale, full_sweep, step, ph_out, und_out, g_out, q_out,
                    store_nodes):
    """Individuals lo..hi−1 × every target, with scratch arrays of its own."""
    T, n = ang.shape[1], ang.shape[2]
    P = np.empty((n + 1, 3))
    R = np.empty((n + 1, 3, 3))
    M = np.empty((3, 3))
    Qs = np.empty((n + 1, 3))
    cand = np.empty(max(cyls.shape[0], 1), dtype=np.int64)
    for i in range(lo, hi):
        for k in range(T):
            forward_kinematics(ang[i, k], lens[i], p0, R0, P, R, M)
            Q = q_out[i, k] if store_nodes else Qs
            ph = ph_out[i, k]
            phenotype(P, R, lens[i], targets[k], ends[k], round_scale, Q, M, ph)
            und_out[i, k] = undulation(Q, int(ph[0]))
            config_constraints(P, Q, lens[i], ph, targets[k], ends[k], cyls, bounds,
                               lmin, zlim, full_sweep, step, cand, g_out[i, k])


@njit(cache=True)
def _evaluate_kernel(ang, lens, targets, ends, cyls, p0, R0, bounds, lmin, zlim,
                     round_scale, full_sweep, step, ph_out, und_out, g_out, q_out,
                     store_nodes):
    """The whole population on the calling thread."""
    _evaluate_range(0, ang.shape[0], ang, lens, targets, ends, cyls, p0, R0, bounds, lmin,
                    zlim, round_scale, full_sweep, step, ph_out, und_out, g_out, q_out,
                    store_nodes)


@njit(cache=True, parallel=True)
def _evaluate_kernel_parallel(ang, lens, targets, ends, cyls, p0, R0, bounds, lmin, zlim,
                              round_scale, full_sweep, step, ph_out, und_out, g_out, q_out,
                              store_nodes, n_chunks):
    """The population in n_chunks contiguous chunks on numba's threads. Each pair is
    computed by the same serial code, so results do not depend on the thread count."""
    N = ang.shape[0]
    for c in prange(n_chunks):
        _evaluate_range(c * N // n_chunks, (c + 1) * N // n_chunks, ang, lens, targets, ends,
                        cyls, p0, R0, bounds, lmin, zlim, round_scale, full_sweep, step,
                        ph_out, und_out, g_out, q_out, store_nodes)


def evaluate_population(
    ang: np.ndarray,
    lens: np.ndarray,
    targets: np.ndarray,
    ends: np.ndarray,
    cyls: np.ndarray,
    home_position: np.ndarray,
    home_rotation: np.ndarray,
    bounds: np.ndarray,
    lmin: float,
    zlim: np.ndarray,
    round_decimals: int | None = 3,
    full_sweep: bool = False,
    sweep_step: float = 3.0,
    store_nodes: bool = True,
    threads: int = 1,
) -> Evaluation:
    """Evaluate N genotypes on |t| targets.

    ang: (N, t, n, 2) joint angles (θx, θy) in degrees, first joint included;
    lens: (N, n) link lengths in cm; targets, ends: (t, 3) targets and orientation
    segment ends; cyls: (|o|, 5) from ``geometry.cylinder_array``; bounds:
    (θx_min, θx_max, θy_min, θy_max); zlim: (zmin, zmax); round_decimals: round
    node–segment distances as the original does (None: exact); store_nodes: False
    leaves ``nodes`` None (an optimisation does not need them); threads: > 1 splits the
    population over numba's threads (same results; numba's threading layer then starts,
    and GNU OpenMP's is not fork-safe — fork child processes before, or use spawn).
    """
    ang = np.ascontiguousarray(ang, dtype=np.float64)
    lens = np.ascontiguousarray(lens, dtype=np.float64)
    N, T, n = ang.shape[:3]
    ph = np.empty((N, T, 8))
    und = np.empty((N, T))
    g = np.empty((N, T, N_G))
    q = np.empty((N, T, n + 1, 3) if store_nodes else (1, 1, n + 1, 3))
    scale = 0.0 if round_decimals is None else float(10.0**round_decimals)
    args = (
        ang, lens, np.ascontiguousarray(targets, dtype=np.float64),
        np.ascontiguousarray(ends, dtype=np.float64),
        np.ascontiguousarray(cyls, dtype=np.float64).reshape(-1, 5),
        np.asarray(home_position, dtype=np.float64), np.asarray(home_rotation, np.float64),
        np.asarray(bounds, dtype=np.float64), float(lmin), np.asarray(zlim, np.float64),
        scale, bool(full_sweep), float(sweep_step), ph, und, g, q, bool(store_nodes),
    )
    chunks = min(int(threads), N)
    if chunks > 1:
        _evaluate_kernel_parallel(*args, chunks)
    else:
        _evaluate_kernel(*args)
    return Evaluation(
        ik=ph[..., 1].copy(),
        eps=ph[..., 0].astype(np.int64),
        nbar=ph[..., 4].astype(np.int64),
        theta_eps=ph[..., 2:4].copy(),
        l_cut=ph[..., 5].copy(),
        reached=ph[..., 7] > 0.5,
        und=und,
        g=g,
        nodes=q if store_nodes else None,
    )
