"""BBBC's ``noise="original"``: the big bang of the original's code, and setting 59."""

from __future__ import annotations

import json

import numpy as np
import pytest
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_sgr import SGRProblem, paper_settings, paper_task
from pymoo_sgr.algorithms import BBBC, algorithm_label, known_settings
from pymoo_sgr.algorithms.bbbc import original_big_bang
from pymoo_sgr.cli import main
from pymoo_sgr.study import StudySpec


@pytest.mark.parametrize("fixed_in_x", [False, True])
def test_the_original_scatter_ignores_the_joint_bounds(fixed_in_x):
    problem = SGRProblem(paper_task(1), fixed_in_x=fixed_in_x)
    centre = (problem.xl + problem.xu) / 2  # angles 0 (first joint: its fixed 0), lengths 47.5
    X = original_big_bang(centre, problem, 1, 4000, np.random.default_rng(0))
    psi = problem.psi_from_x(X)
    angles, lengths = psi[:, :-1, 1:], psi[:, -1]
    # angles: 0 + 180·U(−1, 1), clipped to [−179, 180]; far outside the joint bounds ±45°
    assert angles.min() == -179.0 and angles.max() < 180.0
    assert np.mean(np.abs(angles) > 45) == pytest.approx(0.75, abs=0.01)
    # lengths: 47.5 + 70·U(−1, 1), clipped to [25, 70]: about 34 % on each bound
    assert lengths.min() == 25.0 and lengths.max() == 70.0
    assert np.mean(lengths == 25.0) == pytest.approx((70 - 22.5) / 140, abs=0.02)
    np.testing.assert_array_equal(psi[:, :-1, 0], 0.0)  # the fixed first joint is kept
    # the k-th big bang scatters by 180°/k and lmax/k around the centre
    X4 = original_big_bang(centre, problem, 4, 4000, np.random.default_rng(1))
    d = problem.psi_from_x(X4) - problem.psi_from_x(centre)
    assert np.abs(d[:, :-1]).max() <= 45.0 and np.abs(d[:, :-1]).max() > 44.9
    assert np.abs(d[:, -1]).max() <= 17.5 and np.abs(d[:, -1]).max() > 17.4


def test_original_noise_in_a_run_and_its_errors():
    problem = SGRProblem(paper_task(1))
    res = minimize(problem, BBBC(pop_size=30, noise="original"), ("n_gen", 4), seed=3)
    other = minimize(problem, BBBC(pop_size=30, noise="original"), ("n_gen", 4), seed=3)
    textbook = minimize(problem, BBBC(pop_size=30), ("n_gen", 4), seed=3)
    np.testing.assert_array_equal(res.X, other.X)  # a fixed seed repeats the run
    assert not np.array_equal(res.pop.get("X"), textbook.pop.get("X"))
    assert np.abs(res.pop.get("X")).max() > 45.0  # the last big bang left the joint bounds
    with pytest.raises(ValueError, match="noise: expected one of"):
        BBBC(noise="wide")
    with pytest.raises(ValueError, match="needs an SGRProblem"):
        minimize(get_problem("sphere", n_var=3), BBBC(pop_size=10, noise="original"),
                 ("n_gen", 3), seed=1)


def test_setting_59_is_known_and_the_paper_settings_are_unchanged():
    known = known_settings()
    assert sorted(known) == list(range(1, 60))
    assert [known[i] for i in range(1, 59)] == paper_settings()
    s = known[59]
    assert (s.algorithm, s.params) == ("BBBC", {"noise": "original"})
    assert s.build(pop_size=10).noise == "original"
    assert algorithm_label(s.algorithm, s.params) == "BBBC (original noise)"
    assert algorithm_label("BBBC", {}) == "BBBC"
    assert algorithm_label("GA", {"noise": "original"}) == "GA"
    spec = StudySpec(tasks=["paper:1"], settings=[58, 59], runs=1, pop_size=10, n_gen=2)
    entry = spec.manifest()["settings"][1]
    assert entry == {"id": 59, "algorithm": "BBBC", "name": "BBBC original noise",
                     "params": {"noise": "original"}}
    assert StudySpec.from_manifest(json.loads(json.dumps(spec.manifest()))).settings == \
        spec.settings
    with pytest.raises(ValueError, match=r"unknown setting id 60 .*59 \(BBBC original noise\)"):
        StudySpec(settings=[60])


def test_setting_59_through_the_cli(tmp_path, capsys):
    assert main(["optimize", "paper:1", "--setting", "59", "--pop", "20", "--gen", "3",
                 "--seed", "1", "--out", str(tmp_path / "d"), "--display", "none",
                 "--no-plot"]) == 0
    meta = json.loads((tmp_path / "d" / "design.json").read_text())
    assert "BBBC original noise" in json.dumps(meta)
    assert main(["study", "run", str(tmp_path / "s"), "--tasks", "paper:1", "--settings",
                 "58-59", "--runs", "1", "--pop", "12", "--gen", "3", "--serial",
                 "--no-progress"]) == 0
    assert (tmp_path / "s" / "runs" / "paper-1" / "s059" / "r001.json").is_file()


def test_the_report_and_the_comparison_keep_the_two_bbbc_apart(tmp_path):
    """Settings 58 (textbook BBBC) and 59 (the original's big bang) are two algorithms in
    the study's report as in ``study compare``."""
    import csv

    from pymoo_sgr.study import StudySpec, analyze, run_study

    spec = StudySpec(tasks=["paper:1"], settings=[1, 58, 59], runs=2, pop_size=10, n_gen=3)
    assert run_study(tmp_path / "s", spec, serial=True, progress=False).ok
    report = analyze(tmp_path / "s")
    with (report.parent / "top_share.csv").open() as fh:
        algorithms = [r["algorithm"] for r in csv.DictReader(fh)]
    assert algorithms == ["GA", "BBBC", "BBBC (original noise)"]
