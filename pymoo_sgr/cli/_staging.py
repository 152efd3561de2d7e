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
from pymoo_sgr.core.names import slug
from pymoo_sgr.export.registry import RUN_OUTPUTS, run_outputs

#: The package's own run files, in the order the summary lists them (one list: the
#: exports' registrations, ``pymoo_sgr.export.registry``; ``run_outputs()`` adds plugins').
OUTPUTS = RUN_OUTPUTS
#: The design file: published last, so a design.json is never newer than the files made
#: from it; its ``meta.outputs`` lists the files published with it.
_DESIGN = RUN_OUTPUTS[0]
#: The staging folder beside --out: ``.<out name>.<random>.partial``, holding ``.lock``.
_STAGE_SUFFIX, _STAGE_LOCK = ".partial", ".lock"
#: Seconds after which a staging folder without a lock file counts as left behind.
_STAGE_GRACE = 3600.0


class UndeclaredOutputError(SGRError):
    """A file in the staging folder that no export declares (it would never be published
    or cleaned up)."""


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


def previous_outputs(out: Path) -> list[str]:
    """The files the run before published into ``out``, as its design file lists them
    (``meta.outputs``; plain file names only), else none."""
    import json

    try:
        listed = json.loads((out / _DESIGN).read_text(encoding="utf-8"))["meta"]["outputs"]
    except (OSError, ValueError, KeyError, TypeError):
        return []
    if not isinstance(listed, list):
        return []
    return [n for n in listed if isinstance(n, str) and n and Path(n).name == n
            and not n.startswith(".") and "\\" not in n]


def ours(out: Path) -> list[str]:
    """The files of ours in ``out``: those a registered export declares (plugins'
    included) and those the earlier run there published (:func:`previous_outputs`)."""
    names = list(dict.fromkeys((*run_outputs(), *previous_outputs(out))))
    return [n for n in names if (out / n).is_file()]


def publish(stage: Path, out: Path) -> list[Path]:
    """Move the finished files from ``stage`` into ``out``, each by one rename over the old
    one (so there is never a moment without a design), the design file last; then remove
    earlier results of ours that this run did not make (files a registered export
    declares, and those the earlier design file lists as published with it), so no stale
    picture, log or plugin's file stays behind. A user's own file of another name is never
    touched.

    Every file in ``stage`` must be declared by a registered export: one that is not is an
    UndeclaredOutputError, raised before anything in ``out`` is replaced."""
    outputs = run_outputs()
    staged = sorted(p.name for p in stage.iterdir() if p.name != _STAGE_LOCK)
    unknown = [n for n in staged if n not in outputs]
    if unknown:
        raise UndeclaredOutputError(
            f"the run wrote {', '.join(unknown)} into its staging folder, which no "
            f"registered export declares; nothing in {out} was replaced")
    out.mkdir(parents=True, exist_ok=True)
    stale = ours(out)
    order = [n for n in outputs if n != _DESIGN] + [_DESIGN]
    written = []
    for name in order:
        if (stage / name).exists():
            os.replace(stage / name, out / name)
            written.append(out / name)
    for name in stale:
        if out / name not in written:
            (out / name).unlink(missing_ok=True)
    return sorted(written, key=lambda p: outputs.index(p.name))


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
