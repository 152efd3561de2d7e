"""Analyse a study: global ranks, best designs, top shares, Friedman per task.

Every run's best design is ranked against all runs of the same task by Rank Partitioning
(1 = best of the task). Designs whose Rank Partitioning sort keys are identical (the binned
keys and the exact f1' = IK + penalty and LEN, see
:meth:`~pymoo_sgr.survival.rank_partitioning.RankingSpec.keys`) are ties and share the
smallest rank of their group ("1224" competition ranking); ``order`` keeps the unique
1-based position in the Rank Partitioning order (ties by record order: setting, run).

The input is a :class:`~pymoo_sgr.study.data.StudyData` (:func:`~pymoo_sgr.study.data.load_study`);
tables are lists of dicts (no pandas). :func:`pymoo_sgr.study.report.analyze` writes them
as the report folder.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from pymoo_sgr.study.data import OBJECTIVE_COLUMNS, StudyAnalysisError, StudyData, algorithm_order
from pymoo_sgr.study.stats import (
    FriedmanResult,
    PairwiseTable,
    bonferroni_dunn,
    critical_difference,
    friedman,
)
from pymoo_sgr.survival.rank_partitioning import rank_partitioning, ranking_spec

__all__ = [
    "TaskFriedman",
    "best_designs",
    "by_task",
    "competition_ranks",
    "friedman_per_task",
    "global_ranks",
    "rank_rows",
    "top_cut",
    "top_share",
]


# ----------------------------------------------------------------------------- ranking


def competition_ranks(keys: np.ndarray, order: np.ndarray) -> np.ndarray:
    """1-based rank per row: rows with identical keys share the smallest rank (1224)."""
    rank = np.empty(order.size, dtype=np.int64)
    for pos, idx in enumerate(order):
        if pos > 0 and np.array_equal(keys[idx], keys[order[pos - 1]]):
            rank[idx] = rank[order[pos - 1]]
        else:
            rank[idx] = pos + 1
    return rank


def rank_rows(
    rows: Sequence[Mapping[str, Any]],
    priority: Sequence[str | int] | None = None,
    bins: Mapping[str | int, float | None] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(rank, position) of each row ranked together by Rank Partitioning, with the
    penalty added to IK as the ranking does (rows: mappings with IK, LtS, UND, LoS, LEN
    and penalty). rank: 1 = best, identical sort keys share the smallest rank; position:
    the unique 1-based place in the Rank Partitioning order."""
    F = np.array([[r[c] for c in OBJECTIVE_COLUMNS] for r in rows], dtype=float)
    F = F.reshape(len(rows), len(OBJECTIVE_COLUMNS))
    pen = np.array([r["penalty"] for r in rows], dtype=float)
    order = rank_partitioning(F, penalty=pen, priority=priority, bins=bins)
    rank = competition_ranks(ranking_spec(priority, bins).keys(F, pen), order)
    position = np.empty(order.size, dtype=np.int64)
    position[order] = np.arange(1, order.size + 1)
    return rank, position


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
    out: list[dict[str, Any]] = []
    for t in data.tasks:
        rows = data.rows_of(t["key"])
        if not rows:
            continue
        rank, position = rank_rows(rows, priority, bins)
        for n, r in enumerate(rows):
            out.append({**r, "rank": int(rank[n]), "total": len(rows),
                        "order": int(position[n])})
    return out


def by_task(ranks: Sequence[Mapping[str, Any]]) -> dict[str, list[Mapping[str, Any]]]:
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
    task; several algorithms are marked only when their designs tie exactly), and how far
    its design misses: max_tip_cm, max_approach_deg (the largest over the targets) and
    missed_targets (how many are missed by more than 0.5 cm or 5°).
    """
    ranks = global_ranks(data) if ranks is None else ranks
    groups = by_task(ranks)
    out = []
    reach = _Reach(data)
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
                **reach(t["key"], best.get("x")),
            })
    return out


class _Reach:
    """How far a run's design misses its targets (its x decoded on the manifest's task):
    the largest tip distance (cm) and approach error (degrees) over the targets and the
    targets missed by more than the default tolerances (``Design.missed_targets``)."""

    def __init__(self, data: StudyData) -> None:
        self.data = data
        self.problems: dict[str, Any] = {}

    def __call__(self, task_key: str, x: Any) -> dict[str, Any]:
        from pymoo_sgr.problem import SGRProblem
        from pymoo_sgr.task.schema import task_from_dict

        if x is None:
            return {"max_tip_cm": None, "max_approach_deg": None, "missed_targets": None}
        if task_key not in self.problems:
            entry = next(t for t in self.data.manifest["tasks"] if t["key"] == task_key)
            self.problems[task_key] = SGRProblem(task_from_dict(entry["task"]))
        design = self.problems[task_key].decode(np.asarray(x, dtype=float))
        return {"max_tip_cm": max(c.tip_distance for c in design.configurations),
                "max_approach_deg": max(c.approach_error for c in design.configurations),
                "missed_targets": len(design.missed_targets())}


def top_cut(total: int, fraction: float) -> int:
    """The largest rank of the top ``fraction`` of ``total`` ranked runs: ⌈fraction·total⌉
    (at least 1); runs tied at that rank all belong to the top."""
    return max(1, math.ceil(fraction * total - 1e-9))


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
    groups = by_task(ranks)
    out = []
    for t in data.tasks:
        rows = groups.get(t["key"], [])
        if not rows:
            continue
        total = len(rows)
        cut = top_cut(total, fraction)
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
    groups = by_task(ranks)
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
