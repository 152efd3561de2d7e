"""The five objectives (SPEC §6), in Rank Partitioning priority order.

f1 IK: mean node–segment distance of node ε (cm); f2 LtS ("links to segment"):
Σ (ε_i − 1); f3 UND: undulation as an integer percentage; f4 LoS ("links on segment"):
Σ (n̄_i − ε_i + 1); f5 LEN: everted length of the longest configuration (cm).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: Objective names in SGRProblem's column order (the paper's priority order).
OBJECTIVES: tuple[str, ...] = ("IK", "LtS", "UND", "LoS", "LEN")

_SIGN_TOL = 1e-9  # rad: angle differences below this count as zero (SPEC §6)


@njit(cache=True, inline="always")
def _sign_tol(x):
    if x > _SIGN_TOL:
        return 1
    if x < -_SIGN_TOL:
        return -1
    return 0


@njit(cache=True)
def undulation(Q, eps):
    """und_i of one configuration from its phenotype nodes Q (n+1, 3) and 1-based ε.

    m = min(ε + 1, n + 1); und = (x-sign changes + y-sign changes) / 2 / (m − 3) over the
    bending directions of consecutive links q_1..q_m, 0 when m < 4.
    """
    n1 = Q.shape[0]
    m = min(eps + 1, n1)
    if m < 4:
        return 0.0
    changes = 0
    psx = 0
    psy = 0
    for j in range(m - 2):
        vx = Q[j + 1, 0] - Q[j, 0]
        vy = Q[j + 1, 1] - Q[j, 1]
        vz = Q[j + 1, 2] - Q[j, 2]
        wx = Q[j + 2, 0] - Q[j + 1, 0]
        wy = Q[j + 2, 1] - Q[j + 1, 1]
        wz = Q[j + 2, 2] - Q[j + 1, 2]
        sx = _sign_tol(math.atan2(vz, vy) - math.atan2(wz, wy))
        sy = _sign_tol(math.atan2(vx, vz) - math.atan2(wx, wz))
        if j > 0:
            if sx != psx:
                changes += 1
            if sy != psy:
                changes += 1
        psx = sx
        psy = sy
    return changes / 2.0 / (m - 3)


def round_half_away(x: np.ndarray) -> np.ndarray:
    """Round to the nearest integer, halves away from zero (MATLAB's ``round``)."""
    return np.sign(x) * np.floor(np.abs(x) + 0.5)


def aggregate(ik, eps, nbar, lcut, und, lens) -> np.ndarray:
    """The objective matrix F (N, 5) from per-configuration phenotype arrays (N, |t|).

    lens is (N, n). LEN_i = Σ_{j<n̄_i} l_j + l_n̄,i, and LEN = max_i LEN_i.
    """
    n = lens.shape[1]
    csum = np.concatenate([np.zeros((lens.shape[0], 1)), np.cumsum(lens, axis=1)], axis=1)
    before = np.take_along_axis(csum, np.clip(nbar - 1, 0, n), axis=1)
    F = np.empty((ik.shape[0], 5))
    F[:, 0] = ik.mean(axis=1)
    F[:, 1] = (eps - 1).sum(axis=1)
    F[:, 2] = round_half_away(100.0 * und.mean(axis=1))
    F[:, 3] = (nbar - eps + 1).sum(axis=1)
    F[:, 4] = (before + lcut).max(axis=1)
    return F
