"""Constraints g1..g9 (and g10) per configuration and the static penalty.

g1..g4: θε within the joint bounds (deg); g5: room for the gripper on a lone final link
(cm); g6: no overshoot (flag); g7: collisions and z-limit violations (count, the
original's walk); g8: steering without collision (flag); g9: shortfall of an
unreachable configuration (cm); g10, only when the task gives a pressure: the worst
bending moment from the robot's own weight over the wrinkling moment, minus 1
(:mod:`pymoo_sgr.model.bending`). 0 = satisfied, > 0 = violation size.
"""

from __future__ import annotations

import math

from ..core._jit import kernel
from .geometry import (
    CYL_R,
    CYL_X,
    CYL_Y,
    CYL_ZBOT,
    CYL_ZTOP,
    segment_hits_any,
    segment_hits_cylinder,
)

#: The per-configuration constraints' names in G's column order (see the docs' concepts
#: page): g1..g9 always, g10 only when the task gives a pressure.
CONSTRAINT_NAMES: tuple[str, ...] = (
    "g1_theta_x_min", "g2_theta_x_max", "g3_theta_y_min", "g4_theta_y_max",
    "g5_gripper_room", "g6_overshoot", "g7_collisions", "g8_steering", "g9_shortfall",
    "g10_wrinkling",
)
#: Constraints per configuration without the wrinkling check; G[:, N_G·i + k − 1] is g_k
#: of target i (with it, n_constraints(True) per configuration in the same way).
N_G = 9
#: 0-based columns, within one configuration's block, of the constraints read by name.
G_COLLISIONS = CONSTRAINT_NAMES.index("g7_collisions")
G_STEERING = CONSTRAINT_NAMES.index("g8_steering")
G_WRINKLING = CONSTRAINT_NAMES.index("g10_wrinkling")
#: g1..g5 enter the static penalty rounded up (ceil), the later ones as they are.
N_CEIL = CONSTRAINT_NAMES.index("g6_overshoot")


def n_constraints(wrinkling: bool) -> int:
    """Constraints per configuration: g1..g9, and g10 with the wrinkling check."""
    return len(CONSTRAINT_NAMES) if wrinkling else N_G


def constraint_names(wrinkling: bool) -> tuple[str, ...]:
    """The names of one configuration's constraints, in G's column order."""
    return CONSTRAINT_NAMES[:n_constraints(wrinkling)]


#: Degrees within which the steering sweep's stop test needs the exact acos (see
#: _steer_hits).
_SWEEP_MARGIN = 1e-4

#: cm added around the swept sector's bounding box when culling cylinders (see
#: _sector_candidates).
_CULL_MARGIN = 1e-6


@kernel(inline="always")
def _acos_deg(x):
    """acos in degrees of a cosine, clamped to [-1, 1] (the real part of MATLAB's acosd)."""
    return math.degrees(math.acos(min(1.0, max(-1.0, x))))


@kernel
def _stub_hits(qx, qy, qz, ux, uy, uz, length, cyls, cand, n_cand):
    """True if the stub q → q + length·u touches one of the candidate cylinders."""
    ex, ey, ez = qx + length * ux, qy + length * uy, qz + length * uz
    for m in range(n_cand):
        if segment_hits_cylinder(qx, qy, qz, ex, ey, ez, cyls, cand[m]):
            return True
    return False


@kernel
def _sector_candidates(qx, qy, qz, ax, ay, az, bx, by, bz, total, lmin, cyls, cand, n_cand):
    """Keep the candidates that the swept stubs can touch; returns their number.

    Every swept stub lies in the circular sector from direction a to b (radius lmin), and
    the sector lies in the quadrilateral q, q + lmin·a, q + lmin·m / cos(total/2), q + lmin·b
    (m the bisector). A cylinder whose z-range or xy-disc misses that quadrilateral's
    bounding box (with a margin) cannot be touched by any of them.
    """
    half = math.radians(total) / 2.0
    if half > math.radians(80.0):
        return n_cand  # the bound grows without limit; keep every candidate
    mx, my, mz = ax + bx, ay + by, az + bz
    nm = math.sqrt(mx * mx + my * my + mz * mz)
    if nm == 0.0:
        return n_cand
    f = lmin / (nm * math.cos(half))
    xs = (qx, qx + lmin * ax, qx + f * mx, qx + lmin * bx)
    ys = (qy, qy + lmin * ay, qy + f * my, qy + lmin * by)
    zs = (qz, qz + lmin * az, qz + f * mz, qz + lmin * bz)
    x0, x1 = min(xs) - _CULL_MARGIN, max(xs) + _CULL_MARGIN
    y0, y1 = min(ys) - _CULL_MARGIN, max(ys) + _CULL_MARGIN
    z0, z1 = min(zs) - _CULL_MARGIN, max(zs) + _CULL_MARGIN
    kept = 0
    for m in range(n_cand):
        c = cand[m]
        if z1 < cyls[c, CYL_ZTOP] or z0 > cyls[c, CYL_ZBOT]:
            continue
        dx = max(x0 - cyls[c, CYL_X], 0.0, cyls[c, CYL_X] - x1)
        dy = max(y0 - cyls[c, CYL_Y], 0.0, cyls[c, CYL_Y] - y1)
        if dx * dx + dy * dy > cyls[c, CYL_R] * cyls[c, CYL_R]:
            continue
        cand[kept] = cand[m]
        kept += 1
    return kept


@kernel
def _steer_hits(Q, j, d1x, d1y, d1z, sweep, lmin, step, cyls, cand):
    """g8 at joint j (0-based node index): does the steering stub touch an obstacle?

    The stub of length lmin starts at q_j along q_j − q_{j−1}; with ``sweep`` it turns
    toward (d1x, d1y, d1z) about the common normal, checked every ``step`` degrees up to
    the angle between the two directions (the final direction only when that angle is
    a multiple of ``step``, as decided by the original's incremental rotation).
    """
    qx, qy, qz = Q[j, 0], Q[j, 1], Q[j, 2]
    # candidate obstacles: a stub of length lmin reaches only cylinders within lmin + r
    n_cand = 0
    for k in range(cyls.shape[0]):
        if qz + lmin < cyls[k, CYL_ZTOP] - 1e-9 or qz - lmin > cyls[k, CYL_ZBOT] + 1e-9:
            continue
        ox, oy = qx - cyls[k, CYL_X], qy - cyls[k, CYL_Y]
        lim = cyls[k, CYL_R] + lmin
        if ox * ox + oy * oy > lim * lim * (1.0 + 1e-12) + 1e-9:
            continue
        cand[n_cand] = k
        n_cand += 1
    if n_cand == 0:
        return False
    ax, ay, az = qx - Q[j - 1, 0], qy - Q[j - 1, 1], qz - Q[j - 1, 2]
    na = math.sqrt(ax * ax + ay * ay + az * az)
    ax, ay, az = ax / na, ay / na, az / na
    if _stub_hits(qx, qy, qz, ax, ay, az, lmin, cyls, cand, n_cand):
        return True
    if not sweep:
        return False
    nb = math.sqrt(d1x * d1x + d1y * d1y + d1z * d1z)
    if nb == 0.0:
        return False
    bx, by, bz = d1x / nb, d1y / nb, d1z / nb
    # rotation axis: the common normal of a and b (the original's incremental sweep:
    # rotate by `step` about it while the turned angle plus a step stays within the
    # angle between a and b — kept as is, since its rounding decides the last stub)
    kx, ky, kz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
    nk = math.sqrt(kx * kx + ky * ky + kz * kz)
    if nk == 0.0:
        return False
    kx, ky, kz = kx / nk, ky / nk, kz / nk
    total = _acos_deg(ax * bx + ay * by + az * bz)
    n_cand = _sector_candidates(qx, qy, qz, ax, ay, az, bx, by, bz, total, lmin, cyls, cand,
                                n_cand)
    if n_cand == 0:
        return False
    c, s = math.cos(math.radians(step)), math.sin(math.radians(step))
    v = 1.0 - c
    r00, r01, r02 = kx * kx * v + c, kx * ky * v - kz * s, kx * kz * v + ky * s
    r10, r11, r12 = kx * ky * v + kz * s, ky * ky * v + c, ky * kz * v - kx * s
    r20, r21, r22 = kx * kz * v - ky * s, ky * kz * v + kx * s, kz * kz * v + c
    ux, uy, uz = ax, ay, az
    # After m rotations the stub has turned m·step degrees up to floating-point noise
    # (acos near 0 is the worst: ~1e-6 deg), so the original's test is decided without
    # an acos unless m·step + step is within _SWEEP_MARGIN of the total.
    m = 0
    while ((m + 1) * step < total - _SWEEP_MARGIN) or (
            (m + 1) * step <= total + _SWEEP_MARGIN
            and _acos_deg(ux * ax + uy * ay + uz * az) + step <= total):
        m += 1
        ux, uy, uz = (
            r00 * ux + r01 * uy + r02 * uz,
            r10 * ux + r11 * uy + r12 * uz,
            r20 * ux + r21 * uy + r22 * uz,
        )
        if _stub_hits(qx, qy, qz, ux, uy, uz, lmin, cyls, cand, n_cand):
            return True
    return False


@kernel
def config_constraints(P, Q, W, ph, t, b, cyls, bounds, lmin, zlim, full_sweep, step,
                       cand, g):
    """Write g1..g9 (9,) of one configuration into ``g``.

    P: FK nodes (n+1, 3); Q: phenotype nodes (n+1, 3); W: (n,) the effective everted
    length of each link (the distance q_k → q_{k+1}; from ``phenotype``, = the material
    lengths without the material-loss model); ph: the phenotype vector from
    ``phenotype`` (ε, IK_i, θx_ε, θy_ε, n̄, l_n̄, shortfall, reached); bounds:
    (θx_min, θx_max, θy_min, θy_max); zlim: (zmin, zmax); cand: int scratch (|o|,).

    With the material-loss model every test reads the geometry (Q, W), so it is the
    effective one: g5 asks for lmin of straight room between joint n̄ and the tip (the
    effective length, never more than the material), g6–g8 use the effective nodes. The
    steering stubs of g8 keep the length lmin: they stand for the space the steering
    needs around a joint, not for a built link, and the longer stub is the safe side.
    """
    eps = int(ph[0])
    thx, thy = ph[2], ph[3]
    nbar = int(ph[4])
    ie = eps - 1
    g[0] = max(0.0, bounds[0] - thx)
    g[1] = max(0.0, thx - bounds[1])
    g[2] = max(0.0, bounds[2] - thy)
    g[3] = max(0.0, thy - bounds[3])
    g[4] = max(0.0, lmin - W[nbar - 1]) if nbar - eps + 1 <= 1 else 0.0
    # g6: overshoot — angle at t between p_ε − t and b − t is ≥ 90° (or undefined)
    dot = 0.0
    for c in range(3):
        dot += (P[ie, c] - t[c]) * (b[c] - t[c])
    g[5] = 1.0 if dot <= 0.0 else 0.0
    # g7: the original's collision walk over the phenotype's links 1..n̄
    count = 0.0
    for k in range(nbar):
        if segment_hits_any(Q[k, 0], Q[k, 1], Q[k, 2], Q[k + 1, 0], Q[k + 1, 1],
                            Q[k + 1, 2], cyls, W[k]):
            count += 1.0
            break
        if Q[k, 2] < zlim[0] or Q[k, 2] > zlim[1]:
            count += 1.0
    g[G_COLLISIONS] = count
    # g8: steering stubs at joints 2..ε
    hit = False
    for j in range(1, ie + 1):
        if j < ie:
            d1x, d1y, d1z = Q[j + 1, 0] - Q[j, 0], Q[j + 1, 1] - Q[j, 1], Q[j + 1, 2] - Q[j, 2]
            sweep = True
        else:
            d1x, d1y, d1z = t[0] - Q[j, 0], t[1] - Q[j, 1], t[2] - Q[j, 2]
            sweep = full_sweep
        if _steer_hits(Q, j, d1x, d1y, d1z, sweep, lmin, step, cyls, cand):
            hit = True
            break
    g[G_STEERING] = 1.0 if hit else 0.0
    g[8] = ph[6]


@kernel
def penalty_terms(g):
    """Σ of the paper's static-penalty terms over the configurations of one individual.

    g: (|t|, 9) g1..g9 per target (or (|t|, 10) with g10); term = ceil(g) for g1..g5
    and g for g6..g10 (negative values count as 0). The static penalty is R times this sum.
    """
    total = 0.0
    for k in range(g.shape[0]):
        for m in range(g.shape[1]):
            v = max(g[k, m], 0.0)
            total += math.ceil(v) if m < N_CEIL else v
    return total
