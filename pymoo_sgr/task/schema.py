"""The task file schema (version 1): dict <-> :class:`Task`, and validation.

The dict form is what YAML and JSON task files hold (see ``docs/task_files.md``). Every
problem found is reported, one per line, in a single :class:`~pymoo_sgr.errors.TaskError`
whose ``problems`` name the offending field, e.g.
``targets[1].position: expected 3 finite numbers, got [1, nan, 2]``. Nothing is clipped or
repaired silently.
"""

from __future__ import annotations

import difflib
import math
import numbers
from collections.abc import Callable, Mapping
from typing import Any

from ..errors import TaskError
from ..material_loss import body_radius_problem
from . import builders
from .builders import _as_list
from .model import Cylinder, HomeBase, Pair, Target, Task, Vec3

__all__ = ["SCHEMA_VERSION", "task_from_dict", "task_to_dict", "validate_task"]

#: The file-schema version this package reads and writes.
SCHEMA_VERSION = 1

_DEFAULT = Task(targets=())
_TOP_REQUIRED = ("version", "targets")
_TOP_OPTIONAL = (
    "name", "description", "n_links", "length_bounds", "angle_bounds", "first_joint_fixed",
    "first_joint_angle", "home_base", "z_limits", "obstacles", "body_radius",
)
_CYLINDER_KEYS = ("x", "y", "z_base", "radius", "height")
# compound obstacle entries: key -> (required keys, optional keys)
_COMPOUND: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "wall": (("start", "end", "radius", "height"), ("z_base", "spacing", "count")),
    "wall_with_hole": (
        ("start", "end", "radius", "height", "hole_center", "hole_width"),
        ("z_base", "spacing", "count", "hole_z"),
    ),
    "box": (("half_size", "radius", "height"), ("center", "target", "z_base", "spacing",
                                                 "open_side")),
}
# builder argument names -> file keys (to name the file's field in builder errors)
_ARG_TO_KEY = {"start_xy": "start", "end_xy": "end", "hole_center_xy": "hole_center",
               "target_or_xy": "center"}


# ----------------------------------------------------------------------------- helpers

#: Stands for a missing key (already reported), so value checks stay quiet about it.
_MISSING: Any = object()

class _Problems:
    """Accumulates ``"<path>: <message>"`` problems."""

    def __init__(self) -> None:
        self.items: list[str] = []

    def add(self, path: str, msg: str) -> None:
        self.items.append(f"{path}: {msg}")


def _join(path: str, key: object) -> str:
    return f"{path}.{key}" if path else str(key)


def _show(v: object) -> str:
    """A short repr of a user value for messages."""
    if hasattr(v, "tolist") and not isinstance(v, (str, bytes)):
        v = v.tolist()  # numpy arrays and scalars
    s = repr(v)
    return s if len(s) <= 80 else s[:77] + "..."


def _is_real(v: object) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _num(p: _Problems, path: str, v: object, *, positive: bool = False) -> float | None:
    """A finite (optionally positive) number as float, or None after reporting."""
    if v is _MISSING:
        return None
    if _is_real(v) and math.isfinite(v) and (not positive or v > 0):  # type: ignore[arg-type]
        return float(v)  # type: ignore[arg-type]
    p.add(path, f"expected {'a positive' if positive else 'a finite'} number, got {_show(v)}")
    return None


def _vec(p: _Problems, path: str, v: object, n: int) -> tuple[float, ...] | None:
    """n finite numbers as a tuple of floats, or None after reporting."""
    if v is _MISSING:
        return None
    vals = _as_list(v)
    if vals is not None and len(vals) == n and all(
        _is_real(a) and math.isfinite(a) for a in vals
    ):
        return tuple(float(a) for a in vals)
    p.add(path, f"expected {n} finite numbers, got {_show(v)}")
    return None


def _int(p: _Problems, path: str, v: object, minimum: int) -> int | None:
    """An integer >= minimum (an integral float such as 20.0 is accepted)."""
    ok = _is_real(v) and math.isfinite(v) and float(v).is_integer()  # type: ignore[arg-type]
    if ok and v >= minimum:  # type: ignore[operator]
        return int(v)  # type: ignore[call-overload]
    p.add(path, f"expected an integer >= {minimum}, got {_show(v)}")
    return None


def _str(p: _Problems, path: str, v: object) -> str | None:
    if isinstance(v, str):
        return v
    p.add(path, f"expected a string, got {_show(v)}")
    return None


def _bool(p: _Problems, path: str, v: object) -> bool | None:
    if isinstance(v, bool):
        return v
    p.add(path, f"expected true or false, got {_show(v)}")
    return None


def _radius(p: _Problems, path: str, v: object) -> float | None:
    """The body radius: a finite number >= 0 (cm), -0.0 read as 0.0."""
    if _is_real(v) and math.isfinite(v) and v >= 0:  # type: ignore[arg-type, operator]
        return float(v) + 0.0  # type: ignore[arg-type]
    p.add(path, f"expected a finite number >= 0 (cm), got {_show(v)}")
    return None


def _radius_fits(p: _Problems, f: dict[str, Any]) -> None:
    """A body radius so large that the shortest link, bent to the joint limits, has no
    length left is reported on ``body_radius`` (material_loss.body_radius_problem)."""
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


def _keys(
    p: _Problems, path: str, d: object, required: tuple[str, ...], optional: tuple[str, ...]
) -> bool:
    """Check that d is a mapping with all required and no unknown keys."""
    if not isinstance(d, Mapping):
        p.add(path or "task", f"expected a mapping, got {_show(d)}")
        return False
    known = required + optional
    for k in d:
        if k not in known:
            close = difflib.get_close_matches(str(k), known, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f" (expected one of {known})"
            p.add(_join(path, k), "unknown key" + hint)
    for k in required:
        if k not in d:
            p.add(_join(path, k), "missing required key")
    return True


def _bounds(p: _Problems, path: str, v: object, kind: str) -> Pair | None:
    """[lo, hi] with lo < hi; kind: 'length' (lo > 0), 'angle' (in (-180, 180)) or 'z'."""
    pair = _vec(p, path, v, 2)
    if pair is None:
        return None
    lo, hi = pair
    names = {"length": ("lmin", "lmax"), "angle": ("θmin", "θmax"), "z": ("zmin", "zmax")}[kind]
    ok = True
    if kind == "length" and lo <= 0:
        p.add(path, f"lmin must be > 0, got {_show(list(pair))}")
        ok = False
    if kind == "angle" and not (-180 < lo < 180 and -180 < hi < 180):
        p.add(path, f"angle bounds must lie in the open interval (-180, 180) deg, "
                    f"got {_show(list(pair))}")
        ok = False
    if not lo < hi:
        p.add(path, f"{names[0]} must be < {names[1]}, got {_show(list(pair))}")
        ok = False
    return pair if ok else None  # type: ignore[return-value]


def _cylinder(p: _Problems, path: str, x: object, y: object, z_base: object, radius: object,
              height: object) -> Cylinder | None:
    vals = (
        _num(p, _join(path, "x"), x), _num(p, _join(path, "y"), y),
        _num(p, _join(path, "z_base"), z_base),
        _num(p, _join(path, "radius"), radius, positive=True),
        _num(p, _join(path, "height"), height, positive=True),
    )
    return None if None in vals else Cylinder(*vals)  # type: ignore[arg-type]


def _target(p: _Problems, path: str, position: object, orientation: object,
            segment_end: object) -> Target | None:
    pos = _vec(p, _join(path, "position"), position, 3)
    ori = _vec(p, _join(path, "orientation"), orientation, 2)
    end = None if segment_end is None else _vec(p, _join(path, "segment_end"), segment_end, 3)
    if pos is None or ori is None or (segment_end is not None and end is None):
        return None
    return Target(pos, ori, end)  # type: ignore[arg-type]


def _home(p: _Problems, path: str, position: object, orientation: object) -> HomeBase | None:
    pos = _vec(p, _join(path, "position"), position, 3)
    ori = _vec(p, _join(path, "orientation"), orientation, 2)
    return None if pos is None or ori is None else HomeBase(pos, ori)  # type: ignore[arg-type]


def _inside(point: Vec3, c: Cylinder) -> bool:
    """Closed-cylinder membership (touching counts)."""
    x, y, z = point
    return math.hypot(x - c.x, y - c.y) <= c.radius and c.z_base - c.height <= z <= c.z_base


def _describe(c: Cylinder) -> str:
    return (f"x={c.x:g}, y={c.y:g}, radius={c.radius:g}, "
            f"z in [{c.z_base - c.height:g}, {c.z_base:g}]")


def _finish(p: _Problems, f: dict[str, Any], targets: list[Target | None] | None,
            obstacles: list[tuple[str, Cylinder]]) -> Task:
    """Cross-field checks, then the Task (or one TaskError with every problem)."""
    if targets is not None and not targets:
        p.add("targets", "at least one target is required")
    _radius_fits(p, f)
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
        hits = [(lab, c) for lab, c in obstacles if _inside(pt, c)]
        if hits:
            more = f" (and {len(hits) - 1} more)" if len(hits) > 1 else ""
            p.add(path, f"{_show(list(pt))} lies inside {hits[0][0]} "
                        f"({_describe(hits[0][1])}){more}")
    if p.items:
        raise TaskError(p.items)
    return Task(targets=tuple(targets),  # type: ignore[arg-type]
                obstacles=tuple(c for _, c in obstacles), **f)


# ------------------------------------------------------------------------ dict -> Task

def _compound(p: _Problems, path: str, kind: str, spec: object,
              targets: list[Target | None] | None) -> list[Cylinder] | None:
    """Expand a compound obstacle entry through its builder."""
    req, opt = _COMPOUND[kind]
    if not _keys(p, path, spec, req, opt):
        return None
    assert isinstance(spec, Mapping)
    kw: dict[str, Any] = {}
    n_before = len(p.items)
    for key in ("radius", "height", "hole_width", "half_size", "spacing"):
        if key in spec:
            kw[key] = _num(p, _join(path, key), spec[key], positive=True)
    if "z_base" in spec:
        kw["z_base"] = _num(p, _join(path, "z_base"), spec["z_base"])
    for key in ("start", "end", "hole_center", "hole_z", "center"):
        if key in spec:
            kw[key] = _vec(p, _join(path, key), spec[key], 2)
    if "count" in spec:
        kw["count"] = _int(p, _join(path, "count"), spec["count"], 1)
        if "spacing" in spec:
            p.add(_join(path, "count"), "give either spacing or count, not both")
    if "open_side" in spec and spec["open_side"] is not None:
        kw["open_side"] = _str(p, _join(path, "open_side"), spec["open_side"])
    if kind == "box":
        if ("center" in spec) == ("target" in spec):
            p.add(path, "give exactly one of 'center' (an [x, y] point) or 'target' (an index)")
        elif "target" in spec:
            idx = _int(p, _join(path, "target"), spec["target"], 0)
            if idx is not None and targets is not None:
                if idx >= len(targets):
                    p.add(_join(path, "target"), f"no target with index {idx} "
                                                 f"(the task has {len(targets)})")
                elif targets[idx] is None:
                    return None  # that target is invalid and already reported
                else:
                    kw["center"] = targets[idx]  # type: ignore[assignment]
            elif targets is None:
                return None
    if len(p.items) > n_before or (kind == "box" and "center" not in kw):
        return None
    try:
        if kind == "box":
            cyls = builders.box_around(kw.pop("center"), **kw)
        else:
            kw["start_xy"], kw["end_xy"] = kw.pop("start"), kw.pop("end")
            if kind == "wall":
                cyls = builders.wall(**kw)
            else:
                kw["hole_center_xy"] = kw.pop("hole_center")
                cyls = builders.wall_with_hole(**kw)
    except TaskError as exc:
        for prob in exc.problems:
            arg, _, msg = prob.partition(": ")
            p.add(_join(path, _ARG_TO_KEY.get(arg, arg)), msg)
        return None
    return list(cyls)


def _obstacles_from(p: _Problems, raw: object,
                    targets: list[Target | None] | None) -> list[tuple[str, Cylinder]]:
    """The (label, cylinder) pairs of the valid entries (problems reported for the rest)."""
    vals = _as_list(raw)
    if vals is None:
        p.add("obstacles", f"expected a list of obstacles, got {_show(raw)}")
        return []
    out: list[tuple[str, Cylinder]] = []
    for i, entry in enumerate(vals):
        path = f"obstacles[{i}]"
        kinds = [k for k in _COMPOUND if isinstance(entry, Mapping) and k in entry]
        if kinds:
            if len(entry) != 1:
                extra = [k for k in entry if k != kinds[0]]
                p.add(path, f"a compound obstacle entry has the single key {kinds[0]!r}, "
                            f"got also {extra}")
                continue
            cyls = _compound(p, _join(path, kinds[0]), kinds[0], entry[kinds[0]], targets)
            if cyls is None:
                continue
            out += [(f"{path} ({kinds[0]}, cylinder {j + 1} of {len(cyls)})", c)
                    for j, c in enumerate(cyls)]
        elif _keys(p, path, entry, _CYLINDER_KEYS, ()):
            c = _cylinder(p, path, *(entry.get(k, _MISSING) for k in _CYLINDER_KEYS))  # type: ignore
            if c is not None:
                out.append((path, c))
    return out


def _fields_from(p: _Problems, d: Mapping[str, Any]) -> dict[str, Any]:
    """The scalar/pair fields of Task (all but targets and obstacles) from a dict."""
    g = d.get
    f: dict[str, Any] = {
        "name": _str(p, "name", g("name", _DEFAULT.name)),
        "description": _str(p, "description", g("description", _DEFAULT.description)),
        "n_links": _int(p, "n_links", g("n_links", _DEFAULT.n_links), 2),
        "length_bounds": _bounds(p, "length_bounds",
                                 g("length_bounds", _DEFAULT.length_bounds), "length"),
        "first_joint_fixed": _bool(p, "first_joint_fixed",
                                   g("first_joint_fixed", _DEFAULT.first_joint_fixed)),
        "z_limits": _bounds(p, "z_limits", g("z_limits", _DEFAULT.z_limits), "z"),
        "body_radius": _radius(p, "body_radius", g("body_radius", _DEFAULT.body_radius)),
    }
    ab = g("angle_bounds", _DEFAULT.angle_bounds_x)
    if isinstance(ab, Mapping):
        if _keys(p, "angle_bounds", ab, ("x", "y"), ()):
            f["angle_bounds_x"] = _bounds(p, "angle_bounds.x", ab.get("x", _MISSING), "angle")
            f["angle_bounds_y"] = _bounds(p, "angle_bounds.y", ab.get("y", _MISSING), "angle")
    else:
        f["angle_bounds_x"] = f["angle_bounds_y"] = _bounds(p, "angle_bounds", ab, "angle")
    fja = g("first_joint_angle", _DEFAULT.first_joint_angle)
    if _is_real(fja):
        a = _num(p, "first_joint_angle", fja)
        f["first_joint_angle"] = None if a is None else (a, a)
    else:
        f["first_joint_angle"] = _vec(p, "first_joint_angle", fja, 2)
    hb = g("home_base", {})
    if _keys(p, "home_base", hb, (), ("position", "orientation")):
        f["home_base"] = _home(p, "home_base", hb.get("position", _DEFAULT.home_base.position),
                               hb.get("orientation", _DEFAULT.home_base.orientation))
    return f


def task_from_dict(data: Mapping[str, Any]) -> Task:
    """Build a validated :class:`Task` from the file schema's dict form.

    Raises:
        TaskError: listing every problem found (one per line, each naming its field).
    """
    p = _Problems()
    if not isinstance(data, Mapping):
        raise TaskError([f"task: expected a mapping at the top level, got {_show(data)}"])
    if "version" in data:
        v = data["version"]
        if not (_is_real(v) and v == SCHEMA_VERSION):
            raise TaskError([f"version: unsupported version {_show(v)} "
                             f"(this package reads version {SCHEMA_VERSION})"])
    _keys(p, "", data, _TOP_REQUIRED, _TOP_OPTIONAL)
    f = _fields_from(p, data)
    targets: list[Target | None] | None = None
    if "targets" in data:
        raw = _as_list(data["targets"])
        if raw is None:
            p.add("targets", f"expected a list of targets, got {_show(data['targets'])}")
        else:
            targets = []
            for i, t in enumerate(raw):
                path = f"targets[{i}]"
                ok = _keys(p, path, t, ("position",), ("orientation", "segment_end"))
                targets.append(_target(p, path, t.get("position", _MISSING),
                                       t.get("orientation", (0.0, 0.0)),
                                       t.get("segment_end")) if ok else None)
    obstacles = _obstacles_from(p, data.get("obstacles", []), targets)
    return _finish(p, f, targets, obstacles)


# ------------------------------------------------------------------------ Task -> Task

def _check_each(p: _Problems, name: str, seq: object, cls: type,
                parse: Callable[[str, Any], Any]) -> list | None:
    vals = seq if isinstance(seq, (tuple, list)) else None
    if vals is None:
        p.add(name, f"expected a tuple of {cls.__name__}, got {_show(seq)}")
        return None
    out = []
    for i, item in enumerate(vals):
        path = f"{name}[{i}]"
        if isinstance(item, cls):
            out.append(parse(path, item))
        else:
            p.add(path, f"expected a {cls.__name__}, got {_show(item)}")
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
        raise TaskError([f"task: expected a Task, got {_show(task)}"])
    p = _Problems()
    t = task
    f: dict[str, Any] = {
        "name": _str(p, "name", t.name),
        "description": _str(p, "description", t.description),
        "n_links": _int(p, "n_links", t.n_links, 2),
        "length_bounds": _bounds(p, "length_bounds", t.length_bounds, "length"),
        "angle_bounds_x": _bounds(p, "angle_bounds_x", t.angle_bounds_x, "angle"),
        "angle_bounds_y": _bounds(p, "angle_bounds_y", t.angle_bounds_y, "angle"),
        "first_joint_fixed": _bool(p, "first_joint_fixed", t.first_joint_fixed),
        "first_joint_angle": _vec(p, "first_joint_angle", t.first_joint_angle, 2),
        "z_limits": _bounds(p, "z_limits", t.z_limits, "z"),
        "body_radius": _radius(p, "body_radius", t.body_radius),
        "home_base": None,
    }
    if isinstance(t.home_base, HomeBase):
        f["home_base"] = _home(p, "home_base", t.home_base.position, t.home_base.orientation)
    else:
        p.add("home_base", f"expected a HomeBase, got {_show(t.home_base)}")
    targets = _check_each(p, "targets", t.targets, Target,
                          lambda path, x: _target(p, path, x.position, x.orientation,
                                                  x.segment_end))
    cyls = _check_each(p, "obstacles", t.obstacles, Cylinder,
                       lambda path, c: _cylinder(p, path, c.x, c.y, c.z_base, c.radius,
                                                 c.height))
    obstacles = [(f"obstacles[{i}]", c) for i, c in enumerate(cyls or ()) if c is not None]
    return _finish(p, f, targets, obstacles)


# ------------------------------------------------------------------------ Task -> dict

def _same(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    """Bit-exact equality (keeps -0.0 apart from 0.0)."""
    return [x.hex() for x in a] == [y.hex() for y in b]


def task_to_dict(task: Task) -> dict[str, Any]:
    """The file schema's dict form of a (validated) task; obstacles as plain cylinders.

    Every key is written, except ``body_radius`` when it is 0 (the default: a task without
    material loss keeps the dict, and so the hash, it had before the key existed).
    ``task_from_dict(task_to_dict(t)) == t`` exactly, floats included.

    Raises:
        TaskError: if the task is invalid.
    """
    t = validate_task(task)
    ax, ay = t.angle_bounds_x, t.angle_bounds_y
    fja = t.first_joint_angle
    d: dict[str, Any] = {
        "version": SCHEMA_VERSION,
        "name": t.name,
        "description": t.description,
        "n_links": t.n_links,
        "length_bounds": list(t.length_bounds),
        "angle_bounds": list(ax) if _same(ax, ay) else {"x": list(ax), "y": list(ay)},
        "first_joint_fixed": t.first_joint_fixed,
        "first_joint_angle": fja[0] if _same(fja[:1], fja[1:]) else list(fja),
        "home_base": {"position": list(t.home_base.position),
                      "orientation": list(t.home_base.orientation)},
        "z_limits": list(t.z_limits),
        **({"body_radius": t.body_radius} if t.body_radius else {}),
        "targets": [],
        "obstacles": [{k: getattr(c, k) for k in _CYLINDER_KEYS} for c in t.obstacles],
    }
    for tg in t.targets:
        e: dict[str, Any] = {"position": list(tg.position), "orientation": list(tg.orientation)}
        if tg.segment_end is not None:
            e["segment_end"] = list(tg.segment_end)
        d["targets"].append(e)
    return d
