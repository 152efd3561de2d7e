"""The task as the studio's page holds it: the task file's dict (``docs/task_files.md``)
split into fields and tables, and back; validation by the package's own task schema,
each problem placed next to the field it names (in the words of ``tasks validate``).

Nothing here coerces a value: what the page holds goes into the dict as it is (an empty
cell is ``None``), and the schema says what is wrong with it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from pymoo_sgr.core.errors import TaskError
from pymoo_sgr.core.readers import parse_json, parse_yaml
from pymoo_sgr.task import (
    Target,
    Task,
    dumps_task,
    loads_task,
    paper_task,
    task_from_dict,
    task_to_dict,
)
from pymoo_sgr.task.paper import PAPER_TASK_IDS

#: The robot's and the scene's single-number fields: page id -> (file key, index or None).
SCALAR_FIELDS: dict[str, tuple[str, int | None]] = {
    "n_links": ("n_links", None),
    "lmin": ("length_bounds", 0), "lmax": ("length_bounds", 1),
    "fja_x": ("first_joint_angle", 0), "fja_y": ("first_joint_angle", 1),
    "body_radius": ("body_radius", None),
    "zmin": ("z_limits", 0), "zmax": ("z_limits", 1),
}
#: Angle bounds per axis: page id -> (axis, index).
ANGLE_FIELDS: dict[str, tuple[str, int]] = {
    "axmin": ("x", 0), "axmax": ("x", 1), "aymin": ("y", 0), "aymax": ("y", 1),
}
#: The home base: page id -> (key, index).
HOME_FIELDS: dict[str, tuple[str, int]] = {
    "home_x": ("position", 0), "home_y": ("position", 1), "home_z": ("position", 2),
    "home_rx": ("orientation", 0), "home_ry": ("orientation", 1),
}
#: The robot's optional keys: page id -> (file key, sub-key or None). An empty field is
#: the key absent (its default); the fabrication's two σ are the keys of its mapping.
OPTIONAL_FIELDS: dict[str, tuple[str, str | None]] = {
    "clearance": ("clearance", None),
    "sigma_length": ("fabrication", "sigma_length"),
    "sigma_angle": ("fabrication", "sigma_angle"),
    "pressure": ("pressure", None),
    "body_mass": ("body_mass", None), "tip_mass": ("tip_mass", None),
}
#: The sub-keys of the fabrication mapping the form edits.
FABRICATION_KEYS = tuple(sub for key, sub in OPTIONAL_FIELDS.values() if key == "fabrication")
#: Every number field of the form, in page order.
NUMBER_FIELDS: tuple[str, ...] = (*SCALAR_FIELDS, *OPTIONAL_FIELDS, *ANGLE_FIELDS,
                                  *HOME_FIELDS)

#: The message slots beside the form's groups: slot -> the file fields whose problems it
#: shows (a problem goes to the first slot one of whose fields starts its path).
MESSAGE_SLOTS: dict[str, tuple[str, ...]] = {
    "n_links": ("n_links",), "length_bounds": ("length_bounds",),
    "angle_bounds": ("angle_bounds",), "first_joint": ("first_joint_fixed",
                                                       "first_joint_angle"),
    "body_radius": ("body_radius",), "clearance": ("clearance",),
    "fabrication": ("fabrication",), "pressure": ("pressure",), "body_mass": ("body_mass",),
    "tip_mass": ("tip_mass",), "z_limits": ("z_limits",), "home_base": ("home_base",),
    "targets": ("targets",), "obstacles": ("obstacles",),
}
#: The slot of every other problem (the name, unknown keys, the other keys' text).
GENERAL_SLOT = "general"

TARGET_COLUMNS = ("x", "y", "z", "rx", "ry", "ux", "uy", "uz", "sx", "sy", "sz")
CYLINDER_COLUMNS = ("x", "y", "z_base", "radius", "height")
BUILDER_KINDS = ("wall", "wall_with_hole", "box")
#: Top-level keys the form edits itself; any other key of a task file (e.g. a newer
#: schema's) is kept in the "other keys" text and validated with the rest.
FORM_KEYS = ("version", "name", "n_links", "length_bounds", "angle_bounds",
             "first_joint_fixed", "first_joint_angle", "home_base", "z_limits",
             "body_radius", "targets", "obstacles",
             *dict.fromkeys(key for key, _ in OPTIONAL_FIELDS.values()))


def _form_holds(key: str, value: object) -> bool:
    """Whether the form's fields hold this top-level key's value: every key of FORM_KEYS,
    except a fabrication that is not a mapping of its σ keys (e.g. one with a misspelt
    key): that one stays in the other keys' text, as it is, for the schema to name."""
    if key == "fabrication":
        return value is None or (isinstance(value, Mapping)
                                 and all(k in FABRICATION_KEYS for k in value))
    return key in FORM_KEYS

#: Decimals of the approach direction shown beside the angles (a unit vector: 1e-6 is
#: 0.00006 deg); the angles themselves are kept as they are.
DIRECTION_DIGITS = 6

#: What the source menu offers besides the paper's tasks.
EMPTY_SOURCE = "empty"


@dataclass(frozen=True)
class FormState:
    """Everything the page shows of a task: number fields, the first joint's switch, the
    name, the tables' rows and the other keys as YAML text."""

    numbers: dict[str, Any]
    first_joint_fixed: bool
    name: str
    targets: list[dict[str, Any]]
    cylinders: list[dict[str, Any]]
    builders: list[dict[str, Any]]
    other: str


def source_options() -> list[dict[str, str]]:
    """The task sources of the page's menu: the paper's tasks, then an empty task."""
    return [*({"label": f"paper:{k} ({paper_task(k).name})", "value": f"paper:{k}"}
              for k in PAPER_TASK_IDS), {"label": "an empty task", "value": EMPTY_SOURCE}]


def source_dict(source: str) -> dict[str, Any]:
    """The task file dict of a menu entry (a paper task, or the empty task: the package's
    defaults and no target)."""
    if source == EMPTY_SOURCE:
        d = task_to_dict(Task(targets=(Target((0.0, 0.0, 100.0)),), name="my task"))
        return {**d, "description": "", "targets": []}  # the defaults, no target yet
    if source.startswith("paper:") and source[6:].isdigit():
        return task_to_dict(paper_task(int(source[6:])))
    raise TaskError([f"source: expected one of {', '.join(o['value'] for o in source_options())}"
                     f", got {source!r}"])


def parse_task_text(text: str, fmt: str, source: str) -> dict[str, Any]:
    """The dict of a task file's text (YAML or JSON), not yet validated (so that a task
    with problems can be loaded and fixed on the page).

    Raises:
        TaskError: the package's message for malformed text, or for a non-mapping.
    """
    try:
        data = parse_json(text) if fmt == "json" else parse_yaml(text)
    except Exception:  # the package's own words for it: loads_task raises them
        loads_task(text, fmt, source=source)  # type: ignore[arg-type]
        raise  # pragma: no cover - loads_task raised
    if not isinstance(data, Mapping):
        raise TaskError([f"task: expected a mapping at the top level, got {type(data).__name__}"],
                        source=source)
    return dict(data)


# ------------------------------------------------------------------------ dict -> form

def _at(seq: object, i: int) -> Any:
    return seq[i] if isinstance(seq, Sequence) and not isinstance(seq, str) and i < len(
        seq) else None


def _direction(rx: Any, ry: Any) -> tuple[Any, Any, Any]:
    """The approach direction u of (rx, ry) in degrees (None when not two numbers)."""
    if not all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
               for v in (rx, ry)):
        return (None, None, None)
    a, b = math.radians(rx), math.radians(ry)
    u = (math.sin(b), -math.sin(a) * math.cos(b), math.cos(a) * math.cos(b))
    return tuple(round(v, DIRECTION_DIGITS) + 0.0 for v in u)  # type: ignore[return-value]


def angles_of(u: Sequence[Any]) -> tuple[float, float] | None:
    """The orientation (rx, ry) in degrees whose approach direction is u (any length > 0):
    u = (sin ry, −sin rx·cos ry, cos rx·cos ry); None if u is not 3 finite numbers or 0."""
    if len(u) != 3 or not all(isinstance(v, int | float) and not isinstance(v, bool)
                              and math.isfinite(v) for v in u):
        return None
    norm = math.sqrt(sum(v * v for v in u))
    if norm == 0.0:
        return None
    ux, uy, uz = (v / norm for v in u)
    return (math.degrees(math.atan2(-uy, uz)), math.degrees(math.asin(max(-1.0, min(1.0, ux)))))


def target_row(t: Mapping[str, Any]) -> dict[str, Any]:
    """A row of the targets table from a target entry of the file."""
    pos, ori = t.get("position"), t.get("orientation", [0.0, 0.0])
    end = t.get("segment_end")
    row = {k: _at(pos, i) for i, k in enumerate(("x", "y", "z"))}
    row.update(rx=_at(ori, 0), ry=_at(ori, 1))
    row.update(zip(("ux", "uy", "uz"), _direction(row["rx"], row["ry"]), strict=True))
    row.update({k: _at(end, i) for i, k in enumerate(("sx", "sy", "sz"))})
    return row


def with_directions(rows: list[dict[str, Any]], previous: list[dict[str, Any]] | None
                    ) -> list[dict[str, Any]]:
    """The targets' rows with approach angles and direction agreeing: where a row's
    direction (ux, uy, uz) was edited (it changed, its angles did not), its angles follow;
    otherwise the direction follows the angles (which are never touched then)."""
    old = previous or []
    out = []
    for i, row in enumerate(rows):
        row = dict(row)
        before = old[i] if i < len(old) else {}
        u = [row.get(k) for k in ("ux", "uy", "uz")]
        if before and any(row.get(k) != before.get(k) for k in ("ux", "uy", "uz")) and all(
                row.get(k) == before.get(k) for k in ("rx", "ry")):
            angles = angles_of(u)
            if angles is not None:
                row["rx"], row["ry"] = angles
        row.update(zip(("ux", "uy", "uz"), _direction(row.get("rx"), row.get("ry")),
                       strict=True))
        out.append(row)
    return out


def _is_cylinder(entry: object) -> bool:
    return isinstance(entry, Mapping) and not any(k in entry for k in BUILDER_KINDS)


def _flow(value: Any) -> str:
    """A builder's parameters as one line of YAML flow style."""
    import yaml

    return yaml.safe_dump(value, default_flow_style=True, sort_keys=False, width=4096).strip()


def form_from_dict(d: Mapping[str, Any]) -> FormState:
    """The page's fields and tables for a task file dict (any values, even invalid)."""
    numbers: dict[str, Any] = {}
    for fid, (key, i) in SCALAR_FIELDS.items():
        default = 0.0 if key == "body_radius" else None
        v = d.get(key, default)
        if key == "first_joint_angle" and isinstance(v, int | float):
            v = [v, v]
        numbers[fid] = v if i is None else _at(v, i)
    for fid, (key, sub) in OPTIONAL_FIELDS.items():
        v = d.get(key)
        if sub is not None:
            v = v.get(sub) if isinstance(v, Mapping) and _form_holds(key, v) else None
        numbers[fid] = v
    ab = d.get("angle_bounds")
    for fid, (axis, i) in ANGLE_FIELDS.items():
        numbers[fid] = _at(ab.get(axis), i) if isinstance(ab, Mapping) else _at(ab, i)
    hb = d.get("home_base") if isinstance(d.get("home_base"), Mapping) else {}
    for fid, (key, i) in HOME_FIELDS.items():
        numbers[fid] = _at(hb.get(key, [0.0] * (3 if key == "position" else 2)), i)
    raw_targets = d.get("targets") if isinstance(d.get("targets"), list) else []
    obstacles = d.get("obstacles") if isinstance(d.get("obstacles"), list) else []
    cylinders = [{k: o.get(k) for k in CYLINDER_COLUMNS} for o in obstacles if _is_cylinder(o)]
    builders = []
    for o in obstacles:
        if not _is_cylinder(o) and isinstance(o, Mapping):
            kind = next(k for k in BUILDER_KINDS if k in o)
            builders.append({"kind": kind, "parameters": _flow(o[kind])})
    other = {k: v for k, v in d.items() if not _form_holds(k, v)}
    return FormState(
        numbers=numbers,
        first_joint_fixed=bool(d.get("first_joint_fixed", True)) if isinstance(
            d.get("first_joint_fixed", True), bool) else True,
        name=str(d.get("name", "task")),
        targets=[target_row(t) if isinstance(t, Mapping) else target_row({})
                 for t in raw_targets],
        cylinders=cylinders, builders=builders,
        other=_yaml(other) if other else "")


def _yaml(d: Mapping[str, Any]) -> str:
    import yaml

    return yaml.safe_dump(dict(d), sort_keys=False, allow_unicode=True, width=4096)


# ------------------------------------------------------------------------ form -> dict

def _cell(v: Any) -> Any:
    """A table cell as the file holds it: an empty cell is None (the schema names it)."""
    return None if v == "" else v


def dict_from_form(numbers: Mapping[str, Any], first_joint_fixed: bool, name: str,
                   targets: Sequence[Mapping[str, Any]], cylinders: Sequence[Mapping[str, Any]],
                   builders: Sequence[Mapping[str, Any]], other: str
                   ) -> tuple[dict[str, Any], list[str]]:
    """(the task file dict, problems found while assembling it) from the page's values.

    The problems are those of the parts the schema cannot see as text: a builder's
    parameters or the other keys that are not YAML. Everything else is left to the schema.
    """
    problems: list[str] = []
    d: dict[str, Any] = {"version": 1, "name": name}
    extra: dict[str, Any] = {}
    if other and other.strip():
        try:
            parsed = parse_yaml(other)
        except Exception as exc:  # the YAML reader's message, with where it is
            problems.append(f"other keys: not YAML ({str(exc).splitlines()[0]})")
        else:
            if isinstance(parsed, Mapping):
                fab_empty = all(numbers.get(f) is None for f, (key, _) in
                                OPTIONAL_FIELDS.items() if key == "fabrication")
                extra = {k: v for k, v in parsed.items() if k not in FORM_KEYS
                         or (k == "fabrication" and fab_empty and v is not None)}
                for k in parsed:
                    if k in FORM_KEYS and k not in extra:
                        problems.append(f"other keys: {k!r} is edited in its own field")
            elif parsed is not None:
                problems.append("other keys: expected 'key: value' lines")
    for fid, (key, i) in SCALAR_FIELDS.items():
        v = numbers.get(fid)
        if i is None:
            d[key] = v
        else:
            d.setdefault(key, [None, None])[i] = v
    d["angle_bounds"] = {axis: [numbers.get(f"a{axis}min"), numbers.get(f"a{axis}max")]
                         for axis in ("x", "y")}
    d["first_joint_fixed"] = first_joint_fixed
    d["home_base"] = {"position": [numbers.get(f"home_{k}") for k in "xyz"],
                      "orientation": [numbers.get("home_rx"), numbers.get("home_ry")]}
    d["targets"] = []
    for row in targets:
        t: dict[str, Any] = {"position": [_cell(row.get(k)) for k in ("x", "y", "z")],
                             "orientation": [_cell(row.get("rx")), _cell(row.get("ry"))]}
        end = [_cell(row.get(k)) for k in ("sx", "sy", "sz")]
        if any(v is not None for v in end):
            t["segment_end"] = end
        d["targets"].append(t)
    obstacles: list[Any] = [{k: _cell(c.get(k)) for k in CYLINDER_COLUMNS} for c in cylinders]
    for j, b in enumerate(builders):
        path = f"obstacles[{len(cylinders) + j}]"
        kind = b.get("kind")
        if kind not in BUILDER_KINDS:
            problems.append(f"{path}: choose a builder ({', '.join(BUILDER_KINDS)})")
            obstacles.append(None)  # keeps the later entries' indices
            continue
        try:
            params = parse_yaml(str(b.get("parameters") or "{}"))
        except Exception as exc:
            problems.append(f"{path}.{kind}: parameters are not YAML "
                            f"({str(exc).splitlines()[0]})")
            params = None  # the schema reports it too; the later indices stay
        obstacles.append({kind: params})
    d["obstacles"] = obstacles
    r = d["body_radius"]
    if isinstance(r, int | float) and not isinstance(r, bool) and r == 0:
        d.pop("body_radius")  # the default (no material lost in bends), as the file omits it
    for fid, (key, sub) in OPTIONAL_FIELDS.items():
        v = numbers.get(fid)
        if v is None:  # an empty field: the key absent, its default
            continue
        if sub is None:
            d[key] = v
        else:
            d.setdefault(key, {})[sub] = v
    d.update(extra)
    return d, problems


# ------------------------------------------------------------------------ validation

@dataclass(frozen=True)
class Checked:
    """A checked task: the Task (None when invalid) and its problems by message slot."""

    task: Task | None
    problems: dict[str, list[str]]

    @property
    def ok(self) -> bool:
        return self.task is not None


def slot_of(problem: str) -> str:
    """The message slot a problem line belongs to (by the field its path starts with)."""
    path = problem.split(": ", 1)[0] if ": " in problem else ""
    for slot, fields in MESSAGE_SLOTS.items():
        if any(path == f or path.startswith((f + ".", f + "[")) for f in fields):
            return slot
    return GENERAL_SLOT


def check(d: Mapping[str, Any], extra_problems: Sequence[str] = ()) -> Checked:
    """Validate a task file dict with the package's schema; every problem in its slot."""
    problems: dict[str, list[str]] = {}
    task = None
    lines = list(extra_problems)
    try:
        task = task_from_dict(d)
    except TaskError as exc:
        lines += list(exc.problems)
    for line in lines:
        problems.setdefault(slot_of(line), []).append(line)
    return Checked(task=None if lines else task, problems=problems)


def problem_rows(problems: Sequence[str], table: str) -> set[int]:
    """The rows of ``table`` ("targets" or "obstacles") that problems name."""
    rows = set()
    for line in problems:
        head = line.split(": ", 1)[0]
        if head.startswith(table + "["):
            idx = head[len(table) + 1:].split("]", 1)[0]
            if idx.isdigit():
                rows.add(int(idx))
    return rows


def paper_id_of(task: Task) -> int | None:
    """The paper task this task is exactly (then it runs as ``paper:K``), else None."""
    for k in PAPER_TASK_IDS:
        if task == paper_task(k):
            return k
    return None


def task_text(task: Task, fmt: str = "yaml") -> str:
    """The task file text of a valid task (the package's writer)."""
    return dumps_task(task, fmt)  # type: ignore[arg-type]
