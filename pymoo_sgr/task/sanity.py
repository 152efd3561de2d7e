"""Task checks that catch a task the robot certainly cannot do, or a stale field.

* A target's explicit ``segment_end`` must lie on the target's approach line, behind the
  target (the direction −u of its orientation): a file started from ``tasks show paper:1``
  keeps the old ends when a target is moved or turned, and the optimiser would aim at the
  old segment. The original's ends carry its 3-decimal rounding of u, so the end may be off
  the exact line by up to :data:`SEGMENT_END_TOLERANCE` of the segment's length.
* A target farther from the home base than n·lmax, or — with a fixed first joint, whose
  link points along the base's axis — farther from every point of that first link than
  (n − 1)·lmax, cannot be reached by any design.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..core.validation import Problems
from .model import Target, approach_direction

__all__ = ["SEGMENT_END_TOLERANCE", "check_reach", "check_segment_ends", "task_warnings"]

#: How far (relative to the segment's length) an explicit segment end may lie off the
#: target's approach line: the original rounded u to 3 decimals (at most 0.0005 per
#: component, 8.7e-4 in angle); the paper's tasks are off by up to 7.1e-4.
SEGMENT_END_TOLERANCE = 1e-3


def check_segment_ends(p: Problems, targets: Sequence[Target | None],
                       prefix: str = "targets") -> None:
    """Report every explicit segment end that is not behind its target on its approach
    line (within :data:`SEGMENT_END_TOLERANCE` of the segment's length, + 1e-6 cm)."""
    for i, t in enumerate(targets):
        if t is None or t.segment_end is None:
            continue
        a = np.asarray(t.position, dtype=float)
        d = np.asarray(t.segment_end, dtype=float) - a
        length = float(np.linalg.norm(d))
        if length == 0.0:
            continue  # a point target (segment_end = position): no approach line to lie on
        u = approach_direction(t.orientation)
        behind = float(-d @ u)  # how far the end lies behind the target along −u
        off = float(np.linalg.norm(d + behind * u))
        path = f"{prefix}[{i}].segment_end"
        fix = (". Remove segment_end and the package computes it from the target's "
               "position and orientation")
        rx, ry = t.orientation
        if behind <= 0.0:
            p.add(path, f"lies {length:.3g} cm in front of the target instead of behind it "
                        f"(the approach direction of orientation ({rx:g}, {ry:g}) deg points "
                        f"from the segment to the target){fix}")
        elif off > SEGMENT_END_TOLERANCE * length + 1e-6:
            p.add(path, f"lies {off:.3g} cm off the target's approach line (orientation "
                        f"({rx:g}, {ry:g}) deg; up to {SEGMENT_END_TOLERANCE * length:.3g} cm "
                        f"is allowed for this {length:.3g} cm segment): was the target moved "
                        f"or turned{fix}")


def check_reach(p: Problems, f: dict[str, Any], targets: Sequence[Target | None],
                prefix: str = "targets") -> None:
    """Report every target no design can reach: farther than n·lmax from the home base,
    or, with a fixed first joint, farther than (n − 1)·lmax from its first link."""
    n, lb, home = f.get("n_links"), f.get("length_bounds"), f.get("home_base")
    if n is None or lb is None or home is None:
        return
    lmin, lmax = lb
    base = np.asarray(home.position, dtype=float)
    first = None
    if f.get("first_joint_fixed") and f.get("first_joint_angle") is not None:
        from ..model.kinematics import rotation_xy  # the robot's frames (a numba kernel module)

        first = rotation_xy(*home.orientation) @ approach_direction(f["first_joint_angle"])
    for i, t in enumerate(targets):
        if t is None:
            continue
        pos = np.asarray(t.position, dtype=float)
        dist = float(np.linalg.norm(pos - base))
        path = f"{prefix}[{i}].position"
        if dist > n * lmax:
            p.add(path, f"{dist:.4g} cm from the home base, farther than the robot can "
                        f"reach: n_links · lmax = {n} · {lmax:g} = {n * lmax:g} cm")
        elif first is not None:
            s = float(np.clip((pos - base) @ first, lmin, lmax))  # nearest point of link 1
            rest = float(np.linalg.norm(pos - (base + s * first)))
            if rest > (n - 1) * lmax:
                p.add(path, f"{rest:.4g} cm from wherever the first link can end (the first "
                            f"joint is fixed, so that link points along the home base's "
                            f"axis), farther than the other {n - 1} links reach: "
                            f"{n - 1} · {lmax:g} = {(n - 1) * lmax:g} cm")


def task_warnings(task: Any) -> list[str]:
    """Doubtful but valid settings of a (valid) task, one line each: z-limits that let
    the body rise above its home base (z points down: a smaller z is higher up), which a
    robot hanging from its mount cannot do."""
    out = []
    zmin, zmax = task.z_limits
    zh = task.home_base.position[2]
    d = task.body_radius + task.clearance  # the checks keep the centre line d inside
    if zmin + d < zh:
        out.append(f"z_limits: [{zmin:g}, {zmax:g}] let the body rise up to "
                   f"{zh - zmin - d:g} cm above its home base (z = {zh:g}; z points down), "
                   f"which a robot hanging from its mount cannot do; use z_limits "
                   f"[{zh - d:g}, {zmax:g}] (or leave the field out) unless the robot can go "
                   "there")
    return out
