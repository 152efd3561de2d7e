"""The study's rules, one home: the manifest, its settings and every run record.

:func:`check_manifest` is what every command that reads a manifest runs (through
:func:`pymoo_sgr.study.store.read_manifest`): ``study run`` (a resume), ``status``,
``analyze``. It checks the fields a study needs, that every task is a valid task and
that every setting is buildable and keeps the paper's ids (ids 1..58 are the paper's
settings, exactly; another id must not carry one of them). :class:`RecordCheck` checks a
run record against its manifest: the same task, setting, budget and seed, and values of
the right types — a record that does not fit is *corrupt*: listed by ``status``, run
again on resume, refused by ``analyze``.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from pymoo_sgr.algorithms.settings import ALGORITHMS, Setting, known_settings
from pymoo_sgr.core.errors import SGRError, TaskError
from pymoo_sgr.core.names import SLUG_RULE
from pymoo_sgr.core.validation import Problems, is_integer, is_real, show
from pymoo_sgr.model.constraints import n_constraints
from pymoo_sgr.model.objectives import OBJECTIVES
from pymoo_sgr.task import task_from_dict

from .seeds import seed_from_hash, task_digest

#: The manifest's and each run record's schema version and the manifest's kind (the one
#: home of these numbers: the spec writes them, the runner stamps records, the checks read).
MANIFEST_SCHEMA = 1
MANIFEST_KIND = "pymoo_sgr.study"
RECORD_SCHEMA = 1

__all__ = ["RecordCheck", "check_manifest",
           "setting_problem"]

#: The algorithms a setting can name.
#: A task's folder name under runs/.
#: The manifest's integer fields, their minimum and maximum (a limit name or None).
MANIFEST_INTS = (("runs", 1, "runs"), ("pop_size", 1, "pop_size"), ("n_gen", 1, "n_gen"),
                 ("root_seed", 0, None))


def _paper() -> dict[int, Setting]:
    """The settings the package knows by id: the paper's 1–58 and the extra ones (59)."""
    return known_settings()


def _same_params(a: Mapping[str, Any], b: Mapping[str, Any]) -> bool:
    return json.dumps(dict(a), sort_keys=True) == json.dumps(dict(b), sort_keys=True)


def setting_problem(s: Setting, pop_size: int | None = None) -> str | None:
    """What is wrong with setting ``s`` (``"id: ..."``, ``"algorithm: ..."``), or None.

    The package's ids are its settings: a setting with id 1..58 (the paper's) or 59 (BBBC
    with the original's big bang) must be that setting (algorithm, name, params); a
    setting with another id must not be one of them.
    With ``pop_size`` the setting must also build with that population size.
    """
    if not is_integer(s.id) or s.id < 1:
        return f"id: expected an integer >= 1, got {show(s.id)}"
    if s.factory is not None:
        return _factory_problem(s)
    if not isinstance(s.algorithm, str) or s.algorithm not in ALGORITHMS:  # the package's
        return f"algorithm: expected one of {list(ALGORITHMS)}, got {show(s.algorithm)}"
    if not isinstance(s.name, str):
        return f"name: expected a string, got {show(s.name)}"
    if (wrong := _params_problem(s.params)) is not None:
        return wrong
    paper = _paper()
    mine = paper.get(int(s.id))
    if mine is not None:
        if (s.algorithm, s.name) != (mine.algorithm, mine.name) or not _same_params(
                s.params, mine.params):
            return (f"id: {s.id} is the paper's setting {mine.id} ({mine.name}, params "
                    f"{show(mine.params)}), got {s.algorithm} {show(s.name)} with params "
                    f"{show(s.params)}; give your own setting an id above {max(paper)}")
        return None
    for other in paper.values():
        if s.algorithm == other.algorithm and _same_params(s.params, other.params):
            return (f"id: this is the paper's setting {other.id} ({other.name}) under id "
                    f"{s.id}; use id {other.id}")
    if pop_size is not None:
        try:
            s.build(pop_size=pop_size)
        except Exception as exc:  # noqa: BLE001 - any build error is a bad setting
            return f"params: cannot be built with pop_size={pop_size}: {exc}"
    return None


def _params_problem(params: Any) -> str | None:
    """What is wrong with a setting's ``params`` (a JSON-serialisable mapping), if
    anything."""
    if not isinstance(params, Mapping):
        return f"params: expected a mapping, got {show(params)}"
    try:
        json.dumps(dict(params), allow_nan=False)
    except (TypeError, ValueError) as exc:
        return f"params: not JSON-serialisable ({exc})"
    return None


def _factory_problem(s: Setting) -> str | None:
    """What is wrong with a setting from a settings file (its form; building it imports
    the user's module, which the study run does before any work)."""
    if int(s.id) in _paper():
        return (f"id: {s.id} is the package's setting {_paper()[int(s.id)].name}; a "
                f"settings file's ids start at {max(_paper()) + 1}")
    for name in ("algorithm", "name", "factory"):
        v = getattr(s, name)
        if not isinstance(v, str) or not v.strip():
            return f"{name}: expected a non-empty string, got {show(v)}"
    if (wrong := _params_problem(s.params)) is not None:
        return wrong
    if s.folder is not None and not isinstance(s.folder, str):
        return f"folder: expected a folder name, got {show(s.folder)}"
    if not isinstance(s.problem, Mapping) or any(
            k not in ("rank_key", "constraints") or not isinstance(v, bool)
            for k, v in s.problem.items()):
        return (f"problem: expected a mapping of rank_key / constraints to true or false, "
                f"got {show(s.problem)}")
    return None


def check_manifest(manifest: Any, error: Callable[[str], Exception]) -> None:
    """Check a study manifest; raises ``error(message)`` at the first problem, the message
    naming the field (``runs: expected an integer >= 1, got '2'``)."""
    p = Problems(lambda probs: error(probs[0]), first=True)
    if not isinstance(manifest, Mapping) or manifest.get("kind") != MANIFEST_KIND:
        p.add("", "not a pymoo_sgr study manifest")
    m = manifest
    if m.get("schema") != MANIFEST_SCHEMA:
        p.add("", f"unsupported manifest schema {show(m.get('schema'))} (this version reads "
                  f"schema {MANIFEST_SCHEMA})")
    for name, minimum, maximum in MANIFEST_INTS:
        if name not in m:
            p.add("", f"missing field {name!r}")
        p.integer(name, m[name], minimum, maximum)
    slugs: set[str] = set()
    for i, t in enumerate(_entries(p, m, "tasks")):
        w = f"tasks[{i}]"
        for name in ("key", "name", "slug", "task"):
            if name not in t:
                p.add(w, f"missing field {name!r}")
        p.string(f"{w}.key", t["key"])
        p.string(f"{w}.name", t["name"])
        slug = t["slug"]
        if not (isinstance(slug, str) and re.match(SLUG_RULE, slug)):
            p.add(f"{w}.slug", f"expected a folder name (letters, digits, '.', '_', '-'), "
                               f"got {show(slug)}")
        if slug in slugs:
            p.add(f"{w}.slug", f"{show(slug)} appears more than once")
        slugs.add(slug)
        if p.mapping(f"{w}.task", t["task"], "an object (a task)") is not None:
            try:
                task_from_dict(t["task"])
            except TaskError as exc:
                p.add(f"{w}.task", str(exc))
    ids: set[int] = set()
    for i, s in enumerate(_entries(p, m, "settings")):
        w = f"settings[{i}]"
        for name in ("id", "algorithm", "name"):
            if name not in s:
                p.add(w, f"missing field {name!r}")
        sid = p.integer(f"{w}.id", s["id"], 1)
        if sid in ids:
            p.add(f"{w}.id", f"{sid} appears more than once")
        ids.add(sid)  # type: ignore[arg-type]
        for name in ("algorithm", "name"):
            p.string(f"{w}.{name}", s[name])
        params = p.mapping(f"{w}.params", s.get("params", {}), "an object")
        problem = setting_problem(Setting(sid, s["algorithm"], s["name"], dict(params or {}),
                                          s.get("factory"), s.get("folder"),
                                          s.get("problem") or {}), m["pop_size"])
        if problem is not None:
            p.add(f"{w}.{problem.split(': ', 1)[0]}", problem.split(": ", 1)[1])


def _entries(p: Problems, m: Mapping[str, Any], name: str) -> list[Mapping[str, Any]]:
    if name not in m:
        p.add("", f"missing field {name!r}")
    items = m[name]
    if not isinstance(items, list) or not items:
        p.add(name, f"expected a non-empty list, got {show(items)}")
        return []
    for i, item in enumerate(items):
        p.mapping(f"{name}[{i}]", item, "an object")
    return items


# ----------------------------------------------------------------------------- records

class RecordCheck:
    """Checks run records against one (valid) manifest.

    ``problem(record, key, failed)`` returns what is wrong with the record found at
    ``key`` = (task slug, setting id, run) — a ``.failed.json`` when ``failed`` — or None.
    Records outside the manifest's grid are checked for their own consistency only.
    """

    def __init__(self, manifest: Mapping[str, Any] | None) -> None:
        self.manifest = manifest
        self.tasks = {t["slug"]: t for t in manifest["tasks"]} if manifest else {}
        self.settings = {s["id"]: s for s in manifest["settings"]} if manifest else {}
        self._hash = {slug: int(task_digest(t["task"])[:8], 16)
                      for slug, t in self.tasks.items()}
        self._sizes = {slug: _design_sizes(t["task"]) for slug, t in self.tasks.items()}
        self._bounds: dict[tuple[str, bool], tuple[Any, Any]] = {}

    def problem(self, rec: Any, key: tuple[str, int, int], failed: bool) -> str | None:
        p = Problems(lambda probs: SGRError(probs[0]), first=True)
        try:
            self._check(p, rec, key, failed)
        except SGRError as exc:
            return str(exc)
        return None

    def _check(self, p: Problems, rec: Any, key: tuple[str, int, int], failed: bool) -> None:
        if not isinstance(rec, Mapping):
            p.add("", "not a JSON object")
        if rec.get("schema") != RECORD_SCHEMA:
            p.add("schema", f"expected {RECORD_SCHEMA}, got {show(rec.get('schema'))}")
        want = "failed" if failed else "ok"
        if rec.get("status") != want:
            p.add("status", f"expected {want!r} in a file of this name, got "
                            f"{show(rec.get('status'))}")
        slug, sid, run = key
        if "task_key" not in rec:
            p.add("task_key", "missing")
        for name, value in (("task_slug", slug), ("setting_id", sid), ("run", run)):
            if rec.get(name) != value or isinstance(rec.get(name), bool):
                p.add(name, f"{show(rec.get(name))} does not match the file's place "
                            f"({slug}/s{sid:03d}/r{run:03d})")
        if not failed:
            self._values(p, rec)
        if self.manifest is None or slug not in self.tasks or sid not in self.settings \
                or not 1 <= run <= self.manifest["runs"]:
            return  # outside the grid: listed, never used
        self._against_manifest(p, rec, slug, sid, run, failed)

    def _values(self, p: Problems, rec: Mapping[str, Any]) -> None:
        for name in ("x", "F", "G", "penalty", "feasible", "objectives", "seed"):
            if name not in rec:
                p.add(name, "missing")
        F = rec["F"]
        if not isinstance(F, list) or len(F) != len(OBJECTIVES):
            p.add("", f"F must be a list of {len(OBJECTIVES)} numbers "
                      f"{list(OBJECTIVES)}, got {show(F)}")
        for name, v in zip(OBJECTIVES, F, strict=True):
            _number_or_null(p, f"F[{name}]", v)
        for name in ("x", "G", "link_lengths", "used_link_lengths"):
            vals = rec.get(name, [])
            if not isinstance(vals, list) or not all(is_real(v) for v in vals):
                p.add("", f"{name} must be a list of numbers, got {show(vals)}")
        p.number("penalty", rec["penalty"], minimum=0.0,
                 what="a number >= 0 (a penalty R·Σ terms)")
        if rec.get("wall_time") is not None:
            p.number("wall_time", rec["wall_time"], minimum=0.0, what="a number of seconds")
        for name, minimum in (("n_eval", 0), ("attempts", 1)):
            if name in rec:
                p.integer(name, rec[name], minimum)
        _phenotype(p, rec.get("phenotype", {}))
        log = rec.get("log", {})
        if p.mapping("log", log, "an object (columns of the run's log)") is not None:
            for k, v in log.items():
                if not isinstance(v, list):
                    p.add(f"log.{k}", f"expected a list (one value per generation), got "
                                      f"{show(v)}")
        feasible = p.boolean("feasible", rec["feasible"])
        p.mapping("objectives", rec["objectives"], "an object")
        # what the numbers mean: a penalty R·Σ terms is never negative, it is 0 exactly
        # for a feasible design, and the objectives repeat F
        pen = rec["penalty"]
        if feasible is not None and feasible != (pen == 0):
            p.add("feasible", f"{show(feasible)} does not fit the penalty {show(pen)} (a design "
                              "is feasible exactly when its penalty is 0)")
        if dict(rec["objectives"]) != dict(zip(OBJECTIVES, F, strict=True)):
            p.add("objectives", f"{show(rec['objectives'])} differ from F {show(F)}")

    def _against_manifest(self, p: Problems, rec: Mapping[str, Any], slug: str, sid: int,
                          run: int, failed: bool) -> None:
        m, task, setting = self.manifest, self.tasks[slug], self.settings[sid]
        assert m is not None
        expected = {
            "task_key": task["key"], "algorithm": setting["algorithm"],
            "setting_name": setting["name"], "pop_size": m["pop_size"], "n_gen": m["n_gen"],
            "seed": seed_from_hash(m["root_seed"], self._hash[slug], sid, run),
        }
        for name, value in expected.items():
            if name not in rec and failed:
                continue  # a failed record keeps what it had
            got = rec.get(name)
            if got != value or isinstance(got, bool):
                p.add(name, f"{show(got)} differs from the manifest's {show(value)}")
        if "params" in rec and not (isinstance(rec["params"], Mapping) and _same_params(
                rec["params"], setting.get("params", {}))):
            p.add("params", f"{show(rec['params'])} differs from the manifest's "
                            f"{show(setting.get('params', {}))}")
        if not failed:  # the sizes of this task's design: x (SGRProblem's n_var) and G
            n_var, n_g = self._sizes[slug]
            for name, size in (("x", n_var), ("G", n_g)):
                if len(rec[name]) != size:
                    p.add(name, f"has {len(rec[name])} values, the task's design has {size}")
            xl, xu = self.bounds(slug, (setting.get("params") or {}).get("noise") == "original")
            with np.errstate(invalid="ignore"):
                x = np.asarray(rec["x"], dtype=float)
                out = np.flatnonzero(~((x >= xl) & (x <= xu)))
            if out.size:
                k = int(out[0])
                p.add(f"x[{k}]", f"{show(rec['x'][k])} is outside the task's bounds "
                                 f"[{xl[k]:g}, {xu[k]:g}] (deg, or cm for a link length)")

    def bounds(self, slug: str, original_noise: bool = False) -> tuple[Any, Any]:
        """(xl, xu) of the task's design (SGRProblem's, as the runs used), made once; with
        ``original_noise`` (BBBC's big bang of the original code, which ignores the joint
        bounds) the angles' range is the original's."""
        if (slug, original_noise) not in self._bounds:
            from pymoo_sgr.algorithms.bbbc import ORIGINAL_ANGLE_RANGE
            from pymoo_sgr.problem import SGRProblem

            problem = SGRProblem(task_from_dict(self.tasks[slug]["task"]))
            xl, xu = np.array(problem.xl, float), np.array(problem.xu, float)
            if original_noise:  # the angle genes: all but the n link lengths at the end
                angle = np.arange(xl.size) < xl.size - problem.task.n_links
                free = angle & (xl < xu)
                xl[free] = np.minimum(xl[free], ORIGINAL_ANGLE_RANGE[0])
                xu[free] = np.maximum(xu[free], ORIGINAL_ANGLE_RANGE[1])
            self._bounds[slug, original_noise] = (xl, xu)
        return self._bounds[slug, original_noise]


def _design_sizes(task: Mapping[str, Any]) -> tuple[int, int]:
    """(n_var, number of constraints) of a study run's design of ``task`` (a checked
    manifest's task dict): SGRProblem's defaults, the fixed first joint left out of x."""
    t = task_from_dict(task)
    n, T = t.n_links, t.n_targets
    n_var = (2 * T + 1) * n - (2 * T if t.first_joint_fixed else 0)
    return n_var, n_constraints(t.checks_wrinkling) * T


#: A record's phenotype: one list entry per target.
_PHENOTYPE_KEYS = ("eps", "n_bar", "l_cut", "theta_eps", "reached")


def _phenotype(p: Problems, ph: Any) -> None:
    """A record's phenotype: an object of lists, one entry per target (checked against x
    by the analysis, which evaluates x again)."""
    if p.mapping("phenotype", ph, "an object (eps, n_bar, l_cut, theta_eps, reached)") is None:
        return
    for k, v in ph.items():
        if k not in _PHENOTYPE_KEYS:
            p.add(f"phenotype.{show(k)}", f"unknown key (expected one of {_PHENOTYPE_KEYS})")
        if not isinstance(v, list):
            p.add(f"phenotype.{k}", f"expected a list (one entry per target), got {show(v)}")


def _number_or_null(p: Problems, name: str, v: Any) -> None:
    """A number, or null (NaN is written as null; it ranks last)."""
    if v is not None and not is_real(v):
        p.add("", f"{name} must be a number or null, got {show(v)}")
