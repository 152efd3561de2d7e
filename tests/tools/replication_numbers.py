"""The numbers of the replication page (docs/replication.md), computed from its runs.

:func:`compute` turns the runs of docs/replication/runs.csv (as
``replication.load_runs`` reads them), the export's study.json and the paper's table into
the text of every placeholder of tests/tools/replication_template.md: the comparison with
the original's stored runs, the best designs beside the paper's table and the paper's
claims checked one by one, with the study's own analysis (global ranks, Friedman,
Bonferroni–Dunn).
"""

from __future__ import annotations

import statistics
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

#: The paper's per-algorithm setting numbers that its claims name, as the package's ids.
PSO4, PSO13, DE6, DE15, BBBC_ID, BBBC_ORIGINAL = 16, 25, 45, 54, 58, 59
ALPHA = 0.05
FRACTION = 0.15


def study_data(rows: Sequence[Mapping[str, Any]], runs: int, where: Path = Path(".")) -> Any:
    """A StudyData of ``rows`` (the paper tasks in order, the settings present)."""
    from pymoo_sgr.algorithms import known_settings
    from pymoo_sgr.study.data import StudyData
    from pymoo_sgr.task import paper_task

    keys = sorted({r["task_key"] for r in rows})
    tasks = [{"key": k, "slug": k.replace(":", "-"), "name": paper_task(k).name,
              "position": n} for n, k in enumerate(keys, 1)]
    known = known_settings()
    settings = [{"id": i, "algorithm": known[i].algorithm, "name": known[i].name}
                for i in sorted({r["setting_id"] for r in rows})]
    return StudyData(where, {}, tasks, settings, runs, [dict(r) for r in rows])


# ---------------------------------------------------------------------------- helpers
def _f(v: float, digits: int = 1) -> str:
    return f"{v:.{digits}f}"


def _pct(v: float) -> str:
    return f"{100 * v:.0f} %"


def _n(v: int) -> str:
    """An integer with a thin space between thousands (1 740)."""
    return f"{v:,}".replace(",", " ")


def _table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    from pymoo_sgr.study.markdown import markdown_table

    return markdown_table(header, rows)


def _pairs(tf: Any) -> dict[tuple[int, int], dict[str, Any]]:
    out = {}
    for r in tf.pairwise.rows():
        i, j = tf.setting_ids[int(r["i"])], tf.setting_ids[int(r["j"])]
        out[(i, j)] = out[(j, i)] = r
    return out


# ---------------------------------------------------------------------------- render
def compute(rows: list[dict[str, Any]], meta: Mapping[str, Any],
            paper: Mapping[str, Any]) -> dict[str, str]:
    """Every value the template needs, as text."""
    from pymoo_sgr.study.analysis import (
        best_designs,
        friedman_per_task,
        global_ranks,
        rank_rows,
        top_share,
    )
    from pymoo_sgr.study.compare import compare_runs
    from pymoo_sgr.study.original import original_runs
    from pymoo_sgr.task import paper_task

    v: dict[str, str] = {}
    studies = meta["studies"]
    main = next(s for s in studies if BBBC_ORIGINAL not in s["settings"])
    extra = next(s for s in studies if BBBC_ORIGINAL in s["settings"])
    paper_rows = [r for r in rows if r["setting_id"] != BBBC_ORIGINAL]
    extra_rows = [r for r in rows if r["setting_id"] == BBBC_ORIGINAL]
    tasks = sorted({r["task_key"] for r in rows})
    n_main, n_extra = len(paper_rows), len(extra_rows)
    complete = n_main == main["expected"] and n_extra == extra["expected"]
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
    from datetime import datetime

    wall = (datetime.fromisoformat(main["last_finished"]) -
            datetime.fromisoformat(main["created"])).total_seconds()
    v["main_wall"] = f"{int(wall // 3600)} h {int(wall % 3600 // 60):02d} min"
    v["main_created"] = main["created"]
    v["main_last"] = (f"its last record was written {main['last_finished']}" if complete
                      else f"its last record so far was written {main['last_finished']}")
    v["run_hours"] = _f((main["run_time_total_s"] + extra["run_time_total_s"]) / 3600)

    # run time per task: ours vs the original's (GA runs)
    time_rows = []
    for k in tasks:
        ours = [r["wall_time"] for r in paper_rows if r["task_key"] == k and
                r["algorithm"] == "GA"]
        theirs = [r["runtime_s"] for r in original_runs(int(k[-1])) if r["algorithm"] == "GA"]
        if ours:
            med, orig = statistics.median(ours), statistics.median(theirs)
            time_rows.append([f"`{k}`", _f(med), _f(orig, 0), _f(orig / med, 0)])
    v["time_table"] = _table(["task", "GA run, this study (median s)",
                              "GA run, the original (median s)", "ratio"], time_rows)

    # pooled comparison with the original's stored runs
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
                          f"**{_f(mine['median_percentile'])}** / "
                          f"{_f(theirs['median_percentile'])}",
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
            cells.append("–" if mine is None else f"**{_f(mine['median_percentile'])}** / "
                                                  f"{_f(theirs['median_percentile'])}")
        head_rows.append([label, *cells])
    v["headline"] = _table(["algorithm", *(f"`{k}` (ours / original)" for k in tasks)],
                           head_rows)
    ga = [(cmp.row(k, "GA", "study"), cmp.row(k, "GA", "original")) for k in tasks]
    v["readme_line"] = (
        "**[Replication](docs/replication.md)**: the paper's 58 settings × 3 tasks rerun on "
        f"pymoo ({_n(n_main)} runs{'' if complete else ', partial'}) and ranked together "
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
    v["_cmp"] = cmp  # type: ignore[assignment]

    # the study's own analysis (settings 1-58), as the paper's
    data = study_data(paper_rows, main["runs"])
    ranks = global_ranks(data)
    best = best_designs(data, ranks)
    shares = top_share(data, ranks, FRACTION)
    tests = friedman_per_task(data, ranks, ALPHA)
    v["_data"], v["_ranks"], v["_tests"] = data, ranks, tests  # type: ignore[assignment]

    # best design per algorithm beside the paper's table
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

    # claim 1: GA retrieves the best designs on all tasks
    c1 = []
    ga_first = True
    for k in tasks:
        first = [b for b in best if b["task_key"] == k and b["overall_best"]]
        algs = [b["algorithm"] for b in first]
        ga_first &= "GA" in algs
        ga_top = [r for r in ranks if r["task_key"] == k and r["rank"] <= 10]
        theirs = [n.rstrip("*") for n in paper["best_per_algorithm"][f"task{k[-1]}"]
                  if n.endswith("*")]
        c1.append(f"`{k}`: the best run is {' and '.join(algs)} "
                  f"({first[0]['setting_name']}, run {first[0]['run']}; in the paper's table: "
                  f"{' and '.join(theirs)}); "
                  f"{sum(r['algorithm'] == 'GA' for r in ga_top)} of the 10 best runs are GA")
    v["claim1"] = "\n".join(f"* {x}" for x in c1)
    v["claim1_verdict"] = "**Holds**" if ga_first else "**Does not hold on every task**"

    # claim 2: the best 15 % of task 3 are all GA
    sh3 = [s for s in shares if s["task_key"] == "paper:3"]
    ga3 = next((s for s in sh3 if s["algorithm"] == "GA"), None)
    c2 = []
    for k in tasks:
        ga = next(s for s in shares if s["task_key"] == k and s["algorithm"] == "GA")
        c2.append(f"`{k}`: GA has {ga['n_top']} of the {ga['n_top_total']} best runs "
                  f"({_pct(ga['share'])}; GA is {_pct(ga['run_share'])} of the runs), and "
                  f"{_pct(ga['in_top_rate'])} of GA's runs are among them")
    v["claim2"] = "\n".join(f"* {x}" for x in c2)
    v["claim2_verdict"] = ("**Holds**" if ga3 and ga3["n_top"] == ga3["n_top_total"] else
                           "**Nearly**" if ga3 and ga3["share"] >= 0.9 else "**Does not hold**")

    # claims 3, 4 and BBBC: Bonferroni–Dunn pairs
    ga_ids = [s["id"] for s in data.settings if s["algorithm"] == "GA"]
    c3, c4, c5 = [], [], []
    no_ga_diff, tested, pso_all, bbbc_never = True, False, True, True
    de_counts: dict[int, list[int]] = {DE6: [], DE15: []}
    for tf in tests:
        if not tf.ok:
            c3.append(f"`{tf.task_key}`: {tf.reason}")
            continue
        tested = True
        pr = _pairs(tf)
        ga_pairs = [(a, b) for i, a in enumerate(ga_ids) for b in ga_ids[i + 1:]]
        sig = sum(pr[p]["significant"] == "Y" for p in ga_pairs)
        no_ga_diff &= sig == 0
        c3.append(f"`{tf.task_key}`: Friedman χ² = {tf.result.statistic:.1f} "
                  f"(dof {tf.result.dof}, p = {tf.result.p_value:.2g}) over "
                  f"{len(tf.blocks)} runs as blocks; {sig} of the {len(ga_pairs)} GA–GA "
                  f"pairs differ significantly (critical difference "
                  f"{tf.critical_difference:.1f} in mean rank, {len(tf.pairwise)} pairs)")
        parts = []
        for sid, name, paper_n in ((PSO4, "PSO 4", "all"), (PSO13, "PSO 13", "all"),
                                   (DE6, "DE 6", "4"), (DE15, "DE 15", "3")):
            same = sum(pr[(sid, g)]["significant"] == "N" for g in ga_ids)
            if sid in (PSO4, PSO13):
                pso_all &= same == len(ga_ids)
            else:
                de_counts[sid].append(same)
            parts.append(f"{name} ({sid}): {same} of 12 (paper: {paper_n})")
        c4.append(f"`{tf.task_key}`: " + "; ".join(parts))
        bb_ga = sum(pr[(BBBC_ID, g)]["significant"] == "N" for g in ga_ids)
        bbbc_never &= bb_ga == 0
        bb_o = [f"{n} {'n.s.' if pr[(BBBC_ID, s)]['significant'] == 'N' else 'significant'}"
                for s, n in ((PSO4, "PSO 4"), (PSO13, "PSO 13"), (DE6, "DE 6"),
                             (DE15, "DE 15"))]
        c5.append(f"`{tf.task_key}`: BBBC is not significantly different from {bb_ga} of "
                  f"the 12 GA settings (paper: none); against {', '.join(bb_o)}")
    v["claim3"] = "\n".join(f"* {x}" for x in c3)
    cds = [tf.task_key for tf in tests if tf.ok]
    ok = [tf for tf in tests if tf.ok]
    v["power"] = ("With too few complete blocks there is no test yet." if not ok else
                  f"With {min(len(tf.blocks) for tf in ok)}–{max(len(tf.blocks) for tf in ok)}"
                  f" complete blocks the critical difference is "
                  f"{min(tf.critical_difference for tf in ok):.0f}–"
                  f"{max(tf.critical_difference for tf in ok):.0f} in mean rank (which runs "
                  "from 1 to 58): only settings from opposite ends of the ranking can differ "
                  "significantly, so \"no significant difference\" is weak evidence here "
                  "(the paper's 50 blocks give about "
                  f"{ok[0].critical_difference * (len(ok[0].blocks) / 50) ** 0.5:.0f}). "
                  + ("Friedman's test itself finds the settings different on every task "
                     "tested." if all(tf.result.p_value < ALPHA for tf in ok) else
                     "Friedman's test does not find the settings different on every task."))
    v["cd_figure"] = "\n\n".join(
        f"![critical-difference diagram of the 58 settings, {k}: settings joined by a bar "
        f"do not differ significantly](images/replication/cd_{k.replace(':', '-')}.png)"
        for k in cds) or "(The critical-difference diagrams need two complete blocks of runs.)"
    untested = "**Not tested yet** (too few complete blocks of runs)"
    n_tested = sum(tf.ok for tf in tests)
    scope = "" if n_tested == len(tests) else (
        f" (on the {n_tested} of {len(tests)} tasks with enough complete blocks so far)")
    v["claim3_verdict"] = (untested if not tested else ("**Holds**" if no_ga_diff else
                           "**Does not hold on every task**") + scope)
    v["claim4_verdict"] = untested if not tested else (
        f"**{'Holds' if pso_all else 'Does not hold'} for PSO 4 and PSO 13**{scope}; DE 6 and "
        "DE 15 "
        f"are not significantly different from {'/'.join(map(str, de_counts[DE6]))} and "
        f"{'/'.join(map(str, de_counts[DE15]))} of the 12 GA settings per task (paper: 4 and "
        "3)")
    v["claim5_verdict"] = untested if not tested else (
        ("**Holds**" if bbbc_never else "**Does not hold**") + scope)
    v["claim4"] = "\n".join(f"* {x}" for x in c4)
    v["claim5"] = "\n".join(f"* {x}" for x in c5)

    # claim: DE worst on task 3; consistency of BBBC
    c6 = []
    for k in tasks:
        med = {a: statistics.median(r["rank"] for r in ranks if r["task_key"] == k and
                                    r["algorithm"] == a) for a in ("GA", "PSO", "DE", "BBBC")}
        order = sorted(med, key=med.get)
        c6.append(f"`{k}`: median global rank GA {med['GA']:.0f}, PSO {med['PSO']:.0f}, "
                  f"DE {med['DE']:.0f}, BBBC {med['BBBC']:.0f} — worst: {order[-1]}")
        if k == "paper:3":
            v["claim6_verdict"] = ("**Holds**" if order[-1] == "DE" else
                                   f"**Does not hold**: {order[-1]} ranks worst on `paper:3`")
    v["claim6"] = "\n".join(f"* {x}" for x in c6)
    v.setdefault("claim6_verdict", "not checked (no `paper:3` runs)")
    c7: list[str] = []
    consistent: list[bool] = []
    for k in tasks:
        def iqr(alg: str, task: str = k) -> list[float]:
            out = []
            for s in data.settings:
                if s["algorithm"] != alg:
                    continue
                rr = sorted(r["rank"] for r in ranks if r["task_key"] == task and
                            r["setting_id"] == s["id"])
                if len(rr) >= 4:
                    q = statistics.quantiles(rr, n=4)
                    out.append(q[2] - q[0])
            return out

        spread = {a: iqr(a) for a in ("GA", "PSO", "DE", "BBBC")}
        if all(spread.values()):
            consistent.append(spread["BBBC"][0] < min(statistics.median(spread["PSO"]),
                                                      statistics.median(spread["DE"])))
        if not all(spread.values()):
            c7.append(f"`{k}`: fewer than 4 runs of some setting so far")
            continue
        c7.append(f"`{k}`: median over an algorithm's settings — GA "
                  f"{statistics.median(spread['GA']):.0f}, PSO "
                  f"{statistics.median(spread['PSO']):.0f}, DE "
                  f"{statistics.median(spread['DE']):.0f}; BBBC (one setting) "
                  f"{spread['BBBC'][0]:.0f}")
    v["claim7"] = "\n".join(f"* {x}" for x in c7)
    where = "" if len(consistent) == len(tasks) else (
        f" (on the {len(consistent)} of {len(tasks)} tasks with 4 runs of every setting)")
    v["claim7_verdict"] = ("**Not tested yet** (fewer than 4 runs per setting)" if not
                           consistent else ("**Holds**" if all(consistent) else
                                            "**Does not hold**" if not any(consistent) else
                                            f"**Holds on {sum(consistent)} of "
                                            f"{len(consistent)} tasks**") + where)
    label_rows = []
    for k in tasks:
        stored = [r for r in original_runs(int(k[-1])) if r["algorithm"] == "BBBC"]
        best_stored = min(stored, key=lambda r: r["IK"] + r["penalty"])
        p = next(x for n, x in paper["best_per_algorithm"][f"task{k[-1]}"].items()
                 if n.rstrip("*") == "BBBC")
        label_rows.append([f"`{k}`", f"{_f(p[0], 2)} (rank {p[5]} of 2 900)",
                           f"{_f(best_stored['IK'], 2)}"
                           + ("" if best_stored["penalty"] == 0 else
                              f" (penalty {best_stored['penalty']:.0f})"),
                           _f(statistics.median(r["IK"] for r in stored), 2)])
    v["bbbc_label_table"] = _table(
        ["task", "paper's best BBBC design: IK (cm)",
         "best of the 20 stored \"BBBC\" runs: IK (cm)", "their median IK (cm)"],
        label_rows)
    genes = meta["bbbc_genes"]
    v["bbbc_genes"] = _table(
        ["task", "the original's stored BBBC runs", "ours, textbook BBBC (58)",
         "ours, original noise (59)"],
        [[f"`{k}`", *(" / ".join(f"{x:.0f} %" for x in genes[k][c]) if c in genes[k]
                      else "–" for c in ("original", "ours_textbook", "ours_original_noise"))]
         for k in tasks])

    # DE 6 / DE 15
    de = meta["de_identity_check"]
    a, b = de["best/1"], de["current-to-best/1"]
    v["de_check"] = (f"one run of each on `{de['task']}` with seed {de['seed']} at N = "
                     f"{de['N']}, G = {de['G']}: best/1 ended with IK {a[0]:.3f} cm, LEN "
                     f"{a[4]:.2f} cm, current-to-best/1 with IK {b[0]:.3f} cm, LEN {b[4]:.2f} "
                     f"cm; " + ("identical objectives" if de["same_F"] else
                                "different designs (the largest gene differs by "
                                f"{de['max_abs_x_difference']:.3g})"))
    v["de_same"] = "the same" if de["same_F"] else "not the same"
    c8 = []
    for tf in tests:
        if not tf.ok:
            continue
        pr = _pairs(tf)
        r6 = [r["rank"] for r in ranks if r["task_key"] == tf.task_key and
              r["setting_id"] == DE6]
        r15 = [r["rank"] for r in ranks if r["task_key"] == tf.task_key and
               r["setting_id"] == DE15]
        c8.append(f"`{tf.task_key}`: median rank DE 6 {statistics.median(r6):.0f}, DE 15 "
                  f"{statistics.median(r15):.0f}; Bonferroni–Dunn p (adjusted) = "
                  f"{pr[(DE6, DE15)]['p_adjusted']:.2g}")
    v["claim8"] = "\n".join(f"* {x}" for x in c8)
    v["blocks"] = (f"{min(len(tf.blocks) for tf in ok)}–{max(len(tf.blocks) for tf in ok)}"
                   if ok else "fewer than 2")
    names = {1: "GA's best runs on every task", 2: "the top 15 % of Task 3 all GA",
             3: "no difference among the GA settings", 5: "BBBC apart from every GA setting",
             6: "DE worst on Task 3", 7: "BBBC more consistent than PSO and DE"}
    differ = [f"{n} ({names[n]}: {v[f'claim{n}_verdict'].replace('**', '').lower()})"
              for n in names
              if not v[f"claim{n}_verdict"].startswith("**Holds**")]
    v["differ_claims"] = ("* **Claims**: every claim checked above holds here." if not differ
                          else "* **Claims** that do not hold here, or not fully: "
                          + "; ".join(differ) + ". Each is discussed with its numbers above.")
    return v
