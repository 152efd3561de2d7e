"""What a study is: tasks × settings × runs at one budget (N, G) and a root seed.

:class:`StudySpec` validates and resolves its inputs once; its :meth:`~StudySpec.manifest`
is the ``manifest.json`` of the on-disk contract, and :func:`manifest_differences` tells a
resume with the same spec from a clash with a different one.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pymoo_sgr.algorithms import Setting, known_settings, paper_settings
from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.names import slug
from pymoo_sgr.core.validation import Problems, is_integer, show
from pymoo_sgr.task import (
    Task,
    is_paper_spec,
    paper_task,
    paper_task_id,
    resolve_task,
    task_from_dict,
    task_to_dict,
)
from pymoo_sgr.versions import versions

from .checks import MANIFEST_INTS, MANIFEST_KIND, MANIFEST_SCHEMA, setting_problem
from .seeds import seed_from_hash, task_digest

__all__ = [
    "PAPER_TASKS",
    "STUDY_FIELDS",
    "StudySpec",
    "StudySpecError",
    "StudyTask",
    "RunJob",
    "manifest_differences",
]

#: The paper's tasks, the default of a study.
PAPER_TASKS = ("paper:1", "paper:2", "paper:3")
#: Manifest fields that define a study (a resume needs all of them identical).
STUDY_FIELDS = ("schema", "kind", "tasks", "settings", "runs", "pop_size", "n_gen", "root_seed",
                "settings_file")


class StudySpecError(SGRError, ValueError):
    """An invalid study specification (the message names the field)."""


def now_iso() -> str:
    """The current time, ISO 8601 in UTC, seconds precision."""
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")


@dataclass(frozen=True)
class StudyTask:
    """One task of a study: ``key`` (as the user named it), ``slug`` (its folder under
    ``runs/``), ``name`` (the task's own name) and the validated :class:`Task`."""

    key: str
    slug: str
    name: str
    task: Task = field(repr=False, compare=False)
    digest: str = field(repr=False, default="")

    def __post_init__(self) -> None:
        if not self.digest:
            object.__setattr__(self, "digest", task_digest(self.task))

    @classmethod
    def resolve(cls, spec: str | os.PathLike[str] | Task | StudyTask) -> StudyTask:
        """From "paper:K", a task file path or a :class:`Task`.

        "paper:K" → key "paper:K", slug "paper-K"; a file → key = the path as given, slug =
        file stem + "-" + 8 hex digits of the task's SHA-256; a Task → key "task:<slug>",
        slug = its name + the same 8 digits.
        """
        if isinstance(spec, StudyTask):
            return spec
        if is_paper_spec(spec):
            k = paper_task_id(spec)  # raises TaskError for an unknown number
            task = paper_task(k)
            return cls(f"paper:{k}", f"paper-{k}", task.name, task, task_digest(task))
        task = resolve_task(spec)
        digest = task_digest(task)
        if isinstance(spec, Task):
            name = f"{slug(task.name)}-{digest[:8]}"
            return cls(f"task:{name}", name, task.name, task, digest)
        path = os.fspath(spec)
        return cls(path, f"{slug(Path(path).stem)}-{digest[:8]}", task.name, task, digest)

    def to_dict(self) -> dict[str, Any]:
        """The manifest entry: key, slug, name and the task in file-schema form."""
        return {"key": self.key, "slug": self.slug, "name": self.name,
                "task": task_to_dict(self.task)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> StudyTask:
        """Back from a manifest entry."""
        task = task_from_dict(d["task"])
        return cls(str(d["key"]), str(d["slug"]), str(d["name"]), task, task_digest(task))


@dataclass(frozen=True)
class RunJob:
    """One run of a study: the task, the setting, the run index (1-based) and its seed."""

    task: StudyTask
    setting: Setting
    run: int
    seed: int

    @property
    def key(self) -> tuple[str, int, int]:
        """(task slug, setting id, run): where its record lives."""
        return (self.task.slug, self.setting.id, self.run)

    @property
    def label(self) -> str:
        """A short name, e.g. ``paper-1/s013/r007``."""
        return f"{self.task.slug}/s{self.setting.id:03d}/r{self.run:03d}"


def _error(probs: list[str]) -> StudySpecError:
    return StudySpecError(probs[0])


def _int_field(name: str, value: Any, minimum: int, maximum: str | None = None) -> int:
    """An integer >= minimum (and within limit ``maximum``), or a StudySpecError."""
    return Problems(_error, first=True).integer(name, value, minimum, maximum)  # type: ignore


def _check_list(field: str, items: Any, scalars: tuple[type, ...], expected: str) -> None:
    """A non-empty sequence that is not itself one item (a str, a Task, ...)."""
    p = Problems(_error, first=True)
    if isinstance(items, scalars) or not isinstance(items, Sequence):
        p.add(field, f"expected a list of {expected}, got {show(items)}")
    if len(items) == 0:
        p.add(field, "the list is empty")


def _resolve_settings(items: Sequence[Setting | int] | None) -> tuple[Setting, ...]:
    if items is None:
        return tuple(paper_settings())
    known = known_settings()
    _check_list("settings", items, (str, bytes, Setting), "setting ids or Settings")
    out: list[Setting] = []
    for i, s in enumerate(items):
        if isinstance(s, Setting):
            problem = setting_problem(s)
            if problem is not None:
                raise StudySpecError(f"settings[{i}].{problem}")
            out.append(s)
        elif is_integer(s):
            if int(s) not in known:
                paper = [p.id for p in paper_settings()]
                extra = ", ".join(f"{e.id} ({e.name})" for e in known.values()
                                  if e.id not in paper)
                raise StudySpecError(f"settings: unknown setting id {s} (the paper's settings "
                                     f"are {min(paper)}..{max(paper)}; also known: {extra})")
            out.append(known[int(s)])
        else:
            raise StudySpecError(f"settings[{i}]: expected a setting id or a Setting, "
                                 f"got {show(s)}")
    seen: set[int] = set()
    for s in out:
        if s.id in seen:
            raise StudySpecError(f"settings: setting id {s.id} appears more than once")
        seen.add(s.id)
    return tuple(out)


def _resolve_tasks(items: Any) -> tuple[StudyTask, ...]:
    _check_list("tasks", items, (str, bytes, os.PathLike, Task),
                "task specs ('paper:1', a task file or a Task)")
    out: list[StudyTask] = []
    for i, t in enumerate(items):
        try:
            st = StudyTask.resolve(t)
        except SGRError as exc:
            raise StudySpecError(f"tasks[{i}]: {exc}") from None
        for j, other in enumerate(out):
            if other.slug == st.slug or other.digest == st.digest:
                raise StudySpecError(f"tasks[{i}] ({st.key!r}) is the same task as tasks[{j}] "
                                     f"({other.key!r})")
        out.append(st)
    return tuple(out)


@dataclass(frozen=True)
class StudySpec:
    """A study: every task × every setting × ``runs`` runs of N = ``pop_size``, G = ``n_gen``.

    Args:
        tasks: "paper:K", task file paths (YAML/JSON) or :class:`Task` objects; default
            the paper's three tasks. Resolved to :class:`StudyTask` on construction.
        settings: :class:`Setting` objects or ids of ``known_settings()`` (the paper's
            1–58, and 59: BBBC with the original's big bang); default the paper's 58.
        runs: runs per (task, setting), numbered 1..runs (paper: 50).
        pop_size: population size N (paper: 500). n_gen: generations G (paper: 500).
        root_seed: the root of every run's seed (see :mod:`pymoo_sgr.study.seeds`).
        max_attempts: attempts per run before it is recorded as failed (not part of the
            manifest: a resume may change it).
        settings_file: the :class:`~pymoo_sgr.study.settings_file.SettingsFile` the
            settings beyond the package's come from (its content goes into the manifest,
            so that a resume with a changed file is refused); ``settings`` then holds its
            Settings (and ids of the package's).

    Raises:
        StudySpecError: naming the offending field.
    """

    tasks: Sequence[Any] = PAPER_TASKS
    settings: Sequence[Setting | int] | None = None
    runs: int = 50
    pop_size: int = 500
    n_gen: int = 500
    root_seed: int = 0
    max_attempts: int = 3
    settings_file: Any = None

    def __post_init__(self) -> None:
        for name, minimum, maximum in (*MANIFEST_INTS, ("max_attempts", 1, "attempts")):
            object.__setattr__(self, name, _int_field(name, getattr(self, name), minimum,
                                                      maximum))
        object.__setattr__(self, "tasks", _resolve_tasks(self.tasks))
        p = Problems(_error, first=True)
        for i, t in enumerate(self.tasks):
            genes = (2 * t.task.n_targets + 1) * t.task.n_links
            p.count("pop_size", self.pop_size * genes, "pop_genes",
                    f"genes in a population of tasks[{i}] ({self.pop_size} × {genes})")
        settings = _resolve_settings(self.settings)
        for s in settings:
            try:
                s.build(pop_size=self.pop_size)
            except Exception as exc:  # noqa: BLE001 - any build error is a spec error
                where = "" if self.settings_file is None else f" (from {self.settings_file.path})"
                raise StudySpecError(f"settings: setting {s.id} ({s.name}){where} cannot be "
                                     f"built with pop_size={self.pop_size}: {exc}") from None
        object.__setattr__(self, "settings", settings)

    @property
    def n_total(self) -> int:
        """Number of runs in the study."""
        return len(self.tasks) * len(self.settings) * self.runs

    def jobs(self) -> Iterator[RunJob]:
        """Every run, run index outermost (then task, then setting).

        That order fills the study block by block: an interrupted study has (nearly) the
        same runs for every setting, which is what Friedman's test (runs as blocks) needs.
        """
        hashes = [int(t.digest[:8], 16) for t in self.tasks]  # = task_hash(t.task)
        for run in range(1, self.runs + 1):
            for t, h in zip(self.tasks, hashes, strict=True):
                for s in self.settings:
                    yield RunJob(t, s, run, seed_from_hash(self.root_seed, h, s.id, run))

    def manifest(self) -> dict[str, Any]:
        """``manifest.json`` (schema 1) of this spec, with creation time and versions."""
        return {
            "schema": MANIFEST_SCHEMA, "kind": MANIFEST_KIND,
            "tasks": [t.to_dict() for t in self.tasks],
            "settings": [s.to_dict() for s in self.settings],
            "runs": self.runs, "pop_size": self.pop_size, "n_gen": self.n_gen,
            "root_seed": self.root_seed,
            **({} if self.settings_file is None
               else {"settings_file": self.settings_file.to_dict()}),
            "created": now_iso(), "versions": versions(),
        }

    @classmethod
    def from_manifest(cls, manifest: Mapping[str, Any], max_attempts: int = 3) -> StudySpec:
        """The spec a manifest describes (to resume a study from its directory alone)."""
        try:
            tasks = [StudyTask.from_dict(d) for d in manifest["tasks"]]
            settings = [Setting.from_dict(d) for d in manifest["settings"]]
            sf = manifest.get("settings_file")
            if sf is not None:
                from .settings_file import SettingsFile

                sf = SettingsFile(str(sf["path"]), str(sf["content"]),
                                  tuple(s for s in settings if s.factory is not None))
            return cls(tasks=tasks, settings=settings, runs=manifest["runs"],
                       pop_size=manifest["pop_size"], n_gen=manifest["n_gen"],
                       root_seed=manifest["root_seed"], max_attempts=max_attempts,
                       settings_file=sf)
        except (KeyError, TypeError) as exc:
            raise StudySpecError(f"manifest: missing or malformed field {exc}") from None


def _short(items: list[Any], limit: int = 8) -> str:
    text = ", ".join(map(str, items[:limit]))
    return f"[{text}{', ...' if len(items) > limit else ''}] ({len(items)})"


def _digest(entry: Any) -> str | None:
    """The content digest of a manifest task entry (None if it holds no task object)."""
    task = entry.get("task") if isinstance(entry, Mapping) else None
    if not isinstance(task, Mapping):
        return None
    try:
        return task_digest(task)
    except (TypeError, ValueError):
        return None


def _task_differences(a: list[Any], b: list[Any]) -> list[str]:
    """Tasks compared by content (digest): order, key and file location do not matter."""
    da = {_digest(t): t for t in a}
    db = {_digest(t): t for t in b}
    if None not in da and None not in db and len(da) == len(a) and len(db) == len(b) \
            and set(da) == set(db):
        return []
    key = lambda t: t.get("key") if isinstance(t, Mapping) else t  # noqa: E731
    only_a = [key(t) for d, t in da.items() if d is None or d not in db]
    only_b = [key(t) for d, t in db.items() if d is None or d not in da]
    changed = [k for k in only_a if k in only_b]
    out = []
    if changed:
        out.append(f"tasks: the content of {', '.join(map(repr, changed))} changed")
    only_a = [k for k in only_a if k not in changed]
    only_b = [k for k in only_b if k not in changed]
    if only_a or only_b:
        out.append(f"tasks: {_short(only_a)} only in the manifest, {_short(only_b)} only now")
    return out or [f"tasks: {_short([key(t) for t in a])} in the manifest, "
                   f"{_short([key(t) for t in b])} now"]


def _setting_differences(a: list[Any], b: list[Any]) -> list[str]:
    """Settings compared by id (order does not matter), then name and params."""
    def by_id(items: list[Any]) -> dict[Any, Any]:
        return {s.get("id") if isinstance(s, Mapping) else s: s for s in items}

    def order(v: Any) -> tuple[int, int, str]:
        return (0, v, "") if isinstance(v, int) else (1, 0, str(v))

    def plain(s: Any) -> Any:  # the factory's folder may move with the file
        return {k: v for k, v in s.items() if k != "folder"} if isinstance(s, Mapping) else s

    a, b = [plain(s) for s in a], [plain(s) for s in b]
    sa, sb = by_id(a), by_id(b)
    if set(sa) != set(sb) or len(sa) != len(a) or len(sb) != len(b):
        ia = sorted(sa, key=order)
        ib = sorted(sb, key=order)
        return [f"settings: ids {_short(ia)} in the manifest, {_short(ib)} now"]
    changed = sorted((i for i in sa if sa[i] != sb[i]), key=order)
    return [f"settings: setting(s) {changed} differ (name or params)"] if changed else []


def manifest_differences(existing: Mapping[str, Any], new: Mapping[str, Any]) -> list[str]:
    """What differs between two manifests in the fields that define a study.

    Tasks are compared by content (the SHA-256 of their canonical JSON), so a task file
    that was moved or renamed is the same task; settings as a set of ids (then name and
    params); the order of either list does not matter. ``created`` and ``versions`` are not
    compared. Returns one line per differing field, e.g. ``"runs: 50 in the manifest, 3
    now"``; empty if the studies are the same.
    """
    a = json.loads(json.dumps({k: existing.get(k) for k in STUDY_FIELDS}))
    b = json.loads(json.dumps({k: new.get(k) for k in STUDY_FIELDS}))
    out: list[str] = []
    for k in STUDY_FIELDS:
        if k == "tasks" and isinstance(a[k], list) and isinstance(b[k], list):
            out += _task_differences(a[k], b[k])
        elif k == "settings" and isinstance(a[k], list) and isinstance(b[k], list):
            out += _setting_differences(a[k], b[k])
        elif k == "settings_file":
            ca, cb = (x.get("content") if isinstance(x, Mapping) else x for x in (a[k], b[k]))
            if ca != cb:
                out.append("settings_file: its content changed (a study keeps the settings "
                           "file it started with)" if ca is not None and cb is not None else
                           f"settings_file: {'none' if ca is None else 'a file'} in the "
                           f"manifest, {'none' if cb is None else 'a file'} now")
        elif a[k] != b[k]:
            out.append(f"{k}: {a[k]!r} in the manifest, {b[k]!r} now")
    return out
