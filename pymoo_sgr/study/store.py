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
import json
import os
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pymoo_sgr.errors import SGRError
from pymoo_sgr.export._atomic import write_text_atomic
from pymoo_sgr.export._json import jsonable

__all__ = [
    "MANIFEST",
    "RUNS",
    "RunIndex",
    "StoreError",
    "failed_path",
    "iter_records",
    "jsonable",
    "read_manifest",
    "record_path",
    "scan",
    "study_lock",
    "write_json_atomic",
]

MANIFEST = "manifest.json"
RUNS = "runs"
TMP_SUFFIX = ".tmp"
_RECORD = re.compile(r"^r(\d{3,})(\.failed)?\.json$")
_SETTING = re.compile(r"^s(\d{3,})$")
_REQUIRED_OK = ("task_slug", "setting_id", "run", "seed", "x", "F", "G", "penalty",
                "feasible", "objectives")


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
    """The study's manifest.

    Raises:
        StoreError: if ``DIR/manifest.json`` is missing or not a study manifest, or a field
            the study needs (tasks, settings, runs, pop_size, n_gen, root_seed) is missing
            or of the wrong type; the message names the file and the field.
    """
    path = Path(directory) / MANIFEST
    if not path.is_file():
        raise StoreError(f"{directory}: not a study directory (no {MANIFEST})")
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise StoreError(f"{path}: cannot read the manifest ({exc})") from None
    if not isinstance(manifest, dict) or manifest.get("kind") != "pymoo_sgr.study":
        raise StoreError(f"{path}: not a pymoo_sgr study manifest")
    if manifest.get("schema") != 1:
        raise StoreError(f"{path}: unsupported manifest schema {manifest.get('schema')!r} "
                         f"(this version reads schema 1)")
    _check_manifest(path, manifest)
    return manifest


_SLUG = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
#: The manifest's integer fields and their minimum.
_MANIFEST_INTS = (("runs", 1), ("pop_size", 1), ("n_gen", 1), ("root_seed", 0))


def _field(path: Path, obj: Mapping[str, Any], name: str, where: str = "") -> Any:
    if name not in obj:
        raise StoreError(f"{path}: {where + ': ' if where else ''}missing field {name!r}")
    return obj[name]


def _expect(path: Path, ok: bool, name: str, what: str, value: Any) -> None:
    if not ok:
        raise StoreError(f"{path}: {name}: expected {what}, got {value!r}")


def _is_int(v: Any, minimum: int) -> bool:
    return isinstance(v, int) and not isinstance(v, bool) and v >= minimum


def _entries(path: Path, manifest: Mapping[str, Any], name: str) -> list[dict[str, Any]]:
    items = _field(path, manifest, name)
    _expect(path, isinstance(items, list) and len(items) > 0, name, "a non-empty list", items)
    for i, item in enumerate(items):
        _expect(path, isinstance(item, dict), f"{name}[{i}]", "an object", item)
    return items


def _check_manifest(path: Path, manifest: Mapping[str, Any]) -> None:
    """Raise StoreError naming the file and the field if a field the study needs is missing
    or of the wrong type (tasks, settings, runs, pop_size, n_gen, root_seed)."""
    for name, minimum in _MANIFEST_INTS:
        value = _field(path, manifest, name)
        _expect(path, _is_int(value, minimum), name, f"an integer >= {minimum}", value)
    slugs: set[str] = set()
    for i, t in enumerate(_entries(path, manifest, "tasks")):
        w = f"tasks[{i}]"
        for name in ("key", "name"):
            v = _field(path, t, name, w)
            _expect(path, isinstance(v, str), f"{w}.{name}", "a string", v)
        slug = _field(path, t, "slug", w)
        _expect(path, isinstance(slug, str) and bool(_SLUG.match(slug)), f"{w}.slug",
                "a folder name (letters, digits, '.', '_', '-')", slug)
        if slug in slugs:
            raise StoreError(f"{path}: {w}.slug: {slug!r} appears more than once")
        slugs.add(slug)
        task = _field(path, t, "task", w)
        _expect(path, isinstance(task, dict), f"{w}.task", "an object (a task)", task)
    ids: set[int] = set()
    for i, s in enumerate(_entries(path, manifest, "settings")):
        w = f"settings[{i}]"
        sid = _field(path, s, "id", w)
        _expect(path, _is_int(sid, 1), f"{w}.id", "an integer >= 1", sid)
        if sid in ids:
            raise StoreError(f"{path}: {w}.id: {sid} appears more than once")
        ids.add(sid)
        for name in ("algorithm", "name"):
            v = _field(path, s, name, w)
            _expect(path, isinstance(v, str), f"{w}.{name}", "a string", v)
        params = s.get("params", {})
        _expect(path, isinstance(params, dict), f"{w}.params", "an object", params)


def _load(path: Path) -> dict[str, Any] | None:
    try:
        obj = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return obj if isinstance(obj, dict) else None


def _valid(obj: dict[str, Any] | None, key: tuple[str, int, int], failed: bool) -> bool:
    if obj is None or obj.get("schema") != 1:
        return False
    if obj.get("status") != ("failed" if failed else "ok"):
        return False
    if (obj.get("task_slug"), obj.get("setting_id"), obj.get("run")) != key:
        return False
    return failed or all(k in obj for k in _REQUIRED_OK)


Key = tuple[str, int, int]


@dataclass
class RunIndex:
    """What a study directory holds, by (task slug, setting id, run).

    done: valid records; failed: valid ``.failed.json`` (without a valid record);
    corrupt: files that do not parse or do not match their path; temp: stray temporary
    files (never counted); wall_time: seconds of each valid record (None if absent).
    """

    done: dict[Key, Path] = field(default_factory=dict)
    failed: dict[Key, Path] = field(default_factory=dict)
    corrupt: dict[Key, list[Path]] = field(default_factory=dict)
    temp: list[Path] = field(default_factory=list)
    wall_time: dict[Key, float | None] = field(default_factory=dict)


def scan(directory: str | os.PathLike[str], load: bool = True) -> RunIndex:
    """Index the run files under ``DIR/runs`` (parsing each one unless ``load=False``)."""
    index = RunIndex()
    root = Path(directory) / RUNS
    if not root.is_dir():
        return index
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
                if load and not _valid(obj, key, is_failed):
                    index.corrupt.setdefault(key, []).append(f)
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


def iter_records(directory: str | os.PathLike[str],
                 include_failed: bool = False) -> Iterator[dict[str, Any]]:
    """The valid run records of the study's grid, sorted by task (manifest order), setting
    (manifest order) and run. Corrupt files and runs outside the manifest's grid are skipped;
    ``include_failed`` also yields the ``.failed.json`` of runs that have no record."""
    manifest = read_manifest(directory)
    task_pos = {t["slug"]: i for i, t in enumerate(manifest["tasks"])}
    set_pos = {s["id"]: i for i, s in enumerate(manifest["settings"])}
    n_runs = int(manifest["runs"])
    index = scan(directory)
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
