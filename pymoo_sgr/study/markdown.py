"""The Markdown of a study's report.md (relative links to figures and CSVs) and its helpers."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from pymoo_sgr.study.analysis import TaskFriedman
    from pymoo_sgr.study.data import StudyData

__all__ = ["fmt", "fmt_p", "markdown_table", "render_report"]


def _esc(v: Any) -> str:
    return str(v).replace("|", "\\|").replace("\n", " ")


def fmt(v: Any, digits: int = 3) -> str:
    """A table cell: yes/no, – for None and NaN, integral floats without decimals."""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if v is None:
        return "–"
    if isinstance(v, float):
        if math.isnan(v):
            return "–"
        if v.is_integer() and abs(v) < 1e15:
            return str(int(v))
        return f"{v:.{digits}f}"
    return str(v)


def fmt_p(v: float) -> str:
    """A p-value: 3 significant digits, scientific below 1e-4."""
    return f"{v:.3g}" if v >= 1e-4 else f"{v:.2e}"


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[Any]],
                   bold: Sequence[bool] | None = None) -> str:
    """A GitHub Markdown table; rows flagged in ``bold`` have every cell in bold."""
    lines = ["| " + " | ".join(_esc(h) for h in header) + " |",
             "|" + "|".join("---" for _ in header) + "|"]
    for n, row in enumerate(rows):
        cells = [_esc(c) for c in row]
        if bold is not None and bold[n]:
            cells = [f"**{c}**" if c else c for c in cells]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _spec_section(data: StudyData) -> list[str]:
    m = data.manifest
    by_alg: dict[str, list[int]] = {}
    for s in data.settings:
        by_alg.setdefault(s["algorithm"], []).append(s["id"])
    algs = ", ".join(f"{a} {len(ids)} ({_ids(ids)})" for a, ids in by_alg.items())
    out = ["## Study", "",
           f"* tasks: {len(data.tasks)} — " + "; ".join(
               f"`{t['key']}` ({t['name']})" for t in data.tasks),
           f"* settings: {len(data.settings)} — {algs}",
           f"* runs per setting and task: {fmt(data.runs_expected)}; population size "
           f"N = {fmt(m.get('pop_size'))}, generations G = {fmt(m.get('n_gen'))}, "
           f"root seed {fmt(m.get('root_seed'))}",
           f"* created: {m.get('created', '–')}"]
    versions = m.get("versions")
    if isinstance(versions, dict) and versions:
        out.append("* versions: " + ", ".join(f"{k} {v}" for k, v in versions.items()))
    for note in data.notes:
        out.append(f"* note: {note}")
    return out + [""]


def _ids(ids: Sequence[int]) -> str:
    s = sorted(ids)
    if s == list(range(s[0], s[-1] + 1)):
        return f"{s[0]}–{s[-1]}" if len(s) > 1 else str(s[0])
    return ", ".join(str(i) for i in s)


def _counts_section(data: StudyData) -> list[str]:
    counts = data.counts()
    n_ok = sum(c["ok"] for c in counts)
    n_failed = sum(c["failed"] for c in counts)
    exp = data.runs_expected
    total = None if exp is None else exp * len(data.tasks) * len(data.settings)
    out = ["## Runs per cell", ""]
    head = f"{n_ok} ok runs" + (f" of {total} expected" if total is not None else "")
    head += f", {n_failed} failed (no successful retry)."
    complete = exp is not None and all(c["ok"] == exp for c in counts)
    out.append(head + (" Every cell is complete." if complete else
                       " Cells are ok/expected runs; failed runs in brackets."))
    out.append("")
    cell = {(c["task_key"], c["setting_id"]): c for c in counts}
    header = ["setting", "algorithm", "name",
              *[f"`{t['key']}`" for t in data.tasks]]
    rows = []
    for s in data.settings:
        row: list[Any] = [s["id"], s["algorithm"], s["name"]]
        for t in data.tasks:
            c = cell[(t["key"], s["id"])]
            txt = f"{c['ok']}/{fmt(exp)}"
            if c["failed"]:
                txt += f" ({c['failed']} failed)"
            row.append(txt)
        rows.append(row)
    out += [markdown_table(header, rows), "", "(also in [counts.csv](counts.csv))", ""]
    return out


def _missed(b: Mapping[str, Any]) -> str:
    """How many targets the design misses (by more than 0.5 cm or 5°) and its worst tip
    distance and approach error, e.g. "2 (0.00 / 13.8)"."""
    if b.get("missed_targets") is None:
        return ""
    return (f"{b['missed_targets']} ({b['max_tip_cm']:.2f} / "
            f"{b['max_approach_deg']:.1f})")


def _best_table(best: Sequence[Mapping[str, Any]]) -> str:
    header = ["algorithm", "setting", "run", "IK (cm)", "LtS", "UND (%)", "LoS", "LEN (cm)",
              "penalty", "rank/total", "feasible", "missed (max tip cm / approach °)"]
    rows = [[b["algorithm"], f"{b['setting_id']} {b['setting_name']}", b["run"],
             fmt(b["IK"]), fmt(b["LtS"]), fmt(b["UND"]), fmt(b["LoS"]), fmt(b["LEN"]),
             fmt(b["penalty"]), f"{b['rank']}/{b['total']}", fmt(b["feasible"]), _missed(b)]
            for b in best]
    return markdown_table(header, rows, bold=[bool(b["overall_best"]) for b in best])


def _friedman_section(tf: TaskFriedman, figs: Mapping[str, str], files: Mapping[str, str],
                      alpha: float) -> list[str]:
    out = ["### Friedman and Bonferroni–Dunn", ""]
    n_runs = len(tf.blocks) + len(tf.dropped_blocks)
    n_set = len(tf.setting_ids)
    out.append(f"Treatments: {n_set} setting{'' if n_set == 1 else 's'}; blocks: run indices. "
               f"{len(tf.blocks)} of {n_runs} run indices have a run of every setting and are "
               f"used; {len(tf.dropped_blocks)} dropped"
               + (f" ({_ids(tf.dropped_blocks)})" if tf.dropped_blocks else "") + ".")
    if tf.excluded_settings:
        out.append(f"Settings with no run in this task (left out): "
                   f"{_ids(tf.excluded_settings)}.")
    out.append("")
    if tf.result is None or tf.pairwise is None or tf.critical_difference is None:
        out += [f"**{tf.reason}** — no test, no pairwise table, no CD diagram.", ""]
        return out
    res, pw = tf.result, tf.pairwise
    out += [f"* Friedman χ²_F = {res.statistic:.4g} (dof {res.dof}, tie-corrected as "
            f"scipy), p = {fmt_p(res.p_value)}",
            f"* Iman–Davenport F_F = {res.iman_davenport:.4g} (dof {res.iman_davenport_dof[0]}"
            f", {res.iman_davenport_dof[1]}), p = {fmt_p(res.iman_davenport_p)}",
            f"* Bonferroni–Dunn over all {pw.n_comparisons} pairs at α = {alpha:g}: "
            f"critical difference CD = {tf.critical_difference:.3f} in mean rank; "
            f"**{int(pw.significant.sum())}** pairs differ significantly"]
    pname = figs.get("pairs")
    if pname in files:
        out.append(f"* all pairs: [{pname}]({files[pname]})")
    out.append("")
    best = int(res.mean_ranks.argmin())
    sid = tf.setting_ids[best]
    sig = []
    for r in pw.rows():
        i, j = int(r["i"]), int(r["j"])
        if r["significant"] == "Y" and best in (i, j):
            other = j if i == best else i
            sig.append((other, float(r["p_adjusted"])))
    out.append(f"Top-ranked setting: **{sid} {tf.names[best]}** (mean rank "
               f"{res.mean_ranks[best]:.2f}). Significantly better than {len(sig)} of "
               f"{len(tf.setting_ids) - 1} other settings" + (":" if sig else "."))
    if sig:
        out.append("")
        sig.sort(key=lambda t: res.mean_ranks[t[0]])
        out.append(markdown_table(
            ["setting", "name", "mean rank", "p adjusted"],
            [[tf.setting_ids[o], tf.names[o], f"{res.mean_ranks[o]:.2f}", fmt_p(p)]
             for o, p in sig]))
    out.append("")
    if "cd" in figs:
        out += [f"![critical-difference diagram, {tf.task_key}]({figs['cd']})", ""]
    return out


def _share_table(shares: Sequence[Mapping[str, Any]]) -> str:
    header = ["algorithm", "runs", "in top", "share of top", "share of runs", "normalised",
              "top rate"]
    rows = [[s["algorithm"], s["n_runs"], s["n_top"], f"{100 * s['share']:.1f} %",
             f"{100 * s['run_share']:.1f} %", f"{s['normalised']:.2f}",
             f"{100 * s['in_top_rate']:.1f} %"] for s in shares]
    return markdown_table(header, rows)


def render_report(
    *,
    data: StudyData,
    ranks: Sequence[Mapping[str, Any]],
    best: Sequence[Mapping[str, Any]],
    shares: Sequence[Mapping[str, Any]],
    tests: Sequence[TaskFriedman],
    figures: Mapping[str, Mapping[str, str]],
    files: Mapping[str, str],
    alpha: float,
    fraction: float,
) -> str:
    """The Markdown text of report.md; ``figures``: task key -> kind -> relative file
    (kinds rank_by_algorithm, rank_by_setting, cd, and pairs: the task's pairwise CSV);
    ``files``: CSV name -> relative file."""
    from pymoo_sgr import __version__

    now = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    out = [f"# Study report: {data.directory.resolve().name}", "",
           f"Generated {now} by pymoo_sgr {__version__} from `{data.directory}`. Ranks are "
           "global Rank Partitioning ranks of each run's best design within its task "
           "(1 = best; identical designs share the smaller rank). Units: IK and LEN in cm, "
           "UND in %.", ""]
    out += _spec_section(data)
    out += _counts_section(data)
    n_by_task: dict[str, int] = {}
    for r in ranks:
        n_by_task[r["task_key"]] = n_by_task.get(r["task_key"], 0) + 1
    for tf in tests:
        figs = figures.get(tf.task_key, {})
        out += [f"## Task `{tf.task_key}`: {tf.task_name}", ""]
        n = n_by_task.get(tf.task_key, 0)
        if n == 0:
            out += ["No finished runs yet.", ""]
            continue
        out += [f"{n} runs ranked together.", ""]
        for kind, what in (("rank_by_algorithm", "global ranks per algorithm"),
                           ("rank_by_setting", "global ranks per setting")):
            if kind in figs:
                out += [f"![{what}, {tf.task_key}]({figs[kind]})", ""]
        out += ["### Best design per algorithm", "",
                "The overall best of the task in **bold** "
                "(see [best_designs.csv](best_designs.csv)). *missed*: how many targets the "
                "design misses by more than 0.5 cm (its tip from the target) or 5° (its last "
                "link off the approach asked for), with the worst of each over its "
                "targets.", "",
                _best_table([b for b in best if b["task_key"] == tf.task_key]), ""]
        out += _friedman_section(tf, figs, files, alpha)
        task_shares = [s for s in shares if s["task_key"] == tf.task_key]
        if task_shares:
            n_top = task_shares[0]["n_top_total"]
            out += [f"### Top {100 * fraction:g} % of the runs", "",
                    f"The {n_top} runs with global rank ≤ ⌈{fraction:g}·{n}⌉ (ties at the "
                    "boundary included); normalised = share of top / share of runs "
                    "(1 = proportional to the algorithm's number of runs). "
                    "See [top_share.csv](top_share.csv).", "",
                    _share_table(task_shares), ""]
    out += ["## Files", "",
            "* [ranks.csv](ranks.csv): every run with its global rank and total",
            "* [best_designs.csv](best_designs.csv), [top_share.csv](top_share.csv), "
            "[counts.csv](counts.csv), [friedman.csv](friedman.csv)"]
    for name in sorted(n for n in files if n.startswith("friedman_bonferroni_dunn")):
        out.append(f"* [{name}]({files[name]})")
    return "\n".join(out) + "\n"
