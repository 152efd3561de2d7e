"""Study analysis (pymoo_sgr.study.analysis/report, pymoo_sgr.plot.study) on synthetic and
real tiny study directories written in the study contract's layout."""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.image import imread
from scipy.stats import friedmanchisquare

from conftest import all_outputs
from pymoo_sgr.algorithms import paper_settings
from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.plot.study import (
    _cliques,
    critical_difference_diagram,
    rank_boxplot_by_algorithm,
    rank_boxplot_by_setting,
)
from pymoo_sgr.study.analysis import best_designs, friedman_per_task, global_ranks, top_share
from pymoo_sgr.study.checks import _design_sizes
from pymoo_sgr.study.data import StudyAnalysisError, load_study
from pymoo_sgr.study.report import analyze
from pymoo_sgr.study.seeds import run_seed
from pymoo_sgr.study.stats import friedman
from pymoo_sgr.task import paper_task, task_to_dict


@pytest.fixture(autouse=True)
def _hand_made_records(monkeypatch):
    """The records here are made by hand (worked numbers, x all zeros), so no x gives
    them: the analysis's re-evaluation of every record (study.recheck) is left out."""
    import pymoo_sgr.study.recheck

    monkeypatch.setattr(pymoo_sgr.study.recheck, "recheck_records", lambda *a, **k: None)

# the paper's settings 1, 2, 13, 40 (a manifest's paper ids carry the paper's settings)
SETTINGS = [{"id": s.id, "algorithm": s.algorithm, "name": s.name, "params": s.params}
            for s in paper_settings() if s.id in (1, 2, 13, 40)]
TASKS = [{"key": "paper:1", "slug": "paper-1", "name": "Task 1"},
         {"key": "paper:2", "slug": "paper-2", "name": "Task 2"}]


def write_json(path: Path, obj: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(obj), encoding="utf-8")


def write_manifest(d: Path, tasks=TASKS, settings=SETTINGS, runs: int = 3) -> None:
    write_json(d / "manifest.json", {
        "schema": 1, "kind": "pymoo_sgr.study",
        "tasks": [{**t, "task": task_to_dict(paper_task(t["key"]))} for t in tasks],
        "settings": settings, "runs": runs,
        "pop_size": 10, "n_gen": 3, "root_seed": 0, "created": "2025-01-01T00:00:00",
        "versions": {"pymoo_sgr": "test"},
    })


def _spec(task: dict, setting: dict, run: int) -> dict[str, Any]:
    return {"schema": 1, "task_key": task["key"], "task_slug": task["slug"],
            "task_name": task["name"], "setting_id": setting["id"],
            "algorithm": setting["algorithm"], "setting_name": setting["name"],
            "params": setting["params"], "run": run,
            "seed": run_seed(0, paper_task(task["key"]), setting["id"], run),
            "pop_size": 10, "n_gen": 3}


def _path(d: Path, task: dict, sid: int, run: int, failed: bool = False) -> Path:
    name = f"r{run:03d}.failed.json" if failed else f"r{run:03d}.json"
    return d / "runs" / task["slug"] / f"s{sid:03d}" / name


def _lower_bounds(key: str, n_var: int) -> list[float]:
    """A valid x (the decision bounds' lower corner) for a record made up for a test."""
    from pymoo_sgr import SGRProblem

    xl = SGRProblem(paper_task(key)).xl
    assert xl.size == n_var
    return xl.tolist()


def write_ok(d: Path, task: dict, setting: dict, run: int, F, penalty: float = 0.0,
             **extra: Any) -> None:
    n_var, n_g = _design_sizes(task_to_dict(paper_task(task["key"])))  # as a run writes
    rec = {**_spec(task, setting, run), "status": "ok", "n_eval": 30, "wall_time": 0.5,
           "attempts": 1, "x": _lower_bounds(task["key"], n_var), "F": list(F),
           "G": [0.0] * n_g,
           "penalty": penalty,
           "feasible": penalty == 0.0,
           "objectives": dict(zip(("IK", "LtS", "UND", "LoS", "LEN"), F, strict=False)),
           "versions": {}, "finished": "2025-01-01T00:00:00", **extra}
    write_json(_path(d, task, setting["id"], run), rec)


def write_failed(d: Path, task: dict, setting: dict, run: int) -> None:
    write_json(_path(d, task, setting["id"], run, failed=True), {
        **_spec(task, setting, run), "status": "failed", "attempts": 3,
        "errors": [{"type": "RuntimeError", "message": "boom", "traceback": ""}],
        "versions": {}, "finished": "2025-01-01T00:00:00"})


S = {s["id"]: s for s in SETTINGS}
T1, T2 = TASKS

#: task 1: (setting, run) -> (IK cm, penalty, LtS); UND 10, LoS 3, LEN 100 cm for all
TASK1 = {
    (1, 1): (0.10, 0.0, 2), (1, 2): (0.30, 0.0, 2), (1, 3): (0.10, 0.0, 2),  # r1, r3 tie
    (2, 1): (0.60, 0.0, 2), (2, 2): (0.20, 0.0, 1), (2, 3): (0.05, 100.0, 2),
    (13, 1): (1.20, 0.0, 2), (13, 2): (0.70, 0.0, 2), (13, 3): (2.00, 0.0, 2),
    (40, 1): (0.15, 0.0, 2), (40, 2): (0.90, 0.0, 2),  # (40, 3) failed
}
#: the expected global ranks: bins of f1' = IK + penalty (0.5 cm), then LtS, ...
EXPECTED_RANK = {(2, 2): 1, (1, 1): 2, (1, 3): 2, (40, 1): 4, (1, 2): 5, (2, 1): 6,
                 (13, 2): 7, (40, 2): 8, (13, 1): 9, (13, 3): 10, (2, 3): 11}


@pytest.fixture
def study(tmp_path: Path) -> Path:
    d = tmp_path / "study"
    write_manifest(d)
    for (sid, run), (ik, pen, lts) in TASK1.items():
        write_ok(d, T1, S[sid], run, [ik, lts, 10, 3, 100.0], pen)
    write_failed(d, T1, S[40], 3)
    write_failed(d, T1, S[1], 1)  # superseded by its ok record: must not count
    for run, ik in ((1, 0.4), (2, 0.2), (3, 0.2)):  # task 2: only setting 1 has runs
        write_ok(d, T2, S[1], run, [ik, 0, 0, 2, 50.0])
    (d / "runs" / "paper-2" / "s001" / ".r004.json.x.tmp").write_text("{")  # never counts
    return d


def test_load_study_tidy_rows_counts_and_failures(study: Path):
    data = load_study(study)
    assert [t["key"] for t in data.tasks] == ["paper:1", "paper:2"]
    assert [t["position"] for t in data.tasks] == [1, 2]
    assert len(data.rows) == len(TASK1) + 3 and data.runs_expected == 3
    row = data.rows[0]
    assert (row["task_key"], row["setting_id"], row["run"]) == ("paper:1", 1, 1)
    assert row["IK"] == 0.10 and row["LEN"] == 100.0 and row["feasible"] is True
    assert set(row) >= {"algorithm", "setting_name", "LtS", "UND", "LoS", "penalty",
                        "wall_time"}
    assert data.failed == {("paper:1", 40): 1}
    cells = {(c["task_key"], c["setting_id"]): c for c in data.counts()}
    assert len(cells) == 8
    c40 = cells[("paper:1", 40)]
    assert (c40["ok"], c40["failed"], c40["expected"], c40["missing"]) == (2, 1, 3, 0)
    assert (cells[("paper:2", 2)]["ok"], cells[("paper:2", 2)]["missing"]) == (0, 3)
    assert cells[("paper:1", 1)]["failed"] == 0
    assert data.notes == []


def test_global_ranks_with_ties(study: Path):
    data = load_study(study)
    ranks = global_ranks(data)
    t1 = {(r["setting_id"], r["run"]): r for r in ranks if r["task_key"] == "paper:1"}
    assert {k: r["rank"] for k, r in t1.items()} == EXPECTED_RANK
    assert all(r["total"] == 11 for r in t1.values())
    # the tie keeps unique positions in the Rank Partitioning order (record order)
    assert (t1[(1, 1)]["order"], t1[(1, 3)]["order"]) == (2, 3)
    assert sorted(r["order"] for r in t1.values()) == list(range(1, 12))
    t2 = {r["run"]: r["rank"] for r in ranks if r["task_key"] == "paper:2"}
    assert t2 == {2: 1, 3: 1, 1: 3}  # runs 2 and 3 are identical
    # IK is binned at 0.5 cm by default; a finer bin changes the order inside bin 0
    fine = {(r["setting_id"], r["run"]): r["rank"]
            for r in global_ranks(data, bins={"IK": 0.01}) if r["task_key"] == "paper:1"}
    assert (fine[(1, 1)], fine[(1, 3)], fine[(40, 1)], fine[(2, 2)]) == (1, 1, 3, 4)


def test_best_designs_marks_overall_best(study: Path):
    data = load_study(study)
    best = best_designs(data)
    t1 = [b for b in best if b["task_key"] == "paper:1"]
    assert [b["algorithm"] for b in t1] == ["GA", "PSO", "DE"]
    got = {b["algorithm"]: (b["setting_id"], b["run"], b["rank"], b["overall_best"]) for b in t1}
    assert got == {"GA": (2, 2, 1, True), "PSO": (13, 2, 7, False), "DE": (40, 1, 4, False)}
    ga = t1[0]
    assert (ga["IK"], ga["LtS"], ga["UND"], ga["LoS"], ga["LEN"]) == (0.2, 1, 10, 3, 100.0)
    assert ga["total"] == 11 and ga["feasible"] is True
    t2 = [b for b in best if b["task_key"] == "paper:2"]
    assert len(t2) == 1 and t2[0]["run"] == 2 and t2[0]["overall_best"]
    # how far the run's design (its x decoded on the manifest's task) misses its targets
    from pymoo_sgr import SGRProblem

    design = SGRProblem(paper_task(1)).decode(SGRProblem(paper_task(1)).xl)
    assert ga["max_approach_deg"] == max(c.approach_error for c in design.configurations)
    assert ga["max_tip_cm"] == max(c.tip_distance for c in design.configurations)
    assert ga["missed_targets"] == len(design.missed_targets()) > 0


def test_top_share_counts_ties_and_normalises(study: Path):
    data = load_study(study)
    sh = {(s["task_key"], s["algorithm"]): s for s in top_share(data, fraction=0.15)}
    ga = sh[("paper:1", "GA")]
    # n_top = ceil(0.15 * 11) = 2, but ranks 2, 2 tie: three runs in the top set
    assert (ga["n_top_total"], ga["n_top"], ga["n_runs"]) == (3, 3, 6)
    assert ga["share"] == 1.0 and ga["run_share"] == pytest.approx(6 / 11)
    assert ga["normalised"] == pytest.approx(11 / 6) and ga["in_top_rate"] == 0.5
    assert sh[("paper:1", "PSO")]["n_top"] == 0 and sh[("paper:1", "DE")]["share"] == 0.0
    half = {(s["task_key"], s["algorithm"]): s for s in top_share(data, fraction=0.5)}
    assert half[("paper:1", "GA")]["n_top"] == 5 and half[("paper:1", "DE")]["n_top"] == 1
    assert half[("paper:1", "DE")]["normalised"] == pytest.approx((1 / 6) / (2 / 11))
    with pytest.raises(StudyAnalysisError, match="fraction"):
        top_share(data, fraction=0.0)


def test_friedman_per_task_partial_and_single_setting(study: Path):
    data = load_study(study)
    t1, t2 = friedman_per_task(data)
    assert t1.setting_ids == [1, 2, 13, 40] and t1.blocks == [1, 2]
    assert t1.dropped_blocks == [3] and t1.ok and t1.excluded_settings == []
    # blocks = runs 1 and 2, values = global ranks of settings 1, 2, 13, 40
    values = np.array([[2, 6, 9, 4], [5, 1, 7, 8]], dtype=float)
    np.testing.assert_allclose(t1.result.mean_ranks, [1.5, 2.0, 3.5, 3.0])
    ref = friedmanchisquare(*values.T)
    assert t1.result.statistic == pytest.approx(float(ref.statistic))
    assert t1.result.p_value == pytest.approx(float(ref.pvalue))
    assert len(t1.pairwise) == 6 and t1.critical_difference > 0
    assert t1.reason is None
    assert not t2.ok and t2.result is None and t2.pairwise is None
    assert "not enough data" in t2.reason and "1 setting" in t2.reason
    assert t2.excluded_settings == [2, 13, 40]


def test_friedman_needs_two_complete_blocks(tmp_path: Path):
    d = tmp_path / "s"
    write_manifest(d, tasks=[T1], settings=SETTINGS[:2], runs=2)
    write_ok(d, T1, S[1], 1, [0.1, 1, 0, 1, 10.0])
    write_ok(d, T1, S[2], 1, [0.9, 1, 0, 1, 10.0])
    write_ok(d, T1, S[1], 2, [0.1, 1, 0, 1, 10.0])  # setting 2 run 2 missing
    (tf,) = friedman_per_task(load_study(d))
    assert not tf.ok and "1 complete block" in tf.reason and tf.dropped_blocks == [2]
    report = analyze(d)
    assert "not enough data" in report.read_text()
    assert not (report.parent / "friedman_bonferroni_dunn_paper-1.csv").exists()


def read_csv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def check_report_links(report: Path) -> list[str]:
    text = report.read_text(encoding="utf-8")
    links = re.findall(r"\]\(([^)]+)\)", text)
    assert links
    for link in links:
        assert not link.startswith(("/", "http")), link
        assert (report.parent / link).is_file(), f"report.md links a missing file: {link}"
    return links


def check_png(path: Path) -> None:
    img = imread(path)
    assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100


def test_analyze_writes_report_and_csvs(study: Path):
    report = analyze(study)
    out = study / "report"
    assert report == out / "report.md"
    ranks = read_csv(out / "ranks.csv")
    assert len(ranks) == 14
    got = {(int(r["setting_id"]), int(r["run"])): int(r["rank"]) for r in ranks
           if r["task_key"] == "paper:1"}
    assert got == EXPECTED_RANK
    assert {r["total"] for r in ranks if r["task_position"] == "1"} == {"11"}
    assert ranks[0]["feasible"] == "Y" and float(ranks[0]["IK"]) == 0.10
    best = read_csv(out / "best_designs.csv")
    assert [(b["task_key"], b["algorithm"], b["overall_best"]) for b in best] == [
        ("paper:1", "GA", "Y"), ("paper:1", "PSO", "N"), ("paper:1", "DE", "N"),
        ("paper:2", "GA", "Y")]
    pairs = read_csv(out / "friedman_bonferroni_dunn_paper-1.csv")
    assert list(pairs[0]) == ["setting_i", "setting_j", "name_i", "name_j", "mean_rank_i",
                              "mean_rank_j", "z", "p", "p_adjusted", "significant"]
    assert [(p["setting_i"], p["setting_j"]) for p in pairs] == [
        ("1", "2"), ("1", "13"), ("1", "40"), ("2", "13"), ("2", "40"), ("13", "40")]
    assert pairs[1]["name_j"] == "PSO ω=0.6 c1=0.5 c2=0.5"
    se = np.sqrt(4 * 5 / (6 * 2))
    assert float(pairs[1]["z"]) == pytest.approx((1.5 - 3.5) / se)
    assert {p["significant"] for p in pairs} == {"N"}  # 2 blocks: nothing is significant
    assert not (out / "friedman_bonferroni_dunn_paper-2.csv").exists()
    shares = read_csv(out / "top_share.csv")
    assert [(s["algorithm"], s["n_top"]) for s in shares if s["task_key"] == "paper:1"] == [
        ("GA", "3"), ("PSO", "0"), ("DE", "0")]
    counts = read_csv(out / "counts.csv")
    c = next(c for c in counts if c["task_key"] == "paper:1" and c["setting_id"] == "40")
    assert (c["ok"], c["failed"], c["expected"]) == ("2", "1", "3")
    fr = read_csv(out / "friedman.csv")
    assert fr[0]["n_blocks"] == "2" and fr[0]["n_blocks_dropped"] == "1"
    assert "not enough data" in fr[1]["note"]
    for name in ("rank_by_algorithm_paper-1.png", "rank_by_setting_paper-1.png",
                 "cd_paper-1.png", "rank_by_algorithm_paper-2.png",
                 "rank_by_setting_paper-2.png"):
        check_png(out / name)
    assert not (out / "cd_paper-2.png").exists()
    links = check_report_links(report)
    assert "cd_paper-1.png" in links and "friedman_bonferroni_dunn_paper-1.csv" in links
    text = report.read_text(encoding="utf-8")
    assert "2/3 (1 failed)" in text and "0/3" in text  # runs per cell vs expected
    assert "**GA**" in text  # the overall best row in bold
    assert "**not enough data" in text
    assert "Top-ranked setting: **1 GA α=0.500 pm=0.2**" in text
    # tasks are named by their key, not numbered by their position in the manifest
    assert "## Task `paper:1`: Task 1" in text and "## Task `paper:2`: Task 2" in text
    # another output folder
    other = analyze(study, out=study / "elsewhere")
    assert other.parent == study / "elsewhere" and (other.parent / "ranks.csv").is_file()


def test_bad_inputs_raise_clear_errors(tmp_path: Path, study: Path):
    with pytest.raises(StudyAnalysisError, match="does not exist"):
        load_study(tmp_path / "nope")
    (tmp_path / "empty").mkdir()
    with pytest.raises(SGRError, match="manifest"):
        load_study(tmp_path / "empty")
    write_ok(study, T1, S[40], 3, [0.1, 1, 0, 1])  # F with 4 values
    with pytest.raises(StudyAnalysisError, match=r"F must be a list of 5"):
        load_study(study)
    write_ok(study, T1, S[40], 3, [0.1, 1, 0, 1, "long"])
    with pytest.raises(StudyAnalysisError, match=r"F\[LEN\]"):
        load_study(study)


def test_empty_study_and_nan_objectives(tmp_path: Path):
    d = tmp_path / "s"
    write_manifest(d, tasks=[T1], settings=SETTINGS[:3], runs=2)
    report = analyze(d)
    assert "No finished runs yet" in report.read_text() and len(read_csv(
        report.parent / "ranks.csv")) == 0
    check_report_links(report)
    # NaN is written as null and ranks last (like +inf)
    write_ok(d, T1, S[1], 1, [None, 1, 0, 1, 10.0])
    write_ok(d, T1, S[2], 1, [5.0, 1, 0, 1, 10.0])
    ranks = {r["setting_id"]: r["rank"] for r in global_ranks(load_study(d))}
    assert ranks == {2: 1, 1: 2}
    assert "0/2" in analyze(d).read_text()


def test_plots_return_figures(study: Path):
    ranks = global_ranks(load_study(study))
    for fn in (rank_boxplot_by_algorithm, rank_boxplot_by_setting):
        fig = fn(ranks, "paper:1")
        assert isinstance(fig, Figure)
        ax = fig.axes[0]
        assert ax.yaxis_inverted()  # rank 1 (best) at the top
    labels = [t.get_text() for t in rank_boxplot_by_setting(ranks, "paper:1").axes[0]
              .get_xticklabels()]
    assert labels == ["1", "2", "13", "40"]
    with pytest.raises(SGRError, match="no ranked runs"):
        rank_boxplot_by_algorithm(ranks, "paper:9")


def test_cd_diagram_58_settings_and_cliques(tmp_path: Path):
    rng = np.random.default_rng(5)
    k = 58
    res = friedman(rng.normal(size=(50, k)) + np.linspace(0, 3, k))
    algs = ["GA"] * 12 + ["PSO"] * 27 + ["DE"] * 18 + ["BBBC"]
    names = [f"#{i + 1}" for i in range(k)]
    fig = critical_difference_diagram(res.mean_ranks, names, 9.0, algs)
    texts = [t.get_text() for t in fig.axes[0].texts]
    labelled = [t for t in texts if "#" in t]
    assert len(labelled) == 15  # best 10 and worst 5
    best = int(np.argmin(res.mean_ranks))
    assert any(t.startswith(f"{names[best]} (") for t in labelled)
    fig.savefig(tmp_path / "cd.png")
    check_png(tmp_path / "cd.png")
    small = critical_difference_diagram([1.2, 2.0, 3.1, 3.7], list("ABCD"), 1.0)
    small_texts = {t.get_text() for t in small.axes[0].texts}
    # few settings: all labelled, best half on the left, worst half on the right
    assert {"A (1.20)", "B (2.00)", "(3.10) C", "(3.70) D", "CD = 1.00"} <= small_texts
    assert _cliques(np.array([1.0, 1.5, 3.0, 3.2]), 1.0) == [(0, 1), (2, 3)]
    assert _cliques(np.array([1.0, 1.9, 2.8, 3.7]), 1.0) == [(0, 1), (1, 2), (2, 3)]
    assert _cliques(np.array([1.0, 3.0]), 1.0) == []
    with pytest.raises(SGRError, match="cd"):
        critical_difference_diagram([1, 2], ["a", "b"], 0.0)
    with pytest.raises(SGRError, match="names"):
        critical_difference_diagram([1, 2], ["a"], 1.0)


# ----------------------------------------------------------------------------- real runs


def _real_record(problem, task_entry, setting, run: int, seed: int) -> dict[str, Any]:
    from pymoo.optimize import minimize

    res = minimize(problem, setting.build(pop_size=10), ("n_gen", 3), seed=seed)
    out = all_outputs(problem, np.atleast_2d(res.X))
    F = out["F"][0].tolist()
    pen = float(out["sgr_penalty"][0])
    return {
        "schema": 1, "status": "ok", "task_key": task_entry["key"],
        "task_slug": task_entry["slug"], "task_name": task_entry["name"],
        "setting_id": setting.id, "algorithm": setting.algorithm, "setting_name": setting.name,
        "params": setting.params, "run": run, "seed": seed, "pop_size": 10, "n_gen": 3,
        "n_eval": 30, "wall_time": 0.1, "attempts": 1, "x": res.X.tolist(), "F": F,
        "G": out["G"][0].tolist(), "penalty": pen, "feasible": pen == 0.0,
        "objectives": dict(zip(("IK", "LtS", "UND", "LoS", "LEN"), F, strict=True)),
        "versions": {}, "finished": "2025-01-01T00:00:00",
    }


def test_real_tiny_runs_end_to_end(tmp_path: Path):
    from pymoo_sgr import SGRProblem, paper_settings, paper_task, rank_partitioning

    d = tmp_path / "real"
    task_entry = {"key": "paper:1", "slug": "paper-1", "name": "paper task 1"}
    chosen = [s for s in paper_settings() if s.id in (1, 13)]
    write_manifest(d, tasks=[task_entry],
                   settings=[{"id": s.id, "algorithm": s.algorithm, "name": s.name,
                              "params": s.params} for s in chosen], runs=2)
    problem = SGRProblem(paper_task(1))
    recs = []
    for s in chosen:
        for run in (1, 2):
            rec = _real_record(problem, task_entry, s, run,
                               seed=run_seed(0, paper_task(1), s.id, run))
            write_json(_path(d, task_entry, s.id, run), json.loads(json.dumps(rec)))
            recs.append(rec)
    report = analyze(d)
    ranks = read_csv(report.parent / "ranks.csv")
    assert len(ranks) == 4
    order = rank_partitioning(np.array([r["F"] for r in recs]),
                              penalty=np.array([r["penalty"] for r in recs]))
    best = recs[int(order[0])]
    rank1 = [r for r in ranks if r["rank"] == "1"]
    assert (int(rank1[0]["setting_id"]), int(rank1[0]["run"])) == (best["setting_id"],
                                                                    best["run"])
    assert sorted(int(r["rank"]) for r in ranks)[0] == 1
    pairs = read_csv(report.parent / "friedman_bonferroni_dunn_paper-1.csv")
    assert len(pairs) == 1 and (pairs[0]["setting_i"], pairs[0]["setting_j"]) == ("1", "13")
    best_rows = read_csv(report.parent / "best_designs.csv")
    assert [b["algorithm"] for b in best_rows] == ["GA", "PSO"]
    assert sum(b["overall_best"] == "Y" for b in best_rows) >= 1
    check_report_links(report)
    for png in report.parent.glob("*.png"):
        check_png(png)
    assert len(list(report.parent.glob("*.png"))) == 3


# ----------------------------------------------------------------------------- report files


def test_report_files_get_the_usual_mode(study: Path):
    import os
    import stat

    old = os.umask(0o027)
    try:
        report = analyze(study)
    finally:
        os.umask(old)
    modes = {p.name: stat.S_IMODE(p.stat().st_mode) for p in report.parent.iterdir()}
    assert "report.md" in modes and "ranks.csv" in modes
    assert modes == dict.fromkeys(modes, 0o640)  # 0o666 & ~umask, not mkstemp's 0o600


def test_reanalysis_removes_its_own_stale_files_only(study: Path):
    import shutil

    out = study / "report"
    analyze(study)
    assert (out / "cd_paper-1.png").is_file()
    assert (out / "friedman_bonferroni_dunn_paper-1.csv").is_file()
    assert (out / "rank_by_setting_paper-2.png").is_file()
    mine = {"notes.md": "my notes", "my_data.csv": "a,b\n", "cd_paper-1.png.bak": "x",
            "ranks_old.csv": "x"}
    for name, text in mine.items():
        (out / name).write_text(text)
    for sid in (2, 13, 40):  # task 1: only setting 1 left -> not enough data
        shutil.rmtree(study / "runs" / "paper-1" / f"s{sid:03d}")
    shutil.rmtree(study / "runs" / "paper-2")  # task 2: no runs -> no figures
    report = analyze(study)
    assert "not enough data" in report.read_text()
    written = {"report.md", "ranks.csv", "best_designs.csv", "top_share.csv", "counts.csv",
               "friedman.csv", "rank_by_algorithm_paper-1.png", "rank_by_setting_paper-1.png"}
    from pymoo_sgr.core._owned import INDEX  # what the package wrote there (and may replace)

    assert {p.name for p in out.iterdir()} == written | set(mine) | {INDEX}
    for name, text in mine.items():
        assert (out / name).read_text() == text
    check_report_links(report)
