"""Seeded short runs of every algorithm configuration give exactly the pinned results.

The cases and how they were made: ``tests/tools/build_regression_runs.py``. A refactor
that keeps the algorithms' behaviour keeps these bit for bit.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from tools.build_regression_runs import run_case

CASES = json.loads((Path(__file__).parent / "data" / "regression_runs.json").read_text())


@pytest.mark.parametrize("case", CASES["cases"], ids=lambda c: f"task{c['task']}-{c['name']}")
def test_pinned_run(case):
    got = run_case(case["task"], case["algorithm"], case["kwargs"], case["ranking"])
    assert got["F"] == case["F"]
    assert got["x"] == case["x"]
    assert got["log"] == case["log"]
