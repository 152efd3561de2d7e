"""Genotype → phenotype for one configuration: ε, θε, n̄, l_n̄ and the nodes.

The paper's "dynamic genotype": ε is the node closest to the target's orientation
segment, θε the joint angles that re-aim link ε at the target, n̄ the last (partially
everted) link and l_n̄ its everted length. Indices are 1-based as in the paper.
:func:`as_built` turns a batch of them into the robot as built: its joint angles and
everted lengths per configuration.
"""

from __future__ import annotations

import math

import numpy as np

from ..core._jit import kernel
from .kinematics import reaim, sincos_deg
from .material_loss import effective_length, material_length


@kernel(inline="always")
def _round_half_away(x, scale):
    """MATLAB-style round(x, k) for x ≥ 0 with scale = 10**k (halves away from zero)."""
    return math.floor(x * scale + 0.5) / scale


@kernel
def segment_distances(P, t, b, round_scale, D):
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
def phenotype(P, R, lens, fk_lens, radius, t, b, round_scale, Q, D, W, out):
    """Phenotype of one configuration.

    P, R: FK nodes (n+1, 3) and frames (n+1, 3, 3) (see ``forward_kinematics``), built
    with the link lengths fk_lens (n,); lens: (n,) material link lengths (the genotype's);
    radius: the body radius r (cm) of the material-loss model, 0 for none (then fk_lens
    is lens); t, b: target and far end of its orientation segment (3,); round_scale: 10**k
    to round node–segment distances to k decimals as the original does (≤ 0: no
    rounding). Writes the phenotype nodes q_1..q_{n+1} into Q (n+1, 3) (folded links
    collapse onto the tip) and the effective everted lengths into W (n,): the distance
    each link spans as built (0 for folded links); D is (n+1,) scratch.
    ``out`` (8,) receives: ε, IK_i (distance of node ε), θx_ε, θy_ε, n̄, l_n̄ (material),
    shortfall (> 0 only if unreachable), reached (1.0/0.0).

    With the loss model (radius > 0) every distance is effective: fk_lens
    holds the effective lengths of the genotype's bends (so nodes 1..ε are where the
    robot puts them); link ε, re-aimed, loses its material to the bend θε; links after ε
    run straight on (joint angles 0: effective = material). The growth walk subtracts
    effective lengths from the distance to the target; the cut is solved for the material
    whose effective length is the rest: on link ε through the inverse of the bend θε,
    on a later link the rest itself. Every node sits at the effective length of the
    reported material (link ε's is recomputed from its cut), so rebuilding the robot from
    the design's angles and material lands on these nodes. A rest shorter than the bend
    alone spans (about r·(1 − cos θε)) has no material: the least (no straight part) is
    cut and the tip passes the target; with joint limits within ±90° such a configuration
    always fails g5 (its reach is below lmin) or g1–g4.
    """
    n = lens.shape[0]
    # 1. closest node to the segment (first index of the minimum, never the base)
    segment_distances(P, t, b, round_scale, D)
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
    sa, ca = sincos_deg(thx)
    sb, cb = sincos_deg(thy)
    # effective length of the re-aimed link ε (material for r = 0)
    e_eps = 0.0
    if ie < n:
        if radius > 0.0:
            e_eps = effective_length(sa, ca, sb, cb, lens[ie], radius)
        else:
            e_eps = lens[ie]
    # 3. growth: walk the links from ε until the remaining distance fits in one
    dx, dy, dz = t[0] - P[ie, 0], t[1] - P[ie, 1], t[2] - P[ie, 2]
    rem = math.sqrt(dx * dx + dy * dy + dz * dz)
    nbar = n
    lcut = lens[n - 1]
    ecut = fk_lens[n - 1] if ie == n else (e_eps if ie == n - 1 else lens[n - 1])
    shortfall = 0.0
    reached = False
    for j in range(ie, n):
        ej = e_eps if j == ie else lens[j]
        if rem < ej:
            nbar = j + 1
            lcut = rem
            ecut = rem
            if j == ie and radius > 0.0:
                lcut = material_length(sa, ca, sb, cb, rem, radius)
                ecut = effective_length(sa, ca, sb, cb, lcut, radius)
            reached = True
            break
        rem -= ej
    if not reached:
        shortfall = rem
        reached = rem == 0.0
    # effective everted lengths as built: the FK's before ε, then the walk's
    for j in range(n):
        if j < ie:
            W[j] = fk_lens[j]
        elif j + 1 < nbar:
            W[j] = e_eps if j == ie else lens[j]
        elif j + 1 == nbar:
            W[j] = ecut
        else:
            W[j] = 0.0
    # phenotype nodes: FK up to ε, then straight along the re-aimed link
    for j in range(ie + 1):
        for c in range(3):
            Q[j, c] = P[j, c]
    # u = R_{ε−1}·Rx(θx)·Ry(θy)·e_z, the re-aimed link's direction
    m02, m12, m22 = sb, -sa * cb, ca * cb
    ux = R[ie, 0, 0] * m02 + R[ie, 0, 1] * m12 + R[ie, 0, 2] * m22
    uy = R[ie, 1, 0] * m02 + R[ie, 1, 1] * m12 + R[ie, 1, 2] * m22
    uz = R[ie, 2, 0] * m02 + R[ie, 2, 1] * m12 + R[ie, 2, 2] * m22
    for j in range(ie, n):
        step = W[j]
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


def round_scale(round_decimals: int | None) -> float:
    """The kernels' ``round_scale`` for rounding node–segment distances to
    ``round_decimals`` decimals (None: no rounding, 0.0)."""
    return 0.0 if round_decimals is None else float(10.0**round_decimals)


def as_built(psi: np.ndarray, eps: np.ndarray, theta_eps: np.ndarray, nbar: np.ndarray,
             l_cut: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The robot as built, for N individuals × |t| configurations: (A, E).

    psi: (N, 2|t|+1, n) genotypes (degrees, cm); eps, nbar: (N, |t|) 1-based ε and n̄;
    theta_eps: (N, |t|, 2) θε (degrees); l_cut: (N, |t|) l_n̄ (cm) — e.g. from an
    ``Evaluation``. A (N, |t|, n, 2): the joint angles (θx, θy) as built — the genotype's
    before joint ε, θε at ε, 0 after it. E (N, |t|, n): the everted lengths — links
    before n̄ fully everted, l_n̄ for link n̄, 0 after (folded).
    """
    psi = np.asarray(psi, dtype=float)
    N, rows, n = psi.shape
    T = (rows - 1) // 2
    j = np.arange(1, n + 1)                                    # 1-based joint / link
    eps = np.asarray(eps)[..., None]
    nbar = np.asarray(nbar)[..., None]
    genotype = np.stack([psi[:, 0:2 * T:2], psi[:, 1:2 * T:2]], axis=-1)  # (N, T, n, 2)
    theta = np.broadcast_to(np.asarray(theta_eps, dtype=float)[:, :, None, :], genotype.shape)
    A = np.where((j < eps)[..., None], genotype, np.where((j == eps)[..., None], theta, 0.0))
    lens = np.broadcast_to(psi[:, -1][:, None, :], (N, T, n))
    E = np.where(j < nbar, lens, np.where(j == nbar, np.asarray(l_cut, float)[..., None], 0.0))
    return A, E
