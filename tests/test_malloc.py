"""pymoo_sgr._malloc: the CLI's glibc settings remove the page faults of array churn."""

from __future__ import annotations

import subprocess
import sys

import pytest

CHURN = r"""
import resource, sys
import numpy as np
if sys.argv[1] == "tuned":
    from pymoo_sgr._malloc import tune_malloc
    assert tune_malloc() and tune_malloc()  # idempotent
a = np.ones(10)
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(100):  # as in a generation: a few ~1.3 MB arrays at once, written, freed
    arrays = [np.empty(162000) for _ in range(4)]
    for a in arrays:
        a[:] = 1.0
    del arrays, a
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


def _faults(mode: str) -> int:
    out = subprocess.run([sys.executable, "-c", CHURN, mode], capture_output=True, text=True,
                         check=True)
    return int(out.stdout.strip())


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc only")
def test_tuned_malloc_keeps_freed_arrays_in_the_heap():
    plain, tuned = _faults("plain"), _faults("tuned")
    assert plain > 10_000  # the freed top of the heap is trimmed; fresh pages each time
    assert tuned < plain / 20


def test_the_cli_tunes_its_own_process_only(monkeypatch):
    from pymoo_sgr import _malloc
    from pymoo_sgr.cli import main

    calls = []
    monkeypatch.setattr("pymoo_sgr.cli.tune_malloc", lambda: calls.append(1) or True)
    assert main(["tasks", "list"]) == 0
    assert calls == [1]
    assert _malloc.tune_malloc.__module__ == "pymoo_sgr._malloc"
