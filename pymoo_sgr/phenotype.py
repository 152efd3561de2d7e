"""Genotype → phenotype for one configuration: ε, θε, n̄, l_n̄ and the nodes.

The paper's "dynamic genotype": ε is the node closest to the target's orientation
segment, θε the joint angles that re-aim link ε at the target, n̄ the last (partially
everted) link and l_n̄ its everted length. Indices are 1-based as in the paper.
"""

from __future__ import annotations

import math

from ._jit import kernel
from .kinematics import reaim, sincos_deg


@kernel(inline="always")
def _round_half_away(x, scale):
    """MATLAB-style round(x, k) for x ≥ 0 with scale = 10**k (halves away from zero)."""
    return math.floor(x * scale + 0.5) / scale


@kernel
def _segment_distances(P, t, b, round_scale, D):
    """D[j] = distance of node P[j] to the segment t→b (closest point clamped to the
    segment), rounded as in ``phenotype`` when round_scale > 0. The loops have no
    branches, so they vectorise."""
    ux, uy, uz = b[0] - t[0], b[1] - t[1], b[2] - t[2]
    uu = ux * ux + uy * uy + uz * uz
    if uu > 0.0:
        for j in range(P.shape[0]):
            wx, wy, wz = P[j, 0] - t[0], P[j, 1] - t[1], P[j, 2] - t[2]
            s = min(max((wx * ux + wy * uy + wz * uz) / uu, 0.0), 1.0)
            dx, dy, dz = wx - s * ux, wy - s * uy, wz - s * uz
            D[j] = math.sqrt(dx * dx + dy * dy + dz * dz)
    else:
        for j in range(P.shape[0]):
            wx, wy, wz = P[j, 0] - t[0], P[j, 1] - t[1], P[j, 2] - t[2]
            D[j] = math.sqrt(wx * wx + wy * wy + wz * wz)
    if round_scale > 0.0:
        for j in range(P.shape[0]):
            D[j] = _round_half_away(D[j], round_scale)


@kernel
def phenotype(P, R, lens, t, b, round_scale, Q, D, out):
    """Phenotype of one configuration.

    P, R: FK nodes (n+1, 3) and frames (n+1, 3, 3) (see ``forward_kinematics``);
    lens: (n,) link lengths; t, b: target and far end of its orientation segment (3,);
    round_scale: 10**k to round node–segment distances to k decimals as the original
    does (≤ 0: no rounding). Writes the phenotype nodes q_1..q_{n+1} into Q (n+1, 3)
    (folded links collapse onto the tip); D is (n+1,) scratch.
    ``out`` (8,) receives: ε, IK_i (distance of node ε), θx_ε, θy_ε, n̄, l_n̄,
    shortfall (> 0 only if unreachable), reached (1.0/0.0).
    """
    n = lens.shape[0]
    # 1. closest node to the segment (first index of the minimum, never the base)
    _segment_distances(P, t, b, round_scale, D)
    best = math.inf
    eps = 1
    for j in range(n + 1):
        if D[j] < best:
            best = D[j]
            eps = j + 1
    if eps == 1:
        eps = 2
        best = D[1]
    ie = eps - 1  # 0-based index of node ε
    # 2. re-aim link ε at the target
    thx, thy, _ = reaim(R, ie, P[ie, 0], P[ie, 1], P[ie, 2], t[0], t[1], t[2])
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
    # u = R_{ε−1}·Rx(θx)·Ry(θy)·e_z, the re-aimed link's direction
    sa, ca = sincos_deg(thx)
    sb, cb = sincos_deg(thy)
    m02, m12, m22 = sb, -sa * cb, ca * cb
    ux = R[ie, 0, 0] * m02 + R[ie, 0, 1] * m12 + R[ie, 0, 2] * m22
    uy = R[ie, 1, 0] * m02 + R[ie, 1, 1] * m12 + R[ie, 1, 2] * m22
    uz = R[ie, 2, 0] * m02 + R[ie, 2, 1] * m12 + R[ie, 2, 2] * m22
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
