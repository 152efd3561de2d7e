"""The study directory on disk: the manifest and one JSON record per run.

Layout (see the study contract)::

    DIR/manifest.json
    DIR/runs/<task_slug>/s<setting:03d>/r<run:03d>.json          a finished run
    DIR/runs/<task_slug>/s<setting:03d>/r<run:03d>.failed.json   failed every attempt

Every file is written atomically (a temporary file in the same folder, fsync, then
``os.replace``), so a reader sees either the whole file or none of it. Temporary files
(``.<name>.<random>.tmp``) never count. A record that does not parse or does not match
its path (e.g. truncated by hand) is *corrupt*: listed by :func:`scan`, skipped by
:func:`iter_records`, and re-run on resume.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pymoo_sgr.core._atomic import write_text_atomic
from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.readers import InputError, parse_json, read_text
from pymoo_sgr.export._json import jsonable

from .checks import RecordCheck, check_manifest

__all__ = [
    "MANIFEST",
    "RUNS",
    "RunIndex",
    "StoreError",
    "edited_by_hand",
    "failed_path",
    "iter_records",
    "jsonable",
    "read_manifest",
    "record_path",
    "scan",
    "sealed",
    "study_lock",
    "write_json_atomic",
]

MANIFEST = "manifest.json"
RUNS = "runs"
TMP_SUFFIX = ".tmp"
_RECORD = re.compile(r"^r(\d{3,})(\.failed)?\.json$")
_SETTING = re.compile(r"^s(\d{3,})$")


class StoreError(SGRError):
    """A study directory that cannot be read (no manifest, corrupt manifest, locked)."""


# ------------------------------------------------------------------------ writing
def write_json_atomic(path: str | os.PathLike[str], obj: Any) -> None:
    """Write ``obj`` as JSON to ``path`` atomically (temp file in the same folder + fsync +
    ``os.replace``, then fsync of the folder); the file gets the usual mode
    (0o666 & ~umask). NaN and ±inf are written as null."""
    text = json.dumps(jsonable(obj), allow_nan=False, ensure_ascii=False) + "\n"
    path = write_text_atomic(path, text)
    _fsync_dir(path.parent)


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - e.g. Windows
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


#: The manifest's key holding the digest of the rest of it (as the package wrote it).
MANIFEST_DIGEST = "digest"


def _content_digest(manifest: Mapping[str, Any]) -> str:
    body = {k: v for k, v in manifest.items() if k != MANIFEST_DIGEST}
    text = json.dumps(jsonable(body), sort_keys=True, ensure_ascii=False, allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def sealed(manifest: Mapping[str, Any]) -> dict[str, Any]:
    """``manifest`` with the digest of its content (see :func:`edited_by_hand`)."""
    return {**manifest, MANIFEST_DIGEST: _content_digest(manifest)}


def edited_by_hand(manifest: Mapping[str, Any]) -> bool:
    """True if the manifest's content no longer matches the digest written with it (a
    manifest of an older version, without a digest, counts as unedited)."""
    stored = manifest.get(MANIFEST_DIGEST)
    return stored is not None and stored != _content_digest(manifest)


# ------------------------------------------------------------------------ paths
def record_path(directory: str | os.PathLike[str], task_slug: str, setting_id: int,
                run: int) -> Path:
    """``DIR/runs/<task_slug>/s<setting:03d>/r<run:03d>.json``."""
    return Path(directory) / RUNS / task_slug / f"s{setting_id:03d}" / f"r{run:03d}.json"


def failed_path(directory: str | os.PathLike[str], task_slug: str, setting_id: int,
                run: int) -> Path:
    """``DIR/runs/<task_slug>/s<setting:03d>/r<run:03d>.failed.json``."""
    return record_path(directory, task_slug, setting_id, run).with_suffix(".failed.json")


# ------------------------------------------------------------------------ reading
def read_manifest(directory: str | os.PathLike[str]) -> dict[str, Any]:
    """The study's manifest, validated: the one reader of ``manifest.json`` that every
    command uses (``study run`` on a resume, ``status``, ``analyze``).

    Raises:
        StoreError: if ``DIR/manifest.json`` is missing, unreadable or not a study manifest,
            or a field the study needs is missing or wrong (see
            :func:`pymoo_sgr.study.checks.check_manifest`: the fields' types, every task a
            valid task, every setting a buildable one that keeps the paper's ids); the
            message names the file and the field.
    """
    path = Path(directory) / MANIFEST
    if not path.exists():
        raise StoreError(f"{directory}: not a study directory (no {MANIFEST})")
    try:
        manifest = parse_json(read_text(path))
    except InputError as exc:
        raise StoreError(f"{path}: cannot read the manifest ({exc})") from None
    except ValueError as exc:  # JSONDecodeError, duplicate keys
        raise StoreError(f"{path}: cannot read the manifest ({exc})") from None
    check_manifest(manifest, lambda msg: StoreError(f"{path}: {msg}"))
    return manifest


def _load(path: Path) -> dict[str, Any] | None:
    try:
        obj = parse_json(read_text(path))
    except ValueError:  # InputError, JSONDecodeError, duplicate keys
        return None
    return obj if isinstance(obj, dict) else None


Key = tuple[str, int, int]


@dataclass
class RunIndex:
    """What a study directory holds, by (task slug, setting id, run).

    done: valid records; failed: valid ``.failed.json`` (without a valid record);
    corrupt: files that do not parse, do not match their path or do not fit the manifest
    (another budget or seed, F not a list of numbers, ...; see
    :class:`~pymoo_sgr.study.checks.RecordCheck`), with ``reasons`` saying why; temp: stray
    temporary files (never counted); wall_time: seconds of each valid record (None if
    absent).
    """

    done: dict[Key, Path] = field(default_factory=dict)
    failed: dict[Key, Path] = field(default_factory=dict)
    corrupt: dict[Key, list[Path]] = field(default_factory=dict)
    temp: list[Path] = field(default_factory=list)
    wall_time: dict[Key, float | None] = field(default_factory=dict)
    reasons: dict[Path, str] = field(default_factory=dict)


def scan(directory: str | os.PathLike[str], load: bool = True,
         manifest: dict[str, Any] | None = None) -> RunIndex:
    """Index the run files under ``DIR/runs`` (parsing and checking each one against the
    manifest — ``manifest``, or DIR's own if there is one — unless ``load=False``)."""
    index = RunIndex()
    root = Path(directory) / RUNS
    if not root.is_dir():
        return index
    if load and manifest is None and (Path(directory) / MANIFEST).exists():
        manifest = read_manifest(directory)
    check = RecordCheck(manifest) if load else None
    for task_dir in sorted(p for p in root.iterdir() if p.is_dir()):
        for set_dir in sorted(p for p in task_dir.iterdir() if p.is_dir()):
            ms = _SETTING.match(set_dir.name)
            for f in sorted(set_dir.iterdir()):
                if f.name.endswith(TMP_SUFFIX):
                    index.temp.append(f)
                    continue
                mr = _RECORD.match(f.name)
                if not (ms and mr and f.is_file()):
                    continue
                key = (task_dir.name, int(ms.group(1)), int(mr.group(1)))
                is_failed = mr.group(2) is not None
                obj = _load(f) if load else None
                why = None
                if check is not None:
                    why = ("not a readable JSON object" if obj is None
                           else check.problem(obj, key, is_failed))
                if why is not None:
                    index.corrupt.setdefault(key, []).append(f)
                    index.reasons[f] = why
                elif is_failed:
                    index.failed[key] = f
                else:
                    index.done[key] = f
                    wt = obj.get("wall_time") if obj else None
                    index.wall_time[key] = float(wt) if isinstance(wt, (int, float)) else None
    for key in index.done:  # a success supersedes an earlier failure
        index.failed.pop(key, None)
        index.corrupt.pop(key, None)
    return index


def refuse_orphans(directory: str | os.PathLike[str]) -> None:
    """Raise StoreError if ``DIR/runs`` holds run files but ``DIR`` has no manifest (a
    deleted manifest): they cannot be checked against a study, so none is adopted."""
    orphans = scan(directory, load=False)
    if orphans.done or orphans.failed:
        raise StoreError(
            f"{directory}: holds {len(orphans.done) + len(orphans.failed)} run file(s) under "
            f"{RUNS}/ but no {MANIFEST} (deleted?), so they cannot be checked against a "
            f"study: restore the manifest, or move {Path(directory) / RUNS} away, or use a "
            "new folder")


def corrupt_note(index: RunIndex) -> str | None:
    """One line naming the runs whose files are corrupt (or do not fit the manifest), with
    the first reasons: they are run again. None if there are none."""
    paths = [p for ps in index.corrupt.values() for p in ps]
    if not paths:
        return None
    shown = "; ".join(f"{p.parent.parent.name}/{p.parent.name}/{p.name}: {index.reasons[p]}"
                      for p in paths[:3])
    more = f" (+{len(paths) - 3} more)" if len(paths) > 3 else ""
    return (f"study: note: {len(index.corrupt)} run(s) have a corrupt record or one that "
            f"does not fit the manifest; they are run again: {shown}{more}")


def iter_records(directory: str | os.PathLike[str], include_failed: bool = False,
                 invalid: Callable[[str], Exception] | None = None
                 ) -> Iterator[dict[str, Any]]:
    """The valid run records of the study's grid, sorted by task (manifest order), setting
    (manifest order) and run. Corrupt files and runs outside the manifest's grid are skipped
    — unless ``invalid`` is given: then a corrupt file of a run of the grid that has no
    valid record raises ``invalid(message)`` (the message names the run and the problem);
    ``include_failed`` also yields the ``.failed.json`` of runs that have no record."""
    manifest = read_manifest(directory)
    task_pos = {t["slug"]: i for i, t in enumerate(manifest["tasks"])}
    set_pos = {s["id"]: i for i, s in enumerate(manifest["settings"])}
    n_runs = int(manifest["runs"])
    index = scan(directory, manifest=manifest)
    if invalid is not None:
        for key, paths in sorted(index.corrupt.items()):
            if key[0] in task_pos and key[1] in set_pos and 1 <= key[2] <= n_runs:
                raise invalid(f"record {key[0]}/s{key[1]:03d}/r{key[2]:03d}: "
                              f"{index.reasons[paths[0]]} ({paths[0]}; a resumed "
                              "`pymoo-sgr study run` runs it again)")
    files = dict(index.done)
    if include_failed:
        files.update({k: p for k, p in index.failed.items() if k not in files})
    keys = [k for k in files if k[0] in task_pos and k[1] in set_pos and 1 <= k[2] <= n_runs]
    keys.sort(key=lambda k: (task_pos[k[0]], set_pos[k[1]], k[2]))
    for k in keys:
        obj = _load(files[k])
        if obj is not None:  # changed under our feet: skip rather than crash
            yield obj


# ------------------------------------------------------------------------ locking
@contextlib.contextmanager
def study_lock(directory: str | os.PathLike[str]) -> Iterator[None]:
    """Hold an exclusive lock on ``DIR/.lock`` (released when the process ends, even when
    killed), so that two drivers never run the same study at once."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows: no lock
        yield
        return
    path = Path(directory) / ".lock"
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a+") as fh:
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise StoreError(f"{directory}: another `study run` is using this study "
                             f"directory") from None
        try:
            fh.seek(0)
            fh.truncate()
            fh.write(f"{os.getpid()}\n")
            fh.flush()
            yield
        finally:
            fcntl.flock(fh.fileno(), fcntl.LOCK_UN)
