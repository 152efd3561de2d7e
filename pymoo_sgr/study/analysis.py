"""Analyse a study directory: global ranks, best designs, Friedman, shares.

Every run's best design is ranked against all runs of the same task by Rank Partitioning
(1 = best of the task). Designs whose Rank Partitioning sort keys are identical (the binned
keys and the exact f1' = IK + penalty and LEN, see
:meth:`~pymoo_sgr.survival.rank_partitioning.RankingSpec.keys`) are ties and share the
smallest rank of their group ("1224" competition ranking); ``order`` keeps the unique
1-based position in the Rank Partitioning order (ties by record order: setting, run).

Tables are lists of dicts (no pandas). :func:`analyze` writes the report folder.
"""

from __future__ import annotations

import csv
import io
import math
import os
import re
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from pymoo_sgr.errors import SGRError
from pymoo_sgr.export._atomic import write_text_atomic
from pymoo_sgr.study import store
from pymoo_sgr.study.stats import (
    FriedmanResult,
    PairwiseTable,
    bonferroni_dunn,
    critical_difference,
    friedman,
)
from pymoo_sgr.survival.rank_partitioning import rank_partitioning, ranking_spec

__all__ = [
    "OBJECTIVE_COLUMNS",
    "StudyAnalysisError",
    "StudyData",
    "TaskFriedman",
    "algorithm_order",
    "analyze",
    "best_designs",
    "friedman_per_task",
    "global_ranks",
    "load_study",
    "top_share",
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
    for rec in store.iter_records(directory, include_failed=True, invalid=StudyAnalysisError):
        where = (f"record {rec.get('task_slug')}/s{rec.get('setting_id')}/"
                 f"r{rec.get('run')}")
        yield where, rec


def _row(where: str, rec: Mapping[str, Any]) -> dict[str, Any]:
    """The table row of an ok record (checked by :func:`store.iter_records` against the
    manifest: :class:`pymoo_sgr.study.checks.RecordCheck`); null numbers are NaN."""
    def num(v: Any) -> float:
        return math.nan if v is None else float(v)

    row: dict[str, Any] = {k: rec[k] for k in ("task_key", "setting_id", "algorithm",
                                                "setting_name", "run")}
    for name, v in zip(OBJECTIVE_COLUMNS, rec["F"], strict=True):
        row[name] = num(v)
    row["penalty"] = num(rec["penalty"])
    row["feasible"] = rec["feasible"]
    row["wall_time"] = num(rec.get("wall_time"))
    return row


def _manifest_lists(
    directory: Path, manifest: Mapping[str, Any]
) -> tuple[list[dict[str, Any]], list[dict[str, Any]], int | None]:
    """The tasks and settings of a manifest checked by :func:`store.read_manifest`."""
    tasks = [{"key": t["key"], "slug": t["slug"], "name": t["name"], "position": n}
             for n, t in enumerate(manifest["tasks"], 1)]
    settings = [{"id": s["id"], "algorithm": s["algorithm"], "name": s["name"]}
                for s in manifest["settings"]]
    return tasks, settings, manifest["runs"]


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


# ----------------------------------------------------------------------------- ranking


def _competition_ranks(keys: np.ndarray, order: np.ndarray) -> np.ndarray:
    """1-based rank per row: rows with identical keys share the smallest rank (1224)."""
    rank = np.empty(order.size, dtype=np.int64)
    for pos, idx in enumerate(order):
        if pos > 0 and np.array_equal(keys[idx], keys[order[pos - 1]]):
            rank[idx] = rank[order[pos - 1]]
        else:
            rank[idx] = pos + 1
    return rank


def global_ranks(
    data: StudyData,
    priority: Sequence[str | int] | None = None,
    bins: Mapping[str | int, float | None] | None = None,
) -> list[dict[str, Any]]:
    """Every ok row with its global Rank Partitioning rank within its task.

    Adds ``rank`` (1 = best of the task; ties share the smallest rank), ``total`` (ranked
    runs of the task) and ``order`` (unique 1-based position in the Rank Partitioning order)
    to a copy of each row; same row order as ``data.rows``. ``priority``/``bins`` as in
    :func:`pymoo_sgr.rank_partitioning` (default: the paper's).
    """
    spec = ranking_spec(priority, bins)
    out: list[dict[str, Any]] = []
    for t in data.tasks:
        rows = data.rows_of(t["key"])
        if not rows:
            continue
        F = np.array([[r[c] for c in OBJECTIVE_COLUMNS] for r in rows], dtype=float)
        pen = np.array([r["penalty"] for r in rows], dtype=float)
        order = rank_partitioning(F, penalty=pen, priority=priority, bins=bins)
        rank = _competition_ranks(spec.keys(F, pen), order)
        position = np.empty(order.size, dtype=np.int64)
        position[order] = np.arange(1, order.size + 1)
        for n, r in enumerate(rows):
            out.append({**r, "rank": int(rank[n]), "total": len(rows),
                        "order": int(position[n])})
    return out


def _by_task(ranks: Sequence[Mapping[str, Any]]) -> dict[str, list[Mapping[str, Any]]]:
    groups: dict[str, list[Mapping[str, Any]]] = {}
    for r in ranks:
        groups.setdefault(r["task_key"], []).append(r)
    return groups


def best_designs(
    data: StudyData, ranks: Sequence[Mapping[str, Any]] | None = None
) -> list[dict[str, Any]]:
    """Per task, per algorithm: its best run (lowest global rank, then Rank Partitioning order).

    Columns: task_key, task_position, algorithm, setting_id, setting_name, run, IK (cm), LtS,
    UND (%), LoS, LEN (cm), penalty, feasible, rank, total, overall_best (rank 1 of the
    task; several algorithms are marked only when their designs tie exactly).
    """
    ranks = global_ranks(data) if ranks is None else ranks
    groups = _by_task(ranks)
    out = []
    for t in data.tasks:
        rows = groups.get(t["key"], [])
        for alg in algorithm_order(r["algorithm"] for r in rows):
            best = min((r for r in rows if r["algorithm"] == alg),
                       key=lambda r: (r["rank"], r["order"]))
            out.append({
                "task_key": t["key"], "task_position": t["position"], "algorithm": alg,
                "setting_id": best["setting_id"], "setting_name": best["setting_name"],
                "run": best["run"], **{c: best[c] for c in OBJECTIVE_COLUMNS},
                "penalty": best["penalty"], "feasible": best["feasible"],
                "rank": best["rank"], "total": best["total"],
                "overall_best": best["rank"] == 1,
            })
    return out


def top_share(
    data: StudyData, ranks: Sequence[Mapping[str, Any]] | None = None, fraction: float = 0.15
) -> list[dict[str, Any]]:
    """Each algorithm's share of the top ``fraction`` of each task's runs.

    The top set is every run with global rank <= n_top = ⌈fraction·total⌉ (so runs tied at
    the boundary all count). Columns: task_key, task_position, algorithm, n_runs,
    n_top_total (size of the top set), n_top (the algorithm's runs in it), share =
    n_top / n_top_total, run_share = n_runs / total, normalised = share / run_share (1 = as
    many as its number of runs predicts), in_top_rate = n_top / n_runs.
    """
    if isinstance(fraction, bool) or not isinstance(fraction, int | float) or not (
        0.0 < fraction <= 1.0
    ):
        raise StudyAnalysisError(f"fraction must be in (0, 1], got {fraction!r}")
    ranks = global_ranks(data) if ranks is None else ranks
    groups = _by_task(ranks)
    out = []
    for t in data.tasks:
        rows = groups.get(t["key"], [])
        if not rows:
            continue
        total = len(rows)
        cut = max(1, math.ceil(fraction * total - 1e-9))
        top = [r for r in rows if r["rank"] <= cut]
        for alg in algorithm_order(r["algorithm"] for r in rows):
            n_runs = sum(r["algorithm"] == alg for r in rows)
            n_top = sum(r["algorithm"] == alg for r in top)
            share = n_top / len(top)
            run_share = n_runs / total
            out.append({
                "task_key": t["key"], "task_position": t["position"], "algorithm": alg,
                "n_runs": n_runs, "n_top_total": len(top), "n_top": n_top, "share": share,
                "run_share": run_share, "normalised": share / run_share,
                "in_top_rate": n_top / n_runs,
            })
    return out


# ----------------------------------------------------------------------------- Friedman


@dataclass
class TaskFriedman:
    """Friedman's test of one task: treatments = settings, blocks = run indices.

    setting_ids/names/algorithms: the settings with at least one ok run in the task
    (ascending id); excluded_settings: study settings with none; blocks: run indices
    recorded for every one of those settings (the blocks used); dropped_blocks: run indices
    missing for some setting. ``result``/``pairwise``/``critical_difference`` are None and
    ``reason`` says why when there is not enough data.
    """

    task_key: str
    task_position: int
    task_name: str
    setting_ids: list[int]
    names: list[str]
    algorithms: list[str]
    excluded_settings: list[int]
    blocks: list[int]
    dropped_blocks: list[int]
    result: FriedmanResult | None = None
    pairwise: PairwiseTable | None = None
    critical_difference: float | None = None
    reason: str | None = None

    @property
    def ok(self) -> bool:
        return self.result is not None


def friedman_per_task(
    data: StudyData, ranks: Sequence[Mapping[str, Any]] | None = None, alpha: float = 0.05
) -> list[TaskFriedman]:
    """Friedman's test (tie-corrected, as scipy) and all-pairs Bonferroni–Dunn per task.

    The values are the global ranks of the task's runs (lower = better). Only run indices
    that every setting of the task has recorded are used as blocks.
    """
    ranks = global_ranks(data) if ranks is None else ranks
    groups = _by_task(ranks)
    info = {s["id"]: s for s in data.settings}
    out = []
    for t in data.tasks:
        rows = groups.get(t["key"], [])
        value = {(r["setting_id"], r["run"]): float(r["rank"]) for r in rows}
        sids = sorted({r["setting_id"] for r in rows})
        runs = sorted({r["run"] for r in rows})
        used = [run for run in runs if all((s, run) in value for s in sids)]
        tf = TaskFriedman(
            task_key=t["key"], task_position=t["position"], task_name=t["name"],
            setting_ids=sids, names=[info[s]["name"] for s in sids],
            algorithms=[info[s]["algorithm"] for s in sids],
            excluded_settings=[s["id"] for s in data.settings if s["id"] not in set(sids)],
            blocks=used, dropped_blocks=[run for run in runs if run not in set(used)],
        )
        if len(sids) < 2:
            tf.reason = (f"not enough data: {len(sids)} setting(s) with runs in this task, "
                         "Friedman's test needs at least 2")
        elif len(used) < 2:
            tf.reason = (f"not enough data: {len(used)} complete block(s) (run indices recorded "
                         f"for all {len(sids)} settings), Friedman's test needs at least 2")
        else:
            values = np.array([[value[(s, run)] for s in sids] for run in used])
            tf.result = friedman(values, lower_is_better=True)
            tf.pairwise = bonferroni_dunn(tf.result.mean_ranks, len(used), alpha)
            tf.critical_difference = critical_difference(len(sids), len(used), alpha)
        out.append(tf)
    return out


# ----------------------------------------------------------------------------- writing


def _cell(v: Any) -> str:
    if isinstance(v, bool):
        return "Y" if v else "N"
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)
    return str(v)


def write_csv(path: Path, columns: Sequence[str], rows: Iterable[Mapping[str, Any]]) -> Path:
    """Write ``rows`` (dicts) as CSV, atomically, with the usual file mode (0o666 & ~umask);
    booleans as Y/N, floats in full precision."""
    buf = io.StringIO(newline="")
    w = csv.writer(buf)
    w.writerow(columns)
    for r in rows:
        w.writerow([_cell(r.get(c)) for c in columns])
    return write_text_atomic(path, buf.getvalue())


RANK_COLUMNS = ("task_key", "task_position", "setting_id", "algorithm", "setting_name", "run",
                *OBJECTIVE_COLUMNS, "penalty", "feasible", "rank", "total", "order",
                "wall_time")
BEST_COLUMNS = ("task_key", "task_position", "algorithm", "setting_id", "setting_name", "run",
                *OBJECTIVE_COLUMNS, "penalty", "feasible", "rank", "total", "overall_best")
SHARE_COLUMNS = ("task_key", "task_position", "algorithm", "n_runs", "n_top_total", "n_top",
                 "share", "run_share", "normalised", "in_top_rate")
PAIR_COLUMNS = ("setting_i", "setting_j", "name_i", "name_j", "mean_rank_i", "mean_rank_j",
                "z", "p", "p_adjusted", "significant")
FRIEDMAN_COLUMNS = ("task_key", "task_position", "k", "n_blocks", "n_blocks_dropped",
                    "statistic", "dof", "p_value", "iman_davenport", "iman_davenport_p",
                    "critical_difference", "n_pairs", "n_significant", "note")
COUNT_COLUMNS = ("task_key", "task_position", "setting_id", "algorithm", "setting_name", "ok",
                 "failed", "expected", "missing")


def pair_rows(tf: TaskFriedman) -> Iterator[dict[str, Any]]:
    """The rows of a task's friedman_bonferroni_dunn CSV (settings by id)."""
    if tf.pairwise is None:
        return
    for r in tf.pairwise.rows():
        i, j = int(r["i"]), int(r["j"])
        yield {"setting_i": tf.setting_ids[i], "setting_j": tf.setting_ids[j],
               "name_i": tf.names[i], "name_j": tf.names[j],
               **{c: r[c] for c in PAIR_COLUMNS[4:]}}


def _friedman_row(tf: TaskFriedman) -> dict[str, Any]:
    row: dict[str, Any] = {"task_key": tf.task_key, "task_position": tf.task_position,
                           "k": len(tf.setting_ids), "n_blocks": len(tf.blocks),
                           "n_blocks_dropped": len(tf.dropped_blocks), "note": tf.reason or ""}
    if tf.result is not None and tf.pairwise is not None:
        row.update(statistic=tf.result.statistic, dof=tf.result.dof, p_value=tf.result.p_value,
                   iman_davenport=tf.result.iman_davenport,
                   iman_davenport_p=tf.result.iman_davenport_p,
                   critical_difference=tf.critical_difference, n_pairs=len(tf.pairwise),
                   n_significant=int(tf.pairwise.significant.sum()))
    return row


def _save(fig: Any, path: Path) -> Path:
    fig.savefig(path, dpi=110)
    return path


#: Names of the files :func:`analyze` writes (a re-analysis removes the ones it did not
#: write this time; any other file in the report folder is left alone).
REPORT_FILES = re.compile(
    r"^(report\.md|ranks\.csv|best_designs\.csv|top_share\.csv|counts\.csv|friedman\.csv"
    r"|friedman_bonferroni_dunn_task\d+\.csv"
    r"|(rank_by_algorithm|rank_by_setting|cd)_task\d+\.png)$")


def _remove_stale(dest: Path, written: set[str]) -> list[Path]:
    """Delete the report files (:data:`REPORT_FILES`) in ``dest`` not in ``written``."""
    removed = []
    for p in sorted(dest.iterdir()):
        if p.name not in written and REPORT_FILES.match(p.name) and p.is_file():
            p.unlink()
            removed.append(p)
    return removed


def analyze(
    directory: str | os.PathLike[str],
    out: str | os.PathLike[str] | None = None,
    *,
    alpha: float = 0.05,
    fraction: float = 0.15,
) -> Path:
    """Analyse a (possibly partial) study and write its report; returns the report.md path.

    Writes into ``out`` (default DIR/report/): report.md, ranks.csv, best_designs.csv,
    top_share.csv, counts.csv, friedman.csv, friedman_bonferroni_dunn_task<k>.csv per task
    with enough data (k = 1-based task position in the manifest) and PNG figures
    (rank_by_algorithm_task<k>.png, rank_by_setting_task<k>.png, cd_task<k>.png). Files
    of those names that this analysis did not write (left by an earlier one) are deleted,
    so the folder holds exactly this report; other files in it are kept.
    """
    from pymoo_sgr.plot.study import (
        critical_difference_diagram,
        rank_boxplot_by_algorithm,
        rank_boxplot_by_setting,
    )
    from pymoo_sgr.study.report import render_report

    data = load_study(directory)
    dest = data.directory / "report" if out is None else Path(out)
    dest.mkdir(parents=True, exist_ok=True)
    ranks = global_ranks(data)
    best = best_designs(data, ranks)
    shares = top_share(data, ranks, fraction)
    tests = friedman_per_task(data, ranks, alpha)

    files: dict[str, str] = {}
    for name, cols, rows in (
        ("ranks.csv", RANK_COLUMNS,
         [{**r, "task_position": data.task(r["task_key"])["position"]} for r in ranks]),
        ("best_designs.csv", BEST_COLUMNS, best),
        ("top_share.csv", SHARE_COLUMNS, shares),
        ("counts.csv", COUNT_COLUMNS, data.counts()),
        ("friedman.csv", FRIEDMAN_COLUMNS, [_friedman_row(tf) for tf in tests]),
    ):
        write_csv(dest / name, cols, rows)
        files[name] = name
    figures: dict[int, dict[str, str]] = {}
    groups = _by_task(ranks)
    for tf in tests:
        k = tf.task_position
        figs: dict[str, str] = {}
        if groups.get(tf.task_key):
            title = f"task {k}: {tf.task_name}"
            for kind, fn in (("rank_by_algorithm", rank_boxplot_by_algorithm),
                             ("rank_by_setting", rank_boxplot_by_setting)):
                fname = f"{kind}_task{k}.png"
                _save(fn(ranks, tf.task_key, title=title), dest / fname)
                figs[kind] = fname
        if tf.ok and tf.result is not None and tf.critical_difference is not None:
            pname = f"friedman_bonferroni_dunn_task{k}.csv"
            write_csv(dest / pname, PAIR_COLUMNS, pair_rows(tf))
            files[pname] = pname
            labels = [f"{s} {n}" for s, n in zip(tf.setting_ids, tf.names, strict=True)]
            fig = critical_difference_diagram(
                tf.result.mean_ranks, labels, tf.critical_difference,
                algorithms=tf.algorithms,
                title=f"task {k}: mean ranks over {len(tf.blocks)} runs, "
                      f"Bonferroni–Dunn α = {alpha:g}",
            )
            _save(fig, dest / f"cd_task{k}.png")
            figs["cd"] = f"cd_task{k}.png"
        figures[k] = figs
    text = render_report(data=data, ranks=ranks, best=best, shares=shares, tests=tests,
                         figures=figures, files=files, alpha=alpha, fraction=fraction)
    report = write_text_atomic(dest / "report.md", text)
    written = {report.name, *files.values(), *(f for figs in figures.values()
                                                for f in figs.values())}
    _remove_stale(dest, written)
    return report
