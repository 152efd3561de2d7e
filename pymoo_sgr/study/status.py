"""What a study directory holds: done / expected runs per task × algorithm, failures,
corrupt files and mean wall time (``pymoo-sgr study status DIR``)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from pymoo_sgr.core.validation import escape

from . import store

__all__ = ["format_status", "study_status"]

_COUNTS = ("expected", "done", "failed", "corrupt", "missing")


def _mean(values: list[float]) -> float | None:
    return sum(values) / len(values) if values else None


def study_status(directory: str | os.PathLike[str]) -> dict[str, Any]:
    """The state of the study in ``directory``.

    Each run of the manifest's grid is in exactly one state: ``done`` (a valid record),
    ``failed`` (a valid ``.failed.json``), ``corrupt`` (only files that are unreadable or
    do not fit the manifest) or ``missing``. Returns ``{"directory", "spec", "cells",
    "totals", "temp_files", "failed_runs", "corrupt_files", "corrupt_reasons"}``
    (``corrupt_reasons``: path -> why it is corrupt); ``cells`` has one dict per task ×
    algorithm (task_key, task_slug, algorithm, n_settings, the counts and
    ``mean_wall_time`` in seconds or None), ``totals`` the counts over the study.

    Raises:
        StoreError: if ``directory`` holds no readable manifest.
    """
    manifest = store.read_manifest(directory)
    index = store.scan(directory, manifest=manifest)
    runs = range(1, int(manifest["runs"]) + 1)
    algorithms: list[str] = []
    for s in manifest["settings"]:
        if s["algorithm"] not in algorithms:
            algorithms.append(s["algorithm"])
    cells: list[dict[str, Any]] = []
    walls_all: list[float] = []
    failed_runs: list[str] = []
    for t in manifest["tasks"]:
        for alg in algorithms:
            ids = [s["id"] for s in manifest["settings"] if s["algorithm"] == alg]
            cell: dict[str, Any] = {"task_key": t["key"], "task_slug": t["slug"],
                                    "algorithm": alg, "n_settings": len(ids),
                                    **dict.fromkeys(_COUNTS, 0)}
            walls: list[float] = []
            for sid in ids:
                for r in runs:
                    key = (t["slug"], sid, r)
                    cell["expected"] += 1
                    if key in index.done:
                        cell["done"] += 1
                        wt = index.wall_time.get(key)
                        if wt is not None:
                            walls.append(wt)
                    elif key in index.failed:
                        cell["failed"] += 1
                        failed_runs.append(f"{t['slug']}/s{sid:03d}/r{r:03d}")
                    elif key in index.corrupt:
                        cell["corrupt"] += 1
                    else:
                        cell["missing"] += 1
            cell["mean_wall_time"] = _mean(walls)
            walls_all += walls
            cells.append(cell)
    totals: dict[str, Any] = {k: sum(c[k] for c in cells) for k in _COUNTS}
    totals["mean_wall_time"] = _mean(walls_all)
    return {
        "directory": str(Path(directory)),
        "spec": {"tasks": [t["key"] for t in manifest["tasks"]],
                 "settings": [s["id"] for s in manifest["settings"]],
                 "runs": manifest["runs"], "pop_size": manifest["pop_size"],
                 "n_gen": manifest["n_gen"], "root_seed": manifest["root_seed"]},
        "cells": cells,
        "totals": totals,
        "temp_files": len(index.temp),
        "failed_runs": failed_runs,
        "corrupt_files": sorted(str(p) for ps in index.corrupt.values() for p in ps),
        "corrupt_reasons": {str(p): why for p, why in sorted(index.reasons.items())},
    }


def _fmt_wall(v: float | None) -> str:
    return "-" if v is None else f"{v:.2f}"


def format_status(status: dict[str, Any]) -> str:
    """``study_status`` as a text table (one row per task × algorithm, then the totals)."""
    sp = status["spec"]
    head = (f"study {status['directory']}: {len(sp['tasks'])} task(s) × "
            f"{len(sp['settings'])} setting(s) × {sp['runs']} run(s) "
            f"(N = {sp['pop_size']}, G = {sp['n_gen']}, root seed {sp['root_seed']})")
    rows = [("task", "algorithm", "done/expected", "failed", "corrupt", "missing",
             "mean wall [s]")]
    for c in status["cells"]:
        rows.append((c["task_key"], f"{c['algorithm']} ({c['n_settings']})",
                     f"{c['done']}/{c['expected']}", str(c["failed"]), str(c["corrupt"]),
                     str(c["missing"]), _fmt_wall(c["mean_wall_time"])))
    t = status["totals"]
    rows.append(("total", "", f"{t['done']}/{t['expected']}", str(t["failed"]),
                 str(t["corrupt"]), str(t["missing"]), _fmt_wall(t["mean_wall_time"])))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = [head, ""]
    for i, r in enumerate(rows):
        cols = [r[0].ljust(widths[0]), r[1].ljust(widths[1])]
        cols += [v.rjust(w) for v, w in zip(r[2:], widths[2:], strict=True)]
        lines.append("  ".join(cols).rstrip())
        if i == 0 or i == len(rows) - 2:
            lines.append("  ".join("-" * w for w in widths))
    if status["temp_files"]:
        lines.append(f"stray temporary files (ignored): {status['temp_files']}")
    if status["failed_runs"]:
        shown = status["failed_runs"][:10]
        more = len(status["failed_runs"]) - len(shown)
        lines.append("failed runs: " + ", ".join(shown) + (f" (+{more} more)" if more else "")
                     + " — `study run` again retries them")
    if status["corrupt_files"]:
        lines.append(f"corrupt files (re-run on resume): {len(status['corrupt_files'])}")
        reasons = status.get("corrupt_reasons", {})
        lines += [f"  {p}" + (f": {reasons[p]}" if p in reasons else "")
                  for p in status["corrupt_files"][:10]]
    if t["done"] == t["expected"]:
        lines.append("complete")
    return "\n".join(escape(line) for line in lines)
