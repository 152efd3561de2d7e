"""Bending moments from the weight of the body and the tip, and the wrinkling limit.

z points down, so gravity acts along +z and a weight's moment about a node comes from
its horizontal (xy) offset. For a configuration with nodes q_1..q_{n̄+1} as built and
everted (material) lengths e_j, link j's mass μ·e_j sits at the midpoint of its two
nodes and the tip mass m_t at q_{n̄+1}; the bending moment about node k (k = 1..n̄) is

    M_k = g·|Σ_{j ≥ k} μ e_j ((q_j + q_{j+1})/2 − q_k)_xy + m_t (q_{n̄+1} − q_k)_xy|.

An inflated thin-walled tube of radius r at gauge pressure p starts to wrinkle when the
bending moment reaches π p r³ / 2 (Comer & Levy 1963; it collapses near π p r³).

Units: lengths in cm and masses in g inside (the kernel's moments are in g·cm); the
conversions to N·m and kPa are :func:`newton_metres`, :func:`wrinkling_moment` and
:func:`pressure_needed`. This module knows no task.
"""

from __future__ import annotations

import math

import numpy as np

from ..core._jit import kernel

#: Standard gravity (m/s²).
GRAVITY = 9.80665
#: N·m per g·cm of weight lever: g · (1 g = 1e-3 kg) · (1 cm = 1e-2 m).
_NM_PER_GCM = GRAVITY * 1e-5


@kernel
def max_moment(Q, L, nbar, l_cut, body_mass, tip_mass):
    """The largest bending moment max_k M_k / g over nodes 1..n̄ of one configuration, in
    g·cm (mass times horizontal lever; :func:`newton_metres` converts).

    Q: (n+1, 3) the nodes as built (folded links collapsed onto the tip, so Q[n̄] is the
    tip); L: (n,) material link lengths; nbar: n̄; l_cut: the material everted of link n̄;
    body_mass: g per cm; tip_mass: g. One backward pass with running sums of mass and
    mass-weighted position beyond each node.
    """
    s0 = tip_mass
    sx = tip_mass * Q[nbar, 0]
    sy = tip_mass * Q[nbar, 1]
    best = 0.0
    for k in range(nbar - 1, -1, -1):
        m = body_mass * (l_cut if k == nbar - 1 else L[k])
        s0 += m
        sx += 0.5 * m * (Q[k, 0] + Q[k + 1, 0])
        sy += 0.5 * m * (Q[k, 1] + Q[k + 1, 1])
        mx = sx - s0 * Q[k, 0]
        my = sy - s0 * Q[k, 1]
        best = max(best, math.sqrt(mx * mx + my * my))
    return best


def node_moments(nodes: np.ndarray, everted: np.ndarray, body_mass: float,
                 tip_mass: float) -> np.ndarray:
    """M_k (N·m) about every node k = 1..n of a stack of configurations.

    nodes: (..., n+1, 3) cm as built, folded links collapsed onto the tip (the last node);
    everted: (..., n) cm of material (0 for folded links); masses in g per cm and g.
    Nodes after n̄ sit at the tip and carry 0.
    """
    q = np.asarray(nodes, dtype=float)[..., :2]
    e = np.asarray(everted, dtype=float)
    m = body_mass * e                                            # (..., n) g
    mid = 0.5 * (q[..., :-1, :] + q[..., 1:, :])                 # (..., n, 2)
    # suffix sums over links j >= k, plus the tip
    mass = np.flip(np.cumsum(np.flip(m, -1), -1), -1) + tip_mass
    first = np.flip(np.cumsum(np.flip(m[..., None] * mid, -2), -2), -2)
    first = first + tip_mass * q[..., -1:, :]
    lever = first - mass[..., None] * q[..., :-1, :]
    return newton_metres(np.hypot(lever[..., 0], lever[..., 1]))


def newton_metres(moment_gcm: np.ndarray | float) -> np.ndarray | float:
    """A moment of weight in g·cm (mass × lever) in N·m."""
    return moment_gcm * _NM_PER_GCM


def wrinkling_moment(pressure: float, radius: float) -> float:
    """π p r³ / 2 in N·m: the bending moment at which a tube of radius r (cm) inflated to
    p (kPa, gauge) starts to wrinkle."""
    return math.pi * (pressure * 1e3) * (radius * 1e-2) ** 3 / 2.0


def pressure_needed(moment: np.ndarray | float, radius: float) -> np.ndarray | float:
    """2·M / (π r³) in kPa: the least pressure at which a tube of radius r (cm) carries
    the moment M (N·m) without wrinkling (inf for r = 0 and M > 0)."""
    m = np.asarray(moment, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = np.where(m > 0, 2.0 * m / (math.pi * (radius * 1e-2) ** 3) / 1e3, 0.0)
    return p if p.ndim else float(p)
