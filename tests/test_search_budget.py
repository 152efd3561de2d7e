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
])
def test_a_bad_budget_is_one_error_naming_its_field(kwargs, field):
    with pytest.raises(SearchError) as info:
        SearchBudget(**kwargs)
    assert str(info.value).startswith(f"{field}: ")


def test_the_default_and_a_small_budget_are_fine():
    assert SearchBudget().runs == 6
    assert SearchBudget(runs=1, refine_gen=0, length_moves=0).refine_gen == 0
