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

Nothing here knows pymoo; :func:`land` is the numpy-facing entry point.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from pymoo_sgr._numba_cache import ensure_consistent_cache

ensure_consistent_cache()

from pymoo_sgr.kinematics import (  # noqa: E402
    forward_kinematics,
    reaim,
    rotation_xy,
    sincos_deg,
    sincos_deg_array,
)

#: Status codes written by :func:`land` per individual and target.
LANDED, NOT_ASKED, NO_CROSSING, OUT_OF_BOUNDS, FIXED_JOINT = 1, 0, -1, -2, -3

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
def _land_kernel(x, src, fixed, targets, ends, p0, R0, xl, xu, nodes, joints, tau, phi,
                 offset, omega, out, status):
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
    """
    N = x.shape[0]
    T = targets.shape[0]
    n = src.shape[1]
    A = np.empty((2 * T, n))
    S = np.empty((2 * T, n))
    C = np.empty((2 * T, n))
    L = np.empty(n)
    P = np.empty((n + 1, 3))
    R = np.empty((n + 1, 3, 3))
    cand = np.empty((2, 3))
    ang = np.empty((2, 2))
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
                # |a + τ·d − c|² = l² with c = node k−1, τ ∈ (0, 1]
                fx, fy, fz = ax - P[j, 0], ay - P[j, 1], az - P[j, 2]
                qb = 2.0 * (fx * dx + fy * dy + fz * dz)
                qc = fx * fx + fy * fy + fz * fz - L[j] * L[j]
                disc = qb * qb - 4.0 * qa * qc
                if disc < 0.0:
                    status[i, t] = NO_CROSSING
                    continue
                root = math.sqrt(disc)
                m = 0
                for sgn in (-1.0, 1.0):
                    tt = (-qb + sgn * root) / (2.0 * qa)
                    if _TAU_MIN <= tt <= 1.0 and (m == 0 or root > 0.0):
                        cand[m, 0] = ax + tt * dx
                        cand[m, 1] = ay + tt * dy
                        cand[m, 2] = az + tt * dz
                        m += 1
                ok = 0
                dist0 = 0.0
                dist1 = 0.0
                for c in range(m):
                    thx, thy, _ = reaim(R, j, P[j, 0], P[j, 1], P[j, 2],
                                        cand[c, 0], cand[c, 1], cand[c, 2])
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
                    status[i, t] = NO_CROSSING if m == 0 else OUT_OF_BOUNDS
                    continue
                second = False
                if ok == 2:
                    u = tau[i, t]
                    second = dist1 < dist0 if u < 0.0 else u >= 0.5
                h = 1 if second else 0
                out[i, cx], out[i, cy] = ang[h, 0], ang[h, 1]
                status[i, t] = LANDED
                continue
            # two joints: node k at q, node k−1 on the circle of the spheres around node
            # k−2 (radius l_{k−2}) and around q (radius l_{k−1})
            tt = min(max(tau[i, t], _TAU_MIN), 1.0)
            qx, qy, qz = ax + tt * dx, ay + tt * dy, az + tt * dz
            r1, r2 = L[j - 1], L[j]
            vx, vy, vz = qx - P[j - 1, 0], qy - P[j - 1, 1], qz - P[j - 1, 2]
            D = math.sqrt(vx * vx + vy * vy + vz * vz)
            if D <= 0.0 or D > r1 + r2 or D < abs(r1 - r2):
                status[i, t] = NO_CROSSING
                continue
            a1 = (D * D + r1 * r1 - r2 * r2) / (2.0 * D)
            hh = math.sqrt(max(r1 * r1 - a1 * a1, 0.0))
            _perp_basis(vx, vy, vz, f)
            cp, sp = math.cos(phi[i, t]), math.sin(phi[i, t])
            mx = P[j - 1, 0] + a1 * vx / D + hh * (cp * f[0, 0] + sp * f[1, 0])
            my = P[j - 1, 1] + a1 * vy / D + hh * (cp * f[0, 1] + sp * f[1, 1])
            mz = P[j - 1, 2] + a1 * vz / D + hh * (cp * f[0, 2] + sp * f[1, 2])
            bx, by = src[2 * t, j - 1], src[2 * t + 1, j - 1]
            th1x, th1y, _ = reaim(R, j - 1, P[j - 1, 0], P[j - 1, 1], P[j - 1, 2], mx, my, mz)
            if not _in_bounds(th1x, th1y, bx, by, xl, xu):
                status[i, t] = OUT_OF_BOUNDS
                continue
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
            if not _in_bounds(th2x, th2y, cx, cy, xl, xu):
                status[i, t] = OUT_OF_BOUNDS
                continue
            out[i, bx], out[i, by] = th1x, th1y
            out[i, cx], out[i, cy] = th2x, th2y
            status[i, t] = LANDED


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

    Returns (X', status) with status (N, |t|) one of LANDED, NOT_ASKED, NO_CROSSING (out of
    reach), OUT_OF_BOUNDS (the angles needed break the joints' bounds) or FIXED_JOINT;
    where not LANDED the configuration is unchanged. Only the turned joints' two angles
    change, so configurations and the link lengths stay as they were.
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
                 _per_config(nodes, shape, np.int64, 0),
                 _per_config(joints, shape, np.int64, 1),
                 _per_config(tau, shape, np.float64, -1.0),
                 _per_config(phi, shape, np.float64, 0.0),
                 _per_config(offset, shape, np.float64, 0.0),
                 _per_config(omega, shape, np.float64, np.nan), out, status)
    return out, status
