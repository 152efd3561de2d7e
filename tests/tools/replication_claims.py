"""The paper's claims checked one by one on the study's runs, as the replication page's text.

:func:`claims` turns the study's own analysis (the global ranks, the best designs, the top
shares and the Friedman/Bonferroni–Dunn tests per task, as
tests/tools/replication_numbers.py computes them), the paper's table and the export's
study.json into the placeholders of tests/tools/replication_template.md for claims 1 to 8:
GA's best runs, the top 15 % of Task 3, the Bonferroni–Dunn pairs (GA–GA, PSO 4/13 and
DE 6/15 against GA, BBBC apart) with the tests' power, DE worst on Task 3, BBBC's
consistency, the original's "BBBC" label tables, the DE 6 / DE 15 identity check, and the
list of the claims that do not hold. Everything it needs comes in as arguments.
"""

from __future__ import annotations

import statistics
from collections.abc import Mapping, Sequence
from typing import Any

from tests.tools.replication_format import (
    ALPHA,
    BBBC_ID,
    DE6,
    DE15,
    NOT_CONTRADICTED,
    PSO4,
    PSO13,
    _f,
    _pairs,
    _pct,
    _span,
    _table,
)


def claims(tasks: Sequence[str], paper: Mapping[str, Any], meta: Mapping[str, Any],
           data: Any, ranks: Any, best: Any, shares: Any, tests: Any) -> dict[str, str]:
    """The text of every claim placeholder (claim1 ... claim8, their verdicts, the power of
    the tests, the BBBC tables, the DE check and ``differ_claims``)."""
    v: dict[str, str] = {}
    v.update(_ga_best(tasks, paper, best, ranks))
    v.update(_ga_top(tasks, shares))
    v.update(_pair_tests(data, tests))
    v.update(_de_worst(tasks, ranks))
    v.update(_consistency(tasks, data, ranks))
    v.update(_bbbc_tables(tasks, paper, meta))
    v.update(_de_settings(meta, ranks, tests))
    v["differ_claims"] = _differ(v)
    return v


def _ga_best(tasks: Sequence[str], paper: Mapping[str, Any], best: Any,
             ranks: Any) -> dict[str, str]:
    """Claim 1: GA retrieves the best designs on all tasks."""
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
    return {"claim1": "\n".join(f"* {x}" for x in c1),
            "claim1_verdict": "**Holds**" if ga_first else "**Does not hold on every task**"}


def _ga_top(tasks: Sequence[str], shares: Any) -> dict[str, str]:
    """Claim 2: the best 15 % of task 3 are all GA."""
    sh3 = [s for s in shares if s["task_key"] == "paper:3"]
    ga3 = next((s for s in sh3 if s["algorithm"] == "GA"), None)
    c2 = []
    for k in tasks:
        ga = next(s for s in shares if s["task_key"] == k and s["algorithm"] == "GA")
        c2.append(f"`{k}`: GA has {ga['n_top']} of the {ga['n_top_total']} best runs "
                  f"({_pct(ga['share'])}; GA is {_pct(ga['run_share'])} of the runs), and "
                  f"{_pct(ga['in_top_rate'])} of GA's runs are among them")
    return {"claim2": "\n".join(f"* {x}" for x in c2),
            "claim2_verdict": ("**Holds**" if ga3 and ga3["n_top"] == ga3["n_top_total"] else
                               "**Nearly**" if ga3 and ga3["share"] >= 0.9 else
                               "**Does not hold**")}


def _pair_tests(data: Any, tests: Any) -> dict[str, str]:
    """Claims 3, 4 and 5 (BBBC apart) from the Bonferroni–Dunn pairs, with the tests'
    power and the critical-difference figures."""
    v: dict[str, str] = {}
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
                  f"With {_span([len(tf.blocks) for tf in ok])}"
                  f" complete blocks the critical difference is "
                  f"{_span([tf.critical_difference for tf in ok], '{:.0f}')} in mean rank "
                  "(which runs "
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
    # "no significant difference" is never confirmed by a test that does not reject it
    v["claim3_verdict"] = (untested if not tested else (
        f"**{NOT_CONTRADICTED}**" if no_ga_diff else "**Does not hold on every task**")
        + scope)
    v["claim4_verdict"] = untested if not tested else (
        f"**{NOT_CONTRADICTED if pso_all else 'Does not hold'} for PSO 4 and PSO 13**"
        f"{scope}; DE 6 and "
        "DE 15 "
        f"are not significantly different from {'/'.join(map(str, de_counts[DE6]))} and "
        f"{'/'.join(map(str, de_counts[DE15]))} of the 12 GA settings per task (paper: 4 and "
        "3)")
    v["claim5_verdict"] = untested if not tested else (
        ("**Holds**" if bbbc_never else "**Does not hold**") + scope)
    v["claim4"] = "\n".join(f"* {x}" for x in c4)
    v["claim5"] = "\n".join(f"* {x}" for x in c5)
    return v


def _de_worst(tasks: Sequence[str], ranks: Any) -> dict[str, str]:
    """Claim 6: DE worst on task 3 (median global rank per algorithm)."""
    v: dict[str, str] = {}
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
    return v


def _iqr(data: Any, ranks: Any, alg: str, task: str) -> list[float]:
    """The interquartile range of the global ranks of each of ``alg``'s settings on
    ``task`` (those with at least 4 runs)."""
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


def _consistency(tasks: Sequence[str], data: Any, ranks: Any) -> dict[str, str]:
    """Claim 7: BBBC more consistent (a smaller rank spread) than PSO and DE."""
    c7: list[str] = []
    consistent: list[bool] = []
    for k in tasks:
        spread = {a: _iqr(data, ranks, a, k) for a in ("GA", "PSO", "DE", "BBBC")}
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
    where = "" if len(consistent) == len(tasks) else (
        f" (on the {len(consistent)} of {len(tasks)} tasks with 4 runs of every setting)")
    return {"claim7": "\n".join(f"* {x}" for x in c7),
            "claim7_verdict": ("**Not tested yet** (fewer than 4 runs per setting)" if not
                               consistent else ("**Holds**" if all(consistent) else
                                                "**Does not hold**" if not any(consistent)
                                                else f"**Holds on {sum(consistent)} of "
                                                     f"{len(consistent)} tasks**") + where)}


def _bbbc_tables(tasks: Sequence[str], paper: Mapping[str, Any],
                 meta: Mapping[str, Any]) -> dict[str, str]:
    """The original's "BBBC" runs beside the paper's best BBBC design, and the share of
    genes each BBBC variant moves."""
    from pymoo_sgr.study.original import original_runs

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
    genes = meta["bbbc_genes"]
    return {
        "bbbc_label_table": _table(
            ["task", "paper's best BBBC design: IK (cm)",
             "best of the 20 stored \"BBBC\" runs: IK (cm)", "their median IK (cm)"],
            label_rows),
        "bbbc_genes": _table(
            ["task", "the original's stored BBBC runs", "ours, textbook BBBC (58)",
             "ours, original noise (59)"],
            [[f"`{k}`", *(" / ".join(f"{x:.0f} %" for x in genes[k][c]) if c in genes[k]
                          else "–" for c in ("original", "ours_textbook",
                                             "ours_original_noise"))]
             for k in tasks])}


def _de_settings(meta: Mapping[str, Any], ranks: Any, tests: Any) -> dict[str, str]:
    """Claim 8: DE 6 (best/1) and DE 15 (current-to-best/1), with the identity check of
    the export and the number of complete blocks."""
    v: dict[str, str] = {}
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
    ok = [tf for tf in tests if tf.ok]
    v["blocks"] = _span([len(tf.blocks) for tf in ok]) if ok else "fewer than 2"
    return v


def _differ(v: Mapping[str, str]) -> str:
    """The summary line of the claims whose verdict (in ``v``) is not "Holds"."""
    names = {1: "GA's best runs on every task", 2: "the top 15 % of Task 3 all GA",
             3: "no difference among the GA settings", 5: "BBBC apart from every GA setting",
             6: "DE worst on Task 3", 7: "BBBC more consistent than PSO and DE"}
    weak = [f"{n} ({names[n]})" for n in names
            if v[f"claim{n}_verdict"].startswith(f"**{NOT_CONTRADICTED}")]
    differ = [f"{n} ({names[n]}: {v[f'claim{n}_verdict'].replace('**', '').lower()})"
              for n in names
              if not v[f"claim{n}_verdict"].startswith(("**Holds**", f"**{NOT_CONTRADICTED}"))]
    line = ("* **Claims**: every claim checked above holds here" if not differ
            else "* **Claims** that do not hold here, or not fully: " + "; ".join(differ))
    if weak:
        line += ("; not contradicted, but with too few runs to confirm a \"no significant "
                 "difference\" (low power): " + "; ".join(weak))
    return line + (". Each is discussed with its numbers above." if differ or weak else ".")
