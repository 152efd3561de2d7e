"""Settings beyond the package's, from a file (YAML or JSON) that names a factory per setting.

.. code-block:: yaml

    settings:
      - id: 101                        # an integer the package's settings do not use (>= 60)
        name: NSGA2 + Rank Partitioning
        factory: my_algorithms:nsga2   # module:callable that returns a pymoo Algorithm
        params: {pop_size: 500}        # keyword arguments, optional
        algorithm: NSGA2               # the label its runs are grouped under (default: name)
        problem: {rank_key: true}      # SGRProblem options (default: the factory's own)
      - id: 102
        name: my toy
        algorithm: toy                 # an algorithm a plugin registered: no factory needed

The module is imported from the file's folder first, then from the installed packages
(``pymoo_sgr.study.factories`` ships factories for pymoo's DE, PSO, CMAES, GA, NSGA2 and
the package's search). :func:`read_settings_file` checks everything — the file, each
entry's fields, that the factory imports and returns a pymoo Algorithm at the study's
population size — before any work; a problem is one :class:`SettingsFileError` naming the
file, the entry and the field.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import yaml

from pymoo_sgr.algorithms.registry import ALGORITHM_REGISTRY, AlgorithmEntry
from pymoo_sgr.algorithms.settings import Setting, SettingError, known_settings, load_factory
from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.readers import InputError, parse_json, parse_yaml, read_text, yaml_message
from pymoo_sgr.core.validation import Problems, escape, show

__all__ = ["ENTRY_KEYS", "PROBLEM_KEYS", "SettingsFile", "SettingsFileError",
           "read_settings_file"]

#: The keys of one entry (required, then optional); an entry without ``factory`` names a
#: plugin's registered algorithm in ``algorithm``.
ENTRY_KEYS = (("id", "name"), ("factory", "params", "algorithm", "problem"))
#: The SGRProblem options an entry's ``problem`` may set.
PROBLEM_KEYS = ("rank_key", "constraints")
#: The largest id of a file's setting.
MAX_ID = 10 ** 6


class SettingsFileError(SGRError, ValueError):
    """A settings file that cannot be used (the message names the file, entry and field)."""


@dataclass(frozen=True)
class SettingsFile:
    """A read and checked settings file: its absolute ``path``, its ``content`` (kept in
    the study's manifest, so that a resume with a changed file is refused) and its
    ``settings`` in file order."""

    path: str
    content: str
    settings: tuple[Setting, ...]

    def to_dict(self) -> dict[str, Any]:
        """The manifest's ``settings_file`` entry."""
        return {"path": self.path, "content": self.content}

    def by_id(self) -> dict[int, Setting]:
        """The file's settings by id."""
        return {s.id: s for s in self.settings}


def read_settings_file(path: str | os.PathLike[str], pop_size: int | None = 500
                       ) -> SettingsFile:
    """Read, check and load the settings file ``path``.

    Each factory is imported and, with ``pop_size`` given, called once at that population
    size (the study's N) to check that it returns a pymoo Algorithm.

    Raises:
        SettingsFileError: ``FILE: settings[i] (id N): field: problem``.
    """
    full = os.path.abspath(os.fspath(path))
    source = escape(os.fspath(path))
    try:
        text = read_text(full)
    except InputError as exc:
        raise SettingsFileError(f"{source}: cannot read the file: {exc}") from None
    data = _parse(text, full, source)
    folder = os.path.dirname(full)
    p = Problems(lambda probs: SettingsFileError(f"{source}: {probs[0]}"), first=True)
    entries: list[Any] = []
    if p.keys("", data, ("settings",), top="(top level)"):
        entries = p.entries("settings", data["settings"], "settings", limit_name="runs",
                            non_empty=True) or []
    known = known_settings()
    out: list[Setting] = []
    for i, e in enumerate(entries):
        where = f"settings[{i}]"
        if isinstance(e, Mapping) and isinstance(e.get("id"), int):
            where += f" (id {e['id']})"
        p.keys(where, e, *ENTRY_KEYS)
        sid = p.integer(f"{where}.id", e["id"], max(known) + 1, MAX_ID)
        if any(s.id == sid for s in out):
            p.add(f"{where}.id", f"{sid} appears more than once")
        name = p.string(f"{where}.name", e["name"])
        if not name or not name.strip():
            p.add(f"{where}.name", "expected a non-empty name")
        entry = _registered(p, where, e)
        factory = (p.string(f"{where}.factory", e["factory"]) if entry is None
                   else factory_of(entry))
        params = dict(p.mapping(f"{where}.params", e.get("params", {}), "a mapping of "
                                "keyword arguments") or {})
        for k in params:
            if not isinstance(k, str) or not k.isidentifier():
                p.add(f"{where}.params", f"{show(k)} is not a keyword argument name")
        try:
            json.dumps(params, allow_nan=False)
        except (TypeError, ValueError) as exc:
            p.add(f"{where}.params", f"not plain data (numbers, strings, lists, mappings): "
                                     f"{exc}")
        label = p.string(f"{where}.algorithm", e.get("algorithm", name))
        label = label if entry is None else entry.name
        try:
            fn = load_factory(factory, folder)  # type: ignore[arg-type]
        except SettingError as exc:
            p.add(where, str(exc))
        problem = dict(getattr(fn, "sgr_problem", {}) if entry is None else entry.problem)
        given = p.mapping(f"{where}.problem", e.get("problem", {}), "a mapping of SGRProblem "
                          "options")
        for k, v in (given or {}).items():
            p.choice(f"{where}.problem", k, PROBLEM_KEYS)
            problem[k] = p.boolean(f"{where}.problem.{k}", v)
        s = Setting(sid, label.strip() or name, name, params, factory,  # type: ignore
                    folder, problem)
        if pop_size is not None:
            _check_builds(p, where, s, pop_size)
        out.append(s)
    return SettingsFile(full, text, tuple(out))


def _registered(p: Problems, where: str, e: Any) -> AlgorithmEntry | None:
    """The plugin's algorithm an entry without ``factory`` names in ``algorithm``."""
    if not isinstance(e, Mapping) or "factory" in e:
        return None
    alg = e.get("algorithm")
    entry = ALGORITHM_REGISTRY.get(alg) if isinstance(alg, str) else None
    if entry is None or entry.paper:
        others = [n for n in ALGORITHM_REGISTRY.names() if not ALGORITHM_REGISTRY[n].paper]
        why = "" if alg is None else (
            f" (algorithm {show(alg)} is no algorithm a plugin registered: "
            + (", ".join(others) if others else "none is") + "; the paper's algorithms "
            "are the settings 1-59, by id)")
        p.add(f"{where}.factory", "missing required key" + why)
    return entry


def factory_of(entry: AlgorithmEntry) -> str:
    """The ``module:callable`` of a registered algorithm's build (what a study's workers
    import); a build that cannot be named so (a lambda, a local function) is an error."""
    spec = f"{entry.module}:{getattr(entry.build, '__qualname__', '')}"
    try:
        same = load_factory(spec) is entry.build
    except SettingError:
        same = False
    if not same:
        raise SettingsFileError(f"algorithm {entry.name!r}: its build cannot be imported by "
                                f"name ({spec}); register a module-level function or class")
    return spec


def _parse(text: str, full: str, source: str) -> Any:
    fmt = "json" if full.lower().endswith(".json") else "yaml"
    try:
        return parse_json(text) if fmt == "json" else parse_yaml(text)
    except json.JSONDecodeError as exc:
        raise SettingsFileError(f"{source}: malformed JSON: {exc.msg} at line {exc.lineno}, "
                                f"column {exc.colno}") from None
    except yaml.YAMLError as exc:
        raise SettingsFileError(f"{source}: malformed YAML: {yaml_message(exc)}") from None
    except ValueError as exc:
        raise SettingsFileError(f"{source}: malformed {fmt.upper()}: {exc}") from None


def _check_builds(p: Problems, where: str, s: Setting, pop_size: int) -> None:
    """The factory returns a pymoo Algorithm at ``pop_size``; and the problem it needs."""
    try:
        algorithm = s.build(pop_size=pop_size)
    except SettingError as exc:
        p.add(where, str(exc))
    except Exception as exc:  # noqa: BLE001 - the user's factory may raise anything
        p.add(f"{where}.factory", f"{s.factory}(**params) raised {type(exc).__name__}: "
                                  f"{exc}")
    single = type(algorithm).__module__.startswith("pymoo.algorithms.soo.")
    if single and s.problem.get("rank_key") is not True:
        p.add(f"{where}.problem", f"{type(algorithm).__name__} is one of pymoo's "
              "single-objective algorithms: it needs Rank Partitioning as one number, "
              "problem: {rank_key: true} (and constraints: false for the paper's "
              "penalty as the only constraint handling)")
