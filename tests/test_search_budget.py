"""The search's budget is checked field by field, within the package's limits."""

from __future__ import annotations

import pytest

from pymoo_sgr.search import SamplerBudget, SearchBudget, SearchError


@pytest.mark.parametrize("kwargs, field", [
    ({"runs": 10**8}, "budget.runs"),
    ({"runs": True}, "budget.runs"),
    ({"pop_size": 0}, "budget.pop_size"),
    ({"n_gen": 2.5}, "budget.n_gen"),
    ({"prob_mut": 2.0}, "budget.prob_mut"),
    ({"samples": SamplerBudget(per_dim=10**9)}, "budget.samples.per_dim"),
    ({"samples": SamplerBudget(cap=10**12)}, "budget.samples.cap"),
    ({"samples": "many"}, "budget.samples"),
    ({"per_target": -1}, "budget.per_target"),
    ({"work": -0.5}, "budget.work"),
    ({"work": float("nan")}, "budget.work"),
    ({"work": "lots"}, "budget.work"),
    ({"fallback_pop": 0}, "budget.fallback_pop"),
    ({"fallback_gen": -1}, "budget.fallback_gen"),
])
def test_a_bad_budget_is_one_error_naming_its_field(kwargs, field):
    with pytest.raises(SearchError) as info:
        SearchBudget(**kwargs)
    assert str(info.value).startswith(f"{field}: ")


def test_the_default_and_a_small_budget_are_fine():
    assert SearchBudget().runs == 6
    assert SearchBudget(runs=1, refine_gen=0, length_moves=0).refine_gen == 0


def test_the_work_cap_is_a_share_of_one_paper_ga_run_per_run():
    from pymoo_sgr.search.budget import FIRST_RUNS, GA_OVERHEAD, GA_RUN_DESIGNS, ga_run_work

    assert GA_RUN_DESIGNS == 500 * 500  # 500 initial designs + 499 generations of 500
    assert ga_run_work(3) == GA_RUN_DESIGNS * (3 + GA_OVERHEAD)
    b = SearchBudget(runs=4, work=2.0, pop_size=10)
    unit = ga_run_work(3)
    # without the fallback every run has an equal share of the cap
    assert b.run_shares(3, fallback=False) == (int(2.0 / 4 * unit), int(2.0 / 4 * unit))
    # with it, the GA takes one paper GA run and the later runs share what is left
    later = (2.0 - 1.0 - 2.0 / 4 * FIRST_RUNS) / (4 - FIRST_RUNS)
    assert b.run_shares(3, fallback=True) == (int(2.0 / 4 * unit),
                                              int(max(later, 0.05) * unit))
    share = b.run_shares(3, fallback=False)[0]
    assert b.sample_cap(share, 3) == max(SamplerBudget().per_dim, share // (4 * 10 * 3))
    assert SearchBudget(work=0.0).run_shares(3, fallback=True) == (None, None)
    assert b.sample_cap(None, 3) is None
    # never fewer samples per node than per_dim
    assert SearchBudget(work=1e-6).sample_cap(1, 3) == SamplerBudget().per_dim
