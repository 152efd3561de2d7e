"""The Dask side of a study: local single-threaded workers, or an existing scheduler.

:func:`local_cluster` starts worker processes with numpy/numba threads pinned to 1 (one
single-threaded run per core); :func:`connect` yields a ``distributed.Client`` for either
kind of cluster, checking that the workers can run pymoo_sgr.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from typing import Any

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.versions import versions

from .progress import Progress

__all__ = ["THREAD_VARS", "connect", "local_cluster", "pinned_threads"]

#: Thread-count variables pinned to 1 in local workers (one single-threaded run per core).
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
               "NUMBA_NUM_THREADS")


@contextlib.contextmanager
def pinned_threads() -> Iterator[None]:
    """Thread variables = 1 while local workers are created.

    dask's Nanny reads ``distributed.nanny.pre-spawn-environ`` when it is created and sets
    it in the environment *before* spawning the worker process (so numpy/OpenBLAS and numba
    see it at import; the Nanny ``env=`` argument is applied too late for OpenBLAS). The
    process environment wins over that config, hence the temporary override.
    """
    import dask

    pin = dict.fromkeys(THREAD_VARS, "1")
    old = {k: os.environ.get(k) for k in THREAD_VARS}
    pre = {**dask.config.get("distributed.nanny.pre-spawn-environ", {}), **pin}
    os.environ.update(pin)
    try:
        with dask.config.set({"distributed.nanny.pre-spawn-environ": pre}):
            yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def local_cluster(workers: int | None = None, **kwargs: Any) -> Any:
    """A dask ``LocalCluster`` of ``workers`` (default: one per core) single-threaded worker
    processes with numpy/numba threads pinned to 1 (see :func:`pinned_threads`).

    The workers' statistical profiler is off: it samples the running thread every 10 ms and
    cost about 7 % of the throughput of study runs here (the dashboard's profile page stays
    empty)."""
    from distributed import LocalCluster

    with pinned_threads():  # the Nanny's config= is given to every (re)started worker
        return LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                            processes=True,
                            config={"distributed.worker.profile.enabled": False}, **kwargs)


def _check_workers(client: Any, address: str, progress: Progress) -> None:
    """Refuse workers that cannot import pymoo_sgr; report versions that differ from ours
    (a different numpy or pymoo may change the runs' numbers)."""
    try:
        found = client.run(versions)
    except Exception as exc:  # noqa: BLE001 - e.g. ModuleNotFoundError on the workers
        raise SGRError(f"scheduler: the workers at {address!r} cannot run pymoo_sgr "
                       f"({type(exc).__name__}: {exc}); install it there") from None
    ours = versions()
    for worker, theirs in sorted(found.items()):
        if theirs != ours:
            progress.message(f"study: note: worker {worker} has {theirs}, this driver {ours}")


def _wait_for_workers(client: Any, address: str, progress: Progress, every: float) -> None:
    """Block until the scheduler at ``address`` has a worker, saying so every ``every``
    seconds (the wait itself sleeps; it does not spin)."""
    while not client.nthreads():
        progress.message(f"study: waiting for workers at {address} ...")
        with contextlib.suppress(TimeoutError):  # distributed's WorkerStartTimeoutError
            client.wait_for_workers(1, timeout=every)


@contextlib.contextmanager
def connect(workers: int | None, scheduler: str | None, progress: Progress,
            wait_note_every: float = 30.0) -> Iterator[Any]:
    """A ``distributed.Client`` of the scheduler at ``scheduler`` (waiting for a first
    worker, with a note on ``progress`` every ``wait_note_every`` seconds, and refusing
    workers that cannot import pymoo_sgr) or of a new :func:`local_cluster` of
    ``workers``; the dashboard link is printed on ``progress``. Closed on exit."""
    from distributed import Client

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise SGRError(f"scheduler: cannot connect to {scheduler!r}: {exc}") from None
        cluster = None
        try:
            _wait_for_workers(client, scheduler, progress, wait_note_every)
            _check_workers(client, scheduler, progress)
        except BaseException:
            client.close()
            raise
    else:
        cluster = local_cluster(workers)
        try:
            client = Client(cluster)
            client.wait_for_workers(len(cluster.workers), timeout=120)
        except BaseException:
            cluster.close()
            raise
    try:
        link = client.dashboard_link
        note = ""
        if cluster is not None:
            try:
                import bokeh  # noqa: F401
            except ImportError:
                note = "  (install bokeh>=3.1 to see it)"
        progress.message(f"study: Dask dashboard: {link}{note}")  # even with progress off
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
