"""pymoo_sgr.core._malloc: the CLI's glibc settings remove the page faults of array churn."""

from __future__ import annotations

import subprocess
import sys

import pytest

CHURN = r"""
import resource, sys
import numpy as np

def churn():  # page faults of 100 rounds of a generation's ~1.3 MB arrays, written, freed
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(100):
        arrays = [np.empty(162000) for _ in range(4)]
        for a in arrays:
            a[:] = 1.0
        del arrays, a
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before

if sys.argv[1] == "library":  # a user's process that imports and uses the package
    import pymoo_sgr
    pymoo_sgr.SGRProblem("paper:1")
elif sys.argv[1] == "cli":  # the pymoo-sgr command's own process
    from pymoo_sgr.cli import main
    assert main(["tasks", "list"]) == 0
print(churn())
"""


def _faults(mode: str) -> int:
    out = subprocess.run([sys.executable, "-c", CHURN, mode], capture_output=True, text=True,
                         check=True)
    return int(out.stdout.strip().splitlines()[-1])


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc only")
def test_the_cli_keeps_freed_arrays_in_the_heap_and_the_library_does_not():
    plain, library, cli = _faults("plain"), _faults("library"), _faults("cli")
    assert plain > 10_000  # glibc trims the freed top of the heap: fresh pages each time
    assert library > plain / 2  # importing the package leaves a user's process alone
    assert cli < plain / 20  # the pymoo-sgr command tunes its own process
