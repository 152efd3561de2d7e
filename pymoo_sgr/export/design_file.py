"""The design file: one Design as JSON, with everything needed to reproduce and build it.

Schema 1 (units cm and degrees)::

    {"schema": 1, "kind": "pymoo_sgr.design",
     "task": {...task file schema...}, "problem": {R, fixed_in_x, ...},
     "meta": {algorithm, settings, seed, pop_size, n_gen, n_eval, wall_time, versions, ...},
     "x": [...], "psi": [[...]...], "objectives": {IK, LtS, UND, LoS, LEN[, TRAVEL]},
     "penalty": .., "feasible": .., "violations": ["target 2: g7 collides", ..],
     "G": [...], "link_lengths": [...],
     "used_link_lengths": [...],
     "configurations": [{"target": 1, "eps": .., "n_bar": .., "l_cut": .., "reached": ..,
                         "ik": .., "und": .., "feasible": .., "joint_angles": [[θx, θy], ..],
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
``problem`` has ``"travel": true``.

Targets are numbered from 1 in the file (``Configuration.target`` is 0-based).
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

from pymoo_sgr._atomic import write_text_atomic
from pymoo_sgr.constraints import constraint_names
from pymoo_sgr.design import Configuration, Design
from pymoo_sgr.errors import SGRError, TaskError
from pymoo_sgr.export._json import jsonable
from pymoo_sgr.readers import InputError, parse_json, read_text
from pymoo_sgr.validation import Problems, escape, join, show
from pymoo_sgr.weight import has_statics

#: The design-file schema version this package reads and writes.
DESIGN_SCHEMA_VERSION = 1
_KIND = "pymoo_sgr.design"


class DesignFileError(SGRError, ValueError):
    """A design file that cannot be read: names the file, the field and the problem."""


def design_to_dict(design: Design) -> dict[str, Any]:
    """The design file's content (schema 1) as a JSON-able dict."""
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
        "violations": list(design.violations), "G": design.G,
        "link_lengths": design.link_lengths, "used_link_lengths": design.used_link_lengths,
        "configurations": configs,
        "visiting_plan": design.visiting_plan().to_dict(),
        **({"statics": design.statics().to_dict()} if has_statics(design.task) else {}),
    })



class _Reader(Problems):
    """The design file's field checks: stops at the first problem, naming the file and
    the field path (see :class:`~pymoo_sgr.validation.Problems`)."""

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

    def real(self, d: Mapping[str, Any], key: str, path: str) -> float:
        return self.number(join(path, key), self.get(d, key, path))  # type: ignore[return-value]

    def int_(self, d: Mapping[str, Any], key: str, path: str) -> int:
        return self.integer(join(path, key), self.get(d, key, path))  # type: ignore

    def flag(self, d: Mapping[str, Any], key: str, path: str) -> bool:
        return self.boolean(join(path, key), self.get(d, key, path))  # type: ignore


def design_from_dict(data: Mapping[str, Any], *, verify: bool = False,
                     source: str = "design") -> Design:
    """Rebuild a Design from :func:`design_to_dict`'s form.

    The stored values are taken as they are. With ``verify=True`` the design is evaluated
    again (``SGRProblem(task, **problem).decode(x)``) and a DesignFileError is raised if
    any objective, constraint or phenotype value differs (e.g. a file edited by hand, or
    made by an incompatible version).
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
        configs.append(Configuration(
            target=i, joint_angles=r.array(c, "joint_angles", p, (n, 2)),
            everted_lengths=r.array(c, "everted_lengths", p, (n,)),
            nodes=r.array(c, "nodes", p, (n + 1, 3)), eps=r.int_(c, "eps", p),
            n_bar=r.int_(c, "n_bar", p), l_cut=r.real(c, "l_cut", p),
            reached=r.flag(c, "reached", p), ik=r.real(c, "ik", p),
            und=r.real(c, "und", p),
            constraints=np.array([r.real(cons, k, f"{p}.constraints") for k in names]),
            segment=r.array(c, "segment", p, (2, 3)),
        ))
    sgr_problem = _check_consistent(task, dict(problem), x, psi, configs, r)  # type: ignore
    objectives = r.get(data, "objectives", "")
    obj = {k: r.real(objectives, k, "objectives") for k in sgr_problem.objective_names}
    design = Design(
        task=task, x=x, psi=psi, link_lengths=psi[-1].copy(), objectives=obj, G=G,
        penalty=r.real(data, "penalty", ""), configurations=tuple(configs),
        problem=dict(problem), meta=dict(meta),  # type: ignore[arg-type]
    )
    if verify:
        _verify(design, sgr_problem, r)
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
                    "travel")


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


def _verify(design: Design, problem: Any, r: _Reader) -> None:
    fresh = problem.decode(design.x)

    def same(a: Any, b: Any) -> bool:
        return bool(np.allclose(np.asarray(a, float), np.asarray(b, float),
                                rtol=1e-9, atol=1e-9))

    checks: list[tuple[str, Any, Any]] = [
        ("psi", design.psi, fresh.psi), ("G", design.G, fresh.G),
        ("penalty", design.penalty, fresh.penalty),
        *((f"objectives.{k}", design.objectives[k], fresh.objectives[k])
          for k in problem.objective_names),
    ]
    for i, (a, b) in enumerate(zip(design.configurations, fresh.configurations, strict=True)):
        for name in ("eps", "n_bar", "l_cut", "reached", "joint_angles", "everted_lengths",
                     "nodes"):
            checks.append((f"configurations[{i}].{name}", getattr(a, name), getattr(b, name)))
    for path, a, b in checks:
        if not same(a, b):
            r.add(path, "differs from a fresh evaluation of x "
                               f"(stored {np.asarray(a).ravel()[:4]}, evaluated "
                               f"{np.asarray(b).ravel()[:4]}); edited by hand or made by "
                               "an incompatible version?")


def save_design(design: Design, path: str | os.PathLike[str]) -> Path:
    """Write the design file (JSON, atomically) and return its path."""
    text = json.dumps(design_to_dict(design), indent=1, ensure_ascii=False, allow_nan=False)
    return write_text_atomic(path, text + "\n")


def load_design(path: str | os.PathLike[str], *, verify: bool = False) -> Design:
    """Read a design file written by :func:`save_design` (see :func:`design_from_dict`)."""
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
