"""Builders for compound obstacles: walls, walls with an opening, boxes.

Every builder returns a tuple of vertical :class:`Cylinder` obstacles (cm; z points down,
``z_base`` is the floor-side end of each cylinder). Invalid arguments raise
:class:`~pymoo_sgr.core.errors.TaskError` naming the argument.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

from ..core.errors import TaskError
from ..core.validation import Problems, as_list, is_real, limit, limit_hint, show
from .model import Cylinder, Target

__all__ = ["wall", "wall_with_hole", "box_around", "BOX_SIDES"]

Side = Literal["+x", "-x", "+y", "-y"]
#: The sides of :func:`box_around`, in the order they are laid out.
BOX_SIDES: tuple[Side, ...] = ("-y", "+x", "+y", "-x")
_XY = Sequence[float]
_NAN2 = (math.nan, math.nan)


def _real(p: Problems, name: str, v: object, *, positive: bool = False,
          coordinate: bool = False) -> float:
    """A finite number (a coordinate, or a length when ``positive``); NaN if reported."""
    got = p.number(name, v, positive=positive,
                   magnitude="coordinate" if coordinate else "length")
    return math.nan if got is None else got


def _xy(p: Problems, name: str, v: object, *, allow_3d: bool = False) -> tuple[float, float]:
    """(x, y) of 2 (or, with ``allow_3d``, 3) finite coordinates; NaNs if reported."""
    vals = as_list(v)
    sizes = (2, 3) if allow_3d else (2,)
    if vals is not None and len(vals) in sizes and all(is_real(a) for a in vals):
        got = p.vector(name, vals, len(vals), magnitude="coordinate")
        return _NAN2 if got is None else (got[0], got[1])
    want = "2 (or 3)" if allow_3d else "2"
    p.add(name, f"expected {want} finite numbers (x, y), got {show(v)}")
    return _NAN2


def _count(p: Problems, v: object) -> int | None:
    return None if v is None else p.integer("count", v, 1, "cylinders")


def _line_points(
    a: tuple[float, float], b: tuple[float, float], spacing: float, count: int | None,
    spacing_arg: str = "spacing",
) -> list[tuple[float, float]]:
    """Evenly spaced points from a to b, both ends included (see :func:`wall`); the
    number of points is checked against the ``cylinders`` limit before any is made."""
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if length == 0.0:
        return [a]
    if count is None:
        need = length / spacing - 1e-9
        if not need < limit("cylinders"):
            raise TaskError([f"{spacing_arg}: a wall of length {length:g} cm at spacing "
                             f"{spacing:g} cm needs more than {limit('cylinders')} cylinders "
                             f"({limit_hint('cylinders')})"])
        count = math.ceil(need) + 1
    if count == 1:
        raise TaskError(["count: a wall of non-zero length needs count >= 2"])
    m = count - 1

    def at(k: int, i: int) -> float:
        # from the nearer end, multiplying before dividing: both ends are bit-exact and
        # round geometry (e.g. -60..60 in 12 steps) gives round numbers
        if 2 * k <= m:
            return a[i] + (b[i] - a[i]) * k / m
        return b[i] - (b[i] - a[i]) * (m - k) / m

    return [(at(k, 0), at(k, 1)) for k in range(count)]


def wall(
    start_xy: _XY,
    end_xy: _XY,
    radius: float,
    height: float,
    z_base: float = 150.0,
    spacing: float | None = None,
    count: int | None = None,
) -> tuple[Cylinder, ...]:
    """A straight wall: a line of equal cylinders from ``start_xy`` to ``end_xy``.

    Both ends carry a cylinder. ``spacing`` is the largest allowed centre-to-centre distance
    (default: one diameter, ``2·radius``, so neighbours touch); the builder uses the fewest
    cylinders that respect it and spreads them evenly, so the actual spacing is
    ``length / (n − 1) <= spacing``. Alternatively give ``count`` (the number of
    cylinders, evenly spaced). A zero-length wall is one cylinder.

    Args:
        start_xy: the axis position (x, y) of the first cylinder (cm).
        end_xy: the axis position (x, y) of the last cylinder (cm).
        radius: of every cylinder (cm, > 0).
        height: of every cylinder (cm, > 0).
        z_base: floor-side end of every cylinder (cm); it occupies [z_base − height, z_base].
        spacing: maximum centre distance (cm, > 0); mutually exclusive with ``count``.
        count: exact number of cylinders (>= 2 unless start == end).
    """
    p = Problems()
    a = _xy(p, "start_xy", start_xy)
    b = _xy(p, "end_xy", end_xy)
    r = _real(p, "radius", radius, positive=True)
    h = _real(p, "height", height, positive=True)
    zb = _real(p, "z_base", z_base, coordinate=True)
    s = 2.0 * r if spacing is None else _real(p, "spacing", spacing, positive=True)
    n = _count(p, count)
    if spacing is not None and count is not None:
        p.add("spacing", "give either spacing or count, not both")
    p.raise_if_any()
    points = _line_points(a, b, s, n, "radius" if spacing is None else "spacing")
    return tuple(Cylinder(x, y, zb, r, h) for x, y in points)


def wall_with_hole(
    start_xy: _XY,
    end_xy: _XY,
    radius: float,
    height: float,
    hole_center_xy: _XY,
    hole_width: float,
    z_base: float = 150.0,
    spacing: float | None = None,
    count: int | None = None,
    hole_z: Sequence[float] | None = None,
) -> tuple[Cylinder, ...]:
    """A :func:`wall` with an opening (a gap, or a window with a lintel).

    The opening is centred on ``hole_center_xy`` (projected onto the wall's line) and is
    ``hole_width`` wide *clear*: every cylinder whose body would reach into it, i.e. whose
    axis lies closer than ``hole_width / 2 + radius`` to the centre along the wall, is
    affected, so the free passage between the remaining cylinders is at least
    ``hole_width``.

    * ``hole_z=None``: the affected cylinders are removed (a full-height gap); an opening
      that would remove every cylinder of the wall is refused.
    * ``hole_z=(z_lo, z_hi)`` (z points down, z_lo < z_hi): a window. Each affected
      cylinder is replaced by its part below the window (z in [z_hi, z_base]) and its part
      above it, the lintel (z in [z_base − height, z_lo]); a part of zero height is left out.

    Args:
        start_xy: as for :func:`wall` (start and end must differ).
        end_xy: as for :func:`wall`.
        radius: as for :func:`wall`.
        height: as for :func:`wall`.
        z_base: as for :func:`wall`.
        spacing: as for :func:`wall`.
        count: as for :func:`wall`.
        hole_center_xy: (x, y) of the opening's centre; must lie on the wall (within
            ``radius`` of its axis line).
        hole_width: clear width of the opening (cm, > 0).
        hole_z: optional (z_lo, z_hi) of a window; must overlap the wall's z-range.
    """
    p = Problems()
    try:
        cyls = wall(start_xy, end_xy, radius, height, z_base, spacing, count)
    except TaskError as exc:
        p.extend(exc.problems)
    c = _xy(p, "hole_center_xy", hole_center_xy)
    w = _real(p, "hole_width", hole_width, positive=True)
    window: tuple[float, float] | None = None
    if hole_z is not None:
        zz = _xy(p, "hole_z", hole_z)
        if math.isfinite(zz[0]) and not zz[0] < zz[1]:
            p.add("hole_z", f"expected z_lo < z_hi, got {show(list(zz))}")
        window = zz
    p.raise_if_any()
    a, b = (cyls[0].x, cyls[0].y), (cyls[-1].x, cyls[-1].y)
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if length == 0.0:
        raise TaskError(["end_xy: a wall with a hole needs start_xy != end_xy"])
    dx, dy = (b[0] - a[0]) / length, (b[1] - a[1]) / length
    along = (c[0] - a[0]) * dx + (c[1] - a[1]) * dy
    off = abs(-(c[0] - a[0]) * dy + (c[1] - a[1]) * dx)
    r, h, zb = cyls[0].radius, cyls[0].height, cyls[0].z_base
    if off > r:
        raise TaskError([f"hole_center_xy: {list(c)!r} is {off:g} cm off the wall's axis line"])
    if window is not None and not (window[0] < zb and window[1] > zb - h):
        raise TaskError([f"hole_z: {list(window)!r} misses the wall's z-range {[zb - h, zb]!r}"])
    out: list[Cylinder] = []
    hit = False
    for cyl in cyls:
        s = (cyl.x - a[0]) * dx + (cyl.y - a[1]) * dy
        if abs(s - along) >= w / 2.0 + r:
            out.append(cyl)
            continue
        hit = True
        if window is None:
            continue
        z_lo, z_hi = window
        if zb > z_hi:  # the part below the window (floor side)
            out.append(Cylinder(cyl.x, cyl.y, zb, r, zb - z_hi))
        if z_lo > zb - h:  # the lintel
            out.append(Cylinder(cyl.x, cyl.y, z_lo, r, z_lo - (zb - h)))
    if not hit:
        raise TaskError([f"hole_center_xy: the opening at {list(c)!r} misses the wall"])
    if not out:
        raise TaskError([f"hole_width: an opening {w:g} cm wide removes every cylinder of "
                         f"the wall ({length:g} cm long, radius {r:g} cm); nothing would be "
                         f"left of it"])
    return tuple(out)


def box_around(
    target_or_xy: Target | _XY,
    half_size: float,
    radius: float,
    height: float,
    z_base: float = 150.0,
    spacing: float | None = None,
    open_side: Side | None = None,
) -> tuple[Cylinder, ...]:
    """Four walls around a point: a square box of side ``2·half_size``, axis-aligned.

    The walls' axes run along the square ``|x − cx| = half_size`` / ``|y − cy| = half_size``
    around the centre (cx, cy). Each side is a :func:`wall` from corner to corner (so the
    corners carry a cylinder, shared by the two sides); sides are laid out in the order
    ``-y, +x, +y, -x``. ``open_side`` leaves one side out (its corners stay, they belong to
    the neighbouring sides). The inner clearance is ``half_size − radius``, which must be
    positive (a box whose cylinders fill its inside is refused).

    Args:
        target_or_xy: a :class:`Target` (its x, y are used) or an (x, y) / (x, y, z) point.
        half_size: distance from the centre to each wall's axis (cm, > 0).
        radius: as for :func:`wall`.
        height: as for :func:`wall`.
        z_base: as for :func:`wall`.
        spacing: as for :func:`wall`.
        open_side: ``"+x"``, ``"-x"``, ``"+y"``, ``"-y"`` or None (closed box).
    """
    p = Problems()
    if isinstance(target_or_xy, Target):
        cx, cy = _xy(p, "target_or_xy", target_or_xy.position, allow_3d=True)
    else:
        cx, cy = _xy(p, "target_or_xy", target_or_xy, allow_3d=True)
    hs = _real(p, "half_size", half_size, positive=True)
    _real(p, "radius", radius, positive=True)
    _real(p, "height", height, positive=True)
    _real(p, "z_base", z_base, coordinate=True)
    if spacing is not None:
        _real(p, "spacing", spacing, positive=True)
    if open_side is not None and not (isinstance(open_side, str) and open_side in BOX_SIDES):
        p.add("open_side", f"expected one of {list(BOX_SIDES)} or None, got {show(open_side)}")
    p.raise_if_any()
    r = float(radius)
    if not hs > r:
        raise TaskError([f"half_size: {hs:g} cm is not larger than the radius {r:g} cm: the "
                         f"box's cylinders would fill its inside (the inner clearance is "
                         f"half_size - radius = {hs - r:g} cm)"])
    x0, x1, y0, y1 = cx - hs, cx + hs, cy - hs, cy + hs
    ends = {"-y": ((x0, y0), (x1, y0)), "+x": ((x1, y0), (x1, y1)),
            "+y": ((x1, y1), (x0, y1)), "-x": ((x0, y1), (x0, y0))}
    out: list[Cylinder] = []
    seen: set[tuple[float, float]] = set()
    for side in BOX_SIDES:
        if side == open_side:
            continue
        for cyl in wall(*ends[side], radius, height, z_base, spacing):
            if (cyl.x, cyl.y) not in seen:
                seen.add((cyl.x, cyl.y))
                out.append(cyl)
    return tuple(out)
