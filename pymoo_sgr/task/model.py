"""The task model: targets, vertical cylinder obstacles, home base, link budget.

All lengths are in cm and all angles in degrees. The world frame has its origin at the
home base and **z pointing down** (the floor of the paper's tasks is the plane z = 150).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

Vec3 = tuple[float, float, float]
Pair = tuple[float, float]


def in_closed_cylinder(p: Sequence[float], x: float, y: float, z_top: float,
                       z_bottom: float, radius: float) -> bool:
    """The one point-in-cylinder rule: point p = (x, y, z) lies in the closed vertical
    cylinder with axis (x, y), z in [z_top, z_bottom] and the given radius (touching
    counts; the horizontal distance is compared squared, as the kernels do)."""
    dx, dy = p[0] - x, p[1] - y
    return bool(dx * dx + dy * dy <= radius * radius and z_top <= p[2] <= z_bottom)


def approach_direction(orientation: Sequence[float]) -> np.ndarray:
    """Unit approach direction u = Rx(rx)·Ry(ry)·e_z for (rx, ry) in degrees: the
    direction the robot's last link points when it arrives (z down; (0, 0) is straight
    down)."""
    rx, ry = np.radians(orientation)
    return np.array([np.sin(ry), -np.sin(rx) * np.cos(ry), np.cos(rx) * np.cos(ry)])


@dataclass(frozen=True)
class Target:
    """A target to reach.

    position: (x, y, z) in cm.
    orientation: approach orientation (rx, ry) in degrees; the final link should point
        along u = Rx(rx)·Ry(ry)·e_z when it arrives.
    segment_end: optional far end b of the orientation segment. The paper's
        tasks carry the original implementation's own values; without it the segment is
        computed from the task (length 2/3 of the farthest target, cut at obstacles).
    """

    position: Vec3
    orientation: Pair = (0.0, 0.0)
    segment_end: Vec3 | None = None


@dataclass(frozen=True)
class Cylinder:
    """A vertical cylinder obstacle.

    (x, y): axis position in cm; z_base: the floor-side (largest-z) end of the axis;
    it occupies horizontal distance <= radius and z in [z_base - height, z_base].
    """

    x: float
    y: float
    z_base: float
    radius: float
    height: float

    @property
    def z_range(self) -> Pair:
        """(z_top, z_base): the z interval the cylinder occupies (z_top < z_base)."""
        return (self.z_base - self.height, self.z_base)

    def contains(self, p: Sequence[float]) -> bool:
        """True if point p = (x, y, z) lies in the closed cylinder (see
        :func:`in_closed_cylinder`)."""
        return in_closed_cylinder(p, self.x, self.y, self.z_base - self.height, self.z_base,
                                  self.radius)


#: How far below the home base (cm) the default workspace reaches: the paper's floor lies
#: 150 cm below its ceiling mount.
DEFAULT_DROP = 150.0


def default_z_limits(home_z: float, margin: float = 0.0) -> Pair:
    """The z-limits of a task that gives none: from the home base's height down to
    :data:`DEFAULT_DROP` cm below it (z points down), so that no node rises above the
    mount the robot hangs from. With a collision margin d (``body_radius + clearance``,
    cm) the upper limit is d above the mount: the collision checks keep the centre line d
    inside the limits, so it may still come up to the mount's height, not above."""
    return (float(home_z) - float(margin), float(home_z) + DEFAULT_DROP)


@dataclass(frozen=True)
class HomeBase:
    """Pose of the robot's base: position (cm) and orientation (rx, ry) in degrees."""

    position: Vec3 = (0.0, 0.0, 0.0)
    orientation: Pair = (0.0, 0.0)


@dataclass(frozen=True)
class Fabrication:
    """How precisely the robot is built (cm, degrees, 1 σ of normal errors): each link's
    length is cut off by σ_L (``sigma_length``), each steered joint angle is off by σ_θ
    (``sigma_angle``, per axis). The robust search and the tolerance analysis default to
    a task's own; the package's defaults are 0.5 cm and 1 degree."""

    sigma_length: float = 0.5
    sigma_angle: float = 1.0


@dataclass(frozen=True)
class Task:
    """A design task.

    n_links: the link budget n. length_bounds: [lmin, lmax] in cm. angle_bounds_x /
    angle_bounds_y: joint bounds [θmin, θmax] per bending axis in degrees.
    first_joint_fixed / first_joint_angle: the joint at the home base does not steer and
    keeps the fixed (θx, θy). z_limits: [zmin, zmax]; a robot node outside counts as a
    collision; None (the default) is :func:`default_z_limits` of the home base's z:
    nothing above the mount, down to 150 cm below it (the paper's tasks give their own
    [-20, 150]). body_radius: the robot body's radius r in cm (≥ 0); r > 0 turns on the
    model of material lost in bends (``pymoo_sgr.model.material_loss``): a bent link then
    reaches less far than its material length. 0 (the default, the paper's model): none.
    pressure: the body's inflation pressure p in kPa (gauge, > 0), or None (the default:
    no wrinkling check). Given, every configuration must hold its own weight: the bending
    moment at each node stays below the wrinkling moment π p r³ / 2 (constraint g10; it
    needs body_radius r > 0). body_mass: g per cm of everted body (≥ 0); tip_mass: g at
    the tip (the tip mount or gripper, ≥ 0); both 0 by default (``pymoo_sgr.statics``).
    The body's radius also counts in every collision check, with ``clearance`` (cm, ≥ 0,
    default 0), a safety margin on top: see :attr:`collision_margin`. fabrication: the
    task's building precision (:class:`Fabrication`) or None (the package's defaults).
    """

    targets: tuple[Target, ...]
    obstacles: tuple[Cylinder, ...] = ()
    name: str = "task"
    description: str = ""
    n_links: int = 20
    length_bounds: Pair = (25.0, 70.0)
    angle_bounds_x: Pair = (-45.0, 45.0)
    angle_bounds_y: Pair = (-45.0, 45.0)
    first_joint_fixed: bool = True
    first_joint_angle: Pair = (0.0, 0.0)
    home_base: HomeBase = field(default_factory=HomeBase)
    z_limits: Pair = None  # type: ignore[assignment]  # None: default_z_limits(home z)
    body_radius: float = 0.0
    pressure: float | None = None
    body_mass: float = 0.0
    tip_mass: float = 0.0
    clearance: float = 0.0
    fabrication: Fabrication | None = None

    @property
    def collision_margin(self) -> float:
        """d = body_radius + clearance (cm): how far the robot's centre line must stay from
        every obstacle's surface and from the z-limits. Every collision check (g7, g8, the
        tolerance analysis, the plots) tests the centre line against each obstacle grown by
        d — radius R + d, its z-range widened by d at both ends — and a node is outside the
        z-limits when z < zmin + d or z > zmax − d. 0 (the default): the paper's lines."""
        return self.body_radius + self.clearance

    def __post_init__(self) -> None:
        if self.z_limits is None:
            home = self.home_base.position if isinstance(self.home_base, HomeBase) else None
            z = home[2] if isinstance(home, tuple | list) and len(home) == 3 else 0.0
            if isinstance(z, bool) or not isinstance(z, int | float) or not math.isfinite(z):
                z = 0.0  # a bad home base: validate_task names it
            margin = (self.body_radius, self.clearance)
            margin = sum(v for v in margin if isinstance(v, int | float)
                         and not isinstance(v, bool) and math.isfinite(v) and v > 0)
            object.__setattr__(self, "z_limits", default_z_limits(z, margin))

    @property
    def n_targets(self) -> int:
        """Number of targets |t| (one robot configuration per target)."""
        return len(self.targets)

    @property
    def checks_wrinkling(self) -> bool:
        """True when the task gives a ``pressure``: each configuration then has the
        constraint g10 (it must hold its own weight without wrinkling)."""
        return self.pressure is not None
