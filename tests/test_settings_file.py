"""Settings beyond the package's, from a file: a study and ``optimize`` run them like the
paper's settings (fair budgets, the best evaluated design, resume, analyze, compare), and a
bad file is one error naming the file, the entry and the field, before any work."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import numpy as np
import pytest

from conftest import run_cli
from pymoo_sgr.study.store import iter_records
from pymoo_sgr.study.tracking import BestEvaluated
from pymoo_sgr.survival.rank_partitioning import rank_partitioning

POP, GEN = 8, 2
MODULE = '''
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.algorithms.soo.nonconvex.ga import GA

from pymoo_sgr.operators import RankTournamentSelection
from pymoo_sgr.survival import RankPartitioning


def nsga2(pop_size=10):
    return NSGA2(pop_size=pop_size, survival=RankPartitioning(),
                 selection=RankTournamentSelection())


def small_ga():  # takes no pop_size: builds its own population of 6
    return GA(pop_size=6)


def broken(pop_size=10):
    raise RuntimeError("no luck")


def not_an_algorithm(pop_size=10):
    return 42
'''
SETTINGS = """
settings:
  - id: 101
    name: NSGA2 + Rank Partitioning
    factory: {module}:nsga2
  - id: 102
    name: pymoo DE
    algorithm: pymoo DE
    factory: pymoo_sgr.study.factories:de
    params: {{variant: DE/rand/1/bin, F: 0.5}}
  - id: 103
    name: small GA
    factory: {module}:small_ga
    problem: {{rank_key: true, constraints: false}}
"""


def write_files(folder: Path, module: str = "my_algorithms", text: str = SETTINGS) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{module}.py").write_text(MODULE)
    path = folder / "settings.yaml"
    path.write_text(text.format(module=module))
    return path


def study(capsys, directory: Path, settings_file: Path, *extra: str) -> tuple[int, str, str]:
    return run_cli(capsys, "study", "run", str(directory), "--settings-file",
                   str(settings_file), "--tasks", "paper:1", "--runs", "2", "--pop", str(POP),
                   "--gen", str(GEN), "--no-progress", *extra)


def records(directory: Path) -> dict[tuple[int, int], dict]:
    return {(r["setting_id"], r["run"]): r for r in iter_records(directory)}


def test_serial_study_runs_resumes_and_refuses_a_changed_file(tmp_path, capsys):
    sf = write_files(tmp_path / "algos", "algos_serial")
    d = tmp_path / "study"
    code, out, err = study(capsys, d, sf, "--settings", "4,101-103", "--serial")
    assert code == 0, err
    assert "8/8 runs done" in out
    recs = records(d)
    assert {k[0] for k in recs} == {4, 101, 102, 103}
    for (sid, _), r in recs.items():
        assert r["status"] == "ok"
        # fair budgets: N·G evaluations for every setting (pymoo may finish a generation)
        assert POP * GEN <= r["n_eval"] < POP * GEN + POP, (sid, r["n_eval"])
        assert len(r["F"]) == 5 and len(r["x"]) == 96
    assert recs[(102, 1)]["algorithm"] == "pymoo DE"
    assert recs[(101, 1)]["algorithm"] == "NSGA2 + Rank Partitioning"  # default: the name
    manifest = json.loads((d / "manifest.json").read_text())
    assert manifest["settings_file"]["content"] == sf.read_text()
    entry = {s["id"]: s for s in manifest["settings"]}[103]
    assert entry["factory"] == "algos_serial:small_ga"
    assert entry["problem"] == {"rank_key": True, "constraints": False}
    # the resume runs nothing; --resume alone reads the manifest (the factory still loads)
    code, out, _ = study(capsys, d, sf, "--settings", "4,101-103", "--serial")
    assert code == 0 and "(0 in this session" in out
    (d / "runs" / "paper-1" / "s101" / "r002.json").unlink()
    code, out, err = run_cli(capsys, "study", "run", str(d), "--resume", "--serial",
                             "--no-progress")
    assert code == 0, err
    assert "(1 in this session" in out
    assert records(d)[(101, 2)]["F"] == recs[(101, 2)]["F"]  # same seed, same run
    # a changed file is refused, nothing written
    sf.write_text(sf.read_text().replace("F: 0.5", "F: 0.75"))
    before = sorted(p.name for p in d.rglob("*"))
    code, _, err = study(capsys, d, sf, "--settings", "4,101-103", "--serial")
    assert code == 1
    assert "holds a different study" in err and "settings" in err
    assert sorted(p.name for p in d.rglob("*")) == before


def test_status_analyze_and_compare_treat_them_as_settings(tmp_path, capsys):
    sf = write_files(tmp_path / "algos", "algos_report")
    d = tmp_path / "study"
    assert study(capsys, d, sf, "--settings", "4,102", "--serial")[0] == 0
    code, out, _ = run_cli(capsys, "study", "status", str(d))
    assert code == 0 and "pymoo DE" in out and "complete" in out
    code, out, err = run_cli(capsys, "study", "analyze", str(d))
    assert code == 0, err
    report = (d / "report" / "report.md").read_text()
    assert "pymoo DE" in report and "102" in report
    code, out, err = run_cli(capsys, "study", "compare", str(d))
    assert code == 0, err
    rows = (d / "report" / "original_comparison.csv").read_text()
    assert "pymoo DE" in rows


def test_local_cluster_imports_the_module_beside_the_file_on_its_workers(tmp_path, capsys):
    sf = write_files(tmp_path / "algos", "algos_cluster")
    d = tmp_path / "study"
    code, out, err = run_cli(capsys, "study", "run", str(d), "--settings-file", str(sf),
                             "--settings", "101", "--tasks", "paper:1", "--runs", "1",
                             "--pop", str(POP), "--gen", str(GEN), "--workers", "1",
                             "--no-progress")
    assert code == 0, err
    assert records(d)[(101, 1)]["status"] == "ok"


def test_optimize_runs_a_setting_of_the_file(tmp_path, capsys):
    sf = write_files(tmp_path / "algos", "algos_optimize")
    out_dir = tmp_path / "out"
    code, out, err = run_cli(capsys, "optimize", "paper:1", "--settings-file", str(sf),
                             "--setting", "102", "--pop", str(POP), "--gen", str(GEN),
                             "--out", str(out_dir), "--no-plot", "--display", "none")
    assert code == 0, err
    meta = json.loads((out_dir / "design.json").read_text())["meta"]
    assert meta["setting_id"] == 102 and meta["factory"] == "pymoo_sgr.study.factories:de"
    assert POP * GEN <= meta["n_eval"] < POP * GEN + POP
    code, _, err = run_cli(capsys, "optimize", "paper:1", "--settings-file", str(sf))
    assert code == 2 and "--settings-file needs --setting" in err


BAD = [
    ("settings: [", "malformed YAML"),
    ("setting: []", "setting: unknown key (did you mean 'settings'?)"),
    ("settings: []", "settings: expected a non-empty list"),
    ("settings:\n  - {id: 101, name: x}", "settings[0] (id 101).factory: missing required key"),
    ("settings:\n  - {id: 5, name: x, factory: 'm:nsga2'}",
     "settings[0] (id 5).id: expected an integer >= 60"),
    ("settings:\n  - {id: 101, name: x, factory: 'm:nsga2', parms: {}}",
     "settings[0] (id 101).parms: unknown key (did you mean 'params'?)"),
    ("settings:\n  - {id: 101, name: x, factory: nsga2}",
     "settings[0] (id 101): factory: expected 'module:callable'"),
    ("settings:\n  - {id: 101, name: x, factory: 'no_such_module_xyz:f'}",
     "settings[0] (id 101): factory: no module 'no_such_module_xyz'"),
    ("settings:\n  - {id: 101, name: x, factory: 'm:nope'}",
     "settings[0] (id 101): factory: module 'm' has no 'nope'"),
    ("settings:\n  - {id: 101, name: x, factory: 'm:broken'}",
     "settings[0] (id 101).factory: m:broken(**params) raised RuntimeError: no luck"),
    ("settings:\n  - {id: 101, name: x, factory: 'm:not_an_algorithm'}",
     "settings[0] (id 101): factory: m:not_an_algorithm returned int, not a pymoo Algorithm"),
    ("settings:\n  - {id: 101, name: x, factory: 'm:small_ga'}",
     "settings[0] (id 101).problem: GA is one of pymoo's single-objective algorithms"),
    ("settings:\n  - {id: 101, name: x, factory: 'm:nsga2', problem: {rank_key: 'yes'}}",
     "settings[0] (id 101).problem.rank_key: expected true or false"),
    ("settings:\n  - {id: 101, name: x, factory: 'm:nsga2', params: {pop_size: .nan}}",
     "settings[0] (id 101).params: not plain data"),
    ("settings:\n  - {id: 101, name: x, factory: 'm:nsga2'}\n"
     "  - {id: 101, name: y, factory: 'm:nsga2'}", "settings[1] (id 101).id: 101 appears "
                                                   "more than once"),
]


@pytest.mark.parametrize(("text", "message"), BAD, ids=[m.split(":")[0] + str(i)
                                                       for i, (_, m) in enumerate(BAD)])
def test_a_bad_file_is_one_error_naming_file_entry_field_and_nothing_is_written(
        tmp_path, capsys, text, message):
    folder = tmp_path / "algos"
    folder.mkdir()
    (folder / "m.py").write_text(MODULE)
    sf = folder / "bad.yaml"
    sf.write_text(text)
    d = tmp_path / "study"
    code, _, err = study(capsys, d, sf, "--serial")
    assert code == 1
    assert f"error: {sf}: {message}" in err, err
    assert not d.exists()
    code, _, err = run_cli(capsys, "optimize", "paper:1", "--settings-file", str(sf),
                           "--setting", "101", "--out", str(tmp_path / "o"))
    assert code == 1 and message in err
    assert not (tmp_path / "o").exists()


def test_settings_ids_must_be_known(tmp_path, capsys):
    sf = write_files(tmp_path / "algos", "algos_ids")
    code, _, err = study(capsys, tmp_path / "s", sf, "--settings", "4,104", "--serial")
    assert code == 2
    assert "setting 104 is neither the package's (1..59) nor in the settings file " \
           "(101, 102, 103)" in err
    assert not (tmp_path / "s").exists()


def test_best_evaluated_is_rank_partitionings_best_of_every_batch():
    rng = np.random.default_rng(0)
    track = BestEvaluated()
    Xs, Fs, pens = [], [], []
    for _ in range(4):
        X = rng.random((6, 3))
        F = np.column_stack([rng.choice([0.0, 0.3, 1.2], 6), rng.integers(0, 3, (6, 3)),
                             rng.random(6) * 20])
        pen = rng.choice([0.0, 100.0], 6)
        track(X, {"F": F, "sgr_penalty": pen})
        Xs.append(X), Fs.append(F), pens.append(pen)
    best = rank_partitioning(np.vstack(Fs), np.concatenate(pens))[0]
    np.testing.assert_array_equal(track.x, np.vstack(Xs)[best])
    assert track.n_seen == 24


def test_a_paper_setting_stays_as_it_was(tmp_path, capsys):
    """Setting 4 in a study with a settings file gives the record it gives without one."""
    sf = write_files(tmp_path / "algos", "algos_same")
    a, b = tmp_path / "a", tmp_path / "b"
    assert study(capsys, a, sf, "--settings", "4,102", "--serial", "--runs", "1")[0] == 0
    assert run_cli(capsys, "study", "run", str(b), "--settings", "4", "--tasks", "paper:1",
                   "--runs", "1", "--pop", str(POP), "--gen", str(GEN), "--serial",
                   "--no-progress")[0] == 0
    ra, rb = records(a)[(4, 1)], records(b)[(4, 1)]
    assert (ra["x"], ra["F"], ra["seed"]) == (rb["x"], rb["F"], rb["seed"])


def test_settings_file_docs_example_is_valid():
    from pymoo_sgr.study import read_settings_file

    sf = read_settings_file(Path(__file__).parents[1] / "docs" / "third_party" /
                            "settings.yaml", pop_size=POP)
    assert [s.id for s in sf.settings] == [60, 61, 62, 63, 64, 65]
    assert all(s.id > 59 for s in sf.settings)
    assert textwrap.dedent(sf.content) == sf.content


def test_search_factory_spends_the_budget_cuts_the_last_run_short_and_repeats_with_its_seed():
    from pymoo.optimize import minimize

    from pymoo_sgr import SGRProblem, paper_task
    from pymoo_sgr.study.factories import search

    def run(budget: int) -> tuple[int, int, np.ndarray]:
        res = minimize(SGRProblem(paper_task(1)), search(budget="tiny"), ("n_evals", budget),
                       seed=7)
        alg = res.algorithm
        spent = sum(r.configurations for r in alg.search_runs)
        assert alg.evaluator.n_eval == -(-spent // 2) + 1  # designs (2 targets) + the result
        assert spent >= budget * 2 > spent - alg.search_runs[-1].configurations
        return len(alg.search_runs), alg.evaluator.n_eval, res.X

    few, many = run(50), run(400)
    assert many[0] > few[0] >= 1

    # the last run stops where the budget ends (within one of its steps), so a setting
    # of the search gets the budget of the others, not most of an extra run
    task = paper_task(3)
    res = minimize(SGRProblem(task), search(budget="tiny"), ("n_evals", 3000), seed=7)
    runs = res.algorithm.search_runs
    over = sum(r.configurations for r in runs) - 3000 * task.n_targets
    assert 0 <= over < runs[-1].configurations / 2
    assert res.algorithm.evaluator.n_eval <= 3000 * 1.05
    np.testing.assert_array_equal(run(50)[2], few[2])


@pytest.mark.parametrize("factory", [None, "pymoo_sgr.study.factories:de"])
@pytest.mark.parametrize("params, message", [
    (["F", 0.5], "params: expected a mapping, got ['F', 0.5]"),
    ({"F": float("nan")}, "params: not JSON-serialisable (Out of range float values"),
    ({"F": object}, "params: not JSON-serialisable (Object of type type"),
])
def test_a_settings_params_must_be_a_json_mapping_for_paper_and_factory_settings(
        factory, params, message):
    from pymoo_sgr.algorithms import Setting
    from pymoo_sgr.study.checks import setting_problem

    s = Setting(id=101, algorithm="DE", name="mine", params=params, factory=factory)
    assert setting_problem(s).startswith(message)
