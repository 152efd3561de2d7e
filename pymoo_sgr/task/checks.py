"""The task's field rules, shared by the file schema and :func:`validate_task`.

Each rule checks one kind of field with a :class:`~pymoo_sgr.core.validation.Problems` and
returns the clean value (floats, tuples) or None after reporting; :func:`finish` adds the
cross-field checks (targets and home base inside an obstacle or outside ``z_limits``, the
size limits, stale segment ends and targets out of reach: :mod:`.sanity`) and builds the
:class:`Task` or raises one TaskError with every problem.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from ..core.errors import TaskError
from ..core.validation import Problems, is_real, join, show
from .model import (
    Cylinder,
    Fabrication,
    HomeBase,
    Pair,
    Target,
    Task,
    Vec3,
    in_closed_cylinder,
)
from .sanity import check_reach, check_segment_ends

__all__ = ["bounds", "cylinder", "finish", "home", "scalar_fields", "target", "validate_task"]

#: (lo, hi) names of each kind of bounds in messages.
_BOUND_NAMES = {"length": ("lmin", "lmax"), "angle": ("θmin", "θmax"), "z": ("zmin", "zmax")}
#: The magnitude limit of each kind of bounds (lengths in cm, z as a coordinate).
_BOUND_LIMIT: dict[str, str] = {"length": "length", "angle": "angle",
                                "z": "coordinate"}


def bounds(p: Problems, path: str, v: object, kind: str) -> Pair | None:
    """[lo, hi] with lo < hi; kind: 'length' (lo > 0), 'angle' (in (-180, 180)) or 'z'."""
    pair = p.vector(path, v, 2, magnitude=_BOUND_LIMIT[kind])
    if pair is None:
        return None
    lo, hi = pair
    names = _BOUND_NAMES[kind]
    ok = True
    if kind == "length" and lo <= 0:
        p.add(path, f"lmin must be > 0, got {show(list(pair))}")
        ok = False
    if kind == "angle" and not (-180 < lo < 180 and -180 < hi < 180):
        p.add(path, f"angle bounds must lie in the open interval (-180, 180) deg, "
                    f"got {show(list(pair))}")
        ok = False
    if not lo < hi:
        p.add(path, f"{names[0]} must be < {names[1]}, got {show(list(pair))}")
        ok = False
    return pair if ok else None  # type: ignore[return-value]


def cylinder(p: Problems, path: str, x: object, y: object, z_base: object, radius: object,
             height: object) -> Cylinder | None:
    """A plain cylinder: x, y, z_base coordinates; radius, height positive lengths."""
    vals = (
        p.number(join(path, "x"), x, magnitude="coordinate"),
        p.number(join(path, "y"), y, magnitude="coordinate"),
        p.number(join(path, "z_base"), z_base, magnitude="coordinate"),
        p.number(join(path, "radius"), radius, positive=True, magnitude="length"),
        p.number(join(path, "height"), height, positive=True, magnitude="length"),
    )
    return None if None in vals else Cylinder(*vals)  # type: ignore[arg-type]


def target(p: Problems, path: str, position: object, orientation: object,
           segment_end: object) -> Target | None:
    """A target: position (and segment_end) coordinates, orientation angles."""
    pos = p.vector(join(path, "position"), position, 3, magnitude="coordinate")
    ori = p.vector(join(path, "orientation"), orientation, 2, magnitude="angle")
    end = None if segment_end is None else p.vector(join(path, "segment_end"), segment_end,
                                                    3, magnitude="coordinate")
    if pos is None or ori is None or (segment_end is not None and end is None):
        return None
    return Target(pos, ori, end)  # type: ignore[arg-type]


def home(p: Problems, path: str, position: object, orientation: object) -> HomeBase | None:
    """The home base pose: a position and an orientation (deg)."""
    pos = p.vector(join(path, "position"), position, 3, magnitude="coordinate")
    ori = p.vector(join(path, "orientation"), orientation, 2, magnitude="angle")
    return None if pos is None or ori is None else HomeBase(pos, ori)  # type: ignore


def body_radius(p: Problems, path: str, v: object, unit: str = "cm",
                magnitude: str = "length") -> float | None:
    """The body radius (or the clearance, a σ of the fabrication): a finite number >= 0
    (in ``unit``, within the ``magnitude`` limit), -0.0 read as 0.0."""
    what = f"a finite number >= 0 ({unit})"
    if not (is_real(v) and p.number(path, v, what=what, magnitude=magnitude) is not None):
        if not is_real(v):
            p.add(path, f"expected {what}, got {show(v)}")
        return None
    if v < 0:  # type: ignore[operator]
        p.add(path, f"expected {what}, got {show(v)}")
        return None
    return float(v) + 0.0  # type: ignore[arg-type]


def non_negative(p: Problems, path: str, v: object, unit: str, magnitude: str
                 ) -> float | None:
    """A finite number >= 0 in ``unit`` within limit ``magnitude``, -0.0 read as 0.0."""
    what = f"a finite number >= 0 ({unit})"
    if not is_real(v):
        p.add(path, f"expected {what}, got {show(v)}")
        return None
    got = p.number(path, v, what=what, magnitude=magnitude)
    if got is None:
        return None
    if got < 0:
        p.add(path, f"expected {what}, got {show(v)}")
        return None
    return got + 0.0


def pressure(p: Problems, path: str, v: object) -> float | None:
    """The inflation pressure: None (no wrinkling check) or a number > 0 (kPa)."""
    if v is None:
        return None
    what = "a number > 0 (kPa, gauge; leave the key out for no wrinkling check)"
    if not is_real(v):
        p.add(path, f"expected {what}, got {show(v)}")
        return None
    return p.number(path, v, positive=True, what=what, magnitude="pressure")


def _pressure_needs_radius(p: Problems, f: dict[str, Any]) -> None:
    """A pressure is a wrinkling check of the body's tube: it needs its radius."""
    if f.get("pressure") is not None and f.get("body_radius") == 0.0:
        p.add("pressure", "the wrinkling check needs the body's radius: give body_radius "
                          "> 0 (cm) too")
def fabrication(p: Problems, path: str, v: object) -> Fabrication | None:
    """None, or the building precision: a Fabrication or a mapping with the optional keys
    sigma_length (cm) and sigma_angle (deg), each a finite number >= 0."""
    if v is None:
        return None
    if isinstance(v, Fabrication):
        v = {"sigma_length": v.sigma_length, "sigma_angle": v.sigma_angle}
    if not p.keys(path, v, (), ("sigma_length", "sigma_angle")):
        return None
    assert isinstance(v, Mapping)
    sl = body_radius(p, join(path, "sigma_length"),
                     v.get("sigma_length", Fabrication.sigma_length))
    sa = body_radius(p, join(path, "sigma_angle"), v.get("sigma_angle", Fabrication.sigma_angle),
                     "deg", "angle")
    return None if sl is None or sa is None else Fabrication(sl, sa)


def _radius_fits(p: Problems, f: dict[str, Any]) -> None:
    """A body radius so large that the shortest link, bent to the joint limits, has no
    length left is reported on ``body_radius`` (material_loss.body_radius_problem)."""
    from ..model.material_loss import body_radius_problem

    r, lb = f.get("body_radius"), f.get("length_bounds")
    ax, ay = f.get("angle_bounds_x"), f.get("angle_bounds_y")
    if not r or lb is None or ax is None or ay is None:
        return
    fja = f.get("first_joint_angle") if f.get("first_joint_fixed") else None
    wx = max(abs(ax[0]), abs(ax[1]), abs(fja[0]) if fja else 0.0)
    wy = max(abs(ay[0]), abs(ay[1]), abs(fja[1]) if fja else 0.0)
    problem = body_radius_problem(r, lb[0], wx, wy)
    if problem is not None:
        p.add("body_radius", problem)


def _margin_fits(p: Problems, f: dict[str, Any], obstacles: list[tuple[str, Cylinder]]
                 ) -> None:
    """With a collision margin d = body_radius + clearance > 0, a home base within d of
    the z-limits or of an obstacle makes every configuration collide (its first link
    starts there): reported on ``home_base.position``."""
    r, c, zl, hb = (f.get(k) for k in ("body_radius", "clearance", "z_limits", "home_base"))
    if r is None or c is None or not r + c or hb is None:
        return
    d = r + c
    what = f"body_radius + clearance = {d:g} cm"
    z = hb.position[2]
    if zl is not None and zl[0] <= z <= zl[1] and not zl[0] + d <= z <= zl[1] - d:
        p.add("home_base.position", f"z = {z:g} lies within {what} of z_limits "
                                    f"[{zl[0]:g}, {zl[1]:g}]: every configuration collides")
    for lab, o in obstacles:
        if not o.contains(hb.position) and in_closed_cylinder(
                hb.position, o.x, o.y, o.z_base - o.height - d, o.z_base + d, o.radius + d):
            p.add("home_base.position", f"{show(list(hb.position))} lies within {what} of "
                                        f"{lab} ({_describe(o)}): every configuration collides")
            break


def scalar_fields(p: Problems, get: Callable[[str], Any], *,
                  integral_n_links: bool) -> dict[str, Any]:
    """name, description, n_links, length_bounds, first_joint_fixed, z_limits,
    body_radius, pressure, body_mass, tip_mass, clearance, fabrication."""
    return {
        "name": p.string("name", get("name")),
        "description": p.string("description", get("description")),
        "n_links": p.integer("n_links", get("n_links"), 2, "links",
                             integral_float=integral_n_links),
        "length_bounds": bounds(p, "length_bounds", get("length_bounds"), "length"),
        "first_joint_fixed": p.boolean("first_joint_fixed", get("first_joint_fixed")),
        "z_limits": bounds(p, "z_limits", get("z_limits"), "z"),
        "body_radius": body_radius(p, "body_radius", get("body_radius")),
        "pressure": pressure(p, "pressure", get("pressure")),
        "body_mass": non_negative(p, "body_mass", get("body_mass"), "g per cm", "mass"),
        "tip_mass": non_negative(p, "tip_mass", get("tip_mass"), "g", "mass"),
        "clearance": body_radius(p, "clearance", get("clearance")),
        "fabrication": fabrication(p, "fabrication", get("fabrication")),
    }


def _describe(c: Cylinder) -> str:
    return (f"x={c.x:g}, y={c.y:g}, radius={c.radius:g}, "
            f"z in [{c.z_base - c.height:g}, {c.z_base:g}]")


def finish(p: Problems, f: dict[str, Any], targets: list[Target | None] | None,
           obstacles: list[tuple[str, Cylinder]]) -> Task:
    """Cross-field checks and the task-wide size limits, then the Task (or one TaskError
    with every problem)."""
    if targets is not None and not targets:
        p.add("targets", "at least one target is required")
    _radius_fits(p, f)
    _pressure_needs_radius(p, f)
    scan = p.count("obstacles", len(obstacles), "cylinders",
                   "cylinders (walls and boxes expanded)")
    n = f.get("n_links")
    if n is not None and targets:
        p.count("n_links", (2 * len(targets) + 1) * n, "genes",
                f"genes ((2·{len(targets)} targets + 1)·{n} links)")
    zl = f.get("z_limits")
    checks: list[tuple[str, Vec3]] = []
    if f.get("home_base") is not None:
        checks.append(("home_base.position", f["home_base"].position))
    for i, t in enumerate(targets or ()):
        if t is not None:
            checks.append((f"targets[{i}].position", t.position))
    for path, pt in checks:
        if zl is not None and not zl[0] <= pt[2] <= zl[1]:
            p.add(path, f"z = {pt[2]:g} lies outside z_limits [{zl[0]:g}, {zl[1]:g}]")
        hits = [(lab, c) for lab, c in obstacles if c.contains(pt)] if scan else []
        if hits:
            more = f" (and {len(hits) - 1} more)" if len(hits) > 1 else ""
            p.add(path, f"{show(list(pt))} lies inside {hits[0][0]} "
                        f"({_describe(hits[0][1])}){more}")
    _margin_fits(p, f, obstacles if scan else [])
    if targets:
        check_segment_ends(p, targets)
        check_reach(p, f, targets)
    p.raise_if_any()
    return Task(targets=tuple(targets),  # type: ignore[arg-type]
                obstacles=tuple(c for _, c in obstacles), **f)


# ------------------------------------------------------------------------ Task -> Task

def _check_each(p: Problems, name: str, seq: object, cls: type, limit_name: str,
                parse: Callable[[str, Any], Any]) -> list | None:
    vals = seq if isinstance(seq, (tuple, list)) else None
    if vals is None:
        p.add(name, f"expected a tuple of {cls.__name__}, got {show(seq)}")
        return None
    if not p.count(name, len(vals), limit_name):
        return None
    out = []
    for i, item in enumerate(vals):
        path = f"{name}[{i}]"
        if isinstance(item, cls):
            out.append(parse(path, item))
        else:
            p.add(path, f"expected a {cls.__name__}, got {show(item)}")
            out.append(None)
    return out


def validate_task(task: Task) -> Task:
    """Validate a :class:`Task` built in Python; return it normalised (floats, tuples).

    Applies the same rules as the file schema; problems name the Task's attributes
    (``angle_bounds_x``, ``targets[0].position``, ...).

    Raises:
        TaskError: listing every problem found.
    """
    if not isinstance(task, Task):
        raise TaskError([f"task: expected a Task, got {show(task)}"])
    p = Problems()
    t = task
    f = scalar_fields(p, lambda k: getattr(t, k), integral_n_links=False)
    f.update({
        "angle_bounds_x": bounds(p, "angle_bounds_x", t.angle_bounds_x, "angle"),
        "angle_bounds_y": bounds(p, "angle_bounds_y", t.angle_bounds_y, "angle"),
        "first_joint_angle": p.vector("first_joint_angle", t.first_joint_angle, 2,
                                      magnitude="angle"),
        "home_base": None,
    })
    if isinstance(t.home_base, HomeBase):
        f["home_base"] = home(p, "home_base", t.home_base.position, t.home_base.orientation)
    else:
        p.add("home_base", f"expected a HomeBase, got {show(t.home_base)}")
    targets = _check_each(p, "targets", t.targets, Target, "targets",
                          lambda path, x: target(p, path, x.position, x.orientation,
                                                 x.segment_end))
    cyls = _check_each(p, "obstacles", t.obstacles, Cylinder, "cylinders",
                       lambda path, c: cylinder(p, path, c.x, c.y, c.z_base, c.radius,
                                                c.height))
    obstacles = [(f"obstacles[{i}]", c) for i, c in enumerate(cyls or ()) if c is not None]
    return finish(p, f, targets, obstacles)

