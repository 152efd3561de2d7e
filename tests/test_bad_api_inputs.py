"""Bad input to the Python API: one clear error (an SGRError naming the argument), never a
numpy or Python error from deep inside (the command line's corpus is test_bad_inputs.py)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pymoo_sgr import SGRProblem, paper_task
from pymoo_sgr.core.errors import SGRError, TaskError
from pymoo_sgr.model.plan import PlanError, plan_totals
from pymoo_sgr.task.builders import box_around, wall_with_hole


@pytest.fixture(scope="module")
def problem():
    return SGRProblem(paper_task(1))


@pytest.mark.parametrize("travel", [False, True])
def test_an_empty_population_evaluates_to_nothing(travel):
    """As pymoo's evaluator does for an empty population: empty outputs of the right
    shapes (the search evaluates one when a stage has nothing left to try)."""
    p = SGRProblem(paper_task(1), travel=travel)
    out = p.evaluate(np.zeros((0, p.n_var)), return_as_dictionary=True,
                     return_values_of=["F", "G", "sgr_penalty", *p.PHENOTYPE_KEYS])
    assert out["F"].shape == (0, 5 + travel) and out["G"].shape == (0, 18)
    assert out["sgr_penalty"].shape == (0,) and out["sgr_theta_eps"].shape == (0, 2, 2)


@pytest.mark.parametrize(("call", "message"), [
    (lambda p: p.psi_from_x(5.0), r"x: expected shape \(96,\) or \(N, 96\), got \(\)"),
    (lambda p: p.psi_from_x("five"), "x: expected an array of numbers, got 'five'"),
])
def test_problem(problem, call, message):
    with pytest.raises(SGRError, match=message):
        call(problem)


def test_plan_totals_of_no_design():
    assert plan_totals(np.zeros((0, 2, 20, 2)), np.zeros((0, 2, 20))).shape == (0,)
    with pytest.raises(PlanError, match="method: expected 'auto', 'exact' or 'heuristic'"):
        plan_totals(np.zeros((0, 2, 20, 2)), np.zeros((0, 2, 20)), method="best")
    with pytest.raises(PlanError, match=r"at least one target and one link, got \(\)"):
        plan_totals(np.zeros(()), np.zeros(()))


def test_builders():
    with pytest.raises(TaskError, match="hole_width: an opening 500 cm wide removes every"):
        wall_with_hole((0, -40), (0, 40), 5, 80, (0, 0), 500)
    with pytest.raises(TaskError, match="half_size: 5 cm is not larger than the radius 5 cm"):
        box_around((0, 0), 5, 5, 80)
    assert len(box_around((0, 0), 5.5, 5, 80)) == 8  # just room inside: 2 cylinders a side


def test_search_workers_are_bounded():
    from pymoo_sgr.search import design_robot

    with pytest.raises(SGRError, match=r"workers: expected at most 256, got 10{21}"):
        design_robot(paper_task(1), workers=10**21, budget="tiny")


def test_load_design_verifies_by_default(problem, tmp_path):
    from pymoo_sgr.export import DesignFileError, design_to_dict, load_design

    x = np.random.default_rng(3).uniform(problem.xl, problem.xu)
    data = json.loads(json.dumps(design_to_dict(problem.decode(x))))
    data["configurations"][1]["ik"] += 1.0
    (tmp_path / "d.json").write_text(json.dumps(data))
    with pytest.raises(DesignFileError, match=r"configurations\[1\]\.ik: stored"):
        load_design(tmp_path / "d.json")
    assert load_design(tmp_path / "d.json", verify=False).configurations[1].ik == pytest.approx(
        data["configurations"][1]["ik"])
    data["configurations"][1]["ik"] = -5
    (tmp_path / "d.json").write_text(json.dumps(data))
    with pytest.raises(DesignFileError, match=r"configurations\[1\]\.ik: expected a number >= 0"):
        load_design(tmp_path / "d.json", verify=False)  # the ranges are always checked
