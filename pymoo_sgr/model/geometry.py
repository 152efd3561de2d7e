"""Geometry primitives: segment–cylinder tests and the targets' orientation segments.

The scalar primitives are numba kernels used by the batched evaluation; they are plain
functions of floats so that objectives, constraints, plots and export share one source.
Cylinders are rows ``(x, y, z_top, z_bottom, r)`` of an (|o|, 5) array, with
z_top = z_base − height (z points down).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..core._jit import kernel
from ..core.errors import SGRError
from ..core.validation import Problems
from ..task.model import Task, approach_direction

#: Column layout of the obstacle array used by the kernels.
CYL_X, CYL_Y, CYL_ZTOP, CYL_ZBOT, CYL_R = range(5)


def cylinder_array(task: Task) -> np.ndarray:
    """The task's obstacles as an (|o|, 5) float array ``(x, y, z_top, z_bottom, r)``."""
    rows = [(o.x, o.y, o.z_base - o.height, o.z_base, o.radius) for o in task.obstacles]
    return np.array(rows, dtype=np.float64).reshape(-1, 5)


def inflate_cylinders(cyls: np.ndarray, margin: float) -> np.ndarray:
    """The obstacle array grown by ``margin`` d (cm): radius R + d and the z-range widened
    by d at both ends. A centre line touching the grown cylinder comes within d of the
    obstacle (at the rims this is conservative: the set within d of a cylinder has
    rounded edges there, the grown cylinder square ones). d = 0: ``cyls`` itself."""
    if not margin:
        return cyls
    out = np.array(cyls, dtype=np.float64, copy=True).reshape(-1, 5)
    out[:, CYL_R] += margin
    out[:, CYL_ZTOP] -= margin
    out[:, CYL_ZBOT] += margin
    return out


def collision_cylinders(task: Task) -> np.ndarray:
    """The obstacles as the collision checks see them: :func:`cylinder_array` grown by the
    task's ``collision_margin`` (body radius + clearance; see :func:`inflate_cylinders`)."""
    return inflate_cylinders(cylinder_array(task), task.collision_margin)


def collision_z_limits(task: Task) -> np.ndarray:
    """(zmin + d, zmax − d): the z-range the robot's nodes must keep (d the task's
    ``collision_margin``; the task's ``z_limits`` themselves when d = 0)."""
    zmin, zmax = task.z_limits
    d = task.collision_margin
    return np.array([zmin + d, zmax - d] if d else [zmin, zmax], dtype=np.float64)


@kernel(inline="always")
def _xy_clear(ax, ay, bx, by, r):
    """True if the 2-D segment a→b (coordinates relative to a cylinder's axis) stays
    clearly outside the disc of radius r: farther than r by a margin (1e-6·r² + 1e-9·
    (|a|² + |b|²) + 1e-9 cm² on the squared distance) far above the rounding of this test
    and of ``segment_hits_cylinder``'s own. Division-free, so cheaper than that test."""
    dx, dy = bx - ax, by - ay
    dd = dx * dx + dy * dy
    aa = ax * ax + ay * ay
    bb = bx * bx + by * by
    lim = r * r * (1.0 + 1e-6) + 1e-9 * (aa + bb) + 1e-9
    ad = -(ax * dx + ay * dy)  # the closest point is a + (ad / dd)·d, clamped
    if ad <= 0.0:
        return aa > lim
    if ad >= dd:
        return bb > lim
    return aa * dd - ad * ad > lim * dd


@kernel
def segment_hits_cylinder(ax, ay, az, bx, by, bz, cyls, k):
    """True if segment a→b touches the vertical cylinder ``cyls[k]``.

    The cylinder is given by the array and its row number, not as a row view (a view
    costs numba reference counting wherever that is on).

    Discard if both ends lie beyond the same z-end; clip to the cylinder's z-range; hit
    if the clipped segment's xy-projection comes within r of the axis (touching counts).
    """
    ztop = cyls[k, CYL_ZTOP]
    zbot = cyls[k, CYL_ZBOT]
    if (az < ztop and bz < ztop) or (az > zbot and bz > zbot):
        return False
    # early out: the whole segment's projection misses the disc, so its clipped part does
    if _xy_clear(ax - cyls[k, CYL_X], ay - cyls[k, CYL_Y], bx - cyls[k, CYL_X],
                 by - cyls[k, CYL_Y], cyls[k, CYL_R]):
        return False
    s0 = 0.0
    s1 = 1.0
    dz = bz - az
    if dz != 0.0:
        t0 = (ztop - az) / dz
        t1 = (zbot - az) / dz
        if t0 > t1:
            t0, t1 = t1, t0
        if t0 > s0:
            s0 = t0
        if t1 < s1:
            s1 = t1
        if s0 > s1:
            return False
    dx = bx - ax
    dy = by - ay
    px = ax + s0 * dx - cyls[k, CYL_X]
    py = ay + s0 * dy - cyls[k, CYL_Y]
    qx = ax + s1 * dx - cyls[k, CYL_X]
    qy = ay + s1 * dy - cyls[k, CYL_Y]
    ex, ey = qx - px, qy - py
    ee = ex * ex + ey * ey
    s = 0.0
    if ee > 0.0:
        s = -(px * ex + py * ey) / ee
        if s < 0.0:
            s = 0.0
        elif s > 1.0:
            s = 1.0
    cx = px + s * ex
    cy = py + s * ey
    r = cyls[k, CYL_R]
    return cx * cx + cy * cy <= r * r


@kernel
def segment_hits_any(ax, ay, az, bx, by, bz, cyls, reach):
    """True if segment a→b touches any cylinder; ``reach`` ≥ its length (for culling)."""
    for k in range(cyls.shape[0]):
        # cull: every point of the segment lies within `reach` of a
        ox, oy = ax - cyls[k, CYL_X], ay - cyls[k, CYL_Y]
        lim = cyls[k, CYL_R] + reach
        if ox * ox + oy * oy > lim * lim * (1.0 + 1e-12) + 1e-9:
            continue
        if segment_hits_cylinder(ax, ay, az, bx, by, bz, cyls, k):
            return True
    return False


def orientation_from_direction(direction: Sequence[float]) -> tuple[float, float]:
    """The orientation (rx, ry) in degrees whose approach direction
    (:func:`approach_direction`) is ``direction``, any non-zero 3-vector (cm or unitless).

    ry = asin(u_x) in [−90, 90], rx = atan2(−u_y, u_z) in (−180, 180], both rounded to
    10 decimals; straight along ±x (ry = ±90) any rx gives the same direction and rx = 0
    is returned. Examples, z down:
    (0, 0, 1) straight down → (0, 0); (1, 0, 0) along +x → (0, 90); (0, 1, 0) along +y →
    (−90, 0); (0, 0, −1) straight up → (180, 0).
    """
    d = np.array(Problems(lambda probs: SGRError(probs[0]), first=True).vector(
        "direction", direction, 3))
    norm = float(np.linalg.norm(d))
    if norm == 0.0:
        raise SGRError("direction: the zero vector has no direction")
    u = d / norm
    horizontal = math.hypot(u[1], u[2])  # = cos ry
    ry = math.degrees(math.atan2(u[0], horizontal))  # asin(u_x), well-conditioned near ±90°
    rx = 0.0 if horizontal < 1e-12 else math.degrees(math.atan2(-u[1], u[2]))
    rx, ry = round(rx, 10), round(ry, 10)  # 45.0, not 44.99999999999999, in a task file
    if rx <= -180.0:
        rx += 360.0  # (−180, 180]
    return (0.0 if rx == 0.0 else rx, 0.0 if ry == 0.0 else ry)  # no −0.0


def first_contact(a: np.ndarray, b: np.ndarray, cyl: np.ndarray) -> float:
    """Smallest s in [0, 1] with a + s·(b − a) in the closed cylinder, or inf if none."""
    d = b - a
    lo, hi = 0.0, 1.0
    # slab in z
    if d[2] != 0.0:
        t0 = (cyl[CYL_ZTOP] - a[2]) / d[2]
        t1 = (cyl[CYL_ZBOT] - a[2]) / d[2]
        lo, hi = max(lo, min(t0, t1)), min(hi, max(t0, t1))
    elif not cyl[CYL_ZTOP] <= a[2] <= cyl[CYL_ZBOT]:
        return math.inf
    # infinite cylinder: |o + s·e|² ≤ r²
    ox, oy = a[0] - cyl[CYL_X], a[1] - cyl[CYL_Y]
    ex, ey = d[0], d[1]
    qa = ex * ex + ey * ey
    qb = 2.0 * (ox * ex + oy * ey)
    qc = ox * ox + oy * oy - cyl[CYL_R] ** 2
    if qa == 0.0:
        if qc > 0.0:
            return math.inf
    else:
        disc = qb * qb - 4.0 * qa * qc
        if disc < 0.0:
            return math.inf
        root = math.sqrt(disc)
        lo = max(lo, (-qb - root) / (2.0 * qa))
        hi = min(hi, (-qb + root) / (2.0 * qa))
    return lo if lo <= hi else math.inf


def orientation_segments(task: Task) -> np.ndarray:
    """Far ends b_i of the targets' orientation segments, shape (|t|, 3).

    An explicit ``segment_end`` is used as given. Otherwise b_i = t_i − L·u_i with
    L = (2/3)·max_k ‖t_k − p_h‖, moved to the first obstacle contact walking from t_i
    (b_i = t_i when the target itself is inside an obstacle).
    """
    cyls = cylinder_array(task)
    home = np.asarray(task.home_base.position, dtype=float)
    tpos = np.array([t.position for t in task.targets], dtype=float).reshape(-1, 3)
    length = (2.0 / 3.0) * float(np.max(np.linalg.norm(tpos - home, axis=1)))
    ends = np.empty_like(tpos)
    for i, target in enumerate(task.targets):
        if target.segment_end is not None:
            ends[i] = target.segment_end
            continue
        a = tpos[i]
        b = a - length * approach_direction(target.orientation)
        s = min((first_contact(a, b, c) for c in cyls), default=math.inf)
        ends[i] = b if not math.isfinite(s) else a + s * (b - a)
    return ends
