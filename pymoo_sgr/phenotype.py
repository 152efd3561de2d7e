"""Genotype → phenotype for one configuration (SPEC §5): ε, θε, n̄, l_n̄ and the nodes.

The paper's "dynamic genotype": ε is the node closest to the target's orientation
segment, θε the joint angles that re-aim link ε at the target, n̄ the last (partially
everted) link and l_n̄ its everted length. Indices are 1-based as in the paper.
"""

from __future__ import annotations

import math

from numba import njit

from .geometry import point_segment_distance
from .kinematics import _rot_xy, reaim


@njit(cache=True, inline="always")
def _round_half_away(x, scale):
    """MATLAB-style round(x, k) for x ≥ 0 with scale = 10**k (halves away from zero)."""
    return math.floor(x * scale + 0.5) / scale


@njit(cache=True)
def phenotype(P, R, lens, t, b, round_scale, Q, M, out):
    """Phenotype of one configuration.

    P, R: FK nodes (n+1, 3) and frames (n+1, 3, 3) (see ``forward_kinematics``);
    lens: (n,) link lengths; t, b: target and far end of its orientation segment (3,);
    round_scale: 10**k to round node–segment distances to k decimals as the original
    does (≤ 0: no rounding). Writes the phenotype nodes q_1..q_{n+1} into Q (n+1, 3)
    (folded links collapse onto the tip); M is (3, 3) scratch.
    ``out`` (8,) receives: ε, IK_i (distance of node ε), θx_ε, θy_ε, n̄, l_n̄,
    shortfall (> 0 only if unreachable, SPEC §5.4), reached (1.0/0.0).
    """
    n = lens.shape[0]
    # 1. closest node to the segment (first index of the minimum, never the base)
    best = math.inf
    eps = 1
    d2 = math.inf
    for j in range(n + 1):
        d = point_segment_distance(
            P[j, 0], P[j, 1], P[j, 2], t[0], t[1], t[2], b[0], b[1], b[2]
        )
        if round_scale > 0.0:
            d = _round_half_away(d, round_scale)
        if j == 1:
            d2 = d
        if d < best:
            best = d
            eps = j + 1
    if eps == 1:
        eps = 2
        best = d2
    ie = eps - 1  # 0-based index of node ε
    # 2. re-aim link ε at the target
    thx, thy, _ = reaim(R[ie], P[ie, 0], P[ie, 1], P[ie, 2], t[0], t[1], t[2])
    # 3. growth: walk the links from ε until the remaining distance fits in one
    dx, dy, dz = t[0] - P[ie, 0], t[1] - P[ie, 1], t[2] - P[ie, 2]
    rem = math.sqrt(dx * dx + dy * dy + dz * dz)
    nbar = n
    lcut = lens[n - 1]
    shortfall = 0.0
    reached = False
    for j in range(ie, n):
        if rem < lens[j]:
            nbar = j + 1
            lcut = rem
            reached = True
            break
        rem -= lens[j]
    if not reached:
        shortfall = rem
        reached = rem == 0.0
    # phenotype nodes: FK up to ε, then straight along the re-aimed link
    for j in range(ie + 1):
        for c in range(3):
            Q[j, c] = P[j, c]
    deg = math.pi / 180.0
    _rot_xy(thx * deg, thy * deg, M)
    Rp = R[ie]
    ux = Rp[0, 0] * M[0, 2] + Rp[0, 1] * M[1, 2] + Rp[0, 2] * M[2, 2]
    uy = Rp[1, 0] * M[0, 2] + Rp[1, 1] * M[1, 2] + Rp[1, 2] * M[2, 2]
    uz = Rp[2, 0] * M[0, 2] + Rp[2, 1] * M[1, 2] + Rp[2, 2] * M[2, 2]
    for j in range(ie, n):
        if j + 1 < nbar:
            step = lens[j]
        elif j + 1 == nbar:
            step = lcut
        else:
            step = 0.0
        Q[j + 1, 0] = Q[j, 0] + step * ux
        Q[j + 1, 1] = Q[j, 1] + step * uy
        Q[j + 1, 2] = Q[j, 2] + step * uz
    out[0] = eps
    out[1] = best
    out[2] = thx
    out[3] = thy
    out[4] = nbar
    out[5] = lcut
    out[6] = shortfall
    out[7] = 1.0 if reached else 0.0
