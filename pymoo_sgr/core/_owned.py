"""Which files of a folder the package wrote, so that it replaces only those.

A command that writes several files into a folder the user names (``study analyze --out``,
``study compare --out``) records what it wrote in a hidden index, ``.pymoo-sgr-written.json``
(file name -> SHA-256 of the content). Before writing again it refuses to replace or delete
a file that is not in the index with that content (the user's own ``report.md``, or one of
the package's files edited since), unless asked to (``--overwrite``).
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Iterable
from pathlib import Path

from ._atomic import write_text_atomic
from .errors import SGRError

__all__ = ["INDEX", "NotOursError", "not_ours", "record_written", "refuse_unless_ours"]

#: The index of the files the package wrote into a folder.
INDEX = ".pymoo-sgr-written.json"


class NotOursError(SGRError):
    """A file the package would replace but did not write (or that was changed since)."""


def _digest(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _index(folder: Path) -> dict[str, str] | None:
    try:
        data = json.loads((folder / INDEX).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict):
        return None
    return {str(k): str(v) for k, v in data.items()}


def not_ours(folder: str | os.PathLike[str], names: Iterable[str], *,
             legacy: bool = False) -> list[str]:
    """The names of ``names`` that exist in ``folder`` but were not written there by the
    package as they are now. ``legacy``: a folder without an index (written by an older
    version) counts as the package's."""
    folder = Path(folder)
    present = [n for n in names if (folder / n).exists() or (folder / n).is_symlink()]
    if not present:
        return []
    index = _index(folder)
    if index is None:
        return [] if legacy else present
    return [n for n in present
            if (folder / n).is_symlink() or not (folder / n).is_file()
            or index.get(n) != _digest(folder / n)]


def refuse_unless_ours(folder: str | os.PathLike[str], names: Iterable[str], *,
                       overwrite: bool, option: str, legacy: bool = False) -> None:
    """Raise :class:`NotOursError` if writing ``names`` into ``folder`` would replace a
    file the package did not write there (see :func:`not_ours`) and ``overwrite`` is off."""
    if overwrite:
        return
    theirs = not_ours(folder, names, legacy=legacy)
    if theirs:
        shown = ", ".join(theirs[:5]) + (", ..." if len(theirs) > 5 else "")
        raise NotOursError(f"{option} {folder}: would replace {shown}, which this package "
                           "did not write there (or which was changed since); choose "
                           "another folder or pass --overwrite")


def record_written(folder: str | os.PathLike[str], paths: Iterable[str | os.PathLike[str]],
                   removed: Iterable[str] = ()) -> None:
    """Add the files ``paths`` (in ``folder``) to the folder's index as written now, and
    drop the ``removed`` names."""
    folder = Path(folder)
    index = _index(folder) or {}
    for name in removed:
        index.pop(name, None)
    for p in paths:
        p = Path(p)
        index[p.name] = _digest(folder / p.name)
    write_text_atomic(folder / INDEX, json.dumps(index, indent=1, sort_keys=True) + "\n")
