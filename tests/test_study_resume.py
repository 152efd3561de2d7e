"""SIGKILL the driver of a study on a LocalCluster mid-way, resume it, and check the records."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pymoo_sgr.study import StudySpec, iter_records, run_study, study_status
from pymoo_sgr.study.store import scan

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")

TASKS = ["paper:1", "paper:3"]
SETTINGS = [1, 13, 40]
RUNS, POP, GEN = 4, 60, 60  # 24 runs of ~0.3 s: several seconds on 2 workers
RECORD_KEYS = {
    "schema", "status", "task_key", "task_slug", "task_name", "setting_id", "algorithm",
    "setting_name", "params", "run", "seed", "pop_size", "n_gen", "n_eval", "wall_time",
    "attempts", "x", "F", "G", "penalty", "feasible", "objectives", "phenotype",
    "link_lengths", "used_link_lengths", "log", "versions", "finished",
}


def command(directory: Path) -> list[str]:
    return [sys.executable, "-m", "pymoo_sgr.cli", "study", "run", str(directory),
            "--tasks", *TASKS, "--settings", ",".join(map(str, SETTINGS)),
            "--runs", str(RUNS), "--pop", str(POP), "--gen", str(GEN), "--workers", "2",
            "--no-progress"]


def record_files(directory: Path) -> list[Path]:
    runs = directory / "runs"
    return sorted(p for p in runs.rglob("*") if p.is_file()) if runs.is_dir() else []


def expected_names() -> set[str]:
    return {f"runs/{t.replace(':', '-')}/s{s:03d}/r{r:03d}.json"
            for t in TASKS for s in SETTINGS for r in range(1, RUNS + 1)}


def kill_group(pgid: int) -> None:
    try:
        os.killpg(pgid, signal.SIGKILL)
    except ProcessLookupError:
        return
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.05)


def test_sigkill_mid_study_then_resume(tmp_path):
    study = tmp_path / "study"
    proc = subprocess.Popen(command(study), start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and proc.poll() is None:
            if sum(not p.name.startswith(".") for p in record_files(study)) >= 6:
                break
            time.sleep(0.02)
        assert proc.poll() is None, "the study finished (or died) before it could be killed: " \
            + proc.stderr.read().decode(errors="replace")
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        kill_group(proc.pid)  # the orphaned workers of the killed driver
        proc.stderr.close()

    # what the killed driver left: only complete records (atomic writes), a quarter or so
    before = {p.relative_to(study).as_posix() for p in record_files(study)
              if not p.name.startswith(".")}
    print(f"records before the kill: {len(before)}/24")
    assert before and before < expected_names()
    for name in before:
        assert json.loads((study / name).read_text())["status"] == "ok"
    assert study_status(study)["totals"]["done"] == len(before)

    resumed = subprocess.run(command(study), capture_output=True, text=True, timeout=120)
    assert resumed.returncode == 0, resumed.stderr
    assert f"{len(TASKS) * len(SETTINGS) * RUNS}/24 runs done" in resumed.stdout
    assert f"({24 - len(before)} in this session" in resumed.stdout

    files = record_files(study)
    # exactly one record per run: no temp file, no .failed.json, nothing else
    assert {p.relative_to(study).as_posix() for p in files} == expected_names()
    index = scan(study)
    assert len(index.done) == 24 and not (index.failed or index.corrupt or index.temp)
    records = list(iter_records(study))
    for r in records:
        assert set(r) == RECORD_KEYS and r["status"] == "ok" and r["n_eval"] == POP * GEN
        assert len(r["log"]["n_gen"]) == GEN and r["log"]["n_gen"][-1] == GEN
    assert len({(r["task_slug"], r["setting_id"], r["run"]) for r in records}) == 24

    fresh = tmp_path / "fresh"
    spec = StudySpec(tasks=TASKS, settings=SETTINGS, runs=RUNS, pop_size=POP, n_gen=GEN)
    assert run_study(fresh, spec, serial=True, progress=False).ok
    strip = lambda r: {k: v for k, v in r.items() if k not in ("wall_time", "finished")}  # noqa: E731
    assert [strip(r) for r in records] == [strip(r) for r in iter_records(fresh)]
