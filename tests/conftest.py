"""Shared fixtures: the paper tasks' problems and the reference data."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))

DATA = Path(__file__).parent / "data"
#: ../shared/reference beside the project checkout (present on developer machines and CI)
SHARED_REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference"


@pytest.fixture(scope="session", params=[1, 2, 3], ids=["task1", "task2", "task3"])
def paper_problem(request):
    from pymoo_sgr import SGRProblem, paper_task

    return request.param, SGRProblem(paper_task(request.param))


def load_npz(path: Path) -> dict[str, np.ndarray]:
    with np.load(path) as f:
        return {k: f[k] for k in f.files}


@pytest.fixture
def rename_fails(monkeypatch):
    """Every atomic write (pymoo_sgr.core._atomic) fails at its last step, the rename over the
    old file, with OSError("disk full"); ``rename_fails.undo()`` lets writes succeed."""
    import pymoo_sgr.core._atomic as atomic

    def no_rename(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(atomic.os, "replace", no_rename)
    return monkeypatch


def run_cli(capsys, *argv: str) -> tuple[int, str, str]:
    """(exit code, stdout, stderr) of ``pymoo-sgr argv`` run in-process; argparse's usage
    errors and ``--help`` (SystemExit) give their exit code."""
    from pymoo_sgr.cli import main

    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


def all_outputs(problem, X) -> dict[str, np.ndarray]:
    """Every output of an SGRProblem for X, as pymoo's ``evaluate`` returns it (float64)."""
    keys = ["F", "G", "sgr_penalty", *problem.PHENOTYPE_KEYS]
    return problem.evaluate(X, return_values_of=keys, return_as_dictionary=True)
