"""A study's runs against the original implementation's own runs (``study compare``).

For every paper task of a study, the best design of each of its runs is pooled with the
original's stored runs of that task (:mod:`pymoo_sgr.study.original`) and the pool is
ranked by Rank Partitioning, the penalty added to IK as in the study's own analysis
(:func:`pymoo_sgr.study.analysis.rank_rows`). A run's pooled percentile is
100·(rank − 1)/(pool size − 1): 0 = best of the pool, 100 = worst. Per task, algorithm
and side (``study`` or ``original``): the number of runs, the median percentile, the share
of feasible runs and the share of the side's runs in the pooled top 15 %.

A paper task is recognised by its content (a task file identical to ``paper:1`` counts).
Settings are grouped by :func:`pymoo_sgr.algorithms.algorithm_label`: BBBC with the
original's big bang (setting 59) is compared as "BBBC (original noise)", beside the
textbook BBBC; both are set against the original's BBBC.
"""

from __future__ import annotations

import os
import statistics
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pymoo_sgr.algorithms.settings import algorithm_family
from pymoo_sgr.core._atomic import write_text_atomic
from pymoo_sgr.core._owned import record_written, refuse_unless_ours
from pymoo_sgr.plot.compare import comparison_boxplot
from pymoo_sgr.study.analysis import rank_rows, top_cut
from pymoo_sgr.study.data import StudyAnalysisError, StudyData, algorithm_order, load_study
from pymoo_sgr.study.markdown import fmt, markdown_table
from pymoo_sgr.study.original import (
    LABEL_NOTE,
    ORIGINAL_N_GEN,
    ORIGINAL_POP_SIZE,
    original_runs,
)
from pymoo_sgr.study.report import save_figure, write_csv
from pymoo_sgr.study.seeds import task_digest
from pymoo_sgr.task.paper import PAPER_TASK_IDS, paper_task

__all__ = ["COMPARISON_COLUMNS", "TOP_FRACTION", "ComparisonWarning", "OriginalComparison",
           "compare", "compare_runs", "paper_task_number"]

#: Columns of ``original_comparison.csv``.
COMPARISON_COLUMNS = ("task", "algorithm", "side", "runs", "median_percentile",
                      "feasible_share", "top15_share")
#: The pooled top set of ``top15_share``: runs with rank <= ⌈0.15 · pool size⌉.
TOP_FRACTION = 0.15
SIDES = ("study", "original")
FILES = ("original_comparison.csv", "original_comparison.md", "original_comparison.png")


class ComparisonWarning(UserWarning):
    """The study and the original's runs are not like for like (e.g. a different budget)."""


@dataclass
class OriginalComparison:
    """The pooled ranking of a study's runs with the original's.

    tasks: (task key, paper task number, task name) of each compared task; pooled: one dict
    per pooled run (task, side, label, algorithm, rank, total, percentile, feasible, in_top,
    and the run's other fields: setting_id and run for the study, index for the original);
    rows: the summary (:data:`COMPARISON_COLUMNS`); warnings and notes: sentences for the
    reader; report: the Markdown file :func:`compare` wrote (None from :func:`compare_runs`).
    """

    tasks: list[tuple[str, int, str]]
    pooled: list[dict[str, Any]]
    rows: list[dict[str, Any]]
    warnings: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    report: Path | None = None

    @property
    def labels(self) -> list[str]:
        """The compared algorithms, GA, PSO, DE, BBBC first."""
        return algorithm_order(r["label"] for r in self.pooled)

    def family(self, label: str) -> str:
        """The algorithm a compared label belongs to ("BBBC (original noise)" -> "BBBC"):
        the original's runs of it are what the label is compared with."""
        return algorithm_family(label)

    def row(self, task: str, label: str, side: str) -> dict[str, Any] | None:
        """The summary row of ``task``, algorithm ``label`` and ``side`` (None if absent)."""
        return next((r for r in self.rows if (r["task"], r["algorithm"], r["side"])
                     == (task, label, side)), None)


def paper_task_number(task: Mapping[str, Any]) -> int | None:
    """The paper task (1, 2, 3) whose content equals ``task`` (a ``task_to_dict`` dict, as
    in a study manifest), or None."""
    try:
        digest = task_digest(task)
    except (TypeError, ValueError):
        return None
    return next((k for k in PAPER_TASK_IDS if task_digest(paper_task(k)) == digest), None)


def _summary(task: str, pooled: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    out = []
    for label in algorithm_order(r["label"] for r in pooled):
        for side in SIDES:
            group = [r for r in pooled if r["label"] == label and r["side"] == side]
            if not group:
                continue
            out.append({
                "task": task, "algorithm": label, "side": side, "runs": len(group),
                "median_percentile": statistics.median(r["percentile"] for r in group),
                "feasible_share": sum(bool(r["feasible"]) for r in group) / len(group),
                "top15_share": sum(r["in_top"] for r in group) / len(group),
            })
    return out


def compare_runs(
    study_runs: Mapping[str, tuple[int, Sequence[Mapping[str, Any]]]],
    original: Mapping[int, Sequence[Mapping[str, Any]]] | None = None,
    names: Mapping[str, str] | None = None,
) -> OriginalComparison:
    """Pool and rank the study's runs with the original's, per paper task.

    ``study_runs``: task key -> (paper task number, runs); a run is a mapping with
    ``label`` (the algorithm as compared), ``algorithm``, IK, LtS, UND, LoS, LEN (IK before
    the penalty), ``penalty`` and ``feasible``; its other fields are kept in ``pooled``.
    ``original``: paper task number -> the original's runs (rows of
    :func:`~pymoo_sgr.study.original.original_runs`, the default). ``names``: task key ->
    name for the output.
    """
    tasks, pooled_all, rows = [], [], []
    for key, (number, runs) in study_runs.items():
        if not runs:
            continue
        theirs = original_runs(number) if original is None else list(original[number])
        pool = [{**r, "side": "study"} for r in runs] + [
            {**r, "side": "original", "label": r["algorithm"]} for r in theirs]
        rank, _ = rank_rows(pool)
        total = len(pool)
        cut = top_cut(total, TOP_FRACTION)
        pooled = []
        for r, k in zip(pool, rank, strict=True):
            pct = 0.0 if total == 1 else 100.0 * (int(k) - 1) / (total - 1)
            pooled.append({**r, "task": key, "rank": int(k), "total": total,
                           "percentile": pct, "in_top": int(k) <= cut})
        tasks.append((key, number, (names or {}).get(key, key)))
        pooled_all += pooled
        rows += _summary(key, pooled)
    return OriginalComparison(tasks, pooled_all, rows, notes=[LABEL_NOTE])


def _study_runs(data: StudyData) -> tuple[dict[str, tuple[int, list[dict[str, Any]]]], list[str]]:
    entries = {t.get("key"): t for t in data.manifest.get("tasks", []) if isinstance(t, Mapping)}
    out, skipped = {}, []
    for t in data.tasks:
        entry = entries.get(t["key"], {})
        number = paper_task_number(entry.get("task")) if isinstance(entry.get("task"),
                                                                     Mapping) else None
        if number is None:
            skipped.append(t["key"])
            continue
        runs = [{**r, "label": r["algorithm"]}  # the study's rows carry the label
                for r in data.rows_of(t["key"])]
        out[t["key"]] = (number, runs)
    return out, skipped


def _pair(a: Mapping[str, Any] | None, b: Mapping[str, Any] | None, col: str,
          show: Callable[[Any], str]) -> str:
    """``"a / b"`` of one column of two summary rows (– for a missing row)."""
    return " / ".join("–" if r is None else show(r[col]) for r in (a, b))


def _share(v: float) -> str:
    return f"{100 * v:.0f} %"


def _markdown(cmp: OriginalComparison, directory: Path, figure: str | None) -> str:
    from pymoo_sgr import __version__

    out = [f"# {directory.resolve().name}: the study against the original's stored runs", "",
           f"Generated by pymoo_sgr {__version__} from `{directory}`. For each paper task, "
           "the best design of every run of this study is pooled with the original "
           f"implementation's stored runs of the task (N = {ORIGINAL_POP_SIZE}, "
           f"G = {ORIGINAL_N_GEN}) and the pool is ranked by Rank Partitioning (penalty "
           "added to IK). Percentile = 100·(rank − 1)/(pool size − 1): 0 = best of the pool, "
           f"100 = worst. Top 15 %: runs with rank ≤ ⌈{TOP_FRACTION:g} · pool size⌉. "
           "Table: [original_comparison.csv](original_comparison.csv).", ""]
    out += [f"* **Warning:** {w}" for w in cmp.warnings]
    out += [f"* Note: {n}" for n in cmp.notes] + [""]
    for key, number, name in cmp.tasks:
        pool = [r for r in cmp.pooled if r["task"] == key]
        n_study = sum(r["side"] == "study" for r in pool)
        best = min(pool, key=lambda r: r["rank"])
        who = (f"this study's {best['label']} (setting {best.get('setting_id')}, run "
               f"{best.get('run')})" if best["side"] == "study" else
               f"the original's {best['label']} (stored run {best.get('index')})")
        paper = "" if key == f"paper:{number}" else f", the paper's task {number}"
        out += [f"## Task `{key}` ({name}{paper})", "",
                f"{n_study} runs of this study + {len(pool) - n_study} of the original = "
                f"{len(pool)} pooled. Best of the pool: {who}.", ""]
        table = []
        for label in cmp.labels:
            mine = cmp.row(key, label, "study")
            theirs = cmp.row(key, cmp.family(label), "original")
            if mine is None and theirs is None:
                continue

            table.append([label, _pair(mine, theirs, "runs", str),
                          _pair(mine, theirs, "median_percentile", lambda v: f"{v:.1f}"),
                          _pair(mine, theirs, "feasible_share", _share),
                          _pair(mine, theirs, "top15_share", _share)])
        out += [markdown_table(["algorithm", "runs (study / original)",
                                "median percentile (study / original)",
                                "feasible (study / original)",
                                "in the pooled top 15 % (study / original)"], table), ""]
    if figure:
        out += [f"![pooled percentiles per algorithm, this study beside the original]({figure})",
                ""]
    return "\n".join(out) + "\n"


def compare(directory: str | os.PathLike[str], out: str | os.PathLike[str] | None = None,
            *, overwrite: bool = False, verify: bool = True) -> OriginalComparison:
    """Compare the study in ``directory`` with the original's stored runs; writes
    ``original_comparison.csv``, ``.md`` and ``.png`` into ``out`` (default DIR/report)
    and returns the comparison (``report``: the path of the ``.md``).

    A file of those names that the package did not write there is not replaced unless
    ``overwrite`` (the command refuses before any work). Every record's x is evaluated
    again first (``verify``, see :func:`~pymoo_sgr.study.data.load_study`).

    Warns (:class:`ComparisonWarning`, also listed in the result and the Markdown) when the
    study's N or G differ from the original's 500 / 350 or some tasks are not paper tasks.

    Raises:
        StudyAnalysisError: the study has no paper task or no finished run of one.
    """
    data = load_study(directory, verify=verify)
    default = data.directory / "report"
    dest = default if out is None else Path(out)
    if dest.is_dir():
        refuse_unless_ours(dest, FILES, overwrite=overwrite, option="--out",
                           legacy=dest.resolve() == default.resolve())
    runs, skipped = _study_runs(data)
    if not runs:
        raise StudyAnalysisError(
            f"{directory}: no paper task in this study (the original's stored runs exist for "
            f"paper:1..paper:3 only; tasks here: {data.task_keys})")
    if not any(r for _, r in runs.values()):
        raise StudyAnalysisError(f"{directory}: no finished run of a paper task yet")
    cmp = compare_runs(runs, names={t["key"]: t["name"] for t in data.tasks})
    m = data.manifest
    if (m.get("pop_size"), m.get("n_gen")) != (ORIGINAL_POP_SIZE, ORIGINAL_N_GEN):
        cmp.warnings.append(
            f"this study ran N = {fmt(m.get('pop_size'))}, G = {fmt(m.get('n_gen'))}; the "
            f"original's runs had N = {ORIGINAL_POP_SIZE}, G = {ORIGINAL_N_GEN}, so the two "
            "sides did not have the same budget")
    if skipped:
        cmp.warnings.append(f"not compared (not a paper task): {', '.join(skipped)}")
    if data.runs_expected is not None:
        expected = data.runs_expected * len(data.settings) * len(runs)
        done = sum(len(r) for _, r in runs.values())
        if done < expected:
            cmp.notes.append(f"partial study: {done} of {expected} runs of the compared tasks "
                             "are finished")
    for w in cmp.warnings:
        warnings.warn(w, ComparisonWarning, stacklevel=2)
    dest.mkdir(parents=True, exist_ok=True)
    write_csv(dest / FILES[0], COMPARISON_COLUMNS, cmp.rows)
    fig = comparison_boxplot(cmp.pooled, [(k, f"{k} ({name})") for k, _, name in cmp.tasks],
                             cmp.labels)
    save_figure(fig, dest / FILES[2])
    cmp.report = write_text_atomic(dest / FILES[1], _markdown(cmp, data.directory, FILES[2]))
    record_written(dest, FILES)
    return cmp
