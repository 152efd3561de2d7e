"""The third-party page: export the study's runs to a CSV, then render docs/third_party.md.

Two steps, run from the project root:

    python tests/tools/third_party.py export STUDY_DIR
        every finished run of the study folder (settings from
        docs/third_party/settings.yaml) -> docs/third_party/runs.csv (the columns of
        docs/replication/runs.csv plus ``name``) and docs/third_party/study.json (the
        settings, the grid, the evaluations each run used, wall times, versions).
    python tests/tools/third_party.py render
        docs/third_party/runs.csv + study.json + docs/replication/runs.csv ->
        docs/third_party.md and the README's third-party line.

Every number on the page comes from ``render``, which reads only those files and the
package (the original's stored runs, the ranking); tests/test_third_party_page.py renders
the page and checks that the committed one is identical.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import statistics
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:  # run as a script: make `tests.tools` importable
    sys.path.insert(0, str(ROOT))

from tests.tools import replication as R  # noqa: E402
from tests.tools.replication_format import _n, _pct, _table, better_pair  # noqa: E402

DATA = R.DOCS / "third_party"
PAGE = R.DOCS / "third_party.md"
CSV_COLUMNS = (*R.CSV_COLUMNS, "name")
#: The paper's settings the page sets the new ones beside: GA, PSO and DE (the settings
#: whose parameters the new pymoo DE and PSO take over).
PAPER_SETTINGS = {4: "GA (setting 4)", 16: "PSO (setting 16)", 45: "DE (setting 45)"}
README_MARK = "**[Third-party algorithms](docs/third_party.md)**"
TASKS = ("paper:1", "paper:2", "paper:3")


# ---------------------------------------------------------------------------- export
def export(directory: Path) -> None:
    from pymoo_sgr.study import iter_records, read_manifest

    m = read_manifest(directory)
    recs = [r for r in iter_records(directory) if r.get("status") == "ok"]
    settings = [s for s in m["settings"] if s.get("factory")]
    names = {s["id"]: s["name"] for s in settings}
    rows = []
    for r in recs:
        if r["setting_id"] not in names:
            continue
        rows.append({"task": r["task_key"], "setting": r["setting_id"], "run": r["run"],
                     "seed": r["seed"], "N": r["pop_size"], "G": r["n_gen"],
                     **{col: r["F"][i] for i, (_, col) in enumerate(R.OBJ)},
                     "penalty": r["penalty"], "feasible": r["feasible"],
                     "wall_time_s": round(r["wall_time"], 2), "name": names[r["setting_id"]]})
    rows.sort(key=lambda r: (r["task"], r["setting"], r["run"]))
    buf = io.StringIO(newline="")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for r in rows:
        w.writerow([R._num(r[c]) for c in CSV_COLUMNS])
    DATA.mkdir(parents=True, exist_ok=True)
    (DATA / "runs.csv").write_text(buf.getvalue(), encoding="utf-8")
    evals = {s["id"]: sorted({r["n_eval"] for r in recs if r["setting_id"] == s["id"]})
             for s in settings}
    finished = sorted(r["finished"] for r in recs)
    meta = {
        "settings": [{k: s.get(k) for k in ("id", "name", "algorithm", "factory", "params",
                                            "problem")} for s in settings],
        "tasks": [t["key"] for t in m["tasks"]], "runs": m["runs"], "N": m["pop_size"],
        "G": m["n_gen"], "root_seed": m["root_seed"],
        "command": (f"pymoo-sgr study run DIR --settings-file docs/third_party/settings.yaml "
                    f"--runs {m['runs']} --pop {m['pop_size']} --gen {m['n_gen']}"),
        "created": m["created"], "last_finished": finished[-1] if finished else None,
        "records": len(rows), "expected": len(m["tasks"]) * len(settings) * m["runs"],
        "n_eval": {str(k): [v[0], v[-1]] if v else None for k, v in evals.items()},
        "run_time_total_s": round(sum(r["wall_time"] for r in recs), 1),
        "versions": m["versions"], "machine": R._machine(),
    }
    (DATA / "study.json").write_text(json.dumps(meta, indent=1) + "\n", encoding="utf-8")
    print(f"{len(rows)} runs -> {DATA / 'runs.csv'}")


# ---------------------------------------------------------------------------- loading
def load_runs(meta: Mapping[str, Any], path: Path = DATA / "runs.csv") -> list[dict[str, Any]]:
    """The new settings' runs, labelled by their algorithm (as in study.json)."""
    label = {s["id"]: s["algorithm"] for s in meta["settings"]}
    out = []
    with open(path, newline="", encoding="utf-8") as f:
        for r in csv.DictReader(f):
            sid = int(r["setting"])
            out.append({
                "task_key": r["task"], "setting_id": sid, "algorithm": label[sid],
                "setting_name": r["name"], "label": label[sid], "run": int(r["run"]),
                "seed": int(r["seed"]), "N": int(r["N"]), "G": int(r["G"]),
                **{name: float(r[col]) for name, col in R.OBJ},
                "penalty": float(r["penalty"]), "feasible": r["feasible"] == "Y",
                "wall_time": float(r["wall_time_s"]),
            })
    return out


def _f(v: float) -> str:
    return f"{v:.1f}"


# ---------------------------------------------------------------------------- numbers
def compute() -> dict[str, str]:
    """Every value of the page, as text."""
    from pymoo_sgr.study.analysis import rank_rows
    from pymoo_sgr.study.compare import compare_runs
    from pymoo_sgr.task import paper_task

    meta = json.loads((DATA / "study.json").read_text(encoding="utf-8"))
    mine = load_runs(meta)
    replication = R.load_runs()
    paper = [{**r, "label": PAPER_SETTINGS[r["setting_id"]]} for r in replication
             if r["setting_id"] in PAPER_SETTINGS]
    labels = [s["algorithm"] for s in meta["settings"]]
    order = [*PAPER_SETTINGS.values(), *labels]
    v: dict[str, str] = {}
    v["n_runs"], v["n_expected"] = _n(len(mine)), _n(meta["expected"])
    v["runs"], v["N"], v["G"] = str(meta["runs"]), str(meta["N"]), str(meta["G"])
    v["command"] = meta["command"]
    done = {(r["label"], r["task_key"]) for r in mine}
    per = {(lab, k): sum(1 for r in mine if (r["label"], r["task_key"]) == (lab, k))
           for lab in labels for k in TASKS}
    v["status"] = ("complete: every run is here" if len(mine) == meta["expected"] else
                   f"**partial**: {_n(len(mine))} of {_n(meta['expected'])} runs are "
                   f"finished ({min(per.values())}–{max(per.values())} per setting and task, "
                   f"of {meta['runs']}); every number below is of the runs there are, and "
                   "with so few runs a difference between two algorithms is a hint, not a "
                   "finding")
    v["settings_table"] = _table(
        ["id", "algorithm", "setting", "factory", "params", "problem", "evaluations per run"],
        [[s["id"], s["algorithm"], s["name"], f"`{s['factory']}`",
          ", ".join(f"{k} = {_value(x)}" for k, x in (s["params"] or {}).items())
          or "defaults",
          ", ".join(f"{k} = {_value(x)}" for k, x in (s["problem"] or {}).items())
          or "five objectives",
          _evals(meta["n_eval"].get(str(s["id"])))] for s in meta["settings"]])
    v["runs_table"] = _table(["algorithm", *(f"`{k}`" for k in TASKS)],
                             [[lab, *(str(per[(lab, k)]) for k in TASKS)] for lab in labels])
    # which algorithms Rank Partitioning makes work: feasible runs, and where they rank
    # among the replication's runs of every paper setting
    pool_rank: dict[tuple[str, str], list[float]] = {}
    best_rank: dict[tuple[str, str], int] = {}
    works_rows = []
    for k in TASKS:
        tagged = [(r, PAPER_SETTINGS.get(r["setting_id"])) for r in replication
                  if r["task_key"] == k] + [(r, r["label"]) for r in mine if r["task_key"] == k]
        rank, _ = rank_rows([r for r, _ in tagged])
        total = len(tagged)
        for (_, lab), rk in zip(tagged, rank, strict=True):
            if lab is None:
                continue
            pool_rank.setdefault((lab, k), []).append(100.0 * (int(rk) - 1) / (total - 1))
            best_rank[(lab, k)] = min(best_rank.get((lab, k), total), int(rk))
        v[f"pool_{k[-1]}"] = _n(total)
    for lab in order:
        cells = []
        for k in TASKS:
            rows = [r for r in (paper if lab in PAPER_SETTINGS.values() else mine)
                    if r["label"] == lab and r["task_key"] == k]
            if not rows:
                cells.append("–")
                continue
            feas = sum(r["feasible"] for r in rows)
            cells.append(f"{feas}/{len(rows)} feasible, median "
                         f"{_f(statistics.median(pool_rank[(lab, k)]))}, best rank "
                         f"{best_rank[(lab, k)]}")
        works_rows.append([lab, *cells])
    v["works_table"] = _table(["algorithm", *(f"`{k}` (pool of {v[f'pool_{k[-1]}']})"
                                              for k in TASKS)], works_rows)
    verdict = []
    for lab in labels:
        rows = [r for r in mine if r["label"] == lab]
        if not rows:
            verdict.append(f"**{lab}**: no runs yet")
            continue
        feas = sum(r["feasible"] for r in rows)
        word = ("every run found a feasible design" if feas == len(rows) else
                "no run found a feasible design" if feas == 0 else
                f"{feas} of {len(rows)} runs found a feasible design")
        tasks_done = sorted({k for (la, k) in done if la == lab})
        med = {k: statistics.median(pool_rank[(lab, k)]) for k in tasks_done}
        ga = {k: statistics.median(pool_rank[(PAPER_SETTINGS[4], k)]) for k in tasks_done}
        beside = ", ".join(f"{_f(med[k])} against GA's {_f(ga[k])} on `{k}`"
                           for k in tasks_done)
        verdict.append(f"**{lab}**: {word} ({_count(len(rows), 'run')} on "
                       f"{_count(len(tasks_done), 'task')}); "
                       f"median pooled percentile {beside}")
    v["verdicts"] = "\n".join(f"* {x}" for x in verdict)
    # pooled with the original's stored runs, as `pymoo-sgr study compare` does
    cmp = compare_runs({k: (int(k[-1]), [r for r in paper + mine if r["task_key"] == k])
                        for k in TASKS}, names={k: paper_task(k).name for k in TASKS})
    table = []
    for k in TASKS:
        for lab in order:
            ours = cmp.row(k, lab, "study")
            if ours is None:
                continue
            fam = lab.split(" ")[0] if lab in PAPER_SETTINGS.values() else None
            theirs = cmp.row(k, fam, "original") if fam else None
            table.append([f"`{k}`", lab, str(ours["runs"]),
                          _f(ours["median_percentile"]) if theirs is None else better_pair(
                              ours["median_percentile"], theirs["median_percentile"]),
                          _pct(ours["feasible_share"]), _pct(ours["top15_share"])])
    v["compare_table"] = _table(["task", "algorithm", "runs",
                                 "median pooled percentile (ours / the original's, same "
                                 "algorithm)", "feasible", "in the pooled top 15 %"], table)
    ok = [lab for lab in labels if any(r["label"] == lab for r in mine) and all(
        r["feasible"] for r in mine if r["label"] == lab)]
    v["readme_line"] = (
        f"{README_MARK}: Rank Partitioning on pymoo's own DE, PSO, CMA-ES, GA and NSGA2 and "
        f"on the package's search, beside the paper's GA, PSO and DE ({_n(len(mine))} of "
        f"{_n(meta['expected'])} runs so far, N = {meta['N']}, G = {meta['G']}): "
        + (f"every run of {', '.join(ok)} found a feasible design." if ok else
           "no algorithm has found a feasible design in every run yet."))
    return v


def _value(x: Any) -> str:
    """A parameter as the settings file writes it (true, 0.5, DE/best/1/bin)."""
    return x if isinstance(x, str) else json.dumps(x)


def _count(n: int, word: str) -> str:
    return f"{n} {word}{'' if n == 1 else 's'}"


def _evals(span: Sequence[int] | None) -> str:
    if not span:
        return "–"
    return _n(span[0]) if span[0] == span[1] else f"{_n(span[0])}–{_n(span[1])}"


TEMPLATE = Path(__file__).with_name("third_party_template.md")


def render() -> tuple[str, str]:
    """(the page's text, the README's line)."""
    import string

    v = compute()
    return string.Template(TEMPLATE.read_text(encoding="utf-8")).substitute(v), \
        v["readme_line"]


def readme_with(line: str, text: str) -> str:
    """README text with its third-party line set (added after the replication line)."""
    lines = text.split("\n")
    at = [n for n, x in enumerate(lines) if x.startswith(README_MARK)]
    if len(at) > 1:
        raise SystemExit(f"README.md: more than one line starting with {README_MARK}")
    if at:
        lines[at[0]] = line
    else:
        rep = [n for n, x in enumerate(lines) if x.startswith(R.README_MARK)]
        lines[rep[0] + 1:rep[0] + 1] = ["", line]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    e = sub.add_parser("export")
    e.add_argument("directory", type=Path)
    sub.add_parser("render")
    args = p.parse_args(argv)
    if args.cmd == "export":
        export(args.directory)
    else:
        page, line = render()
        PAGE.write_text(page, encoding="utf-8")
        R.README.write_text(readme_with(line, R.README.read_text(encoding="utf-8")),
                            encoding="utf-8")
        print(f"{PAGE}\n{R.README}: {line}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
