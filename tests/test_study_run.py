"""Running a study: seeds, spec validation, the store, retries, the CLI on a LocalCluster."""

from __future__ import annotations

import importlib.util
import json
import math
import os

import numpy as np
import pytest
from pymoo.optimize import minimize

from pymoo_sgr import Setting, SGRProblem, paper_task, save_task
from pymoo_sgr.cli import main
from pymoo_sgr.study import (
    StoreError,
    StudySpec,
    StudySpecError,
    iter_records,
    read_manifest,
    record_path,
    run_seed,
    run_study,
    study_status,
    write_json_atomic,
)
from pymoo_sgr.study import cluster as cluster_mod
from pymoo_sgr.study import runner as runner_mod
from pymoo_sgr.study.runner import run_one
from pymoo_sgr.study.spec import manifest_differences
from pymoo_sgr.study.store import failed_path, scan, study_lock

TINY = {"runs": 2, "pop_size": 20, "n_gen": 3}
VOLATILE = ("wall_time", "finished")


def strip(record: dict) -> dict:
    return {k: v for k, v in record.items() if k not in VOLATILE}


def tiny_spec(**kw) -> StudySpec:
    args = {"tasks": ["paper:1"], "settings": [1, 13], **TINY, **kw}
    return StudySpec(**args)


# ------------------------------------------------------------------------ seeds
def test_seed_is_pinned_and_deterministic():
    t1 = paper_task(1)
    assert run_seed(0, t1, 1, 1) == 2557109667  # changing the scheme breaks old studies
    assert run_seed(0, t1, 1, 1) == run_seed(0, t1, 1, 1)
    assert run_seed(1, t1, 1, 1) != run_seed(0, t1, 1, 1)


def test_seeds_of_the_paper_grid_are_distinct():
    spec = StudySpec()  # the paper's study: 3 tasks × 58 settings × 50 runs
    seeds = [job.seed for job in spec.jobs()]
    assert len(seeds) == spec.n_total == 8700
    assert len(set(seeds)) == 8700
    assert all(0 <= s < 2**32 for s in seeds)


def test_seeds_depend_on_task_content_not_file_name_or_position(tmp_path):
    save_task(paper_task(2), tmp_path / "desk.yaml")
    a = StudySpec(tasks=["paper:1", str(tmp_path / "desk.yaml")], settings=[1], runs=2)
    b = StudySpec(tasks=["paper:2", "paper:1"], settings=[1], runs=2)
    seeds_a = {(j.task.task.name, j.run): j.seed for j in a.jobs()}
    seeds_b = {(j.task.task.name, j.run): j.seed for j in b.jobs()}
    assert seeds_a == seeds_b
    assert a.tasks[1].key == str(tmp_path / "desk.yaml")
    assert a.tasks[1].slug.startswith("desk-") and len(a.tasks[1].slug) == len("desk-") + 8


def test_seed_rejects_negative_numbers():
    with pytest.raises(Exception, match="root_seed"):
        run_seed(-1, paper_task(1), 1, 1)


# ------------------------------------------------------------------------ spec
@pytest.mark.parametrize("kwargs, match", [
    ({"settings": [1, 99]}, "unknown setting id 99"),
    ({"settings": [1, 1]}, "setting id 1 appears more than once"),
    ({"settings": []}, "settings: the list is empty"),
    ({"runs": 0}, "runs: expected an integer >= 1, got 0"),
    ({"runs": True}, "runs: expected an integer"),
    ({"pop_size": 2.5}, "pop_size: expected an integer"),
    ({"n_gen": 0}, "n_gen: expected an integer >= 1"),
    ({"root_seed": -3}, "root_seed: expected an integer >= 0"),
    ({"max_attempts": 0}, "max_attempts: expected an integer >= 1"),
    ({"tasks": []}, "tasks: the list is empty"),
    ({"tasks": "paper:1"}, "tasks: expected a list"),
    ({"tasks": ["paper:7"]}, r"tasks\[0\]"),
    ({"tasks": ["no/such/file.yaml"]}, r"(?s)tasks\[0\].*no such task file"),
    ({"tasks": ["paper:1", "paper:01"]}, r"tasks\[1\].*same task as tasks\[0\]"),
    ({"settings": [46], "pop_size": 4}, r"setting 46 \(DE rand/2 F=0.50\) cannot be built"),
])
def test_spec_validation_names_the_field(kwargs, match):
    with pytest.raises(StudySpecError, match=match):
        tiny_spec(**kwargs)


def test_spec_defaults_are_the_papers():
    spec = StudySpec()
    assert [t.key for t in spec.tasks] == ["paper:1", "paper:2", "paper:3"]
    assert [t.slug for t in spec.tasks] == ["paper-1", "paper-2", "paper-3"]
    assert [s.id for s in spec.settings] == list(range(1, 59))
    assert (spec.runs, spec.pop_size, spec.n_gen, spec.root_seed) == (50, 500, 500, 0)


def test_manifest_round_trip_and_differences():
    spec = tiny_spec()
    m = spec.manifest()
    again = StudySpec.from_manifest(json.loads(json.dumps(m))).manifest()
    assert manifest_differences(m, again) == []  # created and versions are not compared
    other = tiny_spec(runs=3, settings=[1, 58]).manifest()
    diff = manifest_differences(m, other)
    assert any(d.startswith("runs: 2 in the manifest, 3 now") for d in diff)
    assert any(d.startswith("settings: ids") for d in diff)
    assert len(diff) == 2


# ------------------------------------------------------------------------ one run
def test_run_one_record_matches_a_direct_run():
    spec = tiny_spec()
    job = next(spec.jobs())
    rec = run_one(**runner_mod.job_arguments(job, spec))
    assert rec["status"] == "ok" and rec["seed"] == job.seed
    problem = SGRProblem(paper_task(1))
    res = minimize(problem, job.setting.build(pop_size=20), ("n_gen", 3), seed=job.seed)
    assert rec["x"] == res.X.tolist()
    assert rec["F"] == res.F.tolist() and rec["G"] == res.G.tolist()
    d = problem.decode(res.X)
    assert rec["penalty"] == d.penalty and rec["feasible"] == d.feasible
    assert rec["phenotype"]["eps"] == [c.eps for c in d.configurations]
    assert rec["n_eval"] == 60 and rec["log"]["n_gen"] == [1, 2, 3]
    assert len(rec["phenotype"]["theta_eps"]) == len(d.configurations)


def test_log_is_subsampled_to_101_rows_with_first_and_last():
    rows = runner_mod._log_rows(500)
    assert len(rows) == 101 and rows[0] == 0 and rows[-1] == 499
    assert list(runner_mod._log_rows(7)) == list(range(7))


# ------------------------------------------------------------------------ store
def test_write_json_atomic_writes_nan_as_null_and_leaves_no_temp(tmp_path):
    p = tmp_path / "a" / "b.json"
    write_json_atomic(p, {"v": np.float64("nan"), "w": [np.inf, 1.5], "n": np.int64(3)})
    assert json.loads(p.read_text()) == {"v": None, "w": [None, 1.5], "n": 3}
    assert [f.name for f in p.parent.iterdir()] == ["b.json"]


def test_stray_temp_and_truncated_record_do_not_count_and_are_rerun(tmp_path):
    spec = tiny_spec()
    run_study(tmp_path, spec, serial=True, progress=False)
    victim = record_path(tmp_path, "paper-1", 13, 2)
    original = json.loads(victim.read_text())
    victim.write_text(victim.read_text()[:200])  # truncated by hand
    stray = victim.parent / f".{victim.name}.deadbeef.tmp"
    stray.write_text('{"schema": 1, "status": "ok"')
    status = study_status(tmp_path)
    assert status["totals"]["done"] == 3 and status["totals"]["corrupt"] == 1
    assert status["temp_files"] == 1 and status["corrupt_files"] == [str(victim)]
    assert len(list(iter_records(tmp_path))) == 3
    summary = run_study(tmp_path, spec, serial=True, progress=False)
    assert (summary.already_done, summary.completed, summary.ok) == (3, 1, True)
    assert not stray.exists()
    assert strip(json.loads(victim.read_text())) == strip(original)
    status = study_status(tmp_path)
    assert status["totals"]["done"] == 4 and status["temp_files"] == 0


def test_a_different_spec_on_an_existing_study_is_an_error(tmp_path, capsys):
    run_study(tmp_path, tiny_spec(), serial=True, progress=False)
    with pytest.raises(StoreError, match="runs: 2 in the manifest, 3 now"):
        run_study(tmp_path, tiny_spec(runs=3), serial=True, progress=False)
    code = main(["study", "run", str(tmp_path), "--tasks", "paper:1", "--settings", "1,13",
                 "--runs", "2", "--pop", "21", "--gen", "3", "--serial", "--no-progress"])
    assert code == 1
    assert "pop_size: 20 in the manifest, 21 now" in capsys.readouterr().err
    again = run_study(tmp_path, tiny_spec(), serial=True, progress=False)  # same spec: resume
    assert (again.completed, again.already_done) == (0, 4)
    assert read_manifest(tmp_path)["runs"] == 2


def test_a_second_driver_on_the_same_directory_is_refused(tmp_path):
    with study_lock(tmp_path), pytest.raises(StoreError, match="another `study run`"):
        run_study(tmp_path, tiny_spec(), serial=True, progress=False)


# ------------------------------------------------------------------------ failures
@pytest.fixture
def flaky(monkeypatch):
    """Setting 13 run 2 always raises; setting 1 run 1 raises on its first attempt only."""
    real = runner_mod._run
    calls: dict[tuple[int, int], int] = {}

    def fake(task, setting, seed, pop_size, n_gen):
        key = (setting.id, next(j.run for j in tiny_spec().jobs() if j.seed == seed))
        calls[key] = calls.get(key, 0) + 1
        if key == (13, 2) or (key == (1, 1) and calls[key] == 1):
            raise RuntimeError(f"boom {key} #{calls[key]}")
        return real(task, setting, seed, pop_size, n_gen)

    monkeypatch.setattr(runner_mod, "_run", fake)
    return calls


def test_a_failing_run_is_retried_then_recorded_as_failed(tmp_path, flaky, monkeypatch):
    summary = run_study(tmp_path, tiny_spec(max_attempts=2), serial=True, progress=False)
    assert summary.failed == ["paper-1/s013/r002"] and not summary.ok
    assert flaky[(13, 2)] == 2 and flaky[(1, 1)] == 2
    failed = json.loads(failed_path(tmp_path, "paper-1", 13, 2).read_text())
    assert failed["status"] == "failed" and failed["attempts"] == 2
    assert [e["message"] for e in failed["errors"]] == ["boom (13, 2) #1", "boom (13, 2) #2"]
    assert all(e["type"] == "RuntimeError" and "Traceback" in e["traceback"]
               for e in failed["errors"])
    assert failed["setting_id"] == 13 and failed["run"] == 2 and "seed" in failed
    retried = json.loads(record_path(tmp_path, "paper-1", 1, 1).read_text())
    assert retried["attempts"] == 2 and retried["status"] == "ok"
    status = study_status(tmp_path)
    assert status["totals"]["failed"] == 1 and status["failed_runs"] == ["paper-1/s013/r002"]
    monkeypatch.undo()  # a resume retries the failed run; with the fault gone it succeeds
    again = run_study(tmp_path, tiny_spec(max_attempts=2), serial=True, progress=False)
    assert again.completed == 1 and again.ok
    assert not failed_path(tmp_path, "paper-1", 13, 2).exists()


def test_cli_exits_1_when_runs_failed(tmp_path, flaky, capsys):
    code = main(["study", "run", str(tmp_path), "--tasks", "paper:1", "--settings", "1,13",
                 "--runs", "2", "--pop", "20", "--gen", "3", "--serial", "--no-progress",
                 "--max-attempts", "1"])
    err = capsys.readouterr().err
    assert code == 1
    assert "2 run(s) failed every attempt" in err and "paper-1/s013/r002" in err


def test_dask_driver_retries_and_records_failures(tmp_path, flaky):
    from distributed import LocalCluster

    # an in-process cluster, so that the monkeypatched run reaches the workers
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                      dashboard_address=":0") as cluster:
        summary = run_study(tmp_path, tiny_spec(max_attempts=3),
                            scheduler=cluster.scheduler_address, progress=False)
    assert summary.failed == ["paper-1/s013/r002"] and summary.completed == 3
    failed = json.loads(failed_path(tmp_path, "paper-1", 13, 2).read_text())
    assert failed["attempts"] == 3 and len(failed["errors"]) == 3
    assert json.loads(record_path(tmp_path, "paper-1", 1, 1).read_text())["attempts"] == 2


def _worker_settings():
    import dask

    return ({k: os.environ.get(k) for k in cluster_mod.THREAD_VARS},
            dask.config.get("distributed.worker.profile.enabled"))


def test_local_workers_are_single_threaded_with_pinned_thread_counts(monkeypatch):
    from distributed import Client

    monkeypatch.setenv("OMP_NUM_THREADS", "4")  # the process environment must not win
    with cluster_mod.local_cluster(1, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        assert list(client.nthreads().values()) == [1]
        (env, profile), = client.run(_worker_settings).values()
    assert env == dict.fromkeys(cluster_mod.THREAD_VARS, "1") and profile is False
    assert os.environ["OMP_NUM_THREADS"] == "4"  # restored in the driver


# ------------------------------------------------------------------------ progress
def test_progress_prints_every_tenth_when_not_a_terminal():
    import io

    from pymoo_sgr.study.progress import Progress, format_duration

    stream = io.StringIO()
    bar = Progress(200, done=40, stream=stream)
    for done in range(41, 201):
        bar.update(done=done)
    bar.close()
    lines = stream.getvalue().splitlines()
    assert len(lines) == 8  # 30 %, 40 %, ..., 100 %; the final line is not repeated
    assert lines[-1].startswith("study: 200/200 runs (100.0 %) | failed 0 |")
    assert format_duration(90061) == "1d 1:01:01"
    quiet = io.StringIO()
    Progress(5, stream=quiet, enabled=False).update(done=5)
    assert quiet.getvalue() == ""


# ------------------------------------------------------------------------ CLI
def test_cli_help_and_usage_errors(capsys):
    for argv in (["study", "--help"], ["study", "run", "--help"], ["study", "status", "--help"],
                 ["study", "analyze", "--help"]):
        with pytest.raises(SystemExit) as e:
            main(argv)
        assert e.value.code == 0
    assert "--scheduler" in capsys.readouterr().out
    for argv in (["study"], ["study", "run"], ["study", "run", "d", "--settings", "1,x"],
                 ["study", "run", "d", "--runs", "0"], ["study", "run", "d", "--settings", "5-2"]):
        with pytest.raises(SystemExit) as e:
            main(argv)
        assert e.value.code == 2


@pytest.mark.parametrize("option, value, limit_name", [
    ("--runs", "100000", "runs"), ("--pop", "1000000", "pop_size"),
    ("--gen", "10000000", "n_gen"), ("--workers", "100000", "workers"),
    ("--max-attempts", "1000", "attempts")])
def test_cli_options_beyond_a_limit_are_usage_errors_naming_the_option(
        tmp_path, capsys, option, value, limit_name):
    # as with `optimize --pop`: exit 2 before anything is made, the option named
    study = tmp_path / "s"
    with pytest.raises(SystemExit) as e:
        main(["study", "run", str(study), "--serial", option, value])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert f"argument {option}: expected at most" in err
    assert f"PYMOO_SGR_LIMITS={limit_name}=" in err
    assert not study.exists()


def test_cli_settings_ranges():
    from pymoo_sgr.cli.study import parse_settings

    assert parse_settings("1-3,13,40-41") == [1, 2, 3, 13, 40, 41]


def test_cli_status_of_a_non_study_is_an_error(tmp_path, capsys):
    assert main(["study", "status", str(tmp_path)]) == 1
    assert "not a study directory" in capsys.readouterr().err


def test_end_to_end_cli_on_a_local_cluster_equals_serial(tmp_path, capsys):
    task_file = tmp_path / "desk.yaml"
    save_task(paper_task(2), task_file)
    cluster_dir, serial_dir = tmp_path / "cluster", tmp_path / "serial"
    args = ["--tasks", "paper:1", str(task_file), "--settings", "1,13,58", "--runs", "3",
            "--pop", "20", "--gen", "5"]
    assert main(["study", "run", str(cluster_dir), *args, "--workers", "2"]) == 0
    captured = capsys.readouterr()
    assert "Dask dashboard: http" in captured.err
    assert "18/18 runs done" in captured.out

    assert main(["study", "status", str(cluster_dir)]) == 0
    out = capsys.readouterr().out
    assert "total" in out and "18/18" in out and "complete" in out
    assert out.count("3/3") == 6  # 2 tasks × 3 algorithms (one setting each)
    st = study_status(cluster_dir)
    assert [(c["task_key"], c["algorithm"], c["done"]) for c in st["cells"]] == [
        (k, a, 3) for k in ("paper:1", str(task_file)) for a in ("GA", "PSO", "BBBC")]

    assert main(["study", "run", str(serial_dir), *args, "--serial", "--no-progress"]) == 0
    a, b = list(iter_records(cluster_dir)), list(iter_records(serial_dir))
    assert len(a) == len(b) == 18
    assert [strip(r) for r in a] == [strip(r) for r in b]
    assert len({r["seed"] for r in a}) == 18
    ma, mb = read_manifest(cluster_dir), read_manifest(serial_dir)
    assert manifest_differences(ma, mb) == [] and ma["tasks"][1]["key"] == str(task_file)
    index = scan(cluster_dir)
    assert len(index.done) == 18 and not (index.failed or index.corrupt or index.temp)
    for r in a:
        assert r["status"] == "ok" and r["attempts"] == 1 and r["n_eval"] == 100
        assert len(r["F"]) == 5 and isinstance(r["feasible"], bool)
        assert all(v is None or math.isfinite(v) for v in r["log"]["IK"])

    if importlib.util.find_spec("pymoo_sgr.study.analysis") is None:
        pytest.skip("pymoo_sgr.study.analysis is not there yet: `study analyze` not checked")
    assert main(["study", "analyze", str(cluster_dir)]) == 0
    report = capsys.readouterr().out.strip().splitlines()[-1]
    assert (cluster_dir / "report" / "report.md").is_file() and report


def test_custom_setting_objects_are_accepted(tmp_path):
    custom = Setting(101, "GA", "GA α=0.3 pm=0.5", {"alpha": 0.3, "prob_mut": 0.5})
    summary = run_study(tmp_path, tiny_spec(settings=[custom], runs=1), serial=True,
                        progress=False)
    assert summary.ok
    rec = json.loads(record_path(tmp_path, "paper-1", 101, 1).read_text())
    assert rec["params"] == {"alpha": 0.3, "prob_mut": 0.5} and rec["setting_id"] == 101


# ------------------------------------------------------------------------ review fixes
MINI = {"runs": 1, "pop_size": 10, "n_gen": 2}


def mini_spec(**kw) -> StudySpec:
    return StudySpec(**{"tasks": ["paper:1"], "settings": [1, 13], **MINI, **kw})


def test_records_and_manifest_get_the_usual_mode(tmp_path):
    import stat

    old = os.umask(0o027)
    try:
        run_study(tmp_path, mini_spec(settings=[1]), serial=True, progress=False)
        write_json_atomic(tmp_path / "x.json", {"a": 1})
    finally:
        os.umask(old)
    for p in (tmp_path / "manifest.json", record_path(tmp_path, "paper-1", 1, 1),
              tmp_path / "x.json"):
        assert stat.S_IMODE(p.stat().st_mode) == 0o640, p


def test_a_study_without_records_takes_a_corrected_spec(tmp_path, monkeypatch):
    import io

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(runner_mod, "_run", interrupted)
    with pytest.raises(KeyboardInterrupt):  # killed before its first run finished
        run_study(tmp_path, mini_spec(runs=5), serial=True, progress=False)
    monkeypatch.undo()
    assert read_manifest(tmp_path)["runs"] == 5 and not scan(tmp_path).done
    stream = io.StringIO()
    summary = run_study(tmp_path, mini_spec(runs=1), serial=True, progress=False,
                        stream=stream)
    assert summary.ok and summary.completed == 2 and read_manifest(tmp_path)["runs"] == 1
    notes = [line for line in stream.getvalue().splitlines() if "manifest" in line]
    assert len(notes) == 1 and "no run records" in notes[0] and "runs: 5" in notes[0]
    with pytest.raises(StoreError, match="runs: 1 in the manifest, 2 now"):  # now it has
        run_study(tmp_path, mini_spec(runs=2), serial=True, progress=False)


def test_a_failed_record_also_locks_the_spec(tmp_path, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("boom")

    monkeypatch.setattr(runner_mod, "_run", broken)
    spec = mini_spec(settings=[1], max_attempts=1)
    assert run_study(tmp_path, spec, serial=True, progress=False).failed
    with pytest.raises(StoreError, match="pop_size: 10 in the manifest, 12 now"):
        run_study(tmp_path, mini_spec(settings=[1], pop_size=12), serial=True, progress=False)


def test_resume_ignores_order_and_task_file_location(tmp_path, capsys):
    first = tmp_path / "desk.yaml"
    save_task(paper_task(2), first)
    study = tmp_path / "study"
    spec = mini_spec(tasks=["paper:1", str(first)])
    assert run_study(study, spec, serial=True, progress=False).completed == 4
    manifest = read_manifest(study)
    moved = tmp_path / "elsewhere" / "renamed.yaml"
    moved.parent.mkdir()
    first.rename(moved)
    again = run_study(study, mini_spec(tasks=[str(moved), "paper:1"], settings=[13, 1]),
                      serial=True, progress=False)
    assert (again.already_done, again.completed, again.ok) == (4, 0, True)
    assert read_manifest(study) == manifest  # keys and slugs stay the manifest's
    bigger = mini_spec(tasks=[str(moved), "paper:1"], settings=[13, 1], runs=2)
    with pytest.raises(StoreError, match="runs: 1 in the manifest, 2 now"):
        run_study(study, bigger, serial=True, progress=False)
    save_task(paper_task(3), moved)  # other content: a different study
    with pytest.raises(StoreError, match=r"tasks: .*manifest"):
        run_study(study, mini_spec(tasks=[str(moved), "paper:1"]), serial=True,
                  progress=False)
    # --resume: the manifest's study, whatever the files are now
    assert main(["study", "run", str(study), "--resume", "--serial", "--no-progress"]) == 0
    assert "4/4 runs done (0 in this session" in capsys.readouterr().out
    assert main(["study", "run", str(study), "--resume", "--max-attempts", "2", "--serial",
                 "--no-progress"]) == 0
    assert "4/4 runs done" in capsys.readouterr().out


def test_cli_resume_rejects_grid_options_and_needs_a_study(tmp_path, capsys):
    for extra in (["--runs", "3"], ["--tasks", "paper:1"], ["--settings", "1"],
                  ["--pop", "10"], ["--gen", "2"], ["--seed", "0"]):
        with pytest.raises(SystemExit) as e:
            main(["study", "run", str(tmp_path), "--resume", *extra])
        assert e.value.code == 2
        assert f"--resume cannot be combined with {extra[0]}" in capsys.readouterr().err
    assert main(["study", "run", str(tmp_path), "--resume", "--serial"]) == 1
    assert "not a study directory" in capsys.readouterr().err


def test_a_scheduler_without_workers_says_it_is_waiting(tmp_path, monkeypatch):
    import io
    import threading
    import time

    from distributed import LocalCluster

    monkeypatch.setattr(runner_mod, "WORKER_WAIT_NOTE", 0.3)
    stream = io.StringIO()
    with LocalCluster(n_workers=0, threads_per_worker=1, processes=False,
                      dashboard_address=":0") as cluster:
        address = cluster.scheduler_address
        out: dict = {}

        def drive() -> None:
            out["summary"] = run_study(tmp_path, mini_spec(settings=[1]), scheduler=address,
                                       progress=False, stream=stream)

        thread = threading.Thread(target=drive, daemon=True)
        thread.start()
        try:
            deadline = time.monotonic() + 20
            while time.monotonic() < deadline and stream.getvalue().count("waiting") < 2:
                time.sleep(0.05)
            notes = [line for line in stream.getvalue().splitlines() if "waiting" in line]
        finally:
            cluster.scale(1)  # lets the driver finish either way
            thread.join(60)
    assert len(notes) >= 2 and notes[0] == f"study: waiting for workers at {address} ..."
    assert not thread.is_alive() and out["summary"].ok


def test_workers_leaving_mid_study_are_reported_and_the_study_resumes(tmp_path, monkeypatch):
    """Every worker leaves while runs are in flight: the driver says so (it used to wait
    silently), and finishes once a worker joins again."""
    import io
    import threading
    import time

    from distributed import LocalCluster

    monkeypatch.setattr(runner_mod, "WORKER_WAIT_NOTE", 0.3)
    stream = io.StringIO()
    spec = mini_spec(settings=[1], runs=6, pop_size=100, n_gen=30)  # ~0.2 s a run
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                      dashboard_address=":0") as cluster:
        out: dict = {}

        def drive() -> None:
            out["summary"] = run_study(tmp_path, spec, scheduler=cluster.scheduler_address,
                                       progress=False, stream=stream)

        thread = threading.Thread(target=drive, daemon=True)
        thread.start()
        try:
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline and not list(tmp_path.glob("runs/**/r*.json")):
                time.sleep(0.02)
            cluster.scale(0)  # every worker leaves, runs still to do
            deadline = time.monotonic() + 30
            while time.monotonic() < deadline and "no workers left" not in stream.getvalue():
                time.sleep(0.05)
            notes = [line for line in stream.getvalue().splitlines() if "no workers left" in line]
        finally:
            cluster.scale(1)
            thread.join(120)
    assert notes and notes[0].startswith(f"study: no workers left at {cluster.scheduler_address}")
    assert "runs wait for one to join" in notes[0]
    assert not thread.is_alive() and out["summary"].ok and out["summary"].done == 6


def test_no_progress_still_prints_messages(tmp_path, flaky):
    import io

    from pymoo_sgr.study.progress import Progress

    stream = io.StringIO()
    bar = Progress(4, stream=stream, enabled=False)
    bar.update(done=4)
    bar.message("study: note: something")
    bar.close()
    assert stream.getvalue() == "study: note: something\n"
    stream = io.StringIO()
    run_study(tmp_path, tiny_spec(max_attempts=1), serial=True, progress=False, stream=stream)
    text = stream.getvalue()
    assert "run paper-1/s013/r002 failed 1 attempt(s): RuntimeError: boom" in text
    assert "runs (" not in text  # no progress line


@pytest.mark.parametrize("edit, match", [
    (lambda m: m.pop("runs"), "missing field 'runs'"),
    (lambda m: m.update(runs="2"), r"runs: expected an integer >= 1, got '2'"),
    (lambda m: m.update(pop_size=0), r"pop_size: expected an integer >= 1, got 0"),
    (lambda m: m.update(root_seed=-1), r"root_seed: expected an integer >= 0"),
    (lambda m: m.pop("n_gen"), "missing field 'n_gen'"),
    (lambda m: m.update(tasks={}), r"tasks: expected a non-empty list"),
    (lambda m: m["tasks"][0].pop("slug"), r"tasks\[0\]: missing field 'slug'"),
    (lambda m: m["tasks"][0].update(slug="../x"), r"tasks\[0\].slug: expected a folder name"),
    (lambda m: m.update(settings=[]), r"settings: expected a non-empty list"),
    (lambda m: m["settings"][1].update(id="13"), r"settings\[1\].id: expected an integer"),
    (lambda m: m["settings"][1].update(id=1), r"settings\[1\].id: 1 appears more than once"),
])
def test_a_hand_edited_manifest_is_a_clear_error(tmp_path, edit, match):
    m = mini_spec().manifest()
    edit(m)
    (tmp_path / "manifest.json").write_text(json.dumps(m))
    for fn in (read_manifest, study_status, lambda d: list(iter_records(d))):
        with pytest.raises(StoreError, match=match) as e:
            fn(tmp_path)
        assert str(tmp_path / "manifest.json") in str(e.value)
    assert main(["study", "status", str(tmp_path)]) == 1
