"""SGRProblem against the original implementation's own numbers (../shared/reference).

Fast tests use the compact copies in tests/data/ (every oracle record, 300 stored runs
per task); the slow ones replay all 1 400 stored runs per task from ../shared when it
is present. Thresholds are the issue's: ≥ 99.5 % per task and field, UND ≥ 98 %.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import DATA, SHARED_REFERENCE, all_outputs, load_npz
from pymoo_sgr import SGRProblem, paper_task
from reference import compare_oracle, compare_stored, min_rate


def _assert_rates(res: dict[str, tuple[int, int]], label: str) -> None:
    failing = {f: (a, n) for f, (a, n) in res.items() if n and a / n < min_rate(f)}
    assert not failing, f"{label}: agreement below threshold: {failing}"
    assert all(n > 0 for f, (_, n) in res.items() if f != "g8_flagged_is_flag")


def test_oracle_records(paper_problem):
    k, problem = paper_problem
    ref = load_npz(DATA / f"oracle_task{k}.npz")
    res = compare_oracle(problem, ref)
    _assert_rates(res, f"oracle task {k}")
    # the literal SPEC reproduces every non-flagged field: only fp-fragile UND may differ
    for field, (agree, n) in res.items():
        if field != "UND":
            assert agree == n, f"oracle task {k}: {field} differs on {n - agree} of {n}"
    und_ok, und_n = res["UND"]
    fragile = ref["rflag_und_fp_fragile"].sum()
    assert und_n - und_ok <= fragile


def test_oracle_segment_ends_match_task(paper_problem):
    k, problem = paper_problem
    ref = load_npz(DATA / f"oracle_task{k}.npz")
    np.testing.assert_array_equal(problem._ends, ref["end_points"])


def test_stored_runs_sample(paper_problem):
    k, problem = paper_problem
    res = compare_stored(problem, load_npz(DATA / f"stored_runs_task{k}.npz"))
    _assert_rates(res, f"stored runs task {k} (sample)")


def test_unreachable_records_report_shortfall(paper_problem):
    """SPEC §5.4 deviation: where the original found no cut, g9 reports the shortfall."""
    k, problem = paper_problem
    ref = load_npz(DATA / f"oracle_task{k}.npz")
    rows = np.flatnonzero(ref["tflag_no_cut"].any(axis=1))
    assert rows.size > 0
    out = all_outputs(problem, problem.x_from_psi(ref["genes"][rows]))
    no_cut = ref["tflag_no_cut"][rows]
    G = out["G"].reshape(len(rows), -1, 9)
    assert np.all(G[..., 8][no_cut] > 0)
    assert np.all(out["sgr_reached"][no_cut] == 0)  # pymoo returns it as 0.0 / 1.0
    assert np.all(out["sgr_n_bar"][no_cut] == problem.n_links)
    assert np.all(out["sgr_penalty"] > 0)


needs_shared = pytest.mark.skipif(not SHARED_REFERENCE.exists(),
                                  reason="../shared/reference not present")


@pytest.mark.slow
@needs_shared
@pytest.mark.parametrize("k", [1, 2, 3])
def test_all_stored_runs(k):
    problem = SGRProblem(paper_task(k))
    res = compare_stored(problem, load_npz(SHARED_REFERENCE / f"stored_runs_task{k}.npz"))
    assert sum(n for _, n in res.values()) > 0
    _assert_rates(res, f"stored runs task {k}")


@pytest.mark.slow
@needs_shared
@pytest.mark.parametrize("k", [1, 2, 3])
def test_shipped_oracle_equals_shared(k):
    """tests/data is a faithful copy of the shared oracle (genes and outputs)."""
    from tools.build_reference_data import oracle_arrays

    full = oracle_arrays(SHARED_REFERENCE / f"oracle_task{k}.json")
    ours = load_npz(DATA / f"oracle_task{k}.npz")
    assert full.keys() == ours.keys()
    for key in full:
        np.testing.assert_array_equal(full[key], ours[key], err_msg=key)
    tasks = json.loads((SHARED_REFERENCE / "tasks.json").read_text())["tasks"]
    assert len(tasks[k - 1]["targets"]) == ours["epsilon"].shape[1]
