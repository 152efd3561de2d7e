"""Load a study directory for analysis: the manifest and every finished run as a tidy table.

:func:`load_study` reads ``DIR/manifest.json`` and the records under ``DIR/runs`` (through
:mod:`pymoo_sgr.study.store`) into a :class:`StudyData`: lists of dicts, no pandas.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pymoo_sgr.errors import SGRError
from pymoo_sgr.study import store

__all__ = [
    "OBJECTIVE_COLUMNS",
    "PAPER_ALGORITHMS",
    "StudyAnalysisError",
    "StudyData",
    "algorithm_order",
    "load_study",
]

#: Objective columns of a record's F, in order (IK cm, LtS, UND %, LoS, LEN cm).
OBJECTIVE_COLUMNS: tuple[str, ...] = ("IK", "LtS", "UND", "LoS", "LEN")
#: The paper's algorithm order; other algorithms follow in order of appearance.
PAPER_ALGORITHMS: tuple[str, ...] = ("GA", "PSO", "DE", "BBBC")


class StudyAnalysisError(SGRError, ValueError):
    """A study directory (manifest or record) that cannot be analysed, or a bad argument."""


@dataclass
class StudyData:
    """A study's manifest and its finished runs as a tidy table.

    tasks: dicts (key, slug, name, position: 1-based in the manifest); settings: dicts (id,
    algorithm, name); runs_expected: runs per cell (task × setting) from the manifest;
    rows: one dict per ok record (task_key, setting_id, algorithm, setting_name, run, IK,
    LtS, UND, LoS, LEN, penalty, feasible, wall_time s), sorted by task, setting, run;
    failed: (task_key, setting_id) -> runs with a failed record and no ok record;
    notes: things the report should mention (records outside the manifest, ...).
    """

    directory: Path
    manifest: dict[str, Any]
    tasks: list[dict[str, Any]]
    settings: list[dict[str, Any]]
    runs_expected: int | None
    rows: list[dict[str, Any]]
    failed: dict[tuple[str, int], int] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

    def task(self, key: str) -> dict[str, Any]:
        """The task entry with this key."""
        for t in self.tasks:
            if t["key"] == key:
                return t
        raise StudyAnalysisError(f"task {key!r} is not in the study (have {self.task_keys})")

    @property
    def task_keys(self) -> list[str]:
        return [t["key"] for t in self.tasks]

    def rows_of(self, task_key: str) -> list[dict[str, Any]]:
        """The ok rows of one task (setting, run order)."""
        return [r for r in self.rows if r["task_key"] == task_key]

    def counts(self) -> list[dict[str, Any]]:
        """Per cell (task × setting): ok runs, failed runs, expected runs, missing runs."""
        ok: dict[tuple[str, int], int] = {}
        for r in self.rows:
            cell = (r["task_key"], r["setting_id"])
            ok[cell] = ok.get(cell, 0) + 1
        out = []
        for t in self.tasks:
            for s in self.settings:
                cell = (t["key"], s["id"])
                n_ok, n_failed = ok.get(cell, 0), self.failed.get(cell, 0)
                exp = self.runs_expected
                out.append({
                    "task_key": t["key"], "task_position": t["position"],
                    "setting_id": s["id"], "algorithm": s["algorithm"],
                    "setting_name": s["name"], "ok": n_ok, "failed": n_failed,
                    "expected": exp,
                    "missing": None if exp is None else max(0, exp - n_ok - n_failed),
                })
        return out


def algorithm_order(names: Iterable[str]) -> list[str]:
    """The distinct algorithms of ``names``: GA, PSO, DE, BBBC first, then the others."""
    seen = list(dict.fromkeys(names))
    return [a for a in PAPER_ALGORITHMS if a in seen] + [a for a in seen
                                                         if a not in PAPER_ALGORITHMS]


# ----------------------------------------------------------------------------- loading


def _iter_raw_records(directory: Path) -> Iterator[tuple[str, dict[str, Any]]]:
    """(where, record) for every valid ok record and every failed run without one."""
    for rec in store.iter_records(directory, include_failed=True):
        where = (f"record {rec.get('task_slug')}/s{rec.get('setting_id')}/"
                 f"r{rec.get('run')}")
        yield where, rec


def _num(where: str, rec: Mapping[str, Any], key: str, value: Any = ...) -> float:
    v = rec.get(key) if value is ... else value
    if v is None:
        return math.nan
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise StudyAnalysisError(f"{where}: {key} must be a number or null, got {v!r}")
    return float(v)


def _int(where: str, rec: Mapping[str, Any], key: str) -> int:
    v = rec.get(key)
    if isinstance(v, bool) or not isinstance(v, int):
        raise StudyAnalysisError(f"{where}: {key} must be an integer, got {v!r}")
    return v


def _str(where: str, rec: Mapping[str, Any], key: str) -> str:
    v = rec.get(key)
    if not isinstance(v, str):
        raise StudyAnalysisError(f"{where}: {key} must be a string, got {v!r}")
    return v


def _row(where: str, rec: Mapping[str, Any]) -> dict[str, Any]:
    F = rec.get("F")
    if not isinstance(F, list) or len(F) != len(OBJECTIVE_COLUMNS):
        raise StudyAnalysisError(
            f"{where}: F must be a list of {len(OBJECTIVE_COLUMNS)} numbers "
            f"{list(OBJECTIVE_COLUMNS)}, got {F!r}"
        )
    feasible = rec.get("feasible")
    if not isinstance(feasible, bool):
        raise StudyAnalysisError(f"{where}: feasible must be true or false, got {feasible!r}")
    row: dict[str, Any] = {
        "task_key": _str(where, rec, "task_key"),
        "setting_id": _int(where, rec, "setting_id"),
        "algorithm": _str(where, rec, "algorithm"),
        "setting_name": _str(where, rec, "setting_name"),
        "run": _int(where, rec, "run"),
    }
    for name, v in zip(OBJECTIVE_COLUMNS, F, strict=True):
        row[name] = _num(where, rec, f"F[{name}]", v)
    row["penalty"] = _num(where, rec, "penalty")
    row["feasible"] = feasible
    row["wall_time"] = _num(where, rec, "wall_time")
    return row


def _manifest_lists(
    directory: Path, manifest: Mapping[str, Any]
) -> tuple[list[dict[str, Any]], list[dict[str, Any]], int | None]:
    where = f"{directory / 'manifest.json'}"
    tasks_raw, settings_raw = manifest.get("tasks"), manifest.get("settings")
    if not isinstance(tasks_raw, list):
        raise StudyAnalysisError(f"{where}: tasks must be a list")
    if not isinstance(settings_raw, list):
        raise StudyAnalysisError(f"{where}: settings must be a list")
    tasks = []
    for n, t in enumerate(tasks_raw, 1):
        if not isinstance(t, dict):
            raise StudyAnalysisError(f"{where}: tasks[{n - 1}] must be an object")
        w = f"{where}: tasks[{n - 1}]"
        key = _str(w, t, "key")
        tasks.append({"key": key, "slug": t.get("slug", key), "name": t.get("name", key),
                      "position": n})
    settings = []
    for n, s in enumerate(settings_raw):
        if not isinstance(s, dict):
            raise StudyAnalysisError(f"{where}: settings[{n}] must be an object")
        w = f"{where}: settings[{n}]"
        settings.append({"id": _int(w, s, "id"), "algorithm": _str(w, s, "algorithm"),
                         "name": _str(w, s, "name")})
    runs = manifest.get("runs")
    if runs is not None and (isinstance(runs, bool) or not isinstance(runs, int) or runs < 0):
        raise StudyAnalysisError(f"{where}: runs must be a non-negative integer, got {runs!r}")
    return tasks, settings, runs


def load_study(directory: str | os.PathLike[str]) -> StudyData:
    """Read DIR/manifest.json and every valid record under DIR/runs (the study contract).

    Records are read with :func:`pymoo_sgr.study.store.iter_records`. Ok records become
    :attr:`StudyData.rows`; failed records count per cell only when the run has no ok record
    (a later successful retry supersedes them). Skipped files (corrupt, outside the grid)
    and records whose task key is not the manifest's are noted in ``notes``.
    """
    d = Path(directory)
    if not d.is_dir():
        raise StudyAnalysisError(f"study directory {str(d)!r} does not exist")
    manifest = store.read_manifest(d)
    tasks, settings, runs = _manifest_lists(d, manifest)
    task_keys = {t["key"] for t in tasks}
    setting_ids = {s["id"] for s in settings}
    rows: list[dict[str, Any]] = []
    seen: dict[tuple[str, int, int], str] = {}
    failed_runs: set[tuple[str, int, int]] = set()
    notes: list[str] = []
    for where, rec in _iter_raw_records(d):
        status = rec.get("status")
        if status == "failed":
            ident = (_str(where, rec, "task_key"), _int(where, rec, "setting_id"),
                     _int(where, rec, "run"))
            failed_runs.add(ident)
            continue
        if status != "ok":
            raise StudyAnalysisError(f"{where}: status must be 'ok' or 'failed', got {status!r}")
        row = _row(where, rec)
        ident = (row["task_key"], row["setting_id"], row["run"])
        if ident in seen:
            raise StudyAnalysisError(
                f"{where}: duplicate record of task {ident[0]!r} setting {ident[1]} run "
                f"{ident[2]} (also in {seen[ident]})"
            )
        seen[ident] = where
        if row["task_key"] not in task_keys:
            task_keys.add(row["task_key"])
            tasks.append({"key": row["task_key"], "slug": rec.get("task_slug", row["task_key"]),
                          "name": rec.get("task_name", row["task_key"]),
                          "position": len(tasks) + 1})
            notes.append(f"task {row['task_key']!r} has records but is not in the manifest")
        if row["setting_id"] not in setting_ids:
            setting_ids.add(row["setting_id"])
            settings.append({"id": row["setting_id"], "algorithm": row["algorithm"],
                             "name": row["setting_name"]})
            notes.append(f"setting {row['setting_id']} has records but is not in the manifest")
        rows.append(row)
    skipped = len(store.scan(d, load=False).done) - len(rows)
    if skipped > 0:
        notes.append(f"{skipped} record file(s) skipped: corrupt or outside the manifest's grid "
                     "(`pymoo-sgr study status` lists them; a resumed run re-runs corrupt ones)")
    position = {t["key"]: t["position"] for t in tasks}
    rows.sort(key=lambda r: (position[r["task_key"]], r["setting_id"], r["run"]))
    failed: dict[tuple[str, int], int] = {}
    for task_key, sid, run in failed_runs:
        if (task_key, sid, run) not in seen:
            failed[(task_key, sid)] = failed.get((task_key, sid), 0) + 1
    return StudyData(d, manifest, tasks, settings, runs, rows, failed, notes)
