"""Forward kinematics and the re-aim at joint ε, as numba kernels.

Angles are in degrees at the interface. Their sines and cosines come from
:func:`sincos_deg`, a kernel of our own (exact reduction in degrees, then fdlibm's
minimax polynomials): as accurate as the C library's (≤ 1.5 ulp), the same bits on every
machine, and a loop of them compiles to SIMD code.
"""

from __future__ import annotations

import math

import numpy as np

from ..core._jit import kernel

# fdlibm's __kernel_sin / __kernel_cos coefficients, valid for |x| ≤ π/4
_S1 = -1.66666666666666324348e-01
_S2 = 8.33333333332248946124e-03
_S3 = -1.98412698298579493134e-04
_S4 = 2.75573137070700676789e-06
_S5 = -2.50507602534068634195e-08
_S6 = 1.58969099521155010221e-10
_C1 = 4.16666666666666019037e-02
_C2 = -1.38888888888741095749e-03
_C3 = 2.48015872894767294178e-05
_C4 = -2.75573143513906633035e-07
_C5 = 2.08757232129817482790e-09
_C6 = -1.13596475577881948265e-11
_DEG = math.pi / 180.0


def _sincos_deg(a):
    """(sin a, cos a) for an angle a in degrees (finite, |a| < 2**50).

    a = 90·k + d exactly with |d| ≤ 45, so the polynomials see x = d·π/180 ∈ [−π/4, π/4]
    and the quadrant k mod 4 swaps and negates the pair. Its only conditionals choose
    between two computed values (no early exit, no loop), which LLVM turns into select /
    blend instructions, so a loop of calls vectorises (AVX on x86-64).
    """
    k = np.floor(a * (1.0 / 90.0) + 0.5)
    x = (a - 90.0 * k) * _DEG
    z = x * x
    w = z * z
    r = _S2 + z * (_S3 + z * _S4) + z * w * (_S5 + z * _S6)
    s = x + z * x * (_S1 + z * r)
    rc = z * (_C1 + z * (_C2 + z * _C3)) + w * w * (_C4 + z * (_C5 + z * _C6))
    hz = 0.5 * z
    w1 = 1.0 - hz
    c = w1 + (((1.0 - w1) - hz) + z * rc)
    q = k - 4.0 * np.floor(k * 0.25)  # quadrant 0..3
    odd = q == 1.0 or q == 3.0
    sn = c if odd else s
    cs = s if odd else c
    if q >= 2.0:
        sn = -sn
    if q == 1.0 or q == 2.0:
        cs = -cs
    return sn, cs


#: The scalar kernel (a call), and the same code inlined where a loop of it should
#: vectorise; one source, so the two give the same bits.
sincos_deg = kernel(_sincos_deg)
_sincos_deg_inline = kernel(inline="always")(_sincos_deg)
sincos_deg.__doc__ = _sincos_deg.__doc__


@kernel
def sincos_deg_array(a, s, c):
    """s, c = sin, cos of every entry of the 2-D array a (degrees), elementwise."""
    for r in range(a.shape[0]):
        for j in range(a.shape[1]):
            s[r, j], c[r, j] = _sincos_deg_inline(a[r, j])


def rotation_xy(rx_deg: float, ry_deg: float) -> np.ndarray:
    """Rx(rx)·Ry(ry) for angles in degrees (the frame of a joint)."""
    out = np.empty((3, 3))
    sa, ca = sincos_deg(float(rx_deg))
    sb, cb = sincos_deg(float(ry_deg))
    _rot_xy(sa, ca, sb, cb, out)
    return out


@kernel(inline="always")
def _rot_xy(sa, ca, sb, cb, out):
    """Write Rx(a)·Ry(b) into the 3×3 array ``out``, from the sines and cosines."""
    out[0, 0] = cb
    out[0, 1] = 0.0
    out[0, 2] = sb
    out[1, 0] = sa * sb
    out[1, 1] = ca
    out[1, 2] = -sa * cb
    out[2, 0] = -ca * sb
    out[2, 1] = sa
    out[2, 2] = ca * cb


@kernel
def forward_kinematics(S, C, rx, ry, lens, p0, R0, P, R):
    """Nodes and link frames of one configuration.

    S, C: sines and cosines of joint angles (see :func:`sincos_deg`), whose rows rx and
    ry (n,) hold this configuration's θx and θy; lens: (n,) link lengths (cm); p0, R0:
    home base position (3,) and orientation (3, 3).
    Writes P (n+1, 3): nodes p_1..p_{n+1} (row j = p_{j+1}, 0-based), and R (n+1, 3, 3):
    R[0] = R_0, R[j] = R_{j−1}·Rx(θx_j)·Ry(θy_j).
    """
    n = lens.shape[0]
    for c in range(3):
        P[0, c] = p0[c]
        for d in range(3):
            R[0, c, d] = R0[c, d]
    for j in range(n):
        sa, ca, sb, cb = S[rx, j], C[rx, j], S[ry, j], C[ry, j]
        # M = Rx·Ry = [[cb, 0, sb], [sa·sb, ca, −sa·cb], [−ca·sb, sa, ca·cb]]; the product
        # keeps every term of R·M (the zero too), as a plain matrix product does
        m10, m12, m20, m22 = sa * sb, -sa * cb, -ca * sb, ca * cb
        for r in range(3):
            r0, r1, r2 = R[j, r, 0], R[j, r, 1], R[j, r, 2]
            R[j + 1, r, 0] = r0 * cb + r1 * m10 + r2 * m20
            R[j + 1, r, 1] = r0 * 0.0 + r1 * ca + r2 * sa
            R[j + 1, r, 2] = r0 * sb + r1 * m12 + r2 * m22
        for c in range(3):
            P[j + 1, c] = P[j, c] + lens[j] * R[j + 1, c, 2]


@kernel
def reaim(R, j, px, py, pz, tx, ty, tz):
    """Joint angles (θx, θy) in degrees that point link ε from p_ε at the target.

    R[j] = R_{ε−1} (frames as from ``forward_kinematics``); v = R_{ε−1}ᵀ·(t − p_ε);
    θx = −atan2(v_y, v_z), θy = atan2(v_x, √(v_y² + v_z²)); when |θx| + |θy| > 180 the
    same direction is re-expressed with less rotation.
    Returns (θx, θy, flipped).
    """
    dx, dy, dz = tx - px, ty - py, tz - pz
    vx = R[j, 0, 0] * dx + R[j, 1, 0] * dy + R[j, 2, 0] * dz
    vy = R[j, 0, 1] * dx + R[j, 1, 1] * dy + R[j, 2, 1] * dz
    vz = R[j, 0, 2] * dx + R[j, 1, 2] * dy + R[j, 2, 2] * dz
    thx = -math.degrees(math.atan2(vy, vz))
    thy = math.degrees(math.atan2(vx, math.sqrt(vy * vy + vz * vz)))
    flipped = False
    if abs(thx) + abs(thy) > 180.0:
        flipped = True
        thx = math.copysign(1.0, thx) * (abs(thx) - 180.0) if thx != 0.0 else 0.0
        sy = 0.0 if thy == 0.0 else math.copysign(1.0, thy)
        thy = 180.0 * sy - thy
    return thx, thy, flipped
