"""Landing a node on (or near) a target's orientation segment: the search's analytic move.

The node ε of a configuration — the first node closest to the target's orientation
segment — sets IK; the links after it only matter through where node ε is. Node k sits
at distance l_{k−1} from node k−1, so turning joint k−1 moves node k on a sphere around
node k−1; where that sphere crosses the segment, the joint angles that put node k exactly
there follow in closed form (the formula of the re-aim at ε). Turning joints k−2 and k−1
together, node k can be put at any chosen point within reach: node k−1 then lies on the
circle where the spheres around node k−2 and around the point meet.

A landing point may also sit a given distance δ from the segment (IK_i = δ): the mean IK
only has to stay within its first bin, and a configuration that cannot touch its segment
without a collision may still reach it with fewer links from a little way off.

With material lost in bends (the task's body radius r > 0, :mod:`pymoo_sgr.model.material_loss`)
a link reaches its effective length, which its own joint's bend sets. The nodes before
the landed link are then built as the evaluation builds them (forward kinematics on the
effective lengths of the genotype's bends), and the sphere's radius is the landed link's
effective length under the very angles the landing finds. That is a fixed point, found
by iteration: land with the material length, take the effective length of the angles
found, land again with it, and so on until the length changes by at most 1e-12 cm
(``_FIXED_POINT_TOL``). It converges because the effective length changes slowly with
the bend (by at most about r per radian) while a change Δ of the radius turns the landed
link only by about Δ·tan β / l (l its length, β the angle between link and segment): each
pass shrinks the error by a factor of about r·tan β / l, some 0.05–0.1 for r = 2 cm and
25–70 cm links, more where the sphere barely touches the segment line (β near 90°). On
the paper's three tasks with r = 2 cm, of the sampler's landings 90 % needed at most 10
passes and 99 % at most 14; the cap ``_MAX_PASSES`` = 40 gave up one in 5 800 (a crossing
without a fixed point by then is dropped: NOT_CONVERGED when no other one lands). Each
crossing is followed on its own, and the choice between two crossings and the
joint-bound check are made on the converged ones; everything is deterministic. Without
loss (r = 0) there is one pass, the very arithmetic of the closed form alone.

Nothing here knows pymoo; :func:`land` is the numpy-facing entry point.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from pymoo_sgr.core._numba_cache import ensure_consistent_cache

ensure_consistent_cache()

from pymoo_sgr.model.kinematics import (  # noqa: E402
    forward_kinematics,
    reaim,
    rotation_xy,
    sincos_deg,
    sincos_deg_array,
)
from pymoo_sgr.model.material_loss import effective_length, effective_lengths_row  # noqa: E402

#: Status codes written by :func:`land` per individual and target.
LANDED, NOT_ASKED, NO_CROSSING, OUT_OF_BOUNDS, FIXED_JOINT, NOT_CONVERGED = 1, 0, -1, -2, -3, -4

#: With material lost in bends a landing is repeated with the landed link's effective
#: length under its own result until that length changes by at most this (cm) ...
_FIXED_POINT_TOL = 1e-12
#: ... in at most this many passes (one without loss); see :func:`_land_one`.
_MAX_PASSES = 40

#: Landing points closer than this (as a fraction of the segment) to the target are not
#: used: a node on the target itself leaves the approach direction undefined.
_TAU_MIN = 1e-6


@njit(cache=True, nogil=True)
def _perp_basis(dx, dy, dz, e):
    """Two unit vectors e[0], e[1] perpendicular to (dx, dy, dz) (assumed non-zero)."""
    nd = math.sqrt(dx * dx + dy * dy + dz * dz)
    ux, uy, uz = dx / nd, dy / nd, dz / nd
    # the coordinate axis least aligned with u, crossed with u
    if abs(ux) <= abs(uy) and abs(ux) <= abs(uz):
        ax, ay, az = 0.0, uz, -uy
    elif abs(uy) <= abs(uz):
        ax, ay, az = -uz, 0.0, ux
    else:
        ax, ay, az = uy, -ux, 0.0
    na = math.sqrt(ax * ax + ay * ay + az * az)
    e[0, 0], e[0, 1], e[0, 2] = ax / na, ay / na, az / na
    e[1, 0] = uy * e[0, 2] - uz * e[0, 1]
    e[1, 1] = uz * e[0, 0] - ux * e[0, 2]
    e[1, 2] = ux * e[0, 1] - uy * e[0, 0]


@njit(cache=True, nogil=True)
def _in_bounds(thx, thy, cx, cy, xl, xu):
    return xl[cx] <= thx <= xu[cx] and xl[cy] <= thy <= xu[cy]


@njit(cache=True, nogil=True)
def _effective(thx, thy, w, radius):
    """The effective length (cm) of a link of material w bent by (θx, θy) degrees."""
    sx, cx = sincos_deg(thx)
    sy, cy = sincos_deg(thy)
    return effective_length(sx, cx, sy, cy, w, radius)


@njit(cache=True, nogil=True)
def _land_one(P, R, j, w, radius, ax, ay, az, dx, dy, dz, qa, cand, ang):
    """The crossings of the line a + τ·d, τ ∈ [τmin, 1], with the sphere around node j+1
    (P[j]) whose radius is link j+1's length as its joint j+1 would bend it to get there.

    w: the link's material length. Without loss (radius 0) the radius is w and each
    crossing is found in one pass. With loss it is the effective length of the landing
    angles themselves: each crossing (the one nearer the target, then the other) is
    followed by a fixed-point iteration, landing with a length, taking the effective
    length of the angles found, landing again, until that length changes by at most
    _FIXED_POINT_TOL. Writes the crossings into cand (2, 3) and their joint angles into
    ang (2, 2); returns (their number, the number of crossings given up without a fixed
    point within _MAX_PASSES passes).
    """
    fx, fy, fz = ax - P[j, 0], ay - P[j, 1], az - P[j, 2]
    qb = 2.0 * (fx * dx + fy * dy + fz * dz)
    ff = fx * fx + fy * fy + fz * fz
    m = 0
    lost = 0
    for sgn in (-1.0, 1.0):
        length = w
        for it in range(_MAX_PASSES):
            # |a + τ·d − c|² = length² with c = node j+1
            qc = ff - length * length
            disc = qb * qb - 4.0 * qa * qc
            if disc < 0.0:
                break
            root = math.sqrt(disc)
            tt = (-qb + sgn * root) / (2.0 * qa)
            px, py, pz = ax + tt * dx, ay + tt * dy, az + tt * dz
            thx, thy, _ = reaim(R, j, P[j, 0], P[j, 1], P[j, 2], px, py, pz)
            if radius > 0.0:
                e = _effective(thx, thy, w, radius)
                if abs(e - length) > _FIXED_POINT_TOL:
                    length = e
                    if it == _MAX_PASSES - 1:
                        lost += 1
                    continue
            if _TAU_MIN <= tt <= 1.0 and (m == 0 or root > 0.0):
                cand[m, 0], cand[m, 1], cand[m, 2] = px, py, pz
                ang[m, 0], ang[m, 1] = thx, thy
                m += 1
            break
    return m, lost


@njit(cache=True, nogil=True)
def _land_two(P, R, j, w1, w2, radius, qx, qy, qz, phi, bx, by, cx, cy, xl, xu, f, ang):
    """Joints j and j+1 (0-based columns j−1, j) turned so that node j+2 (P[j+1]) lies at
    q, node j+1 (P[j]) at angle phi (rad) on the circle where the spheres around node j
    (P[j−1], radius link j's length) and around q (radius link j+1's) meet.

    w1, w2: the two links' material lengths; with loss (radius > 0) the radii are their
    effective lengths under the landing angles, found by the same fixed-point iteration
    as :func:`_land_one` (both at once). Writes θx, θy of both joints into ang (4,);
    returns the status. R[j] and P[j] are overwritten (node j+1 as landed).
    """
    vx, vy, vz = qx - P[j - 1, 0], qy - P[j - 1, 1], qz - P[j - 1, 2]
    D = math.sqrt(vx * vx + vy * vy + vz * vz)
    if D <= 0.0:
        return NO_CROSSING
    _perp_basis(vx, vy, vz, f)
    cp, sp = math.cos(phi), math.sin(phi)
    r1, r2 = w1, w2
    for _ in range(_MAX_PASSES):
        if D > r1 + r2 or D < abs(r1 - r2):
            return NO_CROSSING
        a1 = (D * D + r1 * r1 - r2 * r2) / (2.0 * D)
        hh = math.sqrt(max(r1 * r1 - a1 * a1, 0.0))
        mx = P[j - 1, 0] + a1 * vx / D + hh * (cp * f[0, 0] + sp * f[1, 0])
        my = P[j - 1, 1] + a1 * vy / D + hh * (cp * f[0, 1] + sp * f[1, 1])
        mz = P[j - 1, 2] + a1 * vz / D + hh * (cp * f[0, 2] + sp * f[1, 2])
        th1x, th1y, _ = reaim(R, j - 1, P[j - 1, 0], P[j - 1, 1], P[j - 1, 2], mx, my, mz)
        # frame and position of node k−1 exactly as forward kinematics builds them
        sa, ca = sincos_deg(th1x)
        sb, cb = sincos_deg(th1y)
        m10, m12, m20, m22 = sa * sb, -sa * cb, -ca * sb, ca * cb
        for rr in range(3):
            r0_, r1_, r2_ = R[j - 1, rr, 0], R[j - 1, rr, 1], R[j - 1, rr, 2]
            R[j, rr, 0] = r0_ * cb + r1_ * m10 + r2_ * m20
            R[j, rr, 1] = r0_ * 0.0 + r1_ * ca + r2_ * sa
            R[j, rr, 2] = r0_ * sb + r1_ * m12 + r2_ * m22
        for c in range(3):
            P[j, c] = P[j - 1, c] + r1 * R[j, c, 2]
        th2x, th2y, _ = reaim(R, j, P[j, 0], P[j, 1], P[j, 2], qx, qy, qz)
        if radius > 0.0:
            e1 = effective_length(sa, ca, sb, cb, w1, radius)
            e2 = _effective(th2x, th2y, w2, radius)
            if abs(e1 - r1) > _FIXED_POINT_TOL or abs(e2 - r2) > _FIXED_POINT_TOL:
                r1, r2 = e1, e2
                continue
        if not (_in_bounds(th1x, th1y, bx, by, xl, xu)
                and _in_bounds(th2x, th2y, cx, cy, xl, xu)):
            return OUT_OF_BOUNDS
        ang[0], ang[1], ang[2], ang[3] = th1x, th1y, th2x, th2y
        return LANDED
    return NOT_CONVERGED


@njit(cache=True, nogil=True)
def _land_kernel(x, src, fixed, targets, ends, p0, R0, xl, xu, radius, nodes, joints, tau,
                 phi, offset, omega, out, status):
    """For each individual i and target t with nodes[i, t] = k ≥ 2, turn joint k−1
    (joints[i, t] = 1) or joints k−2 and k−1 (= 2) of configuration t so that node k
    lies on the segment t→b, or at distance offset[i, t] from it; write into out.

    One joint: node k goes where its sphere crosses the line parallel to the segment at
    distance δ, on the side of the node's current position (omega NaN) or in the
    direction omega (rad, around the segment); of two crossings within the joint bounds,
    tau[i, t] < 0 takes the one nearest the node, tau < 0.5 the one nearer the target,
    else the other. Two joints: node k goes to the segment point at fraction tau[i, t]
    from the target (shifted by δ in direction omega), node k−1 to angle phi[i, t] (rad)
    on its circle.

    radius: the body radius r (cm) of the material lost in bends, 0 for none. With r > 0
    the nodes before the landed link sit where the evaluation puts them (forward
    kinematics on the effective lengths of the genotype's bends), and the landed links'
    lengths are their effective lengths under the landing angles (:func:`_land_one`).
    """
    N = x.shape[0]
    T = targets.shape[0]
    n = src.shape[1]
    A = np.empty((2 * T, n))
    S = np.empty((2 * T, n))
    C = np.empty((2 * T, n))
    L = np.empty(n)
    E = np.empty(n)
    P = np.empty((n + 1, 3))
    R = np.empty((n + 1, 3, 3))
    cand = np.empty((2, 3))
    ang = np.empty((2, 2))
    ang2 = np.empty(4)
    e = np.empty((2, 3))
    f = np.empty((2, 3))
    rl = 2 * T  # the row of ψ holding the link lengths
    for i in range(N):
        for j in range(n):
            L[j] = x[i, src[rl, j]] if src[rl, j] >= 0 else fixed[rl, j]
        for t in range(T):
            k = nodes[i, t]
            nj = joints[i, t]
            if k < 2 or k > n + 1 or nj < 1 or nj > 2:
                status[i, t] = NOT_ASKED
                continue
            j = k - 2  # 0-based column of joint k−1 (and j−1 of joint k−2)
            cx, cy = src[2 * t, j], src[2 * t + 1, j]
            if cx < 0 or cy < 0 or (nj == 2 and (j < 1 or src[2 * t, j - 1] < 0
                                                 or src[2 * t + 1, j - 1] < 0)):
                status[i, t] = FIXED_JOINT
                continue
            # nodes 1..k of this configuration (links 1..k−1) are all the landing needs
            r0, nl = 2 * t, j + 1
            for r in range(r0, r0 + 2):
                for jj in range(nl):
                    A[r, jj] = x[i, src[r, jj]] if src[r, jj] >= 0 else fixed[r, jj]
            sincos_deg_array(A[r0:r0 + 2, :nl], S[r0:r0 + 2, :nl], C[r0:r0 + 2, :nl])
            if radius > 0.0:  # the links as the genotype bends them
                effective_lengths_row(S, C, r0, r0 + 1, L[:nl], radius, E[:nl])
                forward_kinematics(S, C, r0, r0 + 1, E[:nl], p0, R0, P, R)
            else:
                forward_kinematics(S, C, r0, r0 + 1, L[:nl], p0, R0, P, R)
            ax, ay, az = targets[t, 0], targets[t, 1], targets[t, 2]
            dx, dy, dz = ends[t, 0] - ax, ends[t, 1] - ay, ends[t, 2] - az
            qa = dx * dx + dy * dy + dz * dz
            if qa <= 0.0:
                status[i, t] = NO_CROSSING
                continue
            # the offset of the landing line: δ along a perpendicular of the segment
            delta = offset[i, t]
            ox, oy, oz = 0.0, 0.0, 0.0
            if delta > 0.0:
                w = omega[i, t]
                if math.isnan(w):  # toward the node's current position
                    px, py, pz = P[j + 1, 0] - ax, P[j + 1, 1] - ay, P[j + 1, 2] - az
                    s = (px * dx + py * dy + pz * dz) / qa
                    px, py, pz = px - s * dx, py - s * dy, pz - s * dz
                    npp = math.sqrt(px * px + py * py + pz * pz)
                    if npp > 0.0:
                        ox, oy, oz = delta * px / npp, delta * py / npp, delta * pz / npp
                else:
                    _perp_basis(dx, dy, dz, e)
                    cw, sw = math.cos(w), math.sin(w)
                    ox = delta * (cw * e[0, 0] + sw * e[1, 0])
                    oy = delta * (cw * e[0, 1] + sw * e[1, 1])
                    oz = delta * (cw * e[0, 2] + sw * e[1, 2])
            ax, ay, az = ax + ox, ay + oy, az + oz
            if nj == 1:
                m, lost = _land_one(P, R, j, L[j], radius, ax, ay, az, dx, dy, dz, qa,
                                    cand, ang)
                ok = 0
                dist0 = 0.0
                dist1 = 0.0
                for c in range(m):
                    thx, thy = ang[c, 0], ang[c, 1]
                    if _in_bounds(thx, thy, cx, cy, xl, xu):
                        ex = cand[c, 0] - P[j + 1, 0]
                        ey = cand[c, 1] - P[j + 1, 1]
                        ez = cand[c, 2] - P[j + 1, 2]
                        if ok == 0:
                            dist0 = ex * ex + ey * ey + ez * ez
                        else:
                            dist1 = ex * ex + ey * ey + ez * ez
                        ang[ok, 0], ang[ok, 1] = thx, thy
                        ok += 1
                if ok == 0:
                    status[i, t] = (OUT_OF_BOUNDS if m > 0 else
                                    NOT_CONVERGED if lost > 0 else NO_CROSSING)
                    continue
                second = False
                if ok == 2:
                    u = tau[i, t]
                    second = dist1 < dist0 if u < 0.0 else u >= 0.5
                h = 1 if second else 0
                out[i, cx], out[i, cy] = ang[h, 0], ang[h, 1]
                status[i, t] = LANDED
                continue
            # two joints: node k at q (the segment point at τ), node k−1 on its circle
            tt = min(max(tau[i, t], _TAU_MIN), 1.0)
            bx, by = src[2 * t, j - 1], src[2 * t + 1, j - 1]
            st = _land_two(P, R, j, L[j - 1], L[j], radius, ax + tt * dx, ay + tt * dy,
                           az + tt * dz, phi[i, t], bx, by, cx, cy, xl, xu, f, ang2)
            status[i, t] = st
            if st == LANDED:
                out[i, bx], out[i, by] = ang2[0], ang2[1]
                out[i, cx], out[i, cy] = ang2[2], ang2[3]


def _per_config(a, shape, dtype, default):
    if a is None:
        return np.full(shape, default, dtype=dtype)
    return np.ascontiguousarray(np.broadcast_to(a, shape), dtype=dtype)


def land(problem, X: np.ndarray, nodes: np.ndarray, joints: np.ndarray | int = 1,
         tau: np.ndarray | None = None, phi: np.ndarray | None = None,
         offset: np.ndarray | None = None, omega: np.ndarray | None = None
         ) -> tuple[np.ndarray, np.ndarray]:
    """Put node ``nodes[i, t]`` of configuration t of every x on (or near) t's segment.

    problem: an :class:`~pymoo_sgr.SGRProblem`; X: (N, n_var); every other argument is
    (N, |t|) (or broadcasts to it): nodes: 1-based node number k (< 2: leave that
    configuration as it is); joints: 1 (turn joint k−1) or 2 (joints k−2 and k−1);
    tau: for one joint, which of two crossings (< 0, the default: the one nearest the
    node now; < 0.5 the one nearer the target; else the other); for two joints, where on
    the segment, as the fraction of its length from the target; phi: for two joints, the
    angle (rad) of node k−1 on its circle; offset: distance δ (cm, default 0) of the
    landing point from the segment; omega: direction of the offset (rad around the
    segment; NaN, the default, for one joint: toward the node's current position).

    With the task's body radius r > 0 the landed node sits on the segment (or at δ) as the
    evaluation builds the robot: with the effective lengths of every link's bend (see the
    module docstring).

    Returns (X', status) with status (N, |t|) one of LANDED, NOT_ASKED, NO_CROSSING (out of
    reach), OUT_OF_BOUNDS (the angles needed break the joints' bounds), FIXED_JOINT or
    NOT_CONVERGED (r > 0: no fixed point of the landed length within the cap); where not
    LANDED the configuration is unchanged. Only the turned joints' two angles change, so
    configurations and the link lengths stay as they were.
    """
    X = np.ascontiguousarray(X, dtype=np.float64)
    if X.ndim != 2 or X.shape[1] != problem.n_var:
        raise ValueError(f"X: expected shape (N, {problem.n_var}), got {X.shape}")
    N, T = X.shape[0], problem.n_targets
    shape = (N, T)
    task = problem.task
    targets = np.array([tg.position for tg in task.targets], dtype=np.float64).reshape(-1, 3)
    fixed = problem.psi_from_x(problem.xl)  # the fixed first-joint angles where ψ has them
    out = X.copy()
    status = np.empty(shape, dtype=np.int64)
    _land_kernel(X, np.ascontiguousarray(problem.psi_columns, dtype=np.int64), fixed, targets,
                 np.ascontiguousarray(problem.segment_ends, dtype=np.float64),
                 np.asarray(task.home_base.position, dtype=np.float64),
                 rotation_xy(*task.home_base.orientation),
                 np.asarray(problem.xl, dtype=np.float64),
                 np.asarray(problem.xu, dtype=np.float64),
                 float(problem.scene.body_radius),
                 _per_config(nodes, shape, np.int64, 0),
                 _per_config(joints, shape, np.int64, 1),
                 _per_config(tau, shape, np.float64, -1.0),
                 _per_config(phi, shape, np.float64, 0.0),
                 _per_config(offset, shape, np.float64, 0.0),
                 _per_config(omega, shape, np.float64, np.nan), out, status)
    return out, status
