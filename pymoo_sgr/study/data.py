"""Load a study directory for analysis: the manifest and every finished run as a tidy table.

:func:`load_study` reads ``DIR/manifest.json`` and the records under ``DIR/runs`` (through
:mod:`pymoo_sgr.study.store`) into a :class:`StudyData`: lists of dicts, no pandas.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pymoo_sgr.algorithms.settings import algorithm_label
from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.names import algorithm_order
from pymoo_sgr.model.objectives import OBJECTIVES
from pymoo_sgr.study import store

__all__ = [
    "OBJECTIVE_COLUMNS",
    "StudyAnalysisError",
    "StudyData",
    "algorithm_order",
    "load_study",
]

#: Objective columns of a record's F, in order (IK cm, LtS, UND %, LoS, LEN cm).
OBJECTIVE_COLUMNS: tuple[str, ...] = OBJECTIVES


class StudyAnalysisError(SGRError, ValueError):
    """A study directory (manifest or record) that cannot be analysed, or a bad argument."""


@dataclass
class StudyData:
    """A study's manifest and its finished runs as a tidy table. An algorithm is named as
    the comparison of algorithms groups it (:func:`~pymoo_sgr.algorithms.algorithm_label`:
    BBBC with the original's big bang, setting 59, is "BBBC (original noise)").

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


def _iter_raw_records(directory: Path) -> Iterator[tuple[str, dict[str, Any]]]:
    """(where, record) for every valid ok record and every failed run without one."""
    for rec in store.iter_records(directory, include_failed=True, invalid=StudyAnalysisError):
        where = (f"record {rec.get('task_slug')}/s{rec.get('setting_id')}/"
                 f"r{rec.get('run')}")
        yield where, rec


def _row(where: str, rec: Mapping[str, Any]) -> dict[str, Any]:
    """The table row of an ok record (checked by :func:`store.iter_records` against the
    manifest: :class:`pymoo_sgr.study.checks.RecordCheck`); null numbers are NaN."""
    def num(v: Any) -> float:
        return math.nan if v is None else float(v)

    row: dict[str, Any] = {k: rec[k] for k in ("task_key", "setting_id", "setting_name",
                                                "run")}
    row["algorithm"] = algorithm_label(rec["algorithm"], rec.get("params") or {})
    for name, v in zip(OBJECTIVE_COLUMNS, rec["F"], strict=True):
        row[name] = num(v)
    row["penalty"] = num(rec["penalty"])
    row["feasible"] = rec["feasible"]
    row["wall_time"] = num(rec.get("wall_time"))
    row["x"] = rec["x"]  # the decision vector (checked for its size): to decode the design
    return row


def _manifest_lists(
    directory: Path, manifest: Mapping[str, Any]
) -> tuple[list[dict[str, Any]], list[dict[str, Any]], int | None]:
    """The tasks and settings of a manifest checked by :func:`store.read_manifest`."""
    tasks = [{"key": t["key"], "slug": t["slug"], "name": t["name"], "position": n}
             for n, t in enumerate(manifest["tasks"], 1)]
    settings = [{"id": s["id"], "algorithm": algorithm_label(s["algorithm"],
                                                             s.get("params") or {}),
                 "name": s["name"]} for s in manifest["settings"]]
    return tasks, settings, manifest["runs"]


def load_study(directory: str | os.PathLike[str], *, verify: bool = True) -> StudyData:
    """Read DIR/manifest.json and every valid record under DIR/runs (the study contract).

    Records are read with :func:`pymoo_sgr.study.store.iter_records`. Ok records become
    :attr:`StudyData.rows`; failed records count per cell only when the run has no ok record
    (a later successful retry supersedes them). Skipped files (corrupt, outside the grid)
    and records whose task key is not the manifest's are noted in ``notes``. By default
    (``verify``) every ok record's x is evaluated again and a record whose stored numbers
    it does not give is refused (:func:`pymoo_sgr.study.recheck.recheck_records`);
    ``verify=False`` takes the stored numbers as they are.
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
    ok_records: list[dict[str, Any]] = []
    for where, rec in _iter_raw_records(d):
        if rec["status"] == "failed":
            failed_runs.add((rec["task_key"], rec["setting_id"], rec["run"]))
            continue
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
        ok_records.append(rec)
    if verify:
        from pymoo_sgr.study.recheck import recheck_records

        recheck_records(manifest, ok_records, StudyAnalysisError)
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
