"""Where ``pymoo-sgr optimize`` writes: a new default folder, a locked staging folder beside
``--out`` (removed when the run ends; one left by a killed run is removed by the next run
for the same ``--out``), and the rename of the finished files over the old ones."""

from __future__ import annotations

import contextlib
import glob
import os
import shutil
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.names import RUN_OUTPUTS, slug

#: Every file a run may write, in the order the summary lists them (one list: core.names).
OUTPUTS = RUN_OUTPUTS
#: The order in which finished files replace the old ones: the design file last, so a
#: design.json is never newer than the files made from it.
_PUBLISH_ORDER = (*OUTPUTS[1:], OUTPUTS[0])
#: The staging folder beside --out: ``.<out name>.<random>.partial``, holding ``.lock``.
_STAGE_SUFFIX, _STAGE_LOCK = ".partial", ".lock"
#: Seconds after which a staging folder without a lock file counts as left behind.
_STAGE_GRACE = 3600.0


class OutputBusyError(SGRError):
    """Another run is writing into the same output folder."""


@contextlib.contextmanager
def locked_out(out: Path) -> Iterator[None]:
    """Hold an exclusive lock on the output folder ``out`` itself (flock on the folder,
    made if needed; released when the run ends, however it ends), so that two runs never
    write into one folder: the second is refused at once."""
    made = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows: no lock
        yield
        return
    fd = os.open(out, os.O_RDONLY)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise OutputBusyError(f"--out {out}: another `pymoo-sgr optimize` is writing into "
                                  "this folder right now; wait for it to end or choose "
                                  "another folder") from None
        try:
            yield
        finally:
            if made:
                with contextlib.suppress(OSError):
                    out.rmdir()  # the folder this run made, if it stayed empty
            fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)


def claim_default_dir(task_name: str, algorithm: str, seed: int) -> Path:
    """A new folder designs/<task>-<alg>-seed<S>[-k], created here (so that two runs never
    share one)."""
    base = Path("designs") / f"{slug(task_name, lower=True)}-{algorithm.lower()}-seed{seed}"
    base.parent.mkdir(parents=True, exist_ok=True)
    out, k = base, 1
    while True:
        try:
            out.mkdir()
            return out
        except FileExistsError:
            k += 1
            out = base.with_name(f"{base.name}-{k}")


def publish(stage: Path, out: Path) -> list[Path]:
    """Move the finished files from ``stage`` into ``out``, each by one rename over the old
    one (so there is never a moment without a design), the design file last; then remove
    earlier results of ours (``OUTPUTS``) that this run did not make, so no stale picture
    or log stays behind."""
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name in _PUBLISH_ORDER:
        if (stage / name).exists():
            os.replace(stage / name, out / name)
            written.append(out / name)
    for name in OUTPUTS:
        if out / name not in written:
            (out / name).unlink(missing_ok=True)
    return sorted(written, key=lambda p: OUTPUTS.index(p.name))


def _lock(path: Path) -> IO[str] | None:
    """``path`` opened and locked (flock, exclusive, non-blocking); None if it is locked
    by a live process. The lock goes with the process, however it ends."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows: no stale-folder detection
        return open(path, "a")
    fh = open(path, "a")  # held for the process's lifetime
    try:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        fh.close()
        return None
    return fh


def _remove_stale_stages(out: Path) -> None:
    """Remove staging folders of earlier runs for ``out`` that were killed (SIGKILL, a
    power cut): their lock is free. A live run's folder is left alone."""
    pattern = f".{glob.escape(out.name)}.*{_STAGE_SUFFIX}"
    for folder in out.parent.glob(pattern):
        if not folder.is_dir() or folder.is_symlink():
            continue
        lock_file = folder / _STAGE_LOCK
        if lock_file.exists():
            fh = _lock(lock_file)
            if fh is None:
                continue  # in use
            fh.close()
        elif time.time() - folder.stat().st_mtime < _STAGE_GRACE:
            continue  # being set up right now
        shutil.rmtree(folder, ignore_errors=True)


@contextlib.contextmanager
def staging(out: Path) -> Iterator[Path]:
    """A hidden staging folder beside ``out``, locked while this run lives and removed
    when it ends (also on Ctrl-C or SIGTERM); one left by a killed run is removed by the
    next run for the same ``out``."""
    _remove_stale_stages(out)
    stage = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=_STAGE_SUFFIX, dir=out.parent))
    fh = _lock(stage / _STAGE_LOCK)
    try:
        yield stage
    finally:
        shutil.rmtree(stage, ignore_errors=True)
        if fh is not None:
            fh.close()
