"""The numbers of the replication page (docs/replication.md), computed from its runs.

:func:`compute` turns the runs of docs/replication/runs.csv (as
``replication.load_runs`` reads them), the export's study.json and the paper's table into
the text of every placeholder of tests/tools/replication_template.md. This module makes
the run facts (commands, seeds, wall time, the time table), the pooled comparison with the
original's stored runs, the study's own analysis (global ranks, Friedman, Bonferroni–Dunn)
and the best designs beside the paper's table; the paper's claims come from
tests/tools/replication_claims.py and the shared constants and formats from
tests/tools/replication_format.py.
"""

from __future__ import annotations

import statistics
from collections.abc import Mapping, Sequence
from datetime import datetime
from typing import Any

from tests.tools.replication_claims import claims
from tests.tools.replication_format import (
    ALPHA,
    BBBC_ORIGINAL,
    FRACTION,
    _f,
    _n,
    _pct,
    _table,
    better_pair,
    study_data,
)


def compute(rows: list[dict[str, Any]], meta: Mapping[str, Any],
            paper: Mapping[str, Any]) -> dict[str, str]:
    """Every value the template needs, as text."""
    studies = meta["studies"]
    main = next(s for s in studies if BBBC_ORIGINAL not in s["settings"])
    extra = next(s for s in studies if BBBC_ORIGINAL in s["settings"])
    paper_rows = [r for r in rows if r["setting_id"] != BBBC_ORIGINAL]
    extra_rows = [r for r in rows if r["setting_id"] == BBBC_ORIGINAL]
    tasks = sorted({r["task_key"] for r in rows})
    n_main, n_extra = len(paper_rows), len(extra_rows)
    complete = n_main == main["expected"] and n_extra == extra["expected"]
    v = _facts(meta, main, extra, n_main, n_extra, complete)
    v["time_table"] = _time_table(tasks, paper_rows)
    cmp, comparison = _comparison(rows, tasks, n_main, complete, main["runs"], main["G"])
    v.update(comparison)
    v["_cmp"] = cmp  # type: ignore[assignment]
    data, ranks, best, shares, tests = _analysis(paper_rows, main["runs"])
    v["_data"], v["_ranks"], v["_tests"] = data, ranks, tests  # type: ignore[assignment]
    v.update(_best_designs(tasks, paper, paper_rows, extra_rows, best, cmp))
    v.update(claims(tasks, paper, meta, data, ranks, best, shares, tests))
    return v


def _facts(meta: Mapping[str, Any], main: Mapping[str, Any], extra: Mapping[str, Any],
           n_main: int, n_extra: int, complete: bool) -> dict[str, str]:
    """How the two studies were run: their size and status, commands, seeds, versions,
    machine and wall time."""
    v: dict[str, str] = {}
    v["n_main"], v["n_main_expected"] = _n(n_main), _n(main["expected"])
    v["n_extra"], v["n_extra_expected"] = _n(n_extra), _n(extra["expected"])
    v["status"] = ("complete: every run of both studies is here" if complete else
                   f"**partial**: {_n(n_main)} of {_n(main['expected'])} runs of the main "
                   f"study and {_n(n_extra)} of {_n(extra['expected'])} of setting 59 are "
                   "finished; every number below is of the runs there are")
    v["main_command"], v["extra_command"] = main["command"], extra["command"]
    v["runs"], v["N"], v["G"] = str(main["runs"]), str(main["N"]), str(main["G"])
    v["runs_per_task"] = _n(main["expected"] // len(main["tasks"]))
    v["root_seed"] = str(main["root_seed"])
    v["versions"] = ", ".join(f"{k} {x}" for k, x in main["versions"].items())
    v["machine"] = meta["machine"]
    wall = (datetime.fromisoformat(main["last_finished"]) -
            datetime.fromisoformat(main["created"])).total_seconds()
    v["main_wall"] = f"{int(wall // 3600)} h {int(wall % 3600 // 60):02d} min"
    v["main_created"] = main["created"]
    v["main_last"] = (f"its last record was written {main['last_finished']}" if complete
                      else f"its last record so far was written {main['last_finished']}")
    v["run_hours"] = _f((main["run_time_total_s"] + extra["run_time_total_s"]) / 3600)
    return v


def _time_table(tasks: Sequence[str], paper_rows: Sequence[Mapping[str, Any]]) -> str:
    """Run time per task: ours vs the original's (GA runs)."""
    from pymoo_sgr.study.original import original_runs

    time_rows = []
    for k in tasks:
        ours = [r["wall_time"] for r in paper_rows if r["task_key"] == k and
                r["algorithm"] == "GA"]
        theirs = [r["runtime_s"] for r in original_runs(int(k[-1])) if r["algorithm"] == "GA"]
        if ours:
            med, orig = statistics.median(ours), statistics.median(theirs)
            time_rows.append([f"`{k}`", _f(med), _f(orig, 0), _f(orig / med, 0)])
    return _table(["task", "GA run, this study (median s)",
                   "GA run, the original (median s)", "ratio"], time_rows)


def _comparison(rows: Sequence[Mapping[str, Any]], tasks: Sequence[str], n_main: int,
                complete: bool, runs: int, n_gen: int) -> tuple[Any, dict[str, str]]:
    """The pooled comparison with the original's stored runs: the comparison itself and
    its texts (tables, best of the pool, headline, the README line, the ordering, BBBC)."""
    from pymoo_sgr.study.compare import compare_runs
    from pymoo_sgr.task import paper_task

    v: dict[str, str] = {}
    cmp = compare_runs({k: (int(k[-1]), [r for r in rows if r["task_key"] == k])
                        for k in tasks}, names={k: paper_task(k).name for k in tasks})
    table = []
    for k in tasks:
        for label in cmp.labels:
            mine, theirs = cmp.row(k, label, "study"), cmp.row(k, cmp.family(label),
                                                               "original")
            if mine is None:
                continue
            table.append([f"`{k}`", label, f"{mine['runs']} / {theirs['runs']}",
                          better_pair(mine['median_percentile'],
                                      theirs['median_percentile']),
                          f"{_pct(mine['feasible_share'])} / {_pct(theirs['feasible_share'])}",
                          f"{_pct(mine['top15_share'])} / {_pct(theirs['top15_share'])}"])
    v["compare_table"] = _table(["task", "algorithm", "runs (ours / original)",
                                 "median pooled percentile (ours / original)",
                                 "feasible (ours / original)",
                                 "in the pooled top 15 % (ours / original)"], table)
    best_pool = []
    for k in tasks:
        pool = [r for r in cmp.pooled if r["task"] == k]
        b = min(pool, key=lambda r: r["rank"])
        who = (f"ours: {b['label']}, setting {b['setting_id']} run {b['run']}"
               if b["side"] == "study" else f"the original's {b['label']} (stored run "
                                            f"{b['index']})")
        ours_best = min((r for r in pool if r["side"] == "study"), key=lambda r: r["rank"])
        best_pool.append(f"`{k}`: rank 1 of {_n(len(pool))} is {who}" + (
            "" if b["side"] == "study" else
            f"; our best is rank {ours_best['rank']} ({ours_best['label']}, setting "
            f"{ours_best['setting_id']})"))
    v["best_of_pool"] = "\n".join(f"* {b}" for b in best_pool)
    head_rows = []
    for label in cmp.labels:
        cells = []
        for k in tasks:
            mine, theirs = cmp.row(k, label, "study"), cmp.row(k, cmp.family(label), "original")
            cells.append("–" if mine is None else better_pair(mine["median_percentile"],
                                                              theirs["median_percentile"]))
        head_rows.append([label, *cells])
    v["headline"] = _table(["algorithm", *(f"`{k}` (ours / original)" for k in tasks)],
                           head_rows)
    ga = [(cmp.row(k, "GA", "study"), cmp.row(k, "GA", "original")) for k in tasks]
    v["readme_line"] = (
        "**[Replication](docs/replication.md)**: the paper's 58 settings × 3 tasks rerun on "
        f"pymoo ({_n(n_main)} runs{'' if complete else ', partial'}: {runs} runs per setting "
        f"at G = {n_gen}) and ranked together "
        "with the original's 4 200 stored runs — GA's median pooled percentile "
        + ", ".join(f"{_f(a['median_percentile'])} vs {_f(b['median_percentile'])}"
                    for a, b in ga if a) + " (ours vs the original's, tasks 1–3; 0 = best).")
    same_order, bbbc_worst_orig, bbbc_worst_ours, bbbc_worst_noise = [], [], [], []
    orders: set[str] = set()
    for k in tasks:
        med = {(side, a): (cmp.row(k, a, side) or {}).get("median_percentile")
               for side in ("study", "original") for a in ("GA", "PSO", "DE", "BBBC")}
        ours = [med[("study", a)] for a in ("GA", "PSO", "DE")]
        theirs = [med[("original", a)] for a in ("GA", "PSO", "DE")]
        if None not in ours:
            mine_order = sorted(range(3), key=ours.__getitem__)
            same_order.append(mine_order == sorted(range(3), key=theirs.__getitem__))
            orders.add(" < ".join(("GA", "PSO", "DE")[i] for i in mine_order))
        if med[("study", "BBBC")] is not None:
            bbbc_worst_orig.append(med[("original", "BBBC")] > max(theirs))
            bbbc_worst_ours.append(med[("study", "BBBC")] > max(ours))
        noisy = cmp.row(k, "BBBC (original noise)", "study")
        if noisy is not None and None not in ours:
            bbbc_worst_noise.append(noisy["median_percentile"] > max(ours))
    v["ordering"] = (
        "GA, PSO and DE rank in the same order as the original's runs of the same algorithm "
        "on every task" + (f" (median percentile {orders.pop()})" if len(orders) == 1 else "")
        + ": the ordering of these three algorithms does not depend on whose implementation "
          "ran them" if same_order and all(same_order) else
        f"GA, PSO and DE rank in the original's order on {sum(same_order)} of "
        f"{len(same_order)} tasks")
    v["bbbc_sentence"] = (
        "The exception is BBBC. The original's stored \"BBBC\" runs have the worst median "
        f"percentile of the four algorithms on {sum(bbbc_worst_orig)} of "
        f"{len(bbbc_worst_orig)} tasks; our textbook BBBC on {sum(bbbc_worst_ours)}, our "
        f"original-noise BBBC on {sum(bbbc_worst_noise)}")
    return cmp, v


def _analysis(paper_rows: Sequence[Mapping[str, Any]], runs: int) -> tuple[Any, ...]:
    """The study's own analysis (settings 1-58), as the paper's: (data, global ranks,
    best designs, top shares, Friedman tests per task)."""
    from pymoo_sgr.study.analysis import (
        best_designs,
        friedman_per_task,
        global_ranks,
        top_share,
    )

    data = study_data(paper_rows, runs)
    ranks = global_ranks(data)
    best = best_designs(data, ranks)
    shares = top_share(data, ranks, FRACTION)
    tests = friedman_per_task(data, ranks, ALPHA)
    return data, ranks, best, shares, tests


def _best_designs(tasks: Sequence[str], paper: Mapping[str, Any],
                  paper_rows: Sequence[Mapping[str, Any]],
                  extra_rows: Sequence[Mapping[str, Any]], best: Any,
                  cmp: Any) -> dict[str, str]:
    """The best design per algorithm beside the paper's table, and the runs per task."""
    from pymoo_sgr.study.analysis import rank_rows

    v: dict[str, str] = {}
    table = []
    for k in tasks:
        ptab = paper["best_per_algorithm"][f"task{k[-1]}"]
        task_rows = [r for r in paper_rows if r["task_key"] == k]
        extra_best = None
        if any(r["task_key"] == k for r in extra_rows):
            cand = [r for r in extra_rows if r["task_key"] == k]
            rank, _ = rank_rows(cand)
            extra_best = cand[int(min(range(len(cand)), key=lambda i: rank[i]))]
        for alg in ("GA", "PSO", "DE", "BBBC", "BBBC (original noise)"):
            if alg == "BBBC (original noise)":
                if extra_best is None:
                    continue
                pool = task_rows + [extra_best]
                rank, _ = rank_rows(pool)
                b = {**extra_best, "rank": int(rank[-1]), "total": len(task_rows)}
                star = False
            else:
                b = next((x for x in best if x["task_key"] == k and x["algorithm"] == alg),
                         None)
                if b is None:
                    continue
                star = b["overall_best"]
            key = next(p for p in ptab if p.rstrip("*") == cmp.family(alg))
            p = ptab[key]
            ours = (f"{_f(b['IK'], 2)} | {b['LtS']:.0f} | {b['UND']:.0f} | {b['LoS']:.0f} | "
                    f"{_f(b['LEN'], 2)} | {b['rank']}{'*' if star else ''}"
                    f"{'' if b['feasible'] else ' (infeasible)'}")
            theirs = (f"{_f(p[0], 2)} | {p[1]} | {p[2]} | {p[3]} | {_f(p[4], 2)} | "
                      f"{p[5]}{'*' if key.endswith('*') else ''}"
                      if alg == cmp.family(alg) else "– | – | – | – | – | –")
            table.append(f"| `{k}` | {alg} | {ours} | {theirs} |")
    v["best_table"] = "\n".join([
        "| task | algorithm | IK (cm) | LtS | UND (%) | LoS | LEN (cm) | rank | paper: IK | "
        "LtS | UND | LoS | LEN | rank of 2 900 |", "|" + "---|" * 14, *table])
    v["runs_of_task"] = ", ".join(
        f"`{k}` {_n(sum(r['task_key'] == k for r in paper_rows))}" for k in tasks)
    return v
