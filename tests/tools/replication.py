"""The replication page: export the study's runs to a CSV, then render docs/replication.md.

Two steps, run from the project root:

    python tests/tools/replication.py export STUDY_DIR [STUDY_DIR ...]
        every finished run of the study folders -> docs/replication/runs.csv (one row per
        run) and docs/replication/study.json (how the studies were run: grid, seeds,
        versions, machine, wall time); also checks that DE best/1 and current-to-best/1 at
        F = 1 give the same run for the same seed (two runs at N = 500, G = 350).
    python tests/tools/replication.py render [--no-figures]
        docs/replication/runs.csv + study.json -> docs/replication.md (from
        tests/tools/replication_template.md), its figures in docs/images/replication/ and
        the README's replication line.

Every number on the page comes from ``render``, which reads only the two files above, the
paper's table (docs/replication/paper_table.json) and the package (the original's stored
runs, the ranking, the statistics); tests/test_replication_page.py renders the page and
checks that the committed one is identical, so the page cannot drift from the data.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import platform
import string
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:  # run as a script: make `tests.tools` importable
    sys.path.insert(0, str(ROOT))

from tests.tools.replication_format import ALPHA, BBBC_ID, BBBC_ORIGINAL  # noqa: E402
from tests.tools.replication_numbers import compute  # noqa: E402

DOCS = ROOT / "docs"
DATA = DOCS / "replication"
FIGURES = DOCS / "images" / "replication"
TEMPLATE = Path(__file__).with_name("replication_template.md")
PAGE = DOCS / "replication.md"
CSV_COLUMNS = ("task", "setting", "run", "seed", "N", "G", "IK_cm", "LtS", "UND_percent",
               "LoS", "LEN_cm", "penalty", "feasible", "wall_time_s")
OBJ = (("IK", "IK_cm"), ("LtS", "LtS"), ("UND", "UND_percent"), ("LoS", "LoS"),
       ("LEN", "LEN_cm"))


# ---------------------------------------------------------------------------- export
def _num(v: Any) -> str:
    if isinstance(v, bool):
        return "Y" if v else "N"
    if isinstance(v, float):
        return str(int(v)) if v.is_integer() else repr(v)
    return str(v)


def _machine() -> str:
    model = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import os

    return f"{os.cpu_count()} cores, {model}, {platform.system()} {platform.machine()}"


def _de_identity(seed: int) -> dict[str, Any]:
    """One run of DE best/1 and of current-to-best/1 at F = 1 with the same seed."""
    import numpy as np
    from pymoo.optimize import minimize

    from pymoo_sgr import DE, SGRProblem, paper_task

    out: dict[str, Any] = {"task": "paper:1", "seed": seed, "N": 500, "G": 350}
    res = {}
    for v in ("best/1", "current-to-best/1"):
        r = minimize(SGRProblem(paper_task(1)), DE(pop_size=500, variant=v, F=1.0),
                     ("n_gen", 350), seed=seed)
        res[v] = r
        out[v] = [float(f) for f in np.asarray(r.F).ravel()]
    a, b = res["best/1"], res["current-to-best/1"]
    out["same_F"] = bool(np.array_equal(a.F, b.F))
    out["max_abs_x_difference"] = float(np.abs(np.asarray(a.X) - np.asarray(b.X)).max())
    return out


def _bbbc_genes(dirs: Sequence[Path]) -> dict[str, dict[str, list[float]]]:
    """Per task: [% of angle genes beyond the joint bounds, % exactly on them] of the best
    designs of our BBBC runs (settings 58, 59) and of the original's stored BBBC runs."""
    import numpy as np

    from pymoo_sgr import SGRProblem, paper_task
    from pymoo_sgr.study import iter_records

    def stats(psis: list[Any], lo: float, hi: float) -> list[float]:
        ang = np.array([p[:-1, 1:] for p in psis])  # the steering joints (not the fixed one)
        return [round(100 * float(np.mean((ang < lo) | (ang > hi))), 1),
                round(100 * float(np.mean((ang == lo) | (ang == hi))), 1)]

    out: dict[str, dict[str, list[float]]] = {}
    recs = [r for d in dirs for r in iter_records(d) if r.get("setting_id") in (BBBC_ID,
                                                                                 BBBC_ORIGINAL)]
    ref = ROOT.parent / "shared" / "reference"
    for k in (1, 2, 3):
        problem = SGRProblem(paper_task(k))
        lo, hi = problem.task.angle_bounds_x
        row: dict[str, list[float]] = {}
        for sid, name in ((BBBC_ID, "ours_textbook"), (BBBC_ORIGINAL, "ours_original_noise")):
            psis = [problem.psi_from_x(np.asarray(r["x"])) for r in recs
                    if r["setting_id"] == sid and r["task_key"] == f"paper:{k}"]
            if psis:
                row[name] = stats(psis, lo, hi)
        s = np.load(ref / f"stored_runs_task{k}.npz")
        row["original"] = stats(list(s["genes"][s["algorithm_guess"] == "BBBC"]), lo, hi)
        out[f"paper:{k}"] = row
    return out


def export(dirs: Sequence[Path]) -> None:
    from pymoo_sgr.study import iter_records, read_manifest

    rows, studies = [], []
    for d in dirs:
        m = read_manifest(d)
        recs = [r for r in iter_records(d) if r.get("status") == "ok"]
        ids = [s["id"] for s in m["settings"]]
        span = (str(ids[0]) if len(ids) == 1 else f"{ids[0]}-{ids[-1]}"
                if ids == list(range(ids[0], ids[-1] + 1)) else ",".join(map(str, ids)))
        finished = sorted(r["finished"] for r in recs)
        studies.append({
            "directory": d.name, "tasks": [t["key"] for t in m["tasks"]], "settings": ids,
            "runs": m["runs"], "N": m["pop_size"], "G": m["n_gen"], "root_seed": m["root_seed"],
            "command": (f"pymoo-sgr study run {d.name} --settings {span} --runs {m['runs']} "
                        f"--pop {m['pop_size']} --gen {m['n_gen']}"),
            "created": m["created"], "first_finished": finished[0] if finished else None,
            "last_finished": finished[-1] if finished else None, "records": len(recs),
            "expected": len(m["tasks"]) * len(ids) * m["runs"],
            "run_time_total_s": round(sum(r["wall_time"] for r in recs), 1),
            "versions": m["versions"],
        })
        for r in recs:
            rows.append({"task": r["task_key"], "setting": r["setting_id"], "run": r["run"],
                         "seed": r["seed"], "N": r["pop_size"], "G": r["n_gen"],
                         **{col: r["F"][i] for i, (_, col) in enumerate(OBJ)},
                         "penalty": r["penalty"], "feasible": r["feasible"],
                         "wall_time_s": round(r["wall_time"], 2)})
    rows.sort(key=lambda r: (r["task"], r["setting"], r["run"]))
    buf = io.StringIO(newline="")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for r in rows:
        w.writerow([_num(r[c]) for c in CSV_COLUMNS])
    DATA.mkdir(parents=True, exist_ok=True)
    (DATA / "runs.csv").write_text(buf.getvalue(), encoding="utf-8")
    meta = {"studies": studies, "machine": _machine(), "bbbc_genes": _bbbc_genes(dirs),
            "de_identity_check": _de_identity(seed=2024)}
    (DATA / "study.json").write_text(json.dumps(meta, indent=1) + "\n", encoding="utf-8")
    print(f"{len(rows)} runs -> {DATA / 'runs.csv'}")


# ---------------------------------------------------------------------------- loading
def load_runs(path: Path = DATA / "runs.csv") -> list[dict[str, Any]]:
    """The CSV's rows with the setting's algorithm, name and comparison label."""
    from pymoo_sgr.algorithms import algorithm_label, known_settings

    known = known_settings()
    out = []
    with open(path, newline="", encoding="utf-8") as f:
        for r in csv.DictReader(f):
            s = known[int(r["setting"])]
            out.append({
                "task_key": r["task"], "setting_id": s.id, "algorithm": s.algorithm,
                "setting_name": s.name, "label": algorithm_label(s.algorithm, s.params),
                "run": int(r["run"]), "seed": int(r["seed"]), "N": int(r["N"]),
                "G": int(r["G"]), **{name: float(r[col]) for name, col in OBJ},
                "penalty": float(r["penalty"]), "feasible": r["feasible"] == "Y",
                "wall_time": float(r["wall_time_s"]),
            })
    return out


def _figures(v: Mapping[str, Any], dest: Path) -> None:
    """The page's figures (and only those: older files in ``dest`` are removed)."""
    from pymoo_sgr.plot.compare import comparison_boxplot
    from pymoo_sgr.plot.study import critical_difference_diagram, rank_boxplot_by_setting

    dest.mkdir(parents=True, exist_ok=True)
    written = {"original_comparison.png"}
    cmp = v["_cmp"]
    fig = comparison_boxplot(cmp.pooled, [(k, f"{k}: {n}") for k, _, n in cmp.tasks],
                             cmp.labels)
    fig.savefig(dest / "original_comparison.png", dpi=90)
    for tf in v["_tests"]:
        slug = tf.task_key.replace(":", "-")
        if tf.task_key == "paper:3":
            rank_boxplot_by_setting(v["_ranks"], tf.task_key,
                                    title=f"{tf.task_key}: global ranks per setting").savefig(
                dest / f"rank_by_setting_{slug}.png", dpi=90)
            written.add(f"rank_by_setting_{slug}.png")
        if tf.ok:
            labels = [f"{s} {n}" for s, n in zip(tf.setting_ids, tf.names, strict=True)]
            critical_difference_diagram(
                tf.result.mean_ranks, labels, tf.critical_difference, algorithms=tf.algorithms,
                title=f"{tf.task_key}: mean ranks over {len(tf.blocks)} runs, "
                      f"Bonferroni–Dunn α = {ALPHA:g}").savefig(dest / f"cd_{slug}.png", dpi=90)
            written.add(f"cd_{slug}.png")
    for old in dest.glob("*.png"):
        if old.name not in written:
            old.unlink()


README = ROOT / "README.md"
README_MARK = "**[Replication](docs/replication.md)**"


def render(figures: bool = True) -> tuple[str, str]:
    """(the page's text, the README's replication line); with ``figures`` the page's
    figures are written to docs/images/replication/."""
    rows = load_runs()
    meta = json.loads((DATA / "study.json").read_text(encoding="utf-8"))
    paper = json.loads((DATA / "paper_table.json").read_text(encoding="utf-8"))
    v = compute(rows, meta, paper)
    if figures:
        _figures(v, FIGURES)
    text = string.Template(TEMPLATE.read_text(encoding="utf-8")).substitute(
        {k: x for k, x in v.items() if not k.startswith("_")})
    return text, v["readme_line"]


def readme_with(line: str, text: str) -> str:
    """README text with its replication line (the one starting with README_MARK) set."""
    lines = text.split("\n")
    at = [n for n, x in enumerate(lines) if x.startswith(README_MARK)]
    if len(at) != 1:
        raise SystemExit(f"README.md: expected one line starting with {README_MARK}")
    lines[at[0]] = line
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    e = sub.add_parser("export")
    e.add_argument("dirs", nargs="+", type=Path)
    r = sub.add_parser("render")
    r.add_argument("--no-figures", action="store_true")
    args = p.parse_args(argv)
    if args.cmd == "export":
        export(args.dirs)
    else:
        page, line = render(figures=not args.no_figures)
        PAGE.write_text(page, encoding="utf-8")
        README.write_text(readme_with(line, README.read_text(encoding="utf-8")),
                          encoding="utf-8")
        print(f"{PAGE}\n{README}: {line}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
