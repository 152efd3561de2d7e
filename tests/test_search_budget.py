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
    from pymoo_sgr.search.budget import GA_RUN_DESIGNS

    assert GA_RUN_DESIGNS == 500 * 500  # 500 initial designs + 499 generations of 500
    b = SearchBudget(runs=4, work=2.0, pop_size=10)
    assert b.run_share(3) == 2.0 * GA_RUN_DESIGNS * 3 // 4
    assert b.sample_cap() == 2.0 * GA_RUN_DESIGNS // 4 // (2 * 10)
    assert SearchBudget(work=0.0).run_share(3) is None and SearchBudget(work=0).sample_cap() is None
    # never fewer samples per node than per_dim
    assert SearchBudget(work=1e-6).sample_cap() == SamplerBudget().per_dim
