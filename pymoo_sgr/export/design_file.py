"""The design file: one Design as JSON, with everything needed to reproduce and build it.

Schema 1 (units cm and degrees)::

    {"schema": 1, "kind": "pymoo_sgr.design",
     "task": {...task file schema...}, "problem": {R, fixed_in_x, ...},
     "meta": {algorithm, settings, seed, pop_size, n_gen, n_eval, wall_time, versions, ...},
     "x": [...], "psi": [[...]...], "objectives": {IK, LtS, UND, LoS, LEN[, TRAVEL, ...]},
     "penalty": .., "feasible": .., "violations": ["target 2: g7 collides", ..],
     "missed": {"reach_tol_cm": 0.5, "approach_tol_deg": 5, "targets": ["target 2: ..."]},
     "G": [...], "link_lengths": [...],
     "used_link_lengths": [...],
     "configurations": [{"target": 1, "eps": .., "n_bar": .., "l_cut": .., "reached": ..,
                         "ik": .., "und": .., "feasible": .., "joint_angles": [[θx, θy], ..],
                         "tip_distance": cm, "approach_error": degrees,
                         "everted_lengths": [...], "nodes": [[x, y, z], ..],
                         "segment": [[x, y, z], [x, y, z]], "constraints": {g1_..: ..}}],
     "visiting_plan": {method, exact, return_home, angle_tol, total, order: [..],
                       steps: [{target, retract, grow, joints: [{joint, angles}]}],
                       retract_home}}

With material lost in bends (the task's ``body_radius`` > 0) the file also holds
``"material_loss": {"body_radius_cm": r, "lengths": "material", ...}`` and each
configuration its ``"effective_lengths"`` (how far each link reaches as bent); every other
length stays material. Without it neither key is written.

A task with a ``pressure`` has g10_wrinkling among each configuration's constraints (and
10 per target in G). A task with a pressure, a body_mass or a tip_mass adds ``"statics"``
(:meth:`pymoo_sgr.Statics.to_dict`: the moments per node in N·m, the wrinkling moment,
whether each configuration holds and the pressure it needs in kPa); like the visiting
plan it is written for the builder and not read back.

``objectives`` holds the problem's objectives: the paper's five, and TRAVEL (cm) when
``problem`` has ``"travel": true``, or the extra objectives ``problem`` lists as
``"objectives": [...]`` (TRAVEL, a plugin's), in that order. Reading a file whose extra
objective is a plugin's that is not loaded is an error naming it.

Targets are numbered from 1 in the file (``Configuration.target`` is 0-based).
``tip_distance`` (how far the tip ends from the target, cm) and ``approach_error`` (the
angle between the last link and the approach asked for, degrees) and ``missed`` (the
targets missed by more than the tolerances the file was written with) are written for the
reader and not read back: they follow from the nodes and the task.
``visiting_plan`` (the open plan of :meth:`Design.visiting_plan`) is written for the
builder and not read back: it follows from the configurations, and files without it
load as well.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from pymoo_sgr.core._atomic import write_text_atomic
from pymoo_sgr.core.errors import SGRError, TaskError
from pymoo_sgr.core.readers import InputError, parse_json, read_text
from pymoo_sgr.core.validation import Problems, escape, join, show
from pymoo_sgr.design import (
    APPROACH_TOL_DEG,
    REACH_TOL_CM,
    Configuration,
    Design,
    reach_errors,
)
from pymoo_sgr.export._json import jsonable
from pymoo_sgr.model.constraints import constraint_names
from pymoo_sgr.weight import has_statics

#: The design-file schema version this package reads and writes.
DESIGN_SCHEMA_VERSION = 1
_KIND = "pymoo_sgr.design"


class DesignFileError(SGRError, ValueError):
    """A design file that cannot be read: names the file, the field and the problem."""


def design_to_dict(design: Design, *, reach_tol: float = REACH_TOL_CM,
                   approach_tol: float = APPROACH_TOL_DEG) -> dict[str, Any]:
    """The design file's content (schema 1) as a JSON-able dict; ``reach_tol`` (cm) and
    ``approach_tol`` (degrees) decide which targets ``"missed"`` lists."""
    from pymoo_sgr.task.schema import task_to_dict

    configs = []
    names = constraint_names(design.task.checks_wrinkling)
    radius = design.task.body_radius
    reach = design.effective_lengths if radius else None
    for c in design.configurations:
        configs.append({
            "target": c.target + 1, "eps": c.eps, "n_bar": c.n_bar, "l_cut": c.l_cut,
            "reached": c.reached, "ik": c.ik, "und": c.und, "feasible": c.feasible,
            "joint_angles": c.joint_angles, "everted_lengths": c.everted_lengths,
            "nodes": c.nodes, "segment": c.segment,
            "tip_distance": c.tip_distance, "approach_error": c.approach_error,
            "constraints": dict(zip(names, c.constraints, strict=True)),
            **({"effective_lengths": reach[c.target]} if reach is not None else {}),
        })
    # material lost in bends: lengths are material, the note says with which radius
    loss = {"material_loss": {"body_radius_cm": radius, "lengths": "material",
                              "effective_lengths": "per configuration"}} if radius else {}
    return jsonable({
        "schema": DESIGN_SCHEMA_VERSION, "kind": _KIND, **loss,
        "task": task_to_dict(design.task), "problem": design.problem, "meta": design.meta,
        "x": design.x, "psi": design.psi, "objectives": design.objectives,
        "penalty": design.penalty, "feasible": design.feasible,
        "violations": list(design.violations),
        "missed": {"reach_tol_cm": reach_tol, "approach_tol_deg": approach_tol,
                   "targets": list(design.missed_targets(reach_tol, approach_tol))},
        "G": design.G,
        "link_lengths": design.link_lengths, "used_link_lengths": design.used_link_lengths,
        "configurations": configs,
        "visiting_plan": design.visiting_plan().to_dict(),
        **({"statics": design.statics().to_dict()} if has_statics(design.task) else {}),
    })



class _Reader(Problems):
    """The design file's field checks: stops at the first problem, naming the file and
    the field path (see :class:`~pymoo_sgr.core.validation.Problems`)."""

    def __init__(self, source: str) -> None:
        super().__init__(lambda probs: DesignFileError(f"{source}: {probs[0]}"), first=True)
        self.source = source

    def get(self, d: Mapping[str, Any], key: str, path: str) -> Any:
        if not isinstance(d, Mapping):
            self.add(path or "(top level)", f"expected a mapping, got {type(d).__name__}")
        if key not in d:
            self.add(join(path, key), "missing")
        return d[key]

    def array(self, d: Mapping[str, Any], key: str, path: str, shape: tuple[int | None, ...],
              dtype: type = float) -> np.ndarray:
        where = join(path, key)
        raw = self.get(d, key, path)
        try:
            a = np.asarray(raw, dtype=dtype)
        except (TypeError, ValueError, OverflowError):
            self.add(where, f"expected numbers, got {show(raw)}")
        if a.ndim != len(shape) or any(s is not None and s != t
                                       for s, t in zip(shape, a.shape, strict=True)):
            want = "×".join("?" if s is None else str(s) for s in shape)
            self.add(where, f"expected shape {want}, got {'×'.join(map(str, a.shape))}")
        if dtype is float and not np.all(np.isfinite(a)):
            self.add(where, "contains a missing or non-finite number")
        return a

    def real(self, d: Mapping[str, Any], key: str, path: str, *,
             minimum: float | None = None, maximum: float | None = None) -> float:
        return self.number(join(path, key), self.get(d, key, path),  # type: ignore
                           minimum=minimum, maximum=maximum)

    def int_(self, d: Mapping[str, Any], key: str, path: str) -> int:
        return self.integer(join(path, key), self.get(d, key, path))  # type: ignore

    def flag(self, d: Mapping[str, Any], key: str, path: str) -> bool:
        return self.boolean(join(path, key), self.get(d, key, path))  # type: ignore


def design_from_dict(data: Mapping[str, Any], *, verify: bool = True,
                     source: str = "design") -> Design:
    """Rebuild a Design from :func:`design_to_dict`'s form.

    Every field is checked (types, shapes, ranges). By default (``verify=True``) the
    design is also evaluated again (``SGRProblem(task, **problem).decode(x)``) and a
    DesignFileError names the first stored number that differs
    (:func:`verify_design_data`: e.g. a file edited by hand, or made by an incompatible
    version). ``verify=False`` skips that evaluation: the stored objectives, constraints
    and configurations are then taken as they are.
    """
    from pymoo_sgr.task.schema import task_from_dict

    r = _Reader(source)
    if not isinstance(data, Mapping):
        r.add("(top level)", f"expected a mapping, got {type(data).__name__}")
    if data.get("kind", _KIND) != _KIND:
        r.add("kind", f"expected {_KIND!r}, got {show(data.get('kind'))}")
    schema = r.get(data, "schema", "")
    if schema != DESIGN_SCHEMA_VERSION:
        r.add("schema", f"this version reads schema {DESIGN_SCHEMA_VERSION}, got {show(schema)}")
    try:
        task = task_from_dict(r.get(data, "task", ""))
    except TaskError as exc:
        r.add("task", str(exc))
    n, T = task.n_links, task.n_targets
    problem = r.mapping("problem", r.get(data, "problem", ""))
    meta = data.get("meta", {})
    meta = r.mapping("meta", {} if meta is None else meta)  # [] or "" is no mapping
    x = r.array(data, "x", "", (None,))
    psi = r.array(data, "psi", "", (2 * T + 1, n))
    names = constraint_names(task.checks_wrinkling)
    G = r.array(data, "G", "", (len(names) * T,))
    raw_configs = r.get(data, "configurations", "")
    if not isinstance(raw_configs, list) or len(raw_configs) != T:
        r.add("configurations", f"expected a list of {T} configurations (one per target), "
                                f"got {show(raw_configs)}")
    configs = []
    for i, c in enumerate(raw_configs):
        p = f"configurations[{i}]"
        if r.int_(c, "target", p) != i + 1:
            r.add(f"{p}.target", f"expected {i + 1}, got {show(c['target'])}")
        cons = r.get(c, "constraints", p)
        nodes = r.array(c, "nodes", p, (n + 1, 3))
        tip, approach = reach_errors(nodes, task.targets[i].position,
                                     task.targets[i].orientation)
        configs.append(Configuration(
            target=i, joint_angles=r.array(c, "joint_angles", p, (n, 2)),
            everted_lengths=r.array(c, "everted_lengths", p, (n,)),
            nodes=nodes, eps=r.int_(c, "eps", p),
            n_bar=r.int_(c, "n_bar", p), l_cut=r.real(c, "l_cut", p, minimum=0.0),
            reached=r.flag(c, "reached", p), ik=r.real(c, "ik", p, minimum=0.0),
            und=r.real(c, "und", p, minimum=0.0, maximum=100.0),
            constraints=np.array([r.real(cons, k, f"{p}.constraints") for k in names]),
            segment=r.array(c, "segment", p, (2, 3)),
            tip_distance=tip, approach_error=approach,
        ))
    sgr_problem = _check_consistent(task, dict(problem), x, psi, configs, r)  # type: ignore
    objectives = r.get(data, "objectives", "")
    obj = {k: r.real(objectives, k, "objectives") for k in sgr_problem.objective_names}
    design = Design(
        task=task, x=x, psi=psi, link_lengths=psi[-1].copy(), objectives=obj, G=G,
        penalty=r.real(data, "penalty", "", minimum=0.0), configurations=tuple(configs),
        problem=dict(problem), meta=dict(meta),  # type: ignore[arg-type]
    )
    if verify:
        verify_design_data(data, design, sgr_problem, source)
    return design


def _problem(task: Any, options: dict[str, Any], r: _Reader) -> Any:
    """The SGRProblem the design was made with; bad options name ``problem.<key>``."""
    from pymoo_sgr.problem import SGRProblem

    unknown = sorted((k for k in options if k not in _PROBLEM_OPTIONS), key=str)
    if unknown:
        r.add(f"problem.{escape(str(unknown[0]))}", f"unknown SGRProblem option (known: "
                                                    f"{', '.join(_PROBLEM_OPTIONS)})")
    try:
        return SGRProblem(task, **options)
    except SGRError as exc:
        raise DesignFileError(f"{r.source}: problem.{exc}") from exc


#: SGRProblem options a design file may carry (SGRProblem.options).
_PROBLEM_OPTIONS = ("R", "fixed_in_x", "round_decimals", "full_sweep_at_eps", "sweep_step",
                    "travel", "objectives")


def _check_consistent(task: Any, options: dict[str, Any], x: np.ndarray, psi: np.ndarray,
                      configs: list[Configuration], r: _Reader) -> Any:
    """Cheap checks without evaluating: x fits the task and options, ψ is x's, ε and n̄
    are node / link numbers of this robot. Returns the SGRProblem of the options."""
    problem = _problem(task, options, r)
    if x.shape != (problem.n_var,):
        r.add("x", f"expected {problem.n_var} values for this task and problem options, "
                   f"got {x.size}")
    if not np.array_equal(problem.psi_from_x(x), psi):
        r.add("psi", "does not match x (the same genes laid out as the paper's ψ)")
    n = task.n_links
    for i, c in enumerate(configs):
        if not 2 <= c.eps <= n + 1:
            r.add(f"configurations[{i}].eps", f"expected a node number 2..{n + 1}, "
                                              f"got {c.eps}")
        if not 1 <= c.n_bar <= n:
            r.add(f"configurations[{i}].n_bar", f"expected a link number 1..{n}, "
                                                f"got {c.n_bar}")
    return problem


#: The design file's keys that :func:`verify_design_data` does not compare with a fresh
#: evaluation: what the design was made from (read and checked by the reader) and the
#: free-form record of how it was made.
UNVERIFIED_KEYS = ("schema", "kind", "task", "problem", "meta")
#: How close a stored number must be to the fresh evaluation's.
_RTOL = _ATOL = 1e-9


def _first_difference(stored: Any, fresh: Any, path: str) -> tuple[str, Any, Any] | None:
    """(path, stored value, fresh value) of the first value of ``fresh`` (a JSON-able tree) that
    ``stored`` does not hold; keys only one side has are passed over (an older file
    without a key, or a key of a newer version)."""
    if isinstance(fresh, Mapping):
        if not isinstance(stored, Mapping):
            return path, stored, fresh
        for k, v in fresh.items():
            if k in stored and (path or k not in UNVERIFIED_KEYS):
                diff = _first_difference(stored[k], v, join(path, k))
                if diff is not None:
                    return diff
        return None
    if isinstance(fresh, list):
        if not isinstance(stored, list) or len(stored) != len(fresh):
            return path, stored, fresh
        for k, (a, b) in enumerate(zip(stored, fresh, strict=True)):
            diff = _first_difference(a, b, f"{path}[{k}]")
            if diff is not None:
                return diff
        return None
    if isinstance(fresh, float) and not isinstance(stored, bool) and isinstance(
            stored, int | float):
        if abs(stored - fresh) <= _ATOL + _RTOL * abs(fresh):
            return None
    elif type(stored) is type(fresh) and stored == fresh:
        return None
    return path, stored, fresh


def _stored_tolerances(data: Mapping[str, Any]) -> dict[str, float]:
    """The reach and approach tolerances the file was written with (its ``missed``), so
    that the fresh evaluation lists the missed targets by the same rule."""
    missed = data.get("missed")
    if not isinstance(missed, Mapping):
        return {}
    tol = missed.get("reach_tol_cm"), missed.get("approach_tol_deg")
    if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in tol):
        return {}
    return {"reach_tol": float(tol[0]), "approach_tol": float(tol[1])}


def verify_design_data(data: Mapping[str, Any], design: Design, problem: Any,
                       source: str = "design") -> None:
    """The one verification rule of a design file: evaluate x again
    (``problem.decode(x)``) and compare every stored number (objectives, penalty, G, ψ,
    link lengths, each configuration's ε, n̄, l_n̄, ik, und, joint angles, nodes, segment
    and constraints, the visiting plan, ...: every key but :data:`UNVERIFIED_KEYS`) with
    it. Raises :class:`DesignFileError` naming the first difference."""
    fresh = design_to_dict(problem.decode(design.x), **_stored_tolerances(data))
    diff = _first_difference(data, fresh, "")
    if diff is not None:
        path, a, b = diff
        raise DesignFileError(f"{source}: {path}: stored {show(a)}, but evaluating x gives "
                              f"{show(b)} (edited by hand, or made by an incompatible "
                              "version? --no-verify / verify=False skips this check)")


def save_design(design: Design, path: str | os.PathLike[str], *,
                reach_tol: float = REACH_TOL_CM, approach_tol: float = APPROACH_TOL_DEG) -> Path:
    """Write the design file (JSON, atomically) and return its path (``reach_tol``,
    ``approach_tol``: see :func:`design_to_dict`)."""
    text = json.dumps(design_to_dict(design, reach_tol=reach_tol, approach_tol=approach_tol),
                      indent=1, ensure_ascii=False, allow_nan=False)
    return write_text_atomic(path, text + "\n")


def load_design(path: str | os.PathLike[str], *, verify: bool = True) -> Design:
    """Read a design file written by :func:`save_design`, by default verifying every
    stored number against a fresh evaluation of x (see :func:`design_from_dict`)."""
    path = Path(path)
    try:
        text = read_text(path)
    except InputError as exc:
        raise DesignFileError(f"{path}: cannot read ({exc})") from None
    try:
        data = parse_json(text)
    except json.JSONDecodeError as exc:
        raise DesignFileError(f"{path}: not valid JSON (line {exc.lineno}, column "
                              f"{exc.colno}: {exc.msg})") from None
    except ValueError as exc:  # a duplicate key, an integer of too many digits
        raise DesignFileError(f"{path}: not valid JSON ({exc})") from None
    return design_from_dict(data, verify=verify, source=str(path))
