"""Material lost in bends: how far a bent link reaches (the authors' own model).

A soft growing robot is a tube of body radius r. Where a joint bends by θ the tube's
material curls around the bend, so a link of material length w reaches less far than w
along its new direction. The authors' planar studio (``getLengthWithMaterialLoss``)
rotates a w × r rectangle about its corner and takes the distance it spans:

    b(θ, w, r) = √((w − r·sin|θ|)² + (r·(1 − cos|θ|))²)

and a joint that bends about both axes (θx, then θy, as the frames are built) applies it
twice: the effective length L' = b(θy, b(θx, w, r), r). For small angles
L' ≈ w − r·(|θx| + |θy|) (radians); for r = 0 or θ = 0, L' = w exactly. While the straight
part w − r·sin|θ| is positive b grows with w, and it has the closed-form inverse

    w = r·sin|θ| + √(L'² − (r·(1 − cos|θ|))²),

applied axis by axis in reverse order (first θy, then θx). :func:`body_radius_problem`
is the rule that keeps every link of a task in that regime.

Three forms of one model:

* kernel form (numba, no allocation), for the evaluation and anyone's own kernels:
  :func:`effective_length` / :func:`material_length` of one link from the sines and
  cosines of its joint angles, and :func:`effective_lengths_row` for a configuration;
* numpy form: :func:`effective_lengths` / :func:`material_lengths` of arrays of links
  (angles in degrees, any leading shape), the same bits as the kernels;
* plain Python: :func:`bend_length` / :func:`unbend_length` of one angle (degrees), and
  the task-file rule :func:`body_radius_problem`.

Lengths in cm, angles in degrees at every interface.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..core._jit import kernel
from ..core.errors import SGRError
from ..core.validation import is_real, show
from .kinematics import forward_kinematics, rotation_xy, sincos_deg, sincos_deg_array

__all__ = [
    "MaterialLossError", "body_radius_problem", "bend_length", "built_nodes",
    "effective_length", "effective_lengths", "effective_lengths_row", "largest_body_radius",
    "material_length", "material_lengths", "unbend_length",
]


class MaterialLossError(SGRError, ValueError):
    """Bad input to the material-loss model (the message names it)."""


def _radius(radius: object) -> float:
    """The body radius as a float, or one MaterialLossError naming it (a bool or a string
    is not a radius: ``float(True)`` and ``float("2")`` would pass silently)."""
    try:
        ok = is_real(radius) and math.isfinite(radius) and radius >= 0.0  # type: ignore
    except OverflowError:  # an int too large for a float
        ok = False
    if not ok:
        raise MaterialLossError(f"radius: expected a finite number >= 0 (cm), "
                                f"got {show(radius)}")
    return float(radius)  # type: ignore[arg-type]


def _bend(s, c, w, r):
    """b(θ, w, r) from s = sin|θ| (≥ 0) and c = cos θ."""
    a = w - r * s
    h = r * (1.0 - c)
    return math.sqrt(a * a + h * h)


def _unbend(s, c, length, r):
    """The material length w ≥ r·s with b(θ, w, r) = length (s = sin|θ|, c = cos θ).

    A bent link reaches at least r·(1 − cos|θ|) (its bend alone); for a shorter length
    there is no such w, and the least one, w = r·sin|θ| (no straight part), is returned.
    """
    h = r * (1.0 - c)
    q = length * length - h * h
    return r * s + math.sqrt(q if q > 0.0 else 0.0)


_bend_k = kernel(inline="always")(_bend)
_unbend_k = kernel(inline="always")(_unbend)


@kernel(inline="always")
def effective_length(sx, cx, sy, cy, w, r):
    """L' = b(θy, b(θx, w, r), r) of a link of material length w (cm) whose joint bends by
    (θx, θy), given sx, cx, sy, cy = sin θx, cos θx, sin θy, cos θy (signs of the sines
    do not matter) and the body radius r (cm). Kernel form."""
    return _bend_k(abs(sy), cy, _bend_k(abs(sx), cx, w, r), r)


@kernel(inline="always")
def material_length(sx, cx, sy, cy, length, r):
    """The inverse of :func:`effective_length`: the material length (cm) whose effective
    length is ``length`` (undo θy, then θx). Kernel form."""
    return _unbend_k(abs(sx), cx, _unbend_k(abs(sy), cy, length, r), r)


@kernel
def effective_lengths_row(S, C, rx, ry, lens, r, out):
    """out[j] = effective length of link j with material lens[j] (n,), whose joint angles
    have sines S[rx, j], S[ry, j] and cosines C[rx, j], C[ry, j] (the arrays of
    ``kinematics.sincos_deg_array``); r > 0 the body radius (cm). Kernel form."""
    for j in range(lens.shape[0]):
        out[j] = effective_length(S[rx, j], C[rx, j], S[ry, j], C[ry, j], lens[j], r)


@njit(cache=True)
def _map_lengths(ax, ay, lengths, r, inverse, out):
    for i in range(lengths.shape[0]):
        sx, cx = sincos_deg(ax[i])
        sy, cy = sincos_deg(ay[i])
        if inverse:
            out[i] = material_length(sx, cx, sy, cy, lengths[i], r)
        else:
            out[i] = effective_length(sx, cx, sy, cy, lengths[i], r)


def _lengths(angles: np.ndarray, lengths: np.ndarray, radius: float,
             inverse: bool) -> np.ndarray:
    angles = np.asarray(angles, dtype=np.float64)
    lengths = np.asarray(lengths, dtype=np.float64)
    if angles.shape[-1:] != (2,):
        raise MaterialLossError(f"angles: expected shape (..., 2) (θx, θy in degrees), "
                         f"got {angles.shape}")
    radius = _radius(radius)
    shape = np.broadcast_shapes(angles.shape[:-1], lengths.shape)
    if radius == 0.0:
        return np.array(np.broadcast_to(lengths, shape))
    a = np.broadcast_to(angles, (*shape, 2)).reshape(-1, 2)
    w = np.ascontiguousarray(np.broadcast_to(lengths, shape).reshape(-1))
    out = np.empty(w.shape)
    _map_lengths(np.ascontiguousarray(a[:, 0]), np.ascontiguousarray(a[:, 1]), w, radius,
                 inverse, out)
    return out.reshape(shape)


def effective_lengths(angles: np.ndarray, material: np.ndarray, radius: float) -> np.ndarray:
    """Effective lengths (cm) of links with material lengths ``material`` (..., n) whose
    joints bend by ``angles`` (..., n, 2) = (θx, θy) in degrees, for body radius ``radius``
    (cm); shapes broadcast. Numpy form, the same bits as the evaluation kernel.

    With a :class:`~pymoo_sgr.Design`'s ``Configuration.joint_angles`` and
    ``everted_lengths`` (and the task's ``body_radius``) this gives the distances between
    its consecutive ``nodes``: forward kinematics with these lengths rebuilds them. With
    ``radius`` 0 it returns the material lengths unchanged.
    """
    return _lengths(angles, material, radius, inverse=False)


def material_lengths(angles: np.ndarray, effective: np.ndarray, radius: float) -> np.ndarray:
    """The inverse of :func:`effective_lengths`: the material lengths (cm) that reach the
    ``effective`` lengths (..., n) when bent by ``angles`` (..., n, 2) degrees."""
    return _lengths(angles, effective, radius, inverse=True)


@njit(cache=True)
def _built_nodes(ax, ay, lengths, r, p0, R0, out):
    n = lengths.shape[1]
    A = np.empty((2, n))
    S = np.empty((2, n))
    C = np.empty((2, n))
    E = np.empty(n)
    frames = np.empty((n + 1, 3, 3))
    P = np.empty((n + 1, 3))
    for i in range(lengths.shape[0]):
        A[0], A[1] = ax[i], ay[i]
        sincos_deg_array(A, S, C)
        if r > 0.0:
            effective_lengths_row(S, C, 0, 1, lengths[i], r, E)
        else:
            E[:] = lengths[i]
        forward_kinematics(S, C, 0, 1, E, p0, R0, P, frames)
        out[i] = P


def built_nodes(angles: np.ndarray, material: np.ndarray, radius: float,
                home_position: np.ndarray | tuple = (0.0, 0.0, 0.0),
                home_orientation: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """The nodes (..., n+1, 3) cm of robots built from material lengths (..., n) whose
    joints bend by ``angles`` (..., n, 2) degrees, with body radius ``radius`` (cm):
    forward kinematics (p_{j+1} = p_j + L'_j·R_j·e_z) on the effective lengths, from a home
    base at ``home_position`` with orientation (rx, ry) degrees. Numpy form.

    Give it a Design configuration's ``joint_angles`` and ``everted_lengths`` to rebuild
    its ``nodes`` (to rounding); give it lengths that differ from the design (a cut
    error, a design made without material loss) to see where that robot really goes.
    """
    angles = np.asarray(angles, dtype=np.float64)
    material = np.asarray(material, dtype=np.float64)
    if angles.shape[-1:] != (2,) or angles.ndim < 2:
        raise MaterialLossError(f"angles: expected shape (..., n, 2), got {angles.shape}")
    radius = _radius(radius)
    shape = np.broadcast_shapes(angles.shape[:-1], material.shape)
    n = shape[-1]
    a = np.broadcast_to(angles, (*shape, 2)).reshape(-1, n, 2)
    w = np.ascontiguousarray(np.broadcast_to(material, shape).reshape(-1, n))
    out = np.empty((w.shape[0], n + 1, 3))
    _built_nodes(np.ascontiguousarray(a[..., 0]), np.ascontiguousarray(a[..., 1]), w,
                 radius, np.ascontiguousarray(home_position, dtype=np.float64),
                 rotation_xy(*home_orientation), out)
    return out.reshape(*shape[:-1], n + 1, 3)


def bend_length(theta: float, w: float, r: float) -> float:
    """b(θ, w, r) for one bend of θ degrees (plain Python; cm)."""
    return _bend(abs(math.sin(math.radians(theta))), math.cos(math.radians(theta)), w, r)


def unbend_length(theta: float, length: float, r: float) -> float:
    """The material length w with b(θ, w, r) = length (plain Python; cm)."""
    return _unbend(abs(math.sin(math.radians(theta))), math.cos(math.radians(theta)),
                   length, r)


def _straight_left(r: float, lmin: float, max_x: float, max_y: float) -> float:
    """The smaller straight part (cm) that a link of lmin keeps through both of its bends,
    at their worst within |θx| ≤ max_x, |θy| ≤ max_y (degrees)."""
    sx = math.sin(math.radians(min(max_x, 90.0)))
    sy = math.sin(math.radians(min(max_y, 90.0)))
    # b(θ, lmin, r) shrinks with |θ| up to atan(lmin / r) and grows beyond it
    theta = min(math.radians(max_x), math.atan2(lmin, r))
    shortest = _bend(math.sin(theta), math.cos(theta), lmin, r)
    return min(lmin - r * sx, shortest - r * sy)


def largest_body_radius(lmin: float, max_angle_x: float, max_angle_y: float) -> float:
    """The largest body radius (cm, to 1e-9 relative) for which a link of ``lmin`` cm bent
    by up to ``max_angle_x`` and ``max_angle_y`` degrees keeps a straight part (see
    :func:`body_radius_problem`)."""
    lo, hi = 0.0, lmin
    while _straight_left(hi, lmin, max_angle_x, max_angle_y) > 0.0 and hi < 1e12 * lmin:
        lo, hi = hi, 2.0 * hi
    for _ in range(200):
        if hi - lo <= 1e-9 * hi:
            break
        mid = 0.5 * (lo + hi)
        if _straight_left(mid, lmin, max_angle_x, max_angle_y) > 0.0:
            lo = mid
        else:
            hi = mid
    return lo


def body_radius_problem(radius: float, lmin: float, max_angle_x: float,
                        max_angle_y: float) -> str | None:
    """Why ``radius`` (cm) is too large for a task, or None if it is fine.

    A bend of θ uses up r·sin|θ| of a link before the link runs straight; the model (and
    the robot) needs every link to keep a straight part through both of its bends. The
    worst link is the shortest one (lmin cm) bent as far as its joint allows
    (``max_angle_x``, ``max_angle_y``: the largest |θx|, |θy| in degrees).
    """
    if radius == 0.0 or _straight_left(radius, lmin, max_angle_x, max_angle_y) > 0.0:
        return None
    return (f"{radius:g} cm leaves a link no length: a link of lmin = {lmin:g} cm bent by "
            f"{max_angle_x:g}° and {max_angle_y:g}° (the joint limits) is used up by its "
            f"bends; for these limits the body radius must be below "
            f"{largest_body_radius(lmin, max_angle_x, max_angle_y):.4g} cm")
