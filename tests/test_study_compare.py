"""``study compare``: a study's runs pooled and ranked with the original's stored runs."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from pymoo_sgr import SGRProblem, paper_task
from pymoo_sgr.cli import main
from pymoo_sgr.study.compare import (
    COMPARISON_COLUMNS,
    ComparisonWarning,
    compare,
    compare_runs,
    paper_task_number,
)
from pymoo_sgr.study.data import StudyAnalysisError
from pymoo_sgr.study.original import LABEL_NOTE, original_runs
from pymoo_sgr.study.seeds import run_seed
from pymoo_sgr.task import task_to_dict


@pytest.fixture(autouse=True)
def _hand_made_records(monkeypatch):
    """The records here are made by hand (worked numbers, x all zeros), so no x gives
    them: the analysis's re-evaluation of every record (study.recheck) is left out."""
    import pymoo_sgr.study.recheck

    monkeypatch.setattr(pymoo_sgr.study.recheck, "recheck_records", lambda *a, **k: None)

REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference"


def run(label: str, ik: float, lts: float = 6, und: float = 50, los: float = 2,
        length: float = 200.0, penalty: float = 0.0, **extra: Any) -> dict[str, Any]:
    return {"label": label, "algorithm": label.split(" (")[0], "IK": ik, "LtS": lts,
            "UND": und, "LoS": los, "LEN": length, "penalty": penalty,
            "feasible": penalty == 0.0, **extra}


def test_hand_pooled_small_case():
    """Three study runs and four original runs of one task, ranked by hand: IK + penalty in
    bins of 0.5 cm first, then LtS, UND, LoS, LEN in bins of 5 cm."""
    study = [run("GA", 0.05, setting_id=1, run=1),       # bin 0, LtS 6      -> 1
             run("PSO", 0.60, und=25, setting_id=13, run=1),  # bin 0.5, UND 25 -> 3
             run("BBBC", 1.20, setting_id=58, run=1)]    # bin 1.0          -> 5
    original = [{k: v for k, v in run("GA", 0.20, lts=7, index=0).items() if k != "label"},
                {k: v for k, v in run("PSO", 0.70, und=30, index=1).items() if k != "label"},
                {k: v for k, v in run("DE", 0.10, penalty=100.0, index=2).items()
                 if k != "label"},                       # f1' = 100.1: worst -> 7
                {k: v for k, v in run("BBBC", 3.0, index=3).items() if k != "label"}]
    cmp = compare_runs({"paper:1": (1, study)}, original={1: original})
    got = {(r["side"], r["label"]): (r["rank"], r["percentile"], r["in_top"])
           for r in cmp.pooled}
    # 7 pooled runs: percentile = 100 (rank - 1) / 6; top 15 % = rank <= ceil(1.05) = 2
    assert got == {("study", "GA"): (1, 0.0, True), ("original", "GA"): (2, 100 / 6, True),
                   ("study", "PSO"): (3, 200 / 6, False),
                   ("original", "PSO"): (4, 50.0, False),
                   ("study", "BBBC"): (5, 400 / 6, False),
                   ("original", "BBBC"): (6, 500 / 6, False),
                   ("original", "DE"): (7, 100.0, False)}
    rows = {(r["algorithm"], r["side"]): r for r in cmp.rows}
    assert list(rows) == [("GA", "study"), ("GA", "original"), ("PSO", "study"),
                          ("PSO", "original"), ("DE", "original"), ("BBBC", "study"),
                          ("BBBC", "original")]
    assert rows[("DE", "original")] == {
        "task": "paper:1", "algorithm": "DE", "side": "original", "runs": 1,
        "median_percentile": 100.0, "feasible_share": 0.0, "top15_share": 0.0}
    assert rows[("GA", "original")]["top15_share"] == 1.0
    assert set(cmp.rows[0]) == set(COMPARISON_COLUMNS)
    assert cmp.pooled[0]["setting_id"] == 1 and cmp.pooled[-1]["index"] == 3
    assert cmp.notes == [LABEL_NOTE]


def test_ties_share_a_rank_and_medians_and_shares_per_side():
    same = run("GA", 0.3, setting_id=1, run=1)
    study = [same, {**same, "run": 2}, run("GA", 4.2, setting_id=1, run=3),
             run("BBBC (original noise)", 0.4, und=60, setting_id=59, run=1)]
    original = [{**{k: v for k, v in same.items() if k != "label"}, "index": 0},
                {k: v for k, v in run("BBBC", 0.1, und=70, index=1).items() if k != "label"}]
    cmp = compare_runs({"paper:2": (2, study)}, original={2: original})
    ranks = [r["rank"] for r in cmp.pooled]
    # the three identical designs tie at rank 1 (1224 ranking); then 0.4/UND 60, 0.1/UND 70
    assert ranks == [1, 1, 6, 4, 1, 5]
    ga = cmp.row("paper:2", "GA", "study")
    assert ga["runs"] == 3 and ga["median_percentile"] == 0.0
    assert ga["top15_share"] == pytest.approx(2 / 3)  # top = rank <= ceil(0.9) = 1
    assert cmp.row("paper:2", "BBBC (original noise)", "study")["median_percentile"] == 60.0
    assert cmp.row("paper:2", "BBBC", "study") is None
    assert cmp.labels == ["GA", "BBBC", "BBBC (original noise)"]


def test_original_table_matches_the_reference():
    tables = {k: original_runs(k) for k in (1, 2, 3)}
    assert [len(t) for t in tables.values()] == [1400, 1400, 1400]
    for t in tables.values():
        counts = {a: sum(r["algorithm"] == a for r in t) for a in ("GA", "PSO", "DE", "BBBC")}
        assert counts == {"GA": 240, "PSO": 780, "DE": 360, "BBBC": 20}
    with pytest.raises(StudyAnalysisError, match="paper tasks"):
        original_runs(4)
    if not REFERENCE.is_dir():
        pytest.skip("../shared/reference is not here")
    from tests.tools.build_original_runs import OUT, build

    assert build(REFERENCE) == OUT.read_text(encoding="utf-8")  # the shipped file is current
    s = np.load(REFERENCE / "stored_runs_task3.npz")
    np.testing.assert_array_equal([r["IK"] for r in tables[3]], s["ik_raw"])
    np.testing.assert_array_equal([r["penalty"] for r in tables[3]], s["penalty"])


def test_paper_tasks_are_recognised_by_content():
    assert [paper_task_number(task_to_dict(paper_task(k))) for k in (1, 2, 3)] == [1, 2, 3]
    moved = task_to_dict(paper_task(2))
    moved["home_base"] = {**moved.get("home_base", {}), "position": [1.0, 0.0, 0.0]}
    assert paper_task_number(moved) is None
    assert paper_task_number({}) is None


#: A design of paper task 1 within its bounds (the records' numbers are made by hand).
_X1 = SGRProblem(paper_task(1)).xl.tolist()


def write_study(d: Path, records: list[tuple[int, int, list[float], float]], pop: int = 500,
                gen: int = 350) -> None:
    """A study of paper:1 and one file task; records: (setting, run, F, penalty)."""
    settings = {58: ("BBBC", "BBBC", {}),
                59: ("BBBC", "BBBC original noise", {"noise": "original"})}
    other = task_to_dict(paper_task(1))
    other["name"] = "my-task"
    other["home_base"] = {**other.get("home_base", {}), "position": [0.0, 1.0, 0.0]}
    tasks = [{"key": "paper:1", "slug": "paper-1", "name": "paper-task-1",
              "task": task_to_dict(paper_task(1))},
             {"key": "mine.yaml", "slug": "mine-0000", "name": "my-task", "task": other}]
    manifest = {"schema": 1, "kind": "pymoo_sgr.study", "tasks": tasks,
                "settings": [{"id": i, "algorithm": a, "name": n, "params": p}
                             for i, (a, n, p) in settings.items()],
                "runs": 2, "pop_size": pop, "n_gen": gen, "root_seed": 0,
                "created": "2025-01-01T00:00:00", "versions": {}}
    d.mkdir(parents=True)
    (d / "manifest.json").write_text(json.dumps(manifest))
    for sid, r, F, pen in records:
        a, name, params = settings[sid]
        rec = {"schema": 1, "status": "ok", "task_key": "paper:1", "task_slug": "paper-1",
               "task_name": "paper-task-1", "setting_id": sid, "algorithm": a,
               "setting_name": name, "params": params, "run": r,
               "seed": run_seed(0, paper_task(1), sid, r),  # the seed the manifest implies
               "pop_size": pop, "n_gen": gen, "x": _X1, "F": F, "G": [0.0] * 18,
               "penalty": pen, "feasible": pen == 0.0,
               "objectives": dict(zip(("IK", "LtS", "UND", "LoS", "LEN"), F, strict=True)),
               "wall_time": 1.0}
        p = d / "runs" / "paper-1" / f"s{sid:03d}" / f"r{r:03d}.json"
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(json.dumps(rec))


def read_csv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def test_compare_a_study_directory_through_the_cli(tmp_path, capsys):
    d = tmp_path / "study"
    # a design better than every stored one (all objectives 0, LEN 10 cm) and one worse
    # than all (penalty far above the original's largest)
    write_study(d, [(58, 1, [0.0, 0.0, 0.0, 0.0, 10.0], 0.0),
                    (59, 1, [90.0, 40.0, 100.0, 40.0, 900.0], 1e7)], pop=50, gen=20)
    assert main(["study", "compare", str(d)]) == 0
    out, err = capsys.readouterr()
    assert out.strip() == str(d / "report" / "original_comparison.md")
    assert "warning: this study ran N = 50, G = 20" in err
    assert "not compared (not a paper task): mine.yaml" in err
    rows = read_csv(d / "report" / "original_comparison.csv")
    assert list(rows[0]) == list(COMPARISON_COLUMNS)
    by = {(r["algorithm"], r["side"]): r for r in rows}
    assert by[("BBBC", "study")]["median_percentile"] == "0.0"
    assert by[("BBBC (original noise)", "study")]["median_percentile"] == "100.0"
    assert by[("BBBC (original noise)", "study")]["feasible_share"] == "0.0"
    assert by[("GA", "original")]["runs"] == "240" and ("GA", "study") not in by
    assert {r["task"] for r in rows} == {"paper:1"}
    text = (d / "report" / "original_comparison.md").read_text(encoding="utf-8")
    assert "certain" in text and "GA is certain" in text
    assert "2 runs of this study + 1400 of the original = 1402 pooled" in text
    assert "Best of the pool: this study's BBBC (setting 58, run 1)" in text
    assert "| BBBC (original noise) | 1 / 20 | 100.0 / " in text
    assert "partial study: 2 of 4 runs" in text
    assert (d / "report" / "original_comparison.png").stat().st_size > 10_000
    with pytest.warns(ComparisonWarning, match="N = 50"):
        compare(d, out=tmp_path / "elsewhere")
    assert (tmp_path / "elsewhere" / "original_comparison.csv").is_file()


def test_compare_at_the_original_budget_does_not_warn(tmp_path, recwarn):
    d = tmp_path / "study"
    write_study(d, [(58, 1, [1.0, 6.0, 50.0, 2.0, 200.0], 0.0)])
    cmp = compare(d)
    assert not [w for w in recwarn if "budget" in str(w.message)]
    assert cmp.warnings == ["not compared (not a paper task): mine.yaml"]


def test_compare_needs_a_paper_task_with_runs(tmp_path, capsys):
    d = tmp_path / "study"
    write_study(d, [])
    with pytest.raises(StudyAnalysisError, match="no finished run of a paper task"):
        compare(d)
    assert main(["study", "compare", str(tmp_path / "nope")]) == 1
    assert "does not exist" in capsys.readouterr().err
