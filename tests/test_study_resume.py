"""SIGKILL the driver of a study on a LocalCluster mid-way, resume it, and check the records.

The kill is deterministic: the driver runs with its record writer wrapped so that, when it
writes the 7th record, it leaves half of the temp file on disk and SIGKILLs its own process
— the worst moment for a crash, and no race with the study finishing first.
"""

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


#: The driver, dying while it writes its KILL_AT-th run record (half a temp file on disk).
KILL_AT = 7
DYING_DRIVER = f"""
import os, signal, sys
from pathlib import Path
from pymoo_sgr.study import store
written = []
atomic = store.write_json_atomic
def write(path, obj):
    path = Path(path)
    if path.parent.parent.parent.name != "runs":  # the manifest
        return atomic(path, obj)
    written.append(path)
    if len(written) == {KILL_AT}:  # (its folder may be new: the first run of a setting)
        path.parent.mkdir(parents=True, exist_ok=True)
        (path.parent / ("." + path.name + ".dying" + store.TMP_SUFFIX)).write_text('{{"sch')
        os.kill(os.getpid(), signal.SIGKILL)
    return atomic(path, obj)
store.write_json_atomic = write
from pymoo_sgr.cli import main
sys.exit(main(sys.argv[1:]))
"""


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
    proc = subprocess.Popen([sys.executable, "-c", DYING_DRIVER, *command(study)[3:]],
                            start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    try:
        proc.wait(timeout=120)
    finally:
        kill_group(proc.pid)  # the orphaned workers of the killed driver
        err = proc.stderr.read().decode(errors="replace")
        proc.stderr.close()
    assert proc.returncode == -signal.SIGKILL, err

    # what the killed driver left: the complete records (atomic writes) and a torn temp file
    before = {p.relative_to(study).as_posix() for p in record_files(study)
              if not p.name.startswith(".")}
    assert len(before) == KILL_AT - 1 and before < expected_names()
    for name in before:
        assert json.loads((study / name).read_text())["status"] == "ok"
    assert len(scan(study).temp) == 1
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
