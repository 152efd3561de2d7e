"""The five objectives, in Rank Partitioning priority order, and the names of
every objective a problem can have.

f1 IK: mean node–segment distance of node ε (cm); f2 LtS ("links to segment"):
Σ (ε_i − 1); f3 UND: undulation as an integer percentage; f4 LoS ("links on segment"):
Σ (n̄_i − ε_i + 1); f5 LEN: everted length of the longest configuration (cm). The
optional sixth, TRAVEL, is the visiting plan's total retract + grow length
(cm); it is computed outside the kernel (:mod:`pymoo_sgr.model.plan`). Every objective's
unit, decimals, default bin and (beyond the five) function are registered once in
:mod:`pymoo_sgr.model.objective_registry`, with the plugins' own.
"""

from __future__ import annotations

import math
from typing import Any

from ..core._jit import kernel

#: Objective names in SGRProblem's column order (the paper's priority order).
OBJECTIVES: tuple[str, ...] = ("IK", "LtS", "UND", "LoS", "LEN")
#: The objectives whose values are whole numbers (link counts, the rounded percentage).
COUNT_OBJECTIVES: tuple[str, ...] = ("LtS", "UND", "LoS")
#: The optional sixth objective: the visiting plan's total (cm), ``SGRProblem(travel=True)``.
TRAVEL = "TRAVEL"
#: The package's own objectives, in SGRProblem's column order: the paper's five, then
#: TRAVEL (a plugin's come after them: ``OBJECTIVE_REGISTRY.names()``).
ALL_OBJECTIVES: tuple[str, ...] = (*OBJECTIVES, TRAVEL)


def objective_names(problem: Any = None, travel: bool = False) -> tuple[str, ...]:
    """The names of a problem's objectives, in its column order.

    A problem that names its own (``problem.objective_names``, as SGRProblem does) gets
    those; any other problem, or none, the paper's five (``travel=True``: and TRAVEL).
    """
    names = getattr(problem, "objective_names", None)
    if names is not None:
        return tuple(names)
    return ALL_OBJECTIVES if travel else OBJECTIVES

_SIGN_TOL = 1e-9  # rad: angle differences below this count as zero


@kernel(inline="always")
def _sign_tol(x):
    if x > _SIGN_TOL:
        return 1
    if x < -_SIGN_TOL:
        return -1
    return 0


@kernel
def _turn_sign(px, py, qx, qy):
    """sign, with the ±1e-9 rad dead band, of atan2(py, px) − atan2(qy, qx): the
    bending direction between the 2-D projections p and q of two consecutive links.

    Where the two directions are clearly apart (at least 1e-6 rad, or 90° and more) the
    sign of the difference follows from half-planes and the cross product, which is exact
    there; otherwise (nearly parallel, a zero component, tiny vectors) the two atan2 are
    computed as written above. Same result either way, without most atan2 calls.
    """
    pp = px * px + py * py
    qq = qx * qx + qy * qy
    if px != 0.0 and py != 0.0 and qx != 0.0 and qy != 0.0 and pp > 1e-100 and qq > 1e-100:
        cross = qx * py - qy * px  # |p||q|·sin(α − β)
        dot = px * qx + py * qy
        if dot <= 0.0 or cross * cross > 1e-12 * pp * qq:
            p_up, q_up = py > 0.0, qy > 0.0
            if p_up != q_up:  # α ∈ (0, π) and β ∈ (−π, 0), or the other way
                return 1 if p_up else -1
            if cross != 0.0:  # same half-plane: α − β ∈ (−π, π) has the sign of sin
                return 1 if cross > 0.0 else -1
    return _sign_tol(math.atan2(py, px) - math.atan2(qy, qx))


@kernel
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
        sx = _turn_sign(vy, vz, wy, wz)  # atan2(vz, vy) − atan2(wz, wy)
        sy = _turn_sign(vz, vx, wz, wx)  # atan2(vx, vz) − atan2(wx, wz)
        if j > 0:
            if sx != psx:
                changes += 1
            if sy != psy:
                changes += 1
        psx = sx
        psy = sy
    return changes / 2.0 / (m - 3)


@kernel
def objective_row(ph, und, lens, out):
    """The objectives (IK, LtS, UND, LoS, LEN) of one individual, into ``out`` (5,).

    ph: (|t|, 8) its phenotype rows (see ``phenotype.phenotype``: ε, IK_i, .., n̄, l_n̄, ..);
    und: (|t|,) und_i; lens: (n,) link lengths. IK and UND are means over the targets
    (UND as a percentage rounded half away from zero, like MATLAB's ``round``);
    LEN_i = Σ_{j<n̄_i} l_j + l_n̄,i, and LEN = max_i LEN_i. Sums run in target order.
    """
    T = ph.shape[0]
    ik = 0.0
    lts = 0.0
    u = 0.0
    los = 0.0
    longest = -math.inf
    for k in range(T):
        eps, nbar = ph[k, 0], ph[k, 4]
        ik += ph[k, 1]
        lts += eps - 1.0
        u += und[k]
        los += nbar - eps + 1.0
        before = 0.0
        for j in range(int(nbar) - 1):
            before += lens[j]
        longest = max(longest, before + ph[k, 5])
    out[0] = ik / T
    out[1] = lts
    out[2] = math.floor(100.0 * (u / T) + 0.5)  # ≥ 0, so half away from zero
    out[3] = los
    out[4] = longest
