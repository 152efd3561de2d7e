"""Run a study: every missing run of a :class:`StudySpec`, serially or on dask.distributed.

The unit of work is one whole run (:func:`run_one`, a pure function of its arguments).
The driver — the process calling :func:`run_study` — is the only writer: it writes each
record as its future completes, so workers need no shared filesystem. A run that raises
(or whose worker dies) is resubmitted up to ``max_attempts`` times, then recorded as
``.failed.json``; a later resume tries failed runs again.
"""

from __future__ import annotations

import functools
import os
import sys
import time
import traceback
import uuid
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from pymoo_sgr.algorithms import Setting
from pymoo_sgr.core._malloc import tune_malloc
from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.validation import Problems
from pymoo_sgr.versions import versions

from . import store
from .checks import RECORD_SCHEMA
from .cluster import connect
from .progress import Progress
from .spec import RunJob, StudySpec, manifest_differences, now_iso
from .tracking import BestEvaluated

__all__ = ["LOG_MAX_ROWS", "WORKER_WAIT_NOTE", "StudySummary", "job_arguments", "run_one",
           "run_study"]

#: Convergence-log rows kept per record (always the first and the last generation).
LOG_MAX_ROWS = 101
#: Seconds between the "waiting for workers" notes while a scheduler has no workers (at
#: the start of a study, or when every worker has left during it).
WORKER_WAIT_NOTE = 30.0


# ------------------------------------------------------------------------ one run
@functools.cache
def _versions() -> dict[str, str]:
    """This process's versions (computed once per process)."""
    return versions()


def _error(exc: BaseException) -> dict[str, str]:
    return {"type": type(exc).__name__, "message": str(exc),
            "traceback": "".join(traceback.format_exception(exc))}


def _log_rows(n: int) -> np.ndarray:
    """Indices of at most LOG_MAX_ROWS rows out of n, the first and the last included."""
    if n <= LOG_MAX_ROWS:
        return np.arange(n)
    return np.unique(np.round(np.linspace(0, n - 1, LOG_MAX_ROWS)).astype(int))


def job_arguments(job: RunJob, spec: StudySpec) -> dict[str, Any]:
    """The keyword arguments of :func:`run_one` for ``job`` of ``spec``."""
    from pymoo_sgr.task import task_to_dict

    s = job.setting
    return {"task": task_to_dict(job.task.task), "task_key": job.task.key,
            "task_slug": job.task.slug, "task_name": job.task.name,
            "setting": s.to_dict(),
            "run": job.run, "seed": job.seed, "pop_size": spec.pop_size, "n_gen": spec.n_gen}


def _spec_fields(task_key: str, task_slug: str, task_name: str, setting: Setting, run: int,
                 seed: int, pop_size: int, n_gen: int) -> dict[str, Any]:
    return {"task_key": task_key, "task_slug": task_slug, "task_name": task_name,
            "setting_id": setting.id, "algorithm": setting.algorithm,
            "setting_name": setting.name, "params": dict(setting.params), "run": run,
            "seed": seed, "pop_size": pop_size, "n_gen": n_gen}


def run_one(task: Mapping[str, Any], task_key: str, task_slug: str, task_name: str,
            setting: Mapping[str, Any] | Setting, run: int, seed: int, pop_size: int,
            n_gen: int) -> dict[str, Any]:
    """One run: ``minimize(SGRProblem(task), setting.build(pop_size), ("n_gen", n_gen),
    seed=seed)`` with a :class:`ConvergenceCallback`; returns its record (study contract).

    ``task`` is the ``task_to_dict`` form; ``setting`` a :class:`Setting` or its manifest
    dict. Never raises for a failing run: the result then has ``status: "error"`` and an
    ``error`` {type, message, traceback}, and the driver decides whether to retry.
    """
    if _in_dask_worker():
        tune_malloc()  # a study worker is ours: fewer page faults (pymoo_sgr.core._malloc)
    if not isinstance(setting, Setting):
        setting = Setting.from_dict(setting)
    fields = _spec_fields(task_key, task_slug, task_name, setting, run, seed, pop_size, n_gen)
    try:
        record = _run(task, setting, seed, pop_size, n_gen)
    except Exception as exc:  # noqa: BLE001 - reported to the driver, which retries
        return {"schema": RECORD_SCHEMA, "status": "error", **fields, "error": _error(exc),
                "versions": _versions(), "finished": now_iso()}
    return {"schema": RECORD_SCHEMA, "status": "ok", **fields, **record, "versions": _versions(),
            "finished": now_iso()}


_WARM: list[bool] = []


def _in_dask_worker() -> bool:
    try:
        from distributed import get_worker

        get_worker()
    except (ImportError, ValueError):  # ValueError: not in a worker
        return False
    return True


def _warm_up(problem: Any) -> None:
    """Load the numba kernels once per process (outside the timed run), so ``wall_time``
    measures the run, not the one-off loading or compilation of the kernels."""
    problem.evaluate((problem.xl + problem.xu)[None] / 2)
    _WARM.append(True)


def _run(task: Mapping[str, Any], setting: Setting, seed: int, pop_size: int,
         n_gen: int) -> dict[str, Any]:
    from pymoo.optimize import minimize

    from pymoo_sgr.callbacks import ConvergenceCallback
    from pymoo_sgr.problem import SGRProblem
    from pymoo_sgr.task import task_from_dict

    the_task = task_from_dict(task)
    if not _WARM:
        _warm_up(SGRProblem(the_task))  # a throw-away instance: the run's own stays fresh
    start = time.perf_counter()
    best = BestEvaluated() if setting.factory is not None else None
    problem = (SGRProblem(the_task) if best is None else
               SGRProblem(the_task, callback=best, **setting.problem))
    algorithm = setting.build(pop_size=pop_size)
    res = minimize(problem, algorithm, setting.termination(pop_size, n_gen), seed=seed,
                   callback=ConvergenceCallback(), verbose=False)
    x = res.X if best is None else best.x
    if x is None:
        raise SGRError(f"the run returned no solution (setting {setting.id}, seed {seed})")
    x = np.asarray(x, dtype=float).reshape(-1)
    design = problem.decode(x)
    wall_time = time.perf_counter() - start
    configs = design.configurations
    data = res.algorithm.callback.data
    rows = _log_rows(len(data["n_gen"]))
    return {
        "n_eval": int(res.algorithm.evaluator.n_eval),
        "wall_time": wall_time,
        "attempts": 1,
        "x": x.tolist(),
        "F": [float(v) for v in design.F],
        "G": [float(v) for v in design.G],
        "penalty": float(design.penalty),
        "feasible": bool(design.feasible),
        "objectives": {k: float(v) for k, v in design.objectives.items()},
        "phenotype": {
            "eps": [int(c.eps) for c in configs],
            "n_bar": [int(c.n_bar) for c in configs],
            "l_cut": [float(c.l_cut) for c in configs],
            "theta_eps": [None if c.theta_eps is None else list(c.theta_eps)
                          for c in configs],
            "reached": [bool(c.reached) for c in configs],
        },
        "link_lengths": [float(v) for v in design.link_lengths],
        "used_link_lengths": [float(v) for v in design.used_link_lengths],
        "log": {k: [store.jsonable(v[i]) for i in rows] for k, v in data.items()},
    }


# ------------------------------------------------------------------------ the driver
@dataclass
class StudySummary:
    """The outcome of :func:`run_study`.

    total: runs in the study; already_done: finished before this call; completed: finished
    now; failed: labels (``slug/sNNN/rNNN``) of runs that failed every attempt; elapsed:
    seconds of this call.
    """

    directory: Path
    total: int
    already_done: int = 0
    completed: int = 0
    failed: list[str] = field(default_factory=list)
    elapsed: float = 0.0

    @property
    def done(self) -> int:
        """Runs with a record now."""
        return self.already_done + self.completed

    @property
    def ok(self) -> bool:
        """True if every run of the study has its record."""
        return self.done == self.total


class _Writer:
    """Writes results (driver side) and keeps the counts."""

    def __init__(self, directory: Path, summary: StudySummary, progress: Progress) -> None:
        self.directory, self.summary, self.progress = directory, summary, progress

    def success(self, job: RunJob, record: dict[str, Any], attempts: int) -> None:
        record = {**record, "attempts": attempts}
        store.write_json_atomic(store.record_path(self.directory, *job.key), record)
        store.failed_path(self.directory, *job.key).unlink(missing_ok=True)
        self.summary.completed += 1
        self.progress.update(done=self.summary.done)

    def failure(self, job: RunJob, result: dict[str, Any], errors: list[dict[str, str]]
                ) -> None:
        keep = ("task_key", "task_slug", "task_name", "setting_id", "algorithm",
                "setting_name", "params", "run", "seed", "pop_size", "n_gen")
        failed = {"schema": RECORD_SCHEMA, "status": "failed",
                  **{k: result[k] for k in keep if k in result},
                  "attempts": len(errors), "errors": errors,
                  "versions": result.get("versions", _versions()), "finished": now_iso()}
        store.write_json_atomic(store.failed_path(self.directory, *job.key), failed)
        self.summary.failed.append(job.label)
        self.progress.update(failed=len(self.summary.failed))
        self.progress.message(f"study: run {job.label} failed {len(errors)} attempt(s): "
                              f"{errors[-1]['type']}: {errors[-1]['message']}")


def _error_result(job: RunJob, spec: StudySpec, exc: BaseException) -> dict[str, Any]:
    """An error result for a run whose future itself failed (e.g. its worker died)."""
    args = job_arguments(job, spec)
    fields = _spec_fields(args["task_key"], args["task_slug"], args["task_name"], job.setting,
                          job.run, job.seed, spec.pop_size, spec.n_gen)
    return {"schema": RECORD_SCHEMA, "status": "error", **fields, "error": _error(exc)}


def _run_serial(jobs: list[RunJob], spec: StudySpec, writer: _Writer) -> None:
    for job in jobs:
        errors: list[dict[str, str]] = []
        for attempt in range(1, spec.max_attempts + 1):
            result = run_one(**job_arguments(job, spec))
            if result["status"] == "ok":
                writer.success(job, result, attempt)
                break
            errors.append(result["error"])
        else:
            writer.failure(job, result, errors)


def _run_dask(jobs: list[RunJob], spec: StudySpec, writer: _Writer, client: Any) -> None:
    """Bounded window: at most 2 × (worker threads) runs in flight, fed to
    ``distributed.as_completed`` with ``.add()`` as earlier ones finish.

    Why not submit everything: the runs then finish roughly in the spec's order (block by
    block, see :meth:`StudySpec.jobs`), an interruption loses at most one window of work, the
    scheduler holds a few tasks rather than 8 700, and a shared or adaptive cluster gets more
    work as it grows (the window follows the current worker count). Twice the threads keeps
    every worker busy while the driver writes a record. Each pass of ``as_completed`` waits
    at most :data:`WORKER_WAIT_NOTE` s; a pass in which nothing finished and no worker is
    left is reported, and the next pass goes on with the runs in flight.
    """
    from distributed import as_completed

    queue: deque[tuple[RunJob, int, list[dict[str, str]]]] = deque(
        (job, 1, []) for job in jobs)
    in_flight: dict[Any, tuple[RunJob, int, list[dict[str, str]]]] = {}
    token = uuid.uuid4().hex[:8]
    window_at = [0.0, 2]

    def window() -> int:
        now = time.monotonic()
        if now - window_at[0] > 2.0:
            window_at[:] = [now, max(2, 2 * sum(client.nthreads().values()))]
        return int(window_at[1])

    def fill(pending: Any) -> None:
        while queue and len(in_flight) < window():
            job, attempt, errors = queue.popleft()
            fut = client.submit(run_one, **job_arguments(job, spec), pure=False,
                                key=f"sgr-run-{job.label.replace('/', '-')}-a{attempt}-{token}")
            in_flight[fut] = (job, attempt, errors)
            pending.add(fut)

    def finished(fut: Any) -> None:
        job, attempt, errors = in_flight.pop(fut)
        try:
            result = fut.result()
        except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker: counts as an attempt
            result = _error_result(job, spec, exc)
        fut.release()
        if result["status"] == "ok":
            writer.success(job, result, attempt)
        elif attempt < spec.max_attempts:
            queue.appendleft((job, attempt + 1, [*errors, result["error"]]))
        else:
            writer.failure(job, result, [*errors, result["error"]])

    while queue or in_flight:
        pending = as_completed(list(in_flight), loop=client.loop, timeout=WORKER_WAIT_NOTE)
        fill(pending)
        progressed = False
        try:
            for fut in pending:
                finished(fut)
                progressed = True
                fill(pending)
        except TimeoutError:  # a pass without news: say so if no worker is left
            if not progressed and not client.nthreads():
                writer.progress.message(
                    f"study: no workers left at {client.scheduler.address}; {len(in_flight)} "
                    "runs wait for one to join ...")


def run_study(directory: str | os.PathLike[str], spec: StudySpec | None = None, *,
              workers: int | None = None, scheduler: str | None = None, serial: bool = False,
              progress: bool = True, stream: TextIO | None = None) -> StudySummary:
    """Run (or resume) the study ``spec`` in ``directory``; returns a :class:`StudySummary`.

    Writes ``manifest.json`` on the first call; a later call with the same spec resumes
    (finished runs are skipped; failed, corrupt and missing runs are run). "The same" is
    compared by content: tasks by their content digest (a moved or renamed task file is the
    same task), settings as a set of ids; the resume then runs the manifest's study (its
    task keys, slugs and order). A different spec is an error naming the differing fields
    — unless the directory holds no run file yet (ok, failed or corrupt): then the new spec
    replaces the manifest, with a note on ``stream``. ``spec=None`` resumes the manifest's
    study.

    Args:
        workers: size of the local cluster (default: one worker per core).
        scheduler: address of an existing dask scheduler (``tcp://HOST:PORT``) instead.
        serial: run in this process, no dask.
        progress: print the progress line on ``stream`` (default stderr); notes, warnings,
            failed runs and the dashboard link are printed there in any case.

    Raises:
        StudySpecError, StoreError: bad spec, different manifest, study locked by another
            driver.
    """
    start = time.monotonic()
    directory = Path(directory)
    if workers is not None:
        Problems(lambda probs: SGRError(probs[0]), first=True).integer(
            "workers", workers, 1, "workers")
    if serial and (scheduler is not None or workers is not None):
        raise SGRError("serial: cannot be combined with workers or scheduler")
    if scheduler is not None and workers is not None:
        raise SGRError("workers: sizes a local cluster; it cannot be used with scheduler "
                       "(the cluster at that address has its own workers)")
    if spec is None:
        spec = StudySpec.from_manifest(store.read_manifest(directory))
    directory.mkdir(parents=True, exist_ok=True)
    with store.study_lock(directory):
        spec = _write_or_check_manifest(directory, spec, stream)
        index = store.scan(directory)
        for tmp in index.temp:  # a previous driver died while writing; the lock is ours
            tmp.unlink(missing_ok=True)
        note = store.corrupt_note(index)
        if note:
            print(note, file=sys.stderr if stream is None else stream, flush=True)
        jobs = [job for job in spec.jobs() if job.key not in index.done]
        summary = StudySummary(directory, spec.n_total, spec.n_total - len(jobs))
        bar = Progress(spec.n_total, summary.already_done, stream=stream, enabled=progress)
        writer = _Writer(directory, summary, bar)
        if jobs:
            bar.update()
            if serial:
                _run_serial(jobs, spec, writer)
            else:
                with connect(workers, scheduler, bar, WORKER_WAIT_NOTE) as client:
                    _run_dask(jobs, spec, writer, client)
        bar.close()
    summary.elapsed = time.monotonic() - start
    return summary


def _write_or_check_manifest(directory: Path, spec: StudySpec, stream: TextIO | None
                             ) -> StudySpec:
    """Write the manifest or check ``spec`` against it; returns the spec to run (the
    manifest's, so that records are found under the manifest's slugs)."""
    new = store.sealed(spec.manifest())
    path = directory / store.MANIFEST
    if not path.exists():
        store.refuse_orphans(directory)
        store.write_json_atomic(path, new)
        return spec
    old = store.read_manifest(directory)
    index = store.scan(directory, load=False)
    has_runs = bool(index.done or index.failed or index.corrupt)
    if has_runs and store.edited_by_hand(old):
        raise store.StoreError(
            f"{path}: was edited after the study started (its content no longer matches "
            "the digest written with it), so its runs no longer fit it and a resume would "
            f"run every one of them again. Undo the edit, or start over: move {directory} "
            "away (or choose a new DIR) and run `pymoo-sgr study run` with the grid you "
            "want")
    diff = manifest_differences(old, new)
    if not diff:
        return StudySpec.from_manifest(old, max_attempts=spec.max_attempts)
    if has_runs:
        raise store.StoreError(
            f"{directory}: holds a different study; a resume needs the same spec. "
            "Differences:\n  " + "\n  ".join(diff))
    store.write_json_atomic(path, new)
    print(f"study: {directory}: no run records yet, so this spec replaces the manifest "
          f"({'; '.join(diff)})", file=sys.stderr if stream is None else stream, flush=True)
    return spec
