"""Forward kinematics and the re-aim at joint ε (SPEC §3 and §5.2), as numba kernels.

Angles are in degrees at the interface, converted once per joint inside the kernel.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


def rotation_xy(rx_deg: float, ry_deg: float) -> np.ndarray:
    """Rx(rx)·Ry(ry) for angles in degrees (the frame of a joint, SPEC §1)."""
    out = np.empty((3, 3))
    _rot_xy(math.radians(rx_deg), math.radians(ry_deg), out)
    return out


@njit(cache=True, inline="always")
def _rot_xy(a, b, out):
    """Write Rx(a)·Ry(b) (radians) into the 3×3 array ``out``."""
    ca, sa = math.cos(a), math.sin(a)
    cb, sb = math.cos(b), math.sin(b)
    out[0, 0] = cb
    out[0, 1] = 0.0
    out[0, 2] = sb
    out[1, 0] = sa * sb
    out[1, 1] = ca
    out[1, 2] = -sa * cb
    out[2, 0] = -ca * sb
    out[2, 1] = sa
    out[2, 2] = ca * cb


@njit(cache=True)
def forward_kinematics(ang, lens, p0, R0, P, R, M):
    """Nodes and link frames of one configuration (SPEC §3).

    ang: (n, 2) joint angles (θx, θy) in degrees; lens: (n,) link lengths (cm);
    p0, R0: home base position (3,) and orientation (3, 3).
    Writes P (n+1, 3): nodes p_1..p_{n+1} (row j = p_{j+1}, 0-based), and R (n+1, 3, 3):
    R[0] = R_0, R[j] = R_{j−1}·Rx(θx_j)·Ry(θy_j). M is a (3, 3) scratch array.
    """
    n = lens.shape[0]
    for c in range(3):
        P[0, c] = p0[c]
        for d in range(3):
            R[0, c, d] = R0[c, d]
    deg = math.pi / 180.0
    for j in range(n):
        _rot_xy(ang[j, 0] * deg, ang[j, 1] * deg, M)
        for r in range(3):
            for c in range(3):
                R[j + 1, r, c] = (
                    R[j, r, 0] * M[0, c] + R[j, r, 1] * M[1, c] + R[j, r, 2] * M[2, c]
                )
        for c in range(3):
            P[j + 1, c] = P[j, c] + lens[j] * R[j + 1, c, 2]


@njit(cache=True)
def reaim(Rprev, px, py, pz, tx, ty, tz):
    """Joint angles (θx, θy) in degrees that point link ε from p_ε at the target (SPEC §5.2).

    v = R_{ε−1}ᵀ·(t − p_ε); θx = −atan2(v_y, v_z), θy = atan2(v_x, √(v_y² + v_z²)); when
    |θx| + |θy| > 180 the same direction is re-expressed with less rotation.
    Returns (θx, θy, flipped).
    """
    dx, dy, dz = tx - px, ty - py, tz - pz
    vx = Rprev[0, 0] * dx + Rprev[1, 0] * dy + Rprev[2, 0] * dz
    vy = Rprev[0, 1] * dx + Rprev[1, 1] * dy + Rprev[2, 1] * dz
    vz = Rprev[0, 2] * dx + Rprev[1, 2] * dy + Rprev[2, 2] * dz
    thx = -math.degrees(math.atan2(vy, vz))
    thy = math.degrees(math.atan2(vx, math.sqrt(vy * vy + vz * vz)))
    flipped = False
    if abs(thx) + abs(thy) > 180.0:
        flipped = True
        thx = math.copysign(1.0, thx) * (abs(thx) - 180.0) if thx != 0.0 else 0.0
        sy = 0.0 if thy == 0.0 else math.copysign(1.0, thy)
        thy = 180.0 * sy - thy
    return thx, thy, flipped
