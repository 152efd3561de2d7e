"""Studies: a grid of tasks × settings × runs on dask.distributed, resumable, one JSON
record per run (``DIR/runs/...``), and its analysis (``DIR/report/``).

    from pymoo_sgr.study import StudySpec, run_study, study_status, analyze
    run_study("my_study", StudySpec(tasks=["paper:1"], settings=[1, 13, 58], runs=3,
                                    pop_size=20, n_gen=5), workers=2)
"""

from __future__ import annotations

import os
from pathlib import Path

from .runner import StudySummary, run_one, run_study
from .seeds import run_seed, task_hash
from .settings_file import SettingsFile, SettingsFileError, read_settings_file
from .spec import StudySpec, StudySpecError, StudyTask
from .status import format_status, study_status
from .store import StoreError, iter_records, read_manifest, record_path, write_json_atomic

__all__ = [
    "SettingsFile",
    "SettingsFileError",
    "StoreError",
    "StudySpec",
    "StudySpecError",
    "StudySummary",
    "StudyTask",
    "analyze",
    "format_status",
    "iter_records",
    "read_manifest",
    "read_settings_file",
    "record_path",
    "run_one",
    "run_seed",
    "run_study",
    "study_status",
    "task_hash",
    "write_json_atomic",
]


def analyze(directory: str | os.PathLike[str], out: str | os.PathLike[str] | None = None,
            *, overwrite: bool = False, verify: bool = True) -> Path:
    """Analyse the study in ``directory`` into ``out`` (default ``DIR/report``); returns the
    report's path. See :func:`pymoo_sgr.study.report.analyze` (imported on first use: it
    loads matplotlib); ``overwrite`` replaces report files the package did not write;
    ``verify=False`` skips evaluating every record's x again."""
    from .report import analyze as _analyze

    return _analyze(directory, out, overwrite=overwrite, verify=verify)
