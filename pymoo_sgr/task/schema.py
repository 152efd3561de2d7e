"""The task file schema (version 1): dict <-> :class:`Task`.

The dict form is what YAML and JSON task files hold (see ``docs/task_files.md``). Every
problem found is reported, one per line, in a single :class:`~pymoo_sgr.core.errors.TaskError`
whose ``problems`` name the offending field, e.g.
``targets[1].position: expected 3 finite numbers, got [1, nan, 2]``. Nothing is clipped or
repaired silently. The field rules (shared with :func:`validate_task`, re-exported here)
live in :mod:`pymoo_sgr.task.checks`; compound obstacles are expanded by
:mod:`pymoo_sgr.task.builders`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from ..core.errors import TaskError
from ..core.validation import MISSING, Problems, is_real, join, show
from . import builders
from .checks import bounds, cylinder, finish, home, scalar_fields, target, validate_task
from .model import Cylinder, Target, Task, default_z_limits

__all__ = ["SCHEMA_VERSION", "task_from_dict", "task_to_dict", "validate_task"]

#: The file-schema version this package reads and writes.
SCHEMA_VERSION = 1

_DEFAULT = Task(targets=())
_TOP_REQUIRED = ("version", "targets")
_TOP_OPTIONAL = (
    "name", "description", "n_links", "length_bounds", "angle_bounds", "first_joint_fixed",
    "first_joint_angle", "home_base", "z_limits", "obstacles", "body_radius",
    "pressure", "body_mass", "tip_mass", "clearance", "fabrication",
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
_LENGTH_KEYS = ("radius", "height", "hole_width", "half_size", "spacing")
_XY_KEYS = ("start", "end", "hole_center", "hole_z", "center")


# ------------------------------------------------------------------------ dict -> Task

def _compound(p: Problems, path: str, kind: str, spec: object,
              targets: list[Target | None] | None) -> list[Cylinder] | None:
    """Expand a compound obstacle entry through its builder."""
    req, opt = _COMPOUND[kind]
    n_before = len(p)  # before the keys: a missing or unknown key stops the build too
    if not p.keys(path, spec, req, opt):
        return None
    assert isinstance(spec, Mapping)
    kw: dict[str, Any] = {}
    for key in _LENGTH_KEYS:
        if key in spec:
            kw[key] = p.number(join(path, key), spec[key], positive=True, magnitude="length")
    if "z_base" in spec:
        kw["z_base"] = p.number(join(path, "z_base"), spec["z_base"], magnitude="coordinate")
    for key in _XY_KEYS:
        if key in spec:
            kw[key] = p.vector(join(path, key), spec[key], 2, magnitude="coordinate")
    if "count" in spec:
        kw["count"] = p.integer(join(path, "count"), spec["count"], 1, "cylinders",
                                integral_float=True)
        if "spacing" in spec:
            p.add(join(path, "count"), "give either spacing or count, not both")
    if "open_side" in spec and spec["open_side"] is not None:
        kw["open_side"] = p.choice(join(path, "open_side"), spec["open_side"],
                                   builders.BOX_SIDES)
    if kind == "box":
        if ("center" in spec) == ("target" in spec):
            p.add(path, "give exactly one of 'center' (an [x, y] point) or 'target' (an index)")
        elif "target" in spec:
            idx = p.integer(join(path, "target"), spec["target"], 0, integral_float=True)
            if idx is not None and targets is not None:
                if idx >= len(targets):
                    p.add(join(path, "target"), f"no target with index {idx} "
                                                f"(the task has {len(targets)})")
                elif targets[idx] is None:
                    return None  # that target is invalid and already reported
                else:
                    kw["center"] = targets[idx]  # type: ignore[assignment]
            elif targets is None:
                return None
    if len(p) > n_before or (kind == "box" and "center" not in kw):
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
            p.add(join(path, _ARG_TO_KEY.get(arg, arg)), msg)
        return None
    return list(cyls)


def _obstacles_from(p: Problems, raw: object,
                    targets: list[Target | None] | None) -> list[tuple[str, Cylinder]]:
    """The (label, cylinder) pairs of the valid entries (problems reported for the rest)."""
    vals = p.entries("obstacles", raw, "obstacles", limit_name="cylinders")
    if vals is None:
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
            cyls = _compound(p, join(path, kinds[0]), kinds[0], entry[kinds[0]], targets)
            if cyls is None:
                continue
            out += [(f"{path} ({kinds[0]}, cylinder {j + 1} of {len(cyls)})", c)
                    for j, c in enumerate(cyls)]
        elif p.keys(path, entry, _CYLINDER_KEYS):
            c = cylinder(p, path, *(entry.get(k, MISSING) for k in _CYLINDER_KEYS))  # type: ignore
            if c is not None:
                out.append((path, c))
    return out


def _fields_from(p: Problems, d: Mapping[str, Any]) -> dict[str, Any]:
    """The scalar/pair fields of Task (all but targets and obstacles) from a dict."""
    f = scalar_fields(p, lambda k: d.get(k, getattr(_DEFAULT, k)), integral_n_links=True)
    ab = d.get("angle_bounds", _DEFAULT.angle_bounds_x)
    if isinstance(ab, Mapping):
        if p.keys("angle_bounds", ab, ("x", "y")):
            f["angle_bounds_x"] = bounds(p, "angle_bounds.x", ab.get("x", MISSING), "angle")
            f["angle_bounds_y"] = bounds(p, "angle_bounds.y", ab.get("y", MISSING), "angle")
    else:
        f["angle_bounds_x"] = f["angle_bounds_y"] = bounds(p, "angle_bounds", ab, "angle")
    fja = d.get("first_joint_angle", _DEFAULT.first_joint_angle)
    if is_real(fja):
        a = p.number("first_joint_angle", fja, magnitude="angle")
        f["first_joint_angle"] = None if a is None else (a, a)
    else:
        f["first_joint_angle"] = p.vector("first_joint_angle", fja, 2, magnitude="angle")
    hb = d.get("home_base", {})
    if p.keys("home_base", hb, (), ("position", "orientation")):
        f["home_base"] = home(p, "home_base", hb.get("position", _DEFAULT.home_base.position),
                              hb.get("orientation", _DEFAULT.home_base.orientation))
    if "z_limits" not in d and f.get("home_base") is not None:
        margin = sum(v for v in (d.get("body_radius"), d.get("clearance"))  # checked later
                     if is_real(v) and math.isfinite(v) and v > 0)
        f["z_limits"] = default_z_limits(f["home_base"].position[2], margin)  # not above it
    return f


def task_from_dict(data: Mapping[str, Any]) -> Task:
    """Build a validated :class:`Task` from the file schema's dict form.

    Raises:
        TaskError: listing every problem found (one per line, each naming its field).
    """
    p = Problems()
    if not isinstance(data, Mapping):
        raise TaskError([f"task: expected a mapping at the top level, got {show(data)}"])
    if "version" in data:
        v = data["version"]
        if not (is_real(v) and v == SCHEMA_VERSION):
            raise TaskError([f"version: unsupported version {show(v)} "
                             f"(this package reads version {SCHEMA_VERSION})"])
    p.keys("", data, _TOP_REQUIRED, _TOP_OPTIONAL)
    f = _fields_from(p, data)
    targets: list[Target | None] | None = None
    raw = p.entries("targets", data.get("targets", MISSING), "targets", limit_name="targets")
    if raw is not None:
        targets = []
        for i, t in enumerate(raw):
            path = f"targets[{i}]"
            ok = p.keys(path, t, ("position",), ("orientation", "segment_end"))
            targets.append(target(p, path, t.get("position", MISSING),
                                  t.get("orientation", (0.0, 0.0)),
                                  t.get("segment_end")) if ok else None)
    obstacles = _obstacles_from(p, data.get("obstacles", []), targets)
    return finish(p, f, targets, obstacles)


# ------------------------------------------------------------------------ Task -> dict

def _same(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    """Bit-exact equality (keeps -0.0 apart from 0.0)."""
    return [x.hex() for x in a] == [y.hex() for y in b]


def task_to_dict(task: Task) -> dict[str, Any]:
    """The file schema's dict form of a (validated) task; obstacles as plain cylinders.

    Every key is written, except ``body_radius``, ``body_mass``, ``tip_mass`` and
    ``clearance`` when they are 0 and ``pressure`` and ``fabrication`` when they are None
    (the defaults: a task without material loss, statics or a margin keeps the dict, and
    so the hash, it had before the keys existed).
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
        **({"pressure": t.pressure} if t.pressure is not None else {}),
        **({"body_mass": t.body_mass} if t.body_mass else {}),
        **({"tip_mass": t.tip_mass} if t.tip_mass else {}),
        **({"clearance": t.clearance} if t.clearance else {}),
        **({"fabrication": {"sigma_length": t.fabrication.sigma_length,
                            "sigma_angle": t.fabrication.sigma_angle}}
           if t.fabrication is not None else {}),
        "targets": [],
        "obstacles": [{k: getattr(c, k) for k in _CYLINDER_KEYS} for c in t.obstacles],
    }
    for tg in t.targets:
        e: dict[str, Any] = {"position": list(tg.position), "orientation": list(tg.orientation)}
        if tg.segment_end is not None:
            e["segment_end"] = list(tg.segment_end)
        d["targets"].append(e)
    return d
