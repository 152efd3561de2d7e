"""Write a study's report folder: CSV tables, figures and report.md (:func:`analyze`).

The tables come from :mod:`pymoo_sgr.study.analysis`, the figures from
:mod:`pymoo_sgr.plot.study`, the Markdown text from :mod:`pymoo_sgr.study.markdown`.
Per-task files are named by the task's slug (its folder under ``runs/``), e.g.
``cd_paper-3.png`` for ``paper:3``.
"""

from __future__ import annotations

import csv
import io
import os
import re
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from pymoo_sgr.core._atomic import write_text_atomic
from pymoo_sgr.core._owned import record_written, refuse_unless_ours
from pymoo_sgr.core.output_text import csv_cell
from pymoo_sgr.plot.save import save_figure as plot_save_figure
from pymoo_sgr.plot.study import (
    critical_difference_diagram,
    rank_boxplot_by_algorithm,
    rank_boxplot_by_setting,
)
from pymoo_sgr.study.analysis import (
    TaskFriedman,
    best_designs,
    by_task,
    friedman_per_task,
    global_ranks,
    top_share,
)
from pymoo_sgr.study.data import OBJECTIVE_COLUMNS, load_study
from pymoo_sgr.study.markdown import render_report

__all__ = ["REPORT_FILES", "analyze", "pair_rows", "save_figure", "write_csv"]


def _cell(v: Any) -> str:
    if isinstance(v, bool):
        return "Y" if v else "N"
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return csv_cell(v)  # user text (a task's or setting's name): no formula, one cell
    return str(v)


def write_csv(path: Path, columns: Sequence[str], rows: Iterable[Mapping[str, Any]]) -> Path:
    """Write ``rows`` (dicts) as CSV, atomically, with the usual file mode (0o666 & ~umask);
    booleans as Y/N, floats in full precision, text made safe for a spreadsheet
    (:func:`pymoo_sgr.core.output_text.csv_cell`)."""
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
                *OBJECTIVE_COLUMNS, "penalty", "feasible", "rank", "total", "overall_best",
                "max_tip_cm", "max_approach_deg", "missed_targets")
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


def save_figure(fig: Any, path: Path) -> Path:
    """Save a figure as the report does (PNG at 110 dpi, as drawn); returns ``path``."""
    return plot_save_figure(fig, path, dpi=110, tight=False)


#: Names of the files :func:`analyze` writes (a re-analysis removes the ones it did not
#: write this time; any other file in the report folder is left alone).
REPORT_FILES = re.compile(
    r"^(report\.md|ranks\.csv|best_designs\.csv|top_share\.csv|counts\.csv|friedman\.csv"
    r"|friedman_bonferroni_dunn_[A-Za-z0-9][A-Za-z0-9._-]*\.csv"
    r"|(rank_by_algorithm|rank_by_setting|cd)_[A-Za-z0-9][A-Za-z0-9._-]*\.png)$")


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
    overwrite: bool = False,
    verify: bool = True,
) -> Path:
    """Analyse a (possibly partial) study and write its report; returns the report.md path.

    Writes into ``out`` (default DIR/report/): report.md, ranks.csv, best_designs.csv,
    top_share.csv, counts.csv, friedman.csv, friedman_bonferroni_dunn_<slug>.csv per task
    with enough data (slug = the task's folder under ``runs/``, e.g. ``paper-3``) and PNG
    figures (rank_by_algorithm_<slug>.png, rank_by_setting_<slug>.png, cd_<slug>.png). Files
    of those names that this analysis did not write (left by an earlier one) are deleted,
    so the folder holds exactly this report; other files in it are kept. A file of those
    names that the package did not write there (a ``report.md`` of your own, or a report
    file edited since) is not replaced: the analysis refuses before any work unless
    ``overwrite`` (see :mod:`pymoo_sgr.core._owned`). Every record's x is evaluated again first
    (``verify``, see :func:`~pymoo_sgr.study.data.load_study`).
    """
    data = load_study(directory, verify=verify)
    default = data.directory / "report"
    dest = default if out is None else Path(out)
    if dest.is_dir():
        refuse_unless_ours(dest, [p.name for p in dest.iterdir() if REPORT_FILES.match(p.name)],
                           overwrite=overwrite, option="--out",
                           legacy=dest.resolve() == default.resolve())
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
    figures: dict[str, dict[str, str]] = {}
    groups = by_task(ranks)
    for tf in tests:
        slug = data.task(tf.task_key)["slug"]
        figs: dict[str, str] = {}
        if groups.get(tf.task_key):
            title = f"{tf.task_key}: {tf.task_name}"
            for kind, fn in (("rank_by_algorithm", rank_boxplot_by_algorithm),
                             ("rank_by_setting", rank_boxplot_by_setting)):
                fname = f"{kind}_{slug}.png"
                save_figure(fn(ranks, tf.task_key, title=title), dest / fname)
                figs[kind] = fname
        if tf.ok and tf.result is not None and tf.critical_difference is not None:
            pname = f"friedman_bonferroni_dunn_{slug}.csv"
            write_csv(dest / pname, PAIR_COLUMNS, pair_rows(tf))
            files[pname] = pname
            figs["pairs"] = pname
            labels = [f"{s} {n}" for s, n in zip(tf.setting_ids, tf.names, strict=True)]
            fig = critical_difference_diagram(
                tf.result.mean_ranks, labels, tf.critical_difference,
                algorithms=tf.algorithms,
                title=f"{tf.task_key}: mean ranks over {len(tf.blocks)} runs, "
                      f"Bonferroni–Dunn α = {alpha:g}",
            )
            save_figure(fig, dest / f"cd_{slug}.png")
            figs["cd"] = f"cd_{slug}.png"
        figures[tf.task_key] = figs
    text = render_report(data=data, ranks=ranks, best=best, shares=shares, tests=tests,
                         figures=figures, files=files, alpha=alpha, fraction=fraction)
    report = write_text_atomic(dest / "report.md", text)
    written = {report.name, *files.values(), *(f for figs in figures.values()
                                                for f in figs.values())}
    removed = _remove_stale(dest, written)
    record_written(dest, sorted(written), removed=[p.name for p in removed])
    return report
